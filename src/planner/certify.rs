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
use crate::geometry::bounds::point_box_distance_squared;
use crate::geometry::distance::point_segment_distance_squared;
use crate::geometry::{
    Vec2, WorldShape, bounding_box, point_segment_distance, point_shape_distance,
    segment_shape_distance,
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

/// Largest degree certified without allocation.
const MAX_POINTS: usize = 16;

/// The running state of one obstacle's certification.
struct Search<'a> {
    shape: &'a WorldShape,
    center: Vec2,
    radius: f64,
    tolerance: f64,
    upper: f64,
    witness: Witness,
    lower: f64,
    budget: usize,
    /// Bounds at or above this cannot change the clearance over all obstacles
    /// (another obstacle is already known to be that close): stop refining there.
    ceiling: f64,
    /// The pieces still to refine, nearest first by their boxes' gap (m).
    order: Vec<(f64, usize)>,
}

impl Search<'_> {
    fn consider(&mut self, p: Vec2, piece: usize, s: f64) {
        let d = point_shape_distance(p, self.shape);
        if d < self.upper {
            self.upper = d;
            self.witness = Witness { piece, s, point: p };
        }
    }

    fn close(&mut self, bound: f64) {
        self.lower = self.lower.min(bound);
    }

    /// Bound the sub-curve with control points `pts` (parameters s0..s1 of `piece`).
    fn refine(&mut self, pts: &[Vec2], piece: usize, s0: f64, s1: f64) {
        let n = pts.len();
        let (a, b) = (pts[0], pts[n - 1]);
        let eps = pts
            .iter()
            .map(|q| point_segment_distance_squared(*q, a, b))
            .fold(0.0, f64::max)
            .sqrt()
            + ROUNDING;
        // The bounding circle gives a cheap lower bound first.
        let coarse = (point_segment_distance(self.center, a, b) - self.radius - eps).max(0.0);
        if coarse >= self.upper.min(self.ceiling) - self.tolerance {
            return self.close(coarse);
        }
        let chord = segment_shape_distance(a, b, self.shape);
        let bound = (chord - eps).max(0.0);
        // The end points are on the curve; they can only improve the upper
        // bound when the chord, which is no farther, is below it.
        if chord < self.upper {
            self.consider(a, piece, s0);
            self.consider(b, piece, s1);
        }
        if eps <= self.tolerance
            || bound >= self.upper.min(self.ceiling) - self.tolerance
            || self.budget == 0
        {
            return self.close(bound);
        }
        self.budget -= 1;
        let mut left = [Vec2::zeros(); MAX_POINTS];
        let mut right = [Vec2::zeros(); MAX_POINTS];
        let mut work = [Vec2::zeros(); MAX_POINTS];
        work[..n].copy_from_slice(pts);
        left[0] = work[0];
        right[n - 1] = work[n - 1];
        for j in 1..n {
            for i in 0..n - j {
                work[i] = (work[i] + work[i + 1]) * 0.5;
            }
            left[j] = work[0];
            right[n - 1 - j] = work[n - 1 - j];
        }
        let sm = 0.5 * (s0 + s1);
        self.refine(&left[..n], piece, s0, sm);
        self.refine(&right[..n], piece, sm, s1);
    }
}

/// Certify `pieces` against one obstacle.
pub fn certify_obstacle(pieces: &[Bezier], shape: &WorldShape, tolerance: f64) -> ObstacleBound {
    let boxes: Vec<(Vec2, Vec2)> = pieces.iter().map(|p| bounding_box(&p.points)).collect();
    let mut search = Search::start(pieces, &boxes, shape, tolerance);
    search.run(pieces, f64::INFINITY);
    search.bound()
}

/// Certify `pieces` against every obstacle. The bound is tight (within
/// `tolerance`) for the obstacle closest to the curve and for any below
/// `floor` (the margin: violations are measured exactly); for the others it
/// is a rigorous lower bound at least `floor`, refined only until it cannot
/// be the smallest.
pub fn certify_all<'a>(
    pieces: &[Bezier],
    shapes: impl Iterator<Item = &'a WorldShape>,
    tolerance: f64,
    floor: f64,
) -> Vec<ObstacleBound> {
    let boxes: Vec<(Vec2, Vec2)> = pieces.iter().map(|p| bounding_box(&p.points)).collect();
    let mut searches: Vec<Search<'_>> = shapes
        .map(|shape| Search::start(pieces, &boxes, shape, tolerance))
        .collect();
    // Nearest first, by each obstacle's first upper bound (a point on the
    // curve): the closest obstacle is then usually refined first, and its
    // clearance is the ceiling the others are refined to. Ordered by their
    // bounding circles instead, a third more sub-curves were examined.
    let mut order: Vec<usize> = (0..searches.len()).collect();
    order.sort_unstable_by(|&a, &b| searches[a].upper.total_cmp(&searches[b].upper));
    let mut ceiling = f64::INFINITY;
    for i in order {
        let search = &mut searches[i];
        search.run(pieces, ceiling.max(floor + tolerance));
        ceiling = ceiling.min(search.upper);
    }
    searches.iter().map(Search::bound).collect()
}

impl<'a> Search<'a> {
    /// The search on one obstacle before any refinement: the pieces that may
    /// come nearer than the end points of the nearest piece, nearest first,
    /// and those end points as the first upper bound.
    fn start(
        pieces: &[Bezier],
        boxes: &[(Vec2, Vec2)],
        shape: &'a WorldShape,
        tolerance: f64,
    ) -> Self {
        let (center, radius) = shape.bounding_circle();
        // Squared distances from the centre to the boxes first: a square root
        // only for the pieces that stay.
        let order: Vec<(f64, usize)> = boxes
            .iter()
            .enumerate()
            .map(|(k, &b)| (point_box_distance_squared(center, b), k))
            .collect();
        let mut search = Search {
            shape,
            center,
            radius,
            tolerance,
            upper: f64::INFINITY,
            witness: Witness {
                piece: 0,
                s: 0.0,
                point: pieces[0].points[0],
            },
            lower: f64::INFINITY,
            budget: BRANCH_BUDGET,
            ceiling: f64::INFINITY,
            order,
        };
        let nearest = search.order.iter().min_by(|a, b| a.0.total_cmp(&b.0));
        if let Some(&(_, k)) = nearest {
            let pts = &pieces[k].points;
            search.consider(pts[0], k, 0.0);
            search.consider(pts[pts.len() - 1], k, 1.0);
        }
        // A piece whose box is no nearer than a point already found can
        // neither lower the bound nor improve the witness: left out (with
        // room for rounding, so that no nearer piece is).
        let reach = (search.upper + radius + ROUNDING).powi(2);
        search.order.retain(|&(d2, _)| d2 < reach);
        for entry in &mut search.order {
            entry.0 = entry.0.sqrt() - radius;
        }
        search.order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        search
    }

    /// Refine every piece left in the order, nearest first: the upper bound
    /// tightens early and far pieces are then rejected by their box alone.
    fn run(&mut self, pieces: &[Bezier], ceiling: f64) {
        self.ceiling = ceiling;
        for (box_gap, k) in std::mem::take(&mut self.order) {
            let pts = &pieces[k].points;
            if box_gap >= self.upper.min(self.ceiling) {
                self.close(box_gap);
            } else if pts.len() > MAX_POINTS {
                // Beyond the stack arrays: bound by the hull's box alone (still rigorous).
                self.close(box_gap.max(0.0));
            } else {
                self.refine(pts, k, 0.0, 1.0);
            }
        }
    }

    fn bound(&self) -> ObstacleBound {
        ObstacleBound {
            lower: self.lower.min(self.upper),
            upper: self.upper,
            witness: self.witness,
        }
    }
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
