//! Conservative offset points of a shape: the margin region's outline, enclosed.
//!
//! The planner builds its feature points from the margin-inflated obstacle (the
//! set of centre-line positions closer than the margin). For a polygon that
//! region is bounded by the edges moved out by the margin joined by circular
//! arcs at convex vertices. Each arc is replaced by the polygon circumscribed
//! about it (tangent lines at most 45 degrees apart), so the returned points
//! enclose the true region: a hull of them never cuts into it.

use super::{Vec2, WorldShape, cross};

/// Largest angle between tangents of the circumscribed arc polygons.
const ARC_STEP: f64 = std::f64::consts::FRAC_PI_4;

/// Points of the polygon circumscribed about an inflated circle.
const CIRCLE_POINTS: usize = 16;

/// The directions of the circumscribed polygon's points (at the middle of
/// each of its sides' angles), and the cosine of half a side's angle: computed
/// once, not at every plan.
fn circle_directions() -> &'static ([Vec2; CIRCLE_POINTS], f64) {
    static DIRECTIONS: std::sync::LazyLock<([Vec2; CIRCLE_POINTS], f64)> =
        std::sync::LazyLock::new(|| {
            let directions = std::array::from_fn(|i| {
                let a = std::f64::consts::TAU * (i as f64 + 0.5) / CIRCLE_POINTS as f64;
                Vec2::new(a.cos(), a.sin())
            });
            (
                directions,
                (std::f64::consts::PI / CIRCLE_POINTS as f64).cos(),
            )
        });
    &DIRECTIONS
}

/// Points whose convex hull contains the `margin`-inflated convex parts of `shape`.
///
/// For circles, points of the polygon circumscribed about the inflated circle.
pub fn offset_points(shape: &WorldShape, margin: f64, out: &mut Vec<Vec2>) {
    match shape {
        WorldShape::Circle { center, radius } => {
            let (directions, cos_half_side) = circle_directions();
            let r = (radius + margin) / cos_half_side;
            out.extend(directions.iter().map(|d| center + d * r));
        }
        WorldShape::Polygon { vertices, .. } => {
            let n = vertices.len();
            for i in 0..n {
                let (p, v, q) = (
                    vertices[(i + n - 1) % n],
                    vertices[i],
                    vertices[(i + 1) % n],
                );
                let e1 = (v - p).normalize();
                let e2 = (q - v).normalize();
                // Outward normals of a counter-clockwise polygon point to the right of the edges.
                let n1 = Vec2::new(e1.y, -e1.x);
                let n2 = Vec2::new(e2.y, -e2.x);
                out.push(v + n1 * margin);
                if cross(e1, e2) > 0.0 {
                    let a1 = n1.y.atan2(n1.x);
                    let phi = n1.dot(&n2).clamp(-1.0, 1.0).acos();
                    let steps = (phi / ARC_STEP).ceil().max(1.0) as usize;
                    let d = phi / steps as f64;
                    let r = margin / (d / 2.0).cos();
                    for j in 0..steps {
                        let a = a1 + (j as f64 + 0.5) * d;
                        out.push(v + Vec2::new(a.cos(), a.sin()) * r);
                    }
                }
                out.push(v + n2 * margin);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::hull::{convex_hull, in_convex};
    use crate::geometry::{Pose2, Shape, point_shape_distance};

    #[test]
    fn hull_of_offset_points_encloses_the_margin_region() {
        let shapes = [
            Shape::star(5, 150.0, 57.295),
            Shape::l_shape(200.0, 80.0),
            Shape::triangle(300.0),
            Shape::Circle { radius: 150.0 },
        ];
        for shape in shapes {
            let w = shape.placed(&Pose2::new(Vec2::new(10.0, -20.0), 0.3));
            let mut pts = Vec::new();
            offset_points(&w, 35.0, &mut pts);
            let hull = convex_hull(&pts);
            // Every point of a fine grid closer than the margin is inside the hull.
            for i in -120..=120 {
                for j in -120..=120 {
                    let p = Vec2::new(10.0 + 2.0 * i as f64, -20.0 + 2.0 * j as f64);
                    if point_shape_distance(p, &w) < 35.0 {
                        assert!(in_convex(p, &hull), "{p:?} escapes the hull");
                    }
                }
            }
        }
    }
}
