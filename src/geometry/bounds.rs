//! Axis-aligned bounding boxes, as (min corner, max corner): the broad phase
//! of the planner's certification (boxes of Bezier control polygons, which
//! hold their pieces) and of the nearest-point query on a sampled path
//! (boxes of runs of its segments).

use super::Vec2;

/// The smallest box holding `points`; inverted (min +inf, max -inf) when
/// there are none.
pub fn bounding_box(points: &[Vec2]) -> (Vec2, Vec2) {
    points.iter().fold(
        (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    )
}

/// Distance from `p` to the box (0 inside): a lower bound of its distance
/// to anything the box holds.
pub fn point_box_distance(p: Vec2, (lo, hi): (Vec2, Vec2)) -> f64 {
    point_box_distance_squared(p, (lo, hi)).sqrt()
}

/// The square of [`point_box_distance`].
#[inline]
pub fn point_box_distance_squared(p: Vec2, (lo, hi): (Vec2, Vec2)) -> f64 {
    (p - p.sup(&lo).inf(&hi)).norm_squared()
}

/// Squared distance between two boxes (0 when they overlap): a lower bound
/// of the squared distance between anything the one holds and anything the
/// other holds.
#[inline]
pub fn box_box_distance_squared((lo1, hi1): (Vec2, Vec2), (lo2, hi2): (Vec2, Vec2)) -> f64 {
    let gap = (lo2 - hi1).sup(&(lo1 - hi2)).sup(&Vec2::zeros());
    gap.norm_squared()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_holds_its_points_and_bounds_distances_from_below() {
        let points = [
            Vec2::new(0.0, 1.0),
            Vec2::new(2.0, -1.0),
            Vec2::new(1.0, 3.0),
        ];
        let b = bounding_box(&points);
        assert_eq!(b, (Vec2::new(0.0, -1.0), Vec2::new(2.0, 3.0)));
        assert_eq!(point_box_distance(Vec2::new(1.0, 0.0), b), 0.0);
        assert_eq!(point_box_distance(Vec2::new(5.0, 7.0), b), 5.0);
        assert_eq!(point_box_distance(Vec2::new(-1.0, 0.0), b), 1.0);
    }
}
