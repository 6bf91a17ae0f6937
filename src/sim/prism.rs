//! Obstacle cross-sections extruded along z into rapier colliders: a cylinder
//! for a circle, a convex hull for a convex polygon, and for a non-convex
//! polygon (the star, the L) a compound of the convex prisms of its
//! ear-clipping triangulation, which covers it exactly.

use rapier3d::math::{Pose, Real, Rotation, Vector};
use rapier3d::prelude::{ColliderBuilder, SharedShape};

use crate::geometry::shape::signed_area;
use crate::geometry::{Shape, Vec2, cross};

/// A collider builder for `shape` extruded to `height`, centred on z = 0, in the shape's frame.
pub fn prism(shape: &Shape, height: f64) -> Option<ColliderBuilder> {
    let h = (height / 2.0) as Real;
    match shape {
        // rapier's cylinders run along y: turn it onto z.
        Shape::Circle { radius } => Some(ColliderBuilder::cylinder(h, *radius as Real).position(
            Pose::from_rotation(Rotation::from_rotation_x(std::f32::consts::FRAC_PI_2)),
        )),
        Shape::Polygon { vertices, .. } => {
            if is_convex(vertices) {
                ColliderBuilder::convex_hull(&extrude(vertices, h))
            } else {
                let parts: Vec<(Pose, SharedShape)> = triangulate(vertices)
                    .into_iter()
                    .filter_map(|tri| SharedShape::convex_hull(&extrude(&tri, h)))
                    .map(|s| (Pose::IDENTITY, s))
                    .collect();
                (!parts.is_empty()).then(|| ColliderBuilder::compound(parts))
            }
        }
    }
}

fn extrude(vertices: &[Vec2], h: Real) -> Vec<Vector> {
    vertices
        .iter()
        .flat_map(|v| {
            [
                Vector::new(v.x as Real, v.y as Real, -h),
                Vector::new(v.x as Real, v.y as Real, h),
            ]
        })
        .collect()
}

/// True when every turn of the counter-clockwise polygon is a left turn.
pub fn is_convex(v: &[Vec2]) -> bool {
    let n = v.len();
    (0..n).all(|i| cross(v[(i + 1) % n] - v[i], v[(i + 2) % n] - v[(i + 1) % n]) >= -1e-12)
}

/// Ear-clipping triangulation of a simple counter-clockwise polygon.
pub fn triangulate(vertices: &[Vec2]) -> Vec<[Vec2; 3]> {
    let mut idx: Vec<usize> = (0..vertices.len()).collect();
    let mut out = Vec::with_capacity(vertices.len().saturating_sub(2));
    debug_assert!(signed_area(vertices) > 0.0);
    let mut guard = 0;
    while idx.len() > 3 && guard < 10 * vertices.len() * vertices.len() {
        guard += 1;
        let n = idx.len();
        let ear = (0..n).find(|&i| {
            let (a, b, c) = (
                vertices[idx[(i + n - 1) % n]],
                vertices[idx[i]],
                vertices[idx[(i + 1) % n]],
            );
            cross(b - a, c - b) > 0.0
                && idx
                    .iter()
                    .filter(|&&j| j != idx[(i + n - 1) % n] && j != idx[i] && j != idx[(i + 1) % n])
                    .all(|&j| !in_triangle(vertices[j], a, b, c))
        });
        let Some(i) = ear else { break };
        let n = idx.len();
        out.push([
            vertices[idx[(i + n - 1) % n]],
            vertices[idx[i]],
            vertices[idx[(i + 1) % n]],
        ]);
        idx.remove(i);
    }
    if idx.len() == 3 {
        out.push([vertices[idx[0]], vertices[idx[1]], vertices[idx[2]]]);
    }
    out
}

fn in_triangle(p: Vec2, a: Vec2, b: Vec2, c: Vec2) -> bool {
    cross(b - a, p - a) >= 0.0 && cross(c - b, p - b) >= 0.0 && cross(a - c, p - c) >= 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn star_and_l_triangulate_into_their_area() {
        for shape in [Shape::star(5, 0.15, 0.057295), Shape::l_shape(0.2, 0.08)] {
            let Shape::Polygon { vertices, .. } = &shape else {
                panic!()
            };
            assert!(!is_convex(vertices));
            let tris = triangulate(vertices);
            assert_eq!(tris.len(), vertices.len() - 2);
            let area: f64 = tris.iter().map(|t| signed_area(t)).sum();
            assert!((area - signed_area(vertices)).abs() < 1e-12);
        }
    }
}
