//! Planar geometry for the planner: shapes, poses, exact distances, offsets.
//!
//! Everything here is 2-D, `f64`, on nalgebra, and knows nothing of rapier or
//! rerun. Shapes are obstacles' cross-sections in the plane of motion (the
//! paper's Obs_Information, Section 3.2): the simulation extrudes them along z.
//!
//! Limitations: polygons must be simple (no self-intersections); non-convex
//! polygons are supported by every query here, but [`offset`] only produces a
//! conservative point cloud (enough for the planner's hull-based feature
//! points), not an exact offset curve.

pub mod body_clearance;
pub mod bounds;
pub mod curve_distance;
pub mod distance;
pub mod hull;
pub mod line;
pub mod offset;
pub mod shape;
pub mod units;

pub use body_clearance::{body_clearance, body_clearance_below};
pub use bounds::{bounding_box, point_box_distance};
pub use curve_distance::curve_distance;
pub use distance::{
    closest_point, point_segment_distance, point_shape_distance, point_within,
    segment_segment_distance, segment_shape_distance, self_intersects, shape_distance,
};
pub use line::LineFrame;
pub use shape::{Pose2, Shape, ShapeClass, WorldShape};
pub use units::Units;

/// A planar vector or point, in metres inside the code.
pub type Vec2 = nalgebra::Vector2<f64>;

/// z-component of the 3-D cross product: > 0 when `b` is counter-clockwise from `a`.
#[inline]
pub fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}
