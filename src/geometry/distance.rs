//! Exact Euclidean distances between points, segments and shapes.
//!
//! Distances are unsigned: a point or segment touching or inside a shape is at
//! distance 0. The planner's certification is built on
//! [`segment_shape_distance`]; tests check it against an independent
//! dense-sampling computation.

use super::bounds::{bounding_box, box_box_distance_squared, point_box_distance_squared};
use super::shape::{crosses_ray, edges};
use super::{Vec2, WorldShape, cross};

/// Squared distance from `p` to the segment `ab`.
#[inline]
pub fn point_segment_distance_squared(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + ab * t - p).norm_squared()
}

/// Distance from `p` to the segment `ab`.
#[inline]
pub fn point_segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    point_segment_distance_squared(p, a, b).sqrt()
}

/// True when the closed segments `ab` and `cd` share a point.
#[inline]
pub fn segments_intersect(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> bool {
    let d1 = cross(d - c, a - c);
    let d2 = cross(d - c, b - c);
    let d3 = cross(b - a, c - a);
    let d4 = cross(b - a, d - a);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    // Collinear or touching cases: an end point lies on the other segment.
    (d1 == 0.0 && point_segment_distance(a, c, d) == 0.0)
        || (d2 == 0.0 && point_segment_distance(b, c, d) == 0.0)
        || (d3 == 0.0 && point_segment_distance(c, a, b) == 0.0)
        || (d4 == 0.0 && point_segment_distance(d, a, b) == 0.0)
}

/// Squared distance between the segments `ab` and `cd` (0 when they intersect).
#[inline]
pub fn segment_segment_distance_squared(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    point_segment_distance_squared(a, c, d)
        .min(point_segment_distance_squared(b, c, d))
        .min(point_segment_distance_squared(c, a, b))
        .min(point_segment_distance_squared(d, a, b))
}

/// Distance between the segments `ab` and `cd` (0 when they intersect).
#[inline]
pub fn segment_segment_distance(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> f64 {
    segment_segment_distance_squared(a, b, c, d).sqrt()
}

/// Distance from `p` to a shape (0 inside).
pub fn point_shape_distance(p: Vec2, shape: &WorldShape) -> f64 {
    match shape {
        WorldShape::Circle { center, radius } => ((p - center).norm() - radius).max(0.0),
        WorldShape::Polygon { vertices, .. } => {
            let mut best = f64::INFINITY;
            let mut inside = false;
            for (c, d) in edges(vertices) {
                inside ^= crosses_ray(p, c, d);
                if point_box_distance_squared(p, (c.inf(&d), c.sup(&d))) < best {
                    best = best.min(point_segment_distance_squared(p, c, d));
                }
            }
            if inside { 0.0 } else { best.sqrt() }
        }
    }
}

/// True when `p` is closer than `d` to a shape. A polygon's box rejects
/// most points before the exact distance is taken.
pub fn point_within(p: Vec2, shape: &WorldShape, d: f64) -> bool {
    if let WorldShape::Polygon { vertices, .. } = shape
        && point_box_distance_squared(p, bounding_box(vertices)) >= d * d
    {
        return false;
    }
    point_shape_distance(p, shape) < d
}

/// Distance from the segment `ab` to a shape (0 when it touches or enters it).
pub fn segment_shape_distance(a: Vec2, b: Vec2, shape: &WorldShape) -> f64 {
    match shape {
        WorldShape::Circle { center, radius } => {
            (point_segment_distance(*center, a, b) - radius).max(0.0)
        }
        WorldShape::Polygon { vertices, .. } => {
            let chord = (a.inf(&b), a.sup(&b));
            let mut best = f64::INFINITY;
            let mut inside = false;
            for (c, d) in edges(vertices) {
                inside ^= crosses_ray(a, c, d);
                // An edge whose box is no nearer than the nearest edge so far
                // cannot be nearer (a crossing edge's box overlaps: gap 0).
                if box_box_distance_squared(chord, (c.inf(&d), c.sup(&d))) < best {
                    let dd = segment_segment_distance_squared(a, b, c, d);
                    if dd == 0.0 {
                        return 0.0;
                    }
                    best = best.min(dd);
                }
            }
            // Crossing no edge, the segment is wholly inside or wholly outside.
            if inside { 0.0 } else { best.sqrt() }
        }
    }
}

/// Exact distance between two shapes (0 when they overlap or one contains
/// the other).
pub fn shape_distance(a: &WorldShape, b: &WorldShape) -> f64 {
    match (a, b) {
        (WorldShape::Circle { center, radius }, other)
        | (other, WorldShape::Circle { center, radius }) => {
            (point_shape_distance(*center, other) - radius).max(0.0)
        }
        (WorldShape::Polygon { vertices: va, .. }, WorldShape::Polygon { vertices: vb, .. }) => {
            if va.is_empty() || vb.is_empty() || b.contains(va[0]) || a.contains(vb[0]) {
                return 0.0;
            }
            let m = va.len();
            (0..m)
                .map(|k| segment_shape_distance(va[k], va[(k + 1) % m], b))
                .fold(f64::INFINITY, f64::min)
        }
    }
}

/// The point of `shape` closest to `p` (p itself when inside).
pub fn closest_point(p: Vec2, shape: &WorldShape) -> Vec2 {
    match shape {
        WorldShape::Circle { center, radius } => {
            let d = p - center;
            let n = d.norm();
            if n <= *radius {
                p
            } else {
                center + d * (radius / n)
            }
        }
        WorldShape::Polygon { vertices, .. } => {
            if shape.contains(p) {
                return p;
            }
            let m = vertices.len();
            let mut best = (f64::INFINITY, p);
            for i in 0..m {
                let (a, b) = (vertices[i], vertices[(i + 1) % m]);
                let ab = b - a;
                let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
                let c = a + ab * t;
                let d = (c - p).norm();
                if d < best.0 {
                    best = (d, c);
                }
            }
            best.1
        }
    }
}

/// A closed polygon whose edges cross (other than neighbours at their shared vertex).
pub fn self_intersects(p: &[Vec2]) -> bool {
    let n = p.len();
    for i in 0..n {
        for j in i + 1..n {
            // Adjacent edges share a vertex.
            if j == i + 1 || (i == 0 && j == n - 1) {
                continue;
            }
            if segments_intersect(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]) {
                return true;
            }
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Pose2, Shape};

    #[test]
    fn segment_distances_cover_crossing_parallel_and_touching() {
        let o = Vec2::zeros();
        let x = Vec2::new(1.0, 0.0);
        assert_eq!(
            segment_segment_distance(o, x, Vec2::new(0.5, -1.0), Vec2::new(0.5, 1.0)),
            0.0
        );
        assert!(
            (segment_segment_distance(o, x, Vec2::new(0.0, 2.0), Vec2::new(1.0, 2.0)) - 2.0).abs()
                < 1e-15
        );
        assert_eq!(segment_segment_distance(o, x, x, Vec2::new(2.0, 3.0)), 0.0);
        assert!(
            (segment_segment_distance(o, x, Vec2::new(2.0, 0.0), Vec2::new(3.0, 0.0)) - 1.0).abs()
                < 1e-15
        );
    }

    #[test]
    fn segment_inside_a_polygon_is_at_distance_zero() {
        let square = Shape::rectangle(4.0, 4.0).placed(&Pose2::new(Vec2::zeros(), 0.0));
        assert_eq!(
            segment_shape_distance(Vec2::new(-1.0, 0.0), Vec2::new(1.0, 0.0), &square),
            0.0
        );
        assert!(
            (segment_shape_distance(Vec2::new(3.0, -5.0), Vec2::new(3.0, 5.0), &square) - 1.0)
                .abs()
                < 1e-12
        );
    }

    /// The box-pruned, fused distances against the plain scan of every edge
    /// with a separate inside test, on stars and L shapes at random poses
    /// (points and segments inside, crossing, near and far).
    #[test]
    fn pruned_polygon_distances_equal_the_scan_of_every_edge() {
        use rand::{Rng, SeedableRng, rngs::StdRng};
        let mut rng = StdRng::seed_from_u64(5);
        let shapes = [Shape::star(5, 0.3, 0.12), Shape::l_shape(0.2, 0.08)];
        for case in 0..2000 {
            let pose = Pose2::new(
                Vec2::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)),
                rng.gen_range(-3.0..3.0),
            );
            let shape = shapes[case % 2].placed(&pose);
            let WorldShape::Polygon { vertices, .. } = &shape else {
                panic!()
            };
            let n = vertices.len();
            let mut point =
                || pose.translation + Vec2::new(rng.gen_range(-0.4..0.4), rng.gen_range(-0.4..0.4));
            let (a, b) = (point(), point());
            let scan = |p: Vec2| {
                (0..n)
                    .map(|i| point_segment_distance_squared(p, vertices[i], vertices[(i + 1) % n]))
                    .fold(f64::INFINITY, f64::min)
            };
            let inside = crate::geometry::shape::point_in_polygon(a, vertices);
            let point_reference = if inside { 0.0 } else { scan(a).sqrt() };
            assert_eq!(
                point_shape_distance(a, &shape),
                point_reference,
                "case {case}"
            );
            let segment_reference = {
                let d = (0..n)
                    .map(|i| {
                        segment_segment_distance_squared(a, b, vertices[i], vertices[(i + 1) % n])
                    })
                    .fold(f64::INFINITY, f64::min);
                if d == 0.0 || inside { 0.0 } else { d.sqrt() }
            };
            assert_eq!(
                segment_shape_distance(a, b, &shape),
                segment_reference,
                "case {case}"
            );
        }
    }

    #[test]
    fn non_convex_l_pocket_is_measured_to_the_inner_corner() {
        let l = Shape::l_shape(200.0, 80.0).placed(&Pose2::new(Vec2::zeros(), 0.0));
        // The pocket of the L (upper right) is outside the shape.
        let p = Vec2::new(50.0, 50.0);
        assert!((point_shape_distance(p, &l) - 70.0).abs() < 1e-9);
    }
}
