//! RRT (LaValle 1998): one tree grown from x_start towards uniform samples of
//! the bounds, with a goal bias, edges at most `range` long and each checked
//! exactly against the margin; done when a new node sees x_end within
//! `range` along a free segment.

use rand::rngs::StdRng;

use kdtree::KdTree;
use kdtree::distance::squared_euclidean;

use super::{BaselineParams, biased_sample, steer, trace_back};
use crate::geometry::Vec2;
use crate::planner::outcome::Infeasibility;
use crate::planner::problem::PlanningProblem;
use crate::planner::validity::Checker;

/// Grow the tree until x_end is reached or the samples run out.
pub(super) fn search(
    problem: &PlanningProblem,
    checker: &Checker<'_>,
    params: &BaselineParams,
    rng: &mut StdRng,
) -> Result<Vec<Vec2>, Infeasibility> {
    let range = params.range_for(&problem.bounds);
    let goal = problem.end;
    let mut points = vec![problem.start];
    let mut parent = vec![0usize];
    // Nearest-node queries by k-d tree: the search's cost grows as n log n, not n^2.
    let mut tree: KdTree<f64, usize, [f64; 2]> = KdTree::with_capacity(2, 64);
    let _ = tree.add([problem.start.x, problem.start.y], 0);
    if (goal - problem.start).norm() <= range && checker.segment_free(problem.start, goal) {
        return Ok(vec![problem.start, goal]);
    }
    for _ in 0..params.max_samples {
        let q = biased_sample(problem, params.goal_bias, rng);
        let near = match tree.nearest(&[q.x, q.y], 1, &squared_euclidean) {
            Ok(found) => found.first().map_or(0, |(_, i)| **i),
            Err(_) => continue,
        };
        let new = steer(points[near], q, range);
        if (new - points[near]).norm_squared() == 0.0 || !checker.segment_free(points[near], new) {
            continue;
        }
        points.push(new);
        parent.push(near);
        let leaf = points.len() - 1;
        let _ = tree.add([new.x, new.y], leaf);
        if (goal - new).norm() <= range && checker.segment_free(new, goal) {
            let mut path = trace_back(&points, &parent, leaf);
            if new != goal {
                path.push(goal);
            }
            return Ok(path);
        }
    }
    Err(Infeasibility {
        blocking: vec![],
        reason: format!("RRT found no path in {} samples", params.max_samples),
    })
}
