//! The five-obstacle scene every 0.1 s from t = 0 to 100 s (1001 plans, as in
//! the paper's Table 2) with one stateful planner: every plan certified or
//! repaired, clearance at least the margin (checked independently), G2 at
//! every joint between pieces, and the path short and steady.

mod common;

use std::collections::HashMap;

use common::{assert_certified_and_checked, end_tangents, samples, scene_and_planner};
use gtvp::geometry::{Vec2, cross, curve_distance};
use gtvp::planner::{PathPlanner, PlanStatus, Side};

fn signed_curvature(d1: Vec2, d2: Vec2) -> f64 {
    cross(d1, d2) / d1.norm().powi(3)
}

/// Hausdorff distance between two densely sampled paths, by brute force:
/// every sample of one against every segment of the other's polyline.
fn hausdorff(a: &[Vec2], b: &[Vec2]) -> f64 {
    let one = |a: &[Vec2], b: &[Vec2]| {
        a.iter()
            .map(|p| {
                b.windows(2)
                    .map(|w| seg_dist(*p, w[0], w[1]))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    };
    one(a, b).max(one(b, a))
}

fn seg_dist(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(&ab) / ab.norm_squared().max(1e-300)).clamp(0.0, 1.0);
    (a + ab * t - p).norm()
}

#[test]
fn thousand_and_one_plans_are_certified_g2_short_and_steady() {
    let (scene, mut planner) = scene_and_planner("five_obstacles");
    let margin = planner.params().margin;
    // README: safety 15 mm + link radius 20 mm + the default snake's chord allowance 32.1 mm.
    assert!((margin - 0.0671).abs() < 0.00005, "margin {margin}");

    let mut sides: HashMap<String, Side> = HashMap::new();
    let mut switches = 0;
    let mut repaired = 0;
    let mut lengths = HashMap::new();
    let mut previous: Option<Vec<Vec2>> = None;
    let mut changes = Vec::new();
    for i in 0..=1000 {
        let t = i as f64 / 10.0;
        let problem = scene.problem_at(t);
        let plan = planner.plan(&problem, 0.0);
        let what = format!("t = {t:.1}");
        assert_certified_and_checked(&plan, &problem.obstacles, &what);
        repaired += usize::from(plan.status == PlanStatus::Repaired);

        let (a, b) = end_tangents(&plan.pieces);
        assert!(
            (a - Vec2::new(1.0, 0.0)).norm() < 1e-9 && (b - Vec2::new(1.0, 0.0)).norm() < 1e-9,
            "{what}"
        );
        // G2 at every joint, measured here from the pieces themselves.
        for w in plan.pieces.windows(2) {
            let (l, r) = (&w[0], &w[1]);
            let (l1, r1) = (l.derivative(), r.derivative());
            let (l2, r2) = (l1.derivative(), r1.derivative());
            assert!(
                (l.eval(1.0) - r.eval(0.0)).norm() < 1e-12,
                "{what}: gap at a joint"
            );
            let (tl, tr) = (l1.eval(1.0), r1.eval(0.0));
            assert!(
                cross(tl.normalize(), tr.normalize()).abs() < 1e-9 && tl.dot(&tr) > 0.0,
                "{what}: tangent jump"
            );
            let (kl, kr) = (
                signed_curvature(tl, l2.eval(1.0)),
                signed_curvature(tr, r2.eval(0.0)),
            );
            assert!(
                (kl - kr).abs() <= 1e-6 * (1.0 + kl.abs()),
                "{what}: curvature jump {kl} vs {kr}"
            );
        }
        for o in plan.obstacles.iter().filter(|o| o.blocking) {
            let side = o.side.expect("a blocking obstacle has a side");
            if let Some(old) = sides.insert(o.name.clone(), side)
                && old != side
            {
                switches += 1;
            }
        }
        if [90, 95, 100].contains(&(t as i32)) && (t - t.round()).abs() < 1e-9 {
            lengths.insert(t as i32, plan.metrics().length);
        }
        let now = samples(&plan.pieces, 32);
        if t >= 83.0
            && let Some(prev) = &previous
        {
            let h = hausdorff(&now, prev);
            // The pruned distance that ranks the planner's candidates and the
            // comparison's change column agrees with this brute-force one.
            let pruned = curve_distance(&now, prev);
            assert!(
                (pruned - h).abs() < 1e-9,
                "{what}: pruned change {pruned} vs {h}"
            );
            changes.push(h);
        }
        previous = Some(now);
    }
    changes.sort_by(f64::total_cmp);
    let median = changes[changes.len() / 2];
    let largest = changes[changes.len() - 1];
    println!(
        "1001 plans: {repaired} repaired, {switches} side switches; length at 90/95/100 s: {:.1}/{:.1}/{:.1} mm; \
         change over 83..100 s: median {:.2} mm, largest {:.2} mm",
        lengths[&90] * 1e3,
        lengths[&95] * 1e3,
        lengths[&100] * 1e3,
        median * 1e3,
        largest * 1e3
    );
    // The obstacles cross the line in one direction each: no side ever flips.
    assert_eq!(switches, 0);
    // Shortest 35 mm-clearance paths at t = 100 s are 2080-2120 mm; this margin is larger.
    assert!(
        lengths[&90] > 2000.0e-3 && lengths[&90] < 2150.0e-3,
        "{}",
        lengths[&90]
    );
    assert!(
        lengths[&100] > 2080.0e-3 && lengths[&100] < 2350.0e-3,
        "{}",
        lengths[&100]
    );
    // Steady: consecutive plans stay close (RRT-Connect jumps by 400-700 mm).
    assert!(median < 5e-3, "median change {median}");
    assert!(largest < 30e-3, "largest change {largest}");
}
