//! RRT (LaValle 1998): one tree grown from x_start towards uniform samples of
//! the bounds, with a goal bias, edges at most `range` long and each checked
//! exactly against the margin; done when a new node sees x_end within
//! `range` along a free segment.

use rand::rngs::StdRng;

use kdtree::KdTree;
use kdtree::distance::squared_euclidean;

use super::Search;
use crate::geometry::Vec2;
use crate::planner::outcome::Infeasibility;

/// Grow the tree until x_end is reached or the samples run out.
pub(super) fn search(s: &Search<'_>, rng: &mut StdRng) -> Result<Vec<Vec2>, Infeasibility> {
    let start = s.problem.start;
    let mut points = vec![start];
    let mut parent = vec![0usize];
    // Nearest-node queries by k-d tree: the search's cost grows as n log n, not n^2.
    let mut tree: KdTree<f64, usize, [f64; 2]> = KdTree::with_capacity(2, 64);
    let _ = tree.add([start.x, start.y], 0);
    if s.sees_goal(start) {
        return Ok(vec![start, s.problem.end]);
    }
    for _ in 0..s.params.max_samples {
        let q = s.sample(rng);
        let near = match tree.nearest(&[q.x, q.y], 1, &squared_euclidean) {
            Ok(found) => found.first().map_or(0, |(_, i)| **i),
            Err(_) => continue,
        };
        let Some(new) = s.extend(points[near], q) else {
            continue;
        };
        points.push(new);
        parent.push(near);
        let leaf = points.len() - 1;
        let _ = tree.add([new.x, new.y], leaf);
        if s.sees_goal(new) {
            return Ok(s.path_to_goal(&points, &parent, leaf));
        }
    }
    Err(Infeasibility {
        blocking: vec![],
        reason: format!("RRT found no path in {} samples", s.params.max_samples),
    })
}
