//! The clearance of the snake's body, given as its node chain (joint
//! centres and tip) with every link a capsule of one radius, to a set of
//! shapes: exact segment-to-shape distances, skipped where a shape's
//! bounding circle cannot beat the best so far. The controller judges
//! commands with it; the comparison places the body with it.

use super::distance::{point_segment_distance, segment_shape_distance};
use super::{Vec2, WorldShape};

/// Surface clearance of a node chain (capsules of `radius`) to one shape.
/// `below` bounds the result from above: links whose bounding-circle bound
/// cannot beat it are not measured exactly.
fn chain_clearance(nodes: &[Vec2], shape: &WorldShape, radius: f64, below: f64) -> f64 {
    let (center, reach) = shape.bounding_circle();
    let mut best = below;
    for w in nodes.windows(2) {
        // The bounding circle bounds the distance from below; only a nearer chance needs the exact distance.
        if point_segment_distance(center, w[0], w[1]) - reach - radius >= best {
            continue;
        }
        best = best.min(segment_shape_distance(w[0], w[1], shape) - radius);
    }
    best
}

/// Surface clearance of the body (links as capsules of `radius` on the node
/// chain) to the shapes; infinite when there are none.
pub fn body_clearance<'a>(
    nodes: &[Vec2],
    shapes: impl IntoIterator<Item = &'a WorldShape>,
    radius: f64,
) -> f64 {
    body_clearance_below(nodes, shapes, radius, f64::INFINITY)
}

/// The body's clearance to the shapes where it is below `bound`, else
/// `bound` exactly: a running minimum over many bodies or instants passes
/// itself as the bound, and only links that could beat it are measured.
pub fn body_clearance_below<'a>(
    nodes: &[Vec2],
    shapes: impl IntoIterator<Item = &'a WorldShape>,
    radius: f64,
    bound: f64,
) -> f64 {
    shapes.into_iter().fold(bound, |best, shape| {
        chain_clearance(nodes, shape, radius, best)
    })
}
