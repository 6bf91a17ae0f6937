//! Measuring a planned path, for those who read it (plan JSON and text, the
//! recording, the comparison): its arc length, its smallest radius of
//! curvature at the samples (Eq. 26, with the Bernstein basis tabulated once,
//! as Section 3.7 suggests for Eqs. 19-25) and its continuity at the joints
//! between pieces.
//!
//! Planning does not measure its own path: the controller never reads these
//! figures, and a plan's time is the time to find and certify it. Every
//! planner's path is measured here alike, a sampling planner's polyline as
//! degree-1 pieces: a corner is a G0 joint and has no radius.
//!
//! Limitation: the radius is the smallest at `SAMPLES` points per piece, not
//! over the whole curve; a sharper bend between two samples is missed.

use super::bezier::{BernsteinBasis, Bezier, radius_of_curvature};
use crate::geometry::{Vec2, cross};

/// Geometric smoothness at the joints between pieces, ordered G0 < G1 < G2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
pub enum Continuity {
    G0,
    G1,
    G2,
}

/// A path's shape, measured on demand (`Plan::metrics`, [`measure`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Metrics {
    /// Arc length (m).
    pub length: f64,
    /// Smallest radius of curvature at the sample points (m); zero at a corner.
    pub min_radius: f64,
    pub continuity: Continuity,
}

/// Samples per piece for length and curvature.
pub const SAMPLES: usize = 9;

/// Length, smallest radius and continuity of `pieces`. No pieces (a refused
/// plan) measure zero length, zero radius and G0.
pub fn measure(pieces: &[Bezier]) -> Metrics {
    if pieces.is_empty() {
        return Metrics {
            length: 0.0,
            min_radius: 0.0,
            continuity: Continuity::G0,
        };
    }
    let (mut pts, mut d1, mut d2) = (Vec::new(), Vec::new(), Vec::new());
    let mut basis: Option<BernsteinBasis> = None;
    let mut length = 0.0;
    let mut min_radius = f64::INFINITY;
    let mut continuity = Continuity::G2;
    let mut last: Option<(Vec2, Vec2, Vec2)> = None;
    for piece in pieces {
        let basis = match basis.take() {
            Some(b) if b.degree == piece.degree() => basis.insert(b),
            _ => basis.insert(BernsteinBasis::new(piece.degree(), SAMPLES)),
        };
        basis.sample(piece, &mut pts, &mut d1, &mut d2);
        length += pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum::<f64>();
        for (a, b) in d1.iter().zip(&d2) {
            min_radius = min_radius.min(radius_of_curvature(*a, *b));
        }
        if let Some(end) = last {
            let joint = joint_continuity(end, (pts[0], d1[0], d2[0]), length);
            continuity = continuity.min(joint);
        }
        let k = pts.len() - 1;
        last = Some((pts[k], d1[k], d2[k]));
    }
    if continuity == Continuity::G0 {
        // A corner has no radius: a path that turns there asks for zero.
        min_radius = 0.0;
    }
    Metrics {
        length,
        min_radius,
        continuity,
    }
}

/// The continuity where a piece ending at (point, velocity, acceleration)
/// `a` meets one starting at `b`; `scale` (m) sets the position tolerance.
fn joint_continuity(a: (Vec2, Vec2, Vec2), b: (Vec2, Vec2, Vec2), scale: f64) -> Continuity {
    let tol = 1e-9 * scale.max(1.0);
    if (a.0 - b.0).norm() > tol {
        return Continuity::G0;
    }
    let (ta, tb) = (a.1.normalize(), b.1.normalize());
    if cross(ta, tb).abs() > 1e-7 || ta.dot(&tb) < 0.0 {
        return Continuity::G0;
    }
    let curvature = |d1: Vec2, d2: Vec2| cross(d1, d2) / d1.norm().powi(3);
    let (ka, kb) = (curvature(a.1, a.2), curvature(b.1, b.2));
    if (ka - kb).abs() > 1e-6 * (1.0 + ka.abs().max(kb.abs())) {
        return Continuity::G1;
    }
    Continuity::G2
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(a: (f64, f64), b: (f64, f64)) -> Bezier {
        Bezier::new(vec![Vec2::new(a.0, a.1), Vec2::new(b.0, b.1)])
    }

    #[test]
    fn a_polyline_measures_its_length_and_its_corner() {
        let straight = [line((0.0, 0.0), (1.0, 0.0)), line((1.0, 0.0), (3.0, 0.0))];
        let m = measure(&straight);
        assert!((m.length - 3.0).abs() < 1e-12);
        assert_eq!(
            (m.min_radius, m.continuity),
            (f64::INFINITY, Continuity::G2)
        );
        let turning = [line((0.0, 0.0), (1.0, 0.0)), line((1.0, 0.0), (1.0, 2.0))];
        let m = measure(&turning);
        assert!((m.length - 3.0).abs() < 1e-12);
        assert_eq!((m.min_radius, m.continuity), (0.0, Continuity::G0));
    }

    #[test]
    fn a_quarter_circle_measures_its_radius_and_g1_at_a_straight_join() {
        // The quadratic through (1,0), (1,1), (0,1) bends tightest at its
        // middle: radius |p'|^3 / |p' x p''| = 2^1.5 / 4 at s = 1/2.
        let arc = Bezier::new(vec![
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ]);
        let m = measure(std::slice::from_ref(&arc));
        assert!((m.min_radius - 2f64.powf(1.5) / 4.0).abs() < 1e-12);
        // Joined tangentially to a straight quadratic: curvature jumps.
        let on = Bezier::new(vec![
            Vec2::new(0.0, 1.0),
            Vec2::new(-1.0, 1.0),
            Vec2::new(-2.0, 1.0),
        ]);
        assert_eq!(measure(&[arc, on]).continuity, Continuity::G1);
        assert_eq!(measure(&[]).continuity, Continuity::G0);
    }
}
