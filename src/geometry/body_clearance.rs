//! The clearance of the snake's body, given as its node chain (joint
//! centres and tip) with every link a capsule of one radius, to a set of
//! shapes: exact segment-to-shape distances, skipped where a shape's
//! bounding circle cannot beat the best so far (first against the whole
//! chain's box, then link by link). The controller judges commands with it;
//! the comparison places the body with it.

use super::bounds::{bounding_box, point_box_distance};
use super::distance::{point_segment_distance, segment_shape_distance};
use super::{Vec2, WorldShape};

/// Surface clearance of a node chain (capsules of `radius`) to one shape.
/// `below` bounds the result from above: links whose bounding-circle bound
/// cannot beat it are not measured exactly.
fn chain_clearance(nodes: &[Vec2], shape: &WorldShape, radius: f64, below: f64) -> f64 {
    let (center, reach) = shape.bounding_circle();
    // The whole chain first: its box bounds every link's distance from below.
    if point_box_distance(center, bounding_box(nodes)) - reach - radius >= below {
        return below;
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Pose2, Shape};
    use rand::{Rng, SeedableRng, rngs::StdRng};

    /// The pruned clearance (whole chain by its box, then links by the
    /// bounding circle) against every link measured exactly, on random
    /// chains near and far from stars and discs, with and without a bound.
    #[test]
    fn the_pruned_body_clearance_is_every_link_measured() {
        let mut rng = StdRng::seed_from_u64(3);
        let shapes = [Shape::star(5, 0.3, 0.12), Shape::Circle { radius: 0.1 }];
        for case in 0..1000 {
            let at = Vec2::new(rng.gen_range(-2.0..2.0), rng.gen_range(-2.0..2.0));
            let shape = shapes[case % 2].placed(&Pose2::new(at, rng.gen_range(-3.0..3.0)));
            let mut node = Vec2::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0));
            let nodes: Vec<Vec2> = (0..19)
                .map(|_| {
                    node += Vec2::new(rng.gen_range(-0.1..0.1), rng.gen_range(-0.1..0.1));
                    node
                })
                .collect();
            let radius = 0.02;
            let exact = nodes
                .windows(2)
                .map(|w| segment_shape_distance(w[0], w[1], &shape) - radius)
                .fold(f64::INFINITY, f64::min);
            assert_eq!(
                body_clearance(&nodes, [&shape], radius),
                exact,
                "case {case}"
            );
            let bound = rng.gen_range(0.0..1.0);
            let below = body_clearance_below(&nodes, [&shape], radius, bound);
            assert_eq!(below, exact.min(bound), "case {case}");
        }
    }
}
