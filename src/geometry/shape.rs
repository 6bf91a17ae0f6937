//! Obstacle shapes in their own frame, their poses, and their world-frame form.

use super::{Vec2, cross};

/// How the planner extracts feature points from a shape (Algorithm 3, Obs_Feature).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ShapeClass {
    /// Turning points are the feature points (rectangle, triangle, N-gon, star, L).
    Polygon,
    /// No turning points: feature points by the 60-degree ray construction (Figure 2, Eq. 34).
    Circle,
    /// Feature points by the bounding construction of Eq. 10 (Figure 4).
    Irregular,
}

/// An obstacle's cross-section in its own frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    Circle {
        radius: f64,
    },
    /// A simple polygon, stored counter-clockwise.
    Polygon {
        vertices: Vec<Vec2>,
        class: ShapeClass,
    },
}

impl Shape {
    /// A polygon from vertices in either winding; stored counter-clockwise.
    pub fn polygon(mut vertices: Vec<Vec2>, class: ShapeClass) -> Self {
        if signed_area(&vertices) < 0.0 {
            vertices.reverse();
        }
        Shape::Polygon { vertices, class }
    }

    /// Axis-aligned rectangle `width` (x) by `height` (y), centred on the origin.
    pub fn rectangle(width: f64, height: f64) -> Self {
        let (w, h) = (width / 2.0, height / 2.0);
        Self::polygon(
            vec![
                Vec2::new(-w, -h),
                Vec2::new(w, -h),
                Vec2::new(w, h),
                Vec2::new(-w, h),
            ],
            ShapeClass::Polygon,
        )
    }

    /// Regular N-gon with circumradius `radius`, one vertex towards +y.
    pub fn regular_polygon(sides: usize, radius: f64) -> Self {
        let vertices = (0..sides)
            .map(|i| {
                let a =
                    std::f64::consts::FRAC_PI_2 + std::f64::consts::TAU * i as f64 / sides as f64;
                Vec2::new(radius * a.cos(), radius * a.sin())
            })
            .collect();
        Self::polygon(vertices, ShapeClass::Polygon)
    }

    /// Equilateral triangle with side `side`, centroid at the origin, one vertex towards +y.
    pub fn triangle(side: f64) -> Self {
        Self::regular_polygon(3, side / 3f64.sqrt())
    }

    /// Regular star (pentagram outline for `points = 5`), one outer point towards +y.
    pub fn star(points: usize, outer_radius: f64, inner_radius: f64) -> Self {
        let vertices = (0..2 * points)
            .map(|i| {
                let a =
                    std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * i as f64 / points as f64;
                let r = if i % 2 == 0 {
                    outer_radius
                } else {
                    inner_radius
                };
                Vec2::new(r * a.cos(), r * a.sin())
            })
            .collect();
        Self::polygon(vertices, ShapeClass::Polygon)
    }

    /// The letter L in a `size` x `size` box centred on the origin, arms `thickness` thick:
    /// upright bar on the left, foot at the bottom.
    pub fn l_shape(size: f64, thickness: f64) -> Self {
        let h = size / 2.0;
        let (a, b) = (-h + thickness, -h + thickness);
        Self::polygon(
            vec![
                Vec2::new(-h, -h),
                Vec2::new(h, -h),
                Vec2::new(h, b),
                Vec2::new(a, b),
                Vec2::new(a, h),
                Vec2::new(-h, h),
            ],
            ShapeClass::Polygon,
        )
    }

    pub fn class(&self) -> ShapeClass {
        match self {
            Shape::Circle { .. } => ShapeClass::Circle,
            Shape::Polygon { class, .. } => *class,
        }
    }

    /// The shape scaled by `factor` about its own origin (its reference point).
    pub fn scaled(&self, factor: f64) -> Shape {
        match self {
            Shape::Circle { radius } => Shape::Circle {
                radius: radius * factor,
            },
            Shape::Polygon { vertices, class } => Shape::Polygon {
                vertices: vertices.iter().map(|v| v * factor).collect(),
                class: *class,
            },
        }
    }

    /// Radius of the smallest origin-centred disc containing the shape.
    pub fn bounding_radius(&self) -> f64 {
        match self {
            Shape::Circle { radius } => *radius,
            Shape::Polygon { vertices, .. } => {
                vertices.iter().map(|v| v.norm()).fold(0.0, f64::max)
            }
        }
    }

    /// The shape placed in the world by `world_from_shape`.
    pub fn placed(&self, world_from_shape: &Pose2) -> WorldShape {
        match self {
            Shape::Circle { radius } => WorldShape::Circle {
                center: world_from_shape.translation,
                radius: *radius,
            },
            Shape::Polygon { vertices, class } => WorldShape::Polygon {
                vertices: vertices
                    .iter()
                    .map(|v| world_from_shape.transform(*v))
                    .collect(),
                class: *class,
            },
        }
    }
}

/// A rigid planar pose: rotate by `angle` (rad, counter-clockwise), then translate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose2 {
    pub translation: Vec2,
    pub angle: f64,
}

impl Pose2 {
    pub fn new(translation: Vec2, angle: f64) -> Self {
        Self { translation, angle }
    }

    pub fn transform(&self, p: Vec2) -> Vec2 {
        let (s, c) = self.angle.sin_cos();
        Vec2::new(c * p.x - s * p.y, s * p.x + c * p.y) + self.translation
    }
}

/// A shape at one instant, in world coordinates.
#[derive(Debug, Clone, PartialEq)]
pub enum WorldShape {
    Circle {
        center: Vec2,
        radius: f64,
    },
    Polygon {
        vertices: Vec<Vec2>,
        class: ShapeClass,
    },
}

impl WorldShape {
    pub fn class(&self) -> ShapeClass {
        match self {
            WorldShape::Circle { .. } => ShapeClass::Circle,
            WorldShape::Polygon { class, .. } => *class,
        }
    }

    /// The boundary as a closed ring of points (the first repeated at the
    /// end), a circle as a `circle_segments`-gon: for drawing.
    pub fn outline(&self, circle_segments: usize) -> Vec<Vec2> {
        match self {
            WorldShape::Circle { center, radius } => (0..=circle_segments)
                .map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / circle_segments as f64;
                    center + Vec2::new(a.cos(), a.sin()) * *radius
                })
                .collect(),
            WorldShape::Polygon { vertices, .. } => {
                let mut v = vertices.clone();
                v.extend(vertices.first());
                v
            }
        }
    }

    /// Every coordinate is a finite number.
    pub fn is_finite(&self) -> bool {
        match self {
            WorldShape::Circle { center, radius } => {
                center.x.is_finite() && center.y.is_finite() && radius.is_finite()
            }
            WorldShape::Polygon { vertices, .. } => {
                vertices.iter().all(|v| v.x.is_finite() && v.y.is_finite())
            }
        }
    }

    /// Centre and radius of a disc containing the shape (for cheap rejection).
    pub fn bounding_circle(&self) -> (Vec2, f64) {
        match self {
            WorldShape::Circle { center, radius } => (*center, *radius),
            WorldShape::Polygon { vertices, .. } => {
                let c = vertices.iter().sum::<Vec2>() / vertices.len() as f64;
                let r = vertices.iter().map(|v| (v - c).norm()).fold(0.0, f64::max);
                (c, r)
            }
        }
    }

    /// True when `p` lies inside or on the shape.
    pub fn contains(&self, p: Vec2) -> bool {
        match self {
            WorldShape::Circle { center, radius } => (p - center).norm_squared() <= radius * radius,
            WorldShape::Polygon { vertices, .. } => point_in_polygon(p, vertices),
        }
    }
}

/// The signed area (positive for counter-clockwise winding).
pub fn signed_area(vertices: &[Vec2]) -> f64 {
    let n = vertices.len();
    (0..n)
        .map(|i| cross(vertices[i], vertices[(i + 1) % n]))
        .sum::<f64>()
        / 2.0
}

/// Even-odd rule point-in-polygon test.
pub fn point_in_polygon(p: Vec2, vertices: &[Vec2]) -> bool {
    edges(vertices).fold(false, |inside, (c, d)| inside ^ crosses_ray(p, c, d))
}

/// The edges of a closed polygon, each from its previous vertex (the first
/// from the last): the order [`point_in_polygon`] counts crossings in.
#[inline]
pub(crate) fn edges(vertices: &[Vec2]) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
    let last = vertices.last().copied();
    last.into_iter()
        .chain(vertices.iter().copied())
        .zip(vertices.iter().copied())
}

/// True when the edge from `c` to `d` crosses the ray from `p` towards +x:
/// one step of the even-odd rule.
#[inline]
pub(crate) fn crosses_ray(p: Vec2, c: Vec2, d: Vec2) -> bool {
    (d.y > p.y) != (c.y > p.y) && p.x < (c.x - d.x) * (p.y - d.y) / (c.y - d.y) + d.x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_shapes_match_the_spec() {
        let Shape::Polygon { vertices, .. } = Shape::triangle(300.0) else {
            panic!()
        };
        assert!((vertices[0] - Vec2::new(0.0, 173.205)).norm() < 1e-3);
        let inner = 150.0 * 18f64.to_radians().sin() / 126f64.to_radians().sin();
        assert!((inner - 57.295).abs() < 1e-3);
        let star = Shape::star(5, 150.0, inner);
        assert_eq!(star.bounding_radius(), 150.0);
        let Shape::Polygon { vertices, .. } = Shape::l_shape(200.0, 80.0) else {
            panic!()
        };
        assert!((signed_area(&vertices) - (80.0 * 200.0 + 120.0 * 80.0)).abs() < 1e-9);
    }

    #[test]
    fn polygon_is_stored_counter_clockwise() {
        let cw = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(0.0, 1.0),
            Vec2::new(1.0, 0.0),
        ];
        let Shape::Polygon { vertices, .. } = Shape::polygon(cw, ShapeClass::Polygon) else {
            panic!()
        };
        assert!(signed_area(&vertices) > 0.0);
    }
}
