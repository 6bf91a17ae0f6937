//! Section 5 of the paper: the circle proof (Eqs. 34-44), checked numerically
//! on the whole curve rather than only at p(0.5).

use gtvp::geometry::Vec2;
use gtvp::planner::Bezier;

/// Eq. 44. (The paper's k here is y0 / r, not the scale coefficient.)
fn f(k: f64) -> f64 {
    5.0 * 3f64.sqrt() * (4.0 - k * k).sqrt() + k - 16.0
}

#[test]
fn f_of_k_is_non_negative_on_the_unit_interval() {
    let n = 100_000;
    let mut max_at = 0.0;
    let mut max = f64::NEG_INFINITY;
    for i in 0..=n {
        let k = i as f64 / n as f64;
        let v = f(k);
        assert!(v >= -1e-12, "f({k}) = {v}");
        if v > max {
            max = v;
            max_at = k;
        }
    }
    assert!((f(0.0) - 1.3205).abs() < 1e-4, "f(0) = {}", f(0.0));
    assert!(f(1.0).abs() < 1e-12);
    // The paper's "1/sqrt(1)9" is 1/sqrt(19): f rises up to it and falls after.
    assert!(
        (max_at - 1.0 / 19f64.sqrt()).abs() < 1e-4,
        "maximum at {max_at}"
    );
}

/// The Section 5 construction: O0 at the origin, the circle centred y0 below
/// it, E1..E4 by Eq. 34, amplified with k = 2, between x_start and x_end.
fn section5_curve(r: f64, y0: f64, reach: f64) -> Bezier {
    let xi = (4.0 * r * r - y0 * y0).sqrt() - 3f64.sqrt() * y0;
    let half = (r * r - y0 * y0).sqrt();
    let e = [
        Vec2::new(-half, 0.0),
        Vec2::new(-xi / 4.0, 3f64.sqrt() * xi / 4.0),
        Vec2::new(xi / 4.0, 3f64.sqrt() * xi / 4.0),
        Vec2::new(half, 0.0),
    ];
    let mut p = vec![Vec2::new(-reach, 0.0)];
    p.extend(e.iter().map(|e| e * 2.0));
    p.push(Vec2::new(reach, 0.0));
    Bezier::new(p)
}

#[test]
fn section5_quintic_stays_outside_the_circle() {
    for r in [0.05, 0.15, 0.5, 2.0] {
        for i in 1..100 {
            let k = i as f64 / 100.0;
            let y0 = k * r;
            let half = (r * r - y0 * y0).sqrt();
            for reach_factor in [1.0, 1.5, 3.0, 10.0] {
                // x_start and x_end at or beyond the amplified x_left and x_right.
                let reach = (2.0 * half * reach_factor).max(2.0 * half + 1e-9);
                let curve = section5_curve(r, y0, reach);
                let centre = Vec2::new(0.0, -y0);
                let closest = (0..=20_000)
                    .map(|j| (curve.eval(j as f64 / 20_000.0) - centre).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    closest > r,
                    "r {r} k {k} reach {reach}: the curve comes within {closest} of the centre"
                );
            }
        }
    }
}

#[test]
fn section5_midpoint_matches_eq_40() {
    // p(0.5) has height 10 (1/2)^3 (sqrt(3)/4) xi (Eq. 40).
    let (r, y0): (f64, f64) = (1.0, 0.3);
    let xi = (4.0 * r * r - y0 * y0).sqrt() - 3f64.sqrt() * y0;
    let p = section5_curve(r, y0, 3.0).eval(0.5);
    assert!((p.y - 10.0 * 0.125 * 3f64.sqrt() / 4.0 * xi).abs() < 1e-12);
}
