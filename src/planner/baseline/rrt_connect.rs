//! RRT-Connect (Kuffner and LaValle 2000) by the `rrt` crate's
//! `dual_rrt_connect`: two trees, from x_start and x_end, each extended
//! towards a sample and then connected greedily to the other's new node.
//!
//! The crate asks only whether a point is free and adds points
//! `connect_step` apart, so the planner here declares a point free when it
//! keeps the margin raised to sqrt(margin^2 + step^2 / 4). That is rigorous
//! for every edge of length <= step: for any obstacle point o, the squared
//! distance from o along a segment is a convex quadratic whose minimum is at
//! least the smaller end value minus (length / 2)^2, so the whole segment
//! keeps `margin` (a clearance sqrt(m^2 + s^2/4) at both ends gives m in
//! between). Where the trees meet, the crate's path skips both meeting nodes
//! (its `get_until_root` starts at the parent), leaving one edge up to three
//! steps long that no point check covered: the exact check of every edge
//! catches it, and the search is run again, with the generator moved on, if
//! that edge is not free (at most `RETRIES` times).

use std::cell::RefCell;

use rand::Rng;
use rand::rngs::StdRng;

use super::Search;
use crate::geometry::Vec2;
use crate::planner::outcome::Infeasibility;

/// Searches per plan when the meeting edge is not free.
const RETRIES: usize = 8;

/// Run the crate's search; again, with the generator moved on, when the meeting edge is not free.
pub(super) fn search(s: &Search<'_>, rng: &mut StdRng) -> Result<Vec<Vec2>, Infeasibility> {
    let (problem, checker, params) = (s.problem, s.checker, s.params);
    let step = params.connect_step;
    let point_margin = (checker.margin().powi(2) + step * step / 4.0).sqrt();
    let bounds = problem.bounds;
    let rng = RefCell::new(rng);
    let mut rejected = 0;
    for _ in 0..RETRIES {
        let found = rrt::dual_rrt_connect(
            &[problem.start.x, problem.start.y],
            &[problem.end.x, problem.end.y],
            |q: &[f64]| checker.point_free(Vec2::new(q[0], q[1]), point_margin),
            || {
                let mut rng = rng.borrow_mut();
                vec![
                    rng.gen_range(bounds.min.x..=bounds.max.x),
                    rng.gen_range(bounds.min.y..=bounds.max.y),
                ]
            },
            step,
            params.max_samples,
        );
        let Ok(path) = found else {
            return Err(Infeasibility {
                blocking: vec![],
                reason: format!(
                    "RRT-Connect found no path in {} samples",
                    params.max_samples
                ),
            });
        };
        let points: Vec<Vec2> = path.iter().map(|q| Vec2::new(q[0], q[1])).collect();
        if points.windows(2).all(|w| checker.segment_free(w[0], w[1])) {
            return Ok(points);
        }
        rejected += 1;
    }
    Err(Infeasibility {
        blocking: vec![],
        reason: format!("RRT-Connect's {rejected} paths all had a meeting edge that is not free"),
    })
}
