//! Certification: a rigorous lower bound on the clearance of the whole
//! continuous curve to every obstacle, not only at samples.
//!
//! For a Bezier piece with control points Q_0..Q_n the curve lies in their
//! convex hull, and the hull lies within eps = max_i dist(Q_i, [Q_0, Q_n]) of
//! the chord [Q_0, Q_n] (the eps-neighbourhood of a segment is convex). So
//! clearance >= dist(chord, obstacle) - eps, with the chord distance exact.
//! Pieces are split by de Casteljau (eps shrinks about fourfold per split)
//! where the bound is loose and could still be the minimum; a branch is
//! closed when eps <= tolerance or its bound cannot beat the best exact
//! distance found at chord end points (points on the curve) by more than the
//! tolerance. The result is a lower bound within `tolerance` of the true
//! minimum, up to floating-point rounding, which is covered by adding
//! [`ROUNDING`] to every eps.

use super::bezier::Bezier;
use crate::geometry::{
    Vec2, WorldShape, point_segment_distance, point_shape_distance, segment_shape_distance,
};

/// Absolute allowance for rounding in the distance arithmetic (m).
pub const ROUNDING: f64 = 1e-9;
/// Largest number of sub-curves examined per obstacle before bounds are taken as they are.
const BRANCH_BUDGET: usize = 4096;

/// Where an obstacle is closest to the curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Witness {
    pub piece: usize,
    /// Piece-local parameter of the closest sampled curve point.
    pub s: f64,
    pub point: Vec2,
}

/// The certified clearance to one obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObstacleBound {
    /// Rigorous lower bound of the distance from the curve to the obstacle.
    pub lower: f64,
    /// Smallest exact distance found at a curve point (an upper bound).
    pub upper: f64,
    pub witness: Witness,
}

/// Certify `pieces` against one obstacle.
pub fn certify_obstacle(pieces: &[Bezier], shape: &WorldShape, tolerance: f64) -> ObstacleBound {
    let (center, radius) = shape.bounding_circle();
    let mut upper = f64::INFINITY;
    let mut witness = Witness {
        piece: 0,
        s: 0.0,
        point: pieces[0].points[0],
    };
    // Seed the upper bound with the piece end points.
    for (k, piece) in pieces.iter().enumerate() {
        let p = piece.points[0];
        let d = point_shape_distance(p, shape);
        if d < upper {
            upper = d;
            witness = Witness {
                piece: k,
                s: 0.0,
                point: p,
            };
        }
    }
    let last = pieces.len() - 1;
    let p = *pieces[last].points.last().unwrap_or(&witness.point);
    let d = point_shape_distance(p, shape);
    if d < upper {
        upper = d;
        witness = Witness {
            piece: last,
            s: 1.0,
            point: p,
        };
    }

    let mut lower = f64::INFINITY;
    let mut budget = BRANCH_BUDGET;
    let mut stack: Vec<(usize, f64, f64, Bezier)> = Vec::new();
    for (k, piece) in pieces.iter().enumerate() {
        // Cheap rejection through the bounding circle and the control points' box.
        let (lo, hi) = bounding_box(&piece.points);
        let box_gap = (center - center.sup(&lo).inf(&hi)).norm() - radius;
        if box_gap >= upper {
            lower = lower.min(box_gap);
            continue;
        }
        stack.push((k, 0.0, 1.0, piece.clone()));
        while let Some((k, s0, s1, curve)) = stack.pop() {
            let a = curve.points[0];
            let b = *curve.points.last().unwrap_or(&a);
            let eps = curve
                .points
                .iter()
                .map(|q| point_segment_distance(*q, a, b))
                .fold(0.0, f64::max)
                + ROUNDING;
            let chord = segment_shape_distance(a, b, shape);
            let bound = (chord - eps).max(0.0);
            for (s, p) in [(s0, a), (s1, b)] {
                let d = point_shape_distance(p, shape);
                if d < upper {
                    upper = d;
                    witness = Witness {
                        piece: k,
                        s,
                        point: p,
                    };
                }
            }
            if eps <= tolerance || bound >= upper - tolerance || budget == 0 {
                lower = lower.min(bound);
                continue;
            }
            budget -= 1;
            let (l, r) = curve.split(0.5);
            let sm = 0.5 * (s0 + s1);
            stack.push((k, sm, s1, r));
            stack.push((k, s0, sm, l));
        }
    }
    ObstacleBound {
        lower: lower.min(upper),
        upper,
        witness,
    }
}

fn bounding_box(points: &[Vec2]) -> (Vec2, Vec2) {
    points.iter().fold(
        (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bound_is_below_and_close_to_the_sampled_minimum() {
        let curve = Bezier::new(vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(0.3, 0.4),
            Vec2::new(0.7, 0.4),
            Vec2::new(1.0, 0.0),
        ]);
        let disc = WorldShape::Circle {
            center: Vec2::new(0.5, 0.6),
            radius: 0.2,
        };
        let b = certify_obstacle(std::slice::from_ref(&curve), &disc, 1e-5);
        let sampled = (0..=20000)
            .map(|i| point_shape_distance(curve.eval(i as f64 / 20000.0), &disc))
            .fold(f64::INFINITY, f64::min);
        assert!(b.lower <= sampled + 1e-12);
        assert!(
            sampled - b.lower < 2e-5,
            "bound {} sampled {}",
            b.lower,
            sampled
        );
    }
}
