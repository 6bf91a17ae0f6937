//! Sampling-based baselines for the paper's comparison (Section 6.2,
//! Figures 10-12 and 14): RRT, RRT-Connect and RRT*.
//!
//! They plan the problem GTVP plans: the obstacles at one instant, the same
//! bounds, the same centre-line margin, judged by the same rule
//! ([`validity`](super::validity)). Their paths are polylines, returned as
//! chains of degree-1 Bezier pieces, so the controller, the follow-the-leader
//! mapping, the recorder and the report treat them like GTVP's curves.
//!
//! The paper's baselines were Q-RRT* and MDA+RRT, whose code it does not
//! give; RRT* and RRT-Connect are their well-documented relatives (OMPL ships
//! both). Like OMPL's planners here they return the raw path, without the
//! shortcutting a separate simplifier would do, and they ignore d_start and
//! d_end (the paper's baselines did too). Each planner owns a seeded
//! generator: a run with the same seed gives the same paths.
//!
//! Every returned path is checked exactly ([`check_path`]): segments against
//! obstacles with exact distances. A path that fails is not returned.
//!
//! Limitations: the sampling region is the problem's bounds, so a detour
//! outside them is never found. Neighbour queries are linear scans, which is
//! fine for the few thousand nodes these trees grow here.

mod rrt;
mod rrt_connect;
mod rrt_star;

use rand::Rng;
use rand::rngs::StdRng;

use super::bezier::Bezier;
use super::interface::PathPlanner;
use super::outcome::{Continuity, Infeasibility, Metrics, Plan, PlanMethod, PlanStatus};
use super::problem::{Bounds, PlanningProblem};
use super::validity::{Checker, check_path, problem_fault};
use crate::geometry::Vec2;

/// Settings of the sampling planners (OMPL's defaults where OMPL has one).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BaselineParams {
    /// Longest edge RRT and RRT* add (m); `None`: 0.2 times the bounds'
    /// diagonal, OMPL's default `range`.
    pub range: Option<f64>,
    /// Step of RRT-Connect's extend (m). The `rrt` crate checks only the
    /// points it adds, so this step bounds the unchecked stretch between them.
    pub connect_step: f64,
    /// Probability of sampling x_end instead of a random point (RRT, RRT*).
    pub goal_bias: f64,
    /// Samples before RRT and RRT-Connect give up.
    pub max_samples: usize,
    /// Samples RRT* draws per plan (it keeps improving until then).
    pub star_samples: usize,
    /// RRT*'s rewiring radius factor over the asymptotically optimal one.
    pub rewire_factor: f64,
}

impl Default for BaselineParams {
    fn default() -> Self {
        Self {
            range: None,
            connect_step: 0.05,
            goal_bias: 0.05,
            max_samples: 20_000,
            star_samples: 3_000,
            rewire_factor: 1.1,
        }
    }
}

impl BaselineParams {
    pub fn validate(&self) -> Result<(), String> {
        if let Some(r) = self.range
            && !(r > 0.0 && r.is_finite())
        {
            return Err("`range` must be a positive length".into());
        }
        if !(self.connect_step > 0.0 && self.connect_step.is_finite()) {
            return Err("`connect_step` must be a positive length".into());
        }
        if !(0.0..1.0).contains(&self.goal_bias) {
            return Err("`goal_bias` must be in [0, 1)".into());
        }
        if self.max_samples == 0 || self.star_samples == 0 {
            return Err("sample budgets must be positive".into());
        }
        if !(self.rewire_factor >= 1.0 && self.rewire_factor.is_finite()) {
            return Err("`rewire_factor` must be at least 1".into());
        }
        Ok(())
    }

    /// The edge length for `bounds`.
    pub fn range_for(&self, bounds: &Bounds) -> f64 {
        self.range.unwrap_or(0.2 * bounds.size().norm())
    }
}

/// A uniform sample of the bounds.
fn sample(bounds: &Bounds, rng: &mut StdRng) -> Vec2 {
    Vec2::new(
        rng.gen_range(bounds.min.x..=bounds.max.x),
        rng.gen_range(bounds.min.y..=bounds.max.y),
    )
}

/// `from` moved towards `to` by at most `range`.
fn steer(from: Vec2, to: Vec2, range: f64) -> Vec2 {
    let d = to - from;
    let n = d.norm();
    if n <= range {
        to
    } else {
        from + d * (range / n)
    }
}

/// Index of the point nearest `q`.
fn nearest(points: &[Vec2], q: Vec2) -> usize {
    let mut best = (f64::INFINITY, 0);
    for (i, p) in points.iter().enumerate() {
        let d = (p - q).norm_squared();
        if d < best.0 {
            best = (d, i);
        }
    }
    best.1
}

/// The path from the root to `leaf` through `parent` links.
fn trace_back(points: &[Vec2], parent: &[usize], leaf: usize) -> Vec<Vec2> {
    let mut path = vec![points[leaf]];
    let mut i = leaf;
    while parent[i] != i {
        i = parent[i];
        path.push(points[i]);
    }
    path.reverse();
    path
}

/// A corridor from x_start to x_end for GTVP's guided fallback: RRT's path
/// (every edge exact against the checker's margin), shortcut greedily.
pub(crate) fn corridor(
    problem: &PlanningProblem,
    checker: &Checker<'_>,
    params: &BaselineParams,
    rng: &mut StdRng,
) -> Result<Vec<Vec2>, Infeasibility> {
    rrt::search(problem, checker, params, rng).map(|path| shortcut(&path, checker))
}

/// Greedy shortcutting: from each kept point, jump to the farthest later
/// point that a free segment reaches (the next one always does).
fn shortcut(path: &[Vec2], checker: &Checker<'_>) -> Vec<Vec2> {
    let mut out = Vec::with_capacity(path.len());
    let mut i = 0;
    out.extend(path.first());
    while i + 1 < path.len() {
        let j = (i + 2..path.len())
            .rev()
            .find(|&j| checker.segment_free(path[i], path[j]))
            .unwrap_or(i + 1);
        out.push(path[j]);
        i = j;
    }
    out
}

/// The sampling algorithms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Algorithm {
    Rrt,
    RrtConnect,
    RrtStar,
}

/// A sampling planner: its algorithm, settings and seeded generator, which
/// it carries from plan to plan (a run with the same seed repeats).
#[derive(Debug, Clone)]
pub struct SamplingPlanner {
    algorithm: Algorithm,
    margin: f64,
    params: BaselineParams,
    rng: StdRng,
}

impl PathPlanner for SamplingPlanner {
    fn name(&self) -> &str {
        match self.algorithm {
            Algorithm::Rrt => "rrt",
            Algorithm::RrtConnect => "rrt-connect",
            Algorithm::RrtStar => "rrt-star",
        }
    }

    fn plan(&mut self, problem: &PlanningProblem, extra_margin: f64) -> Plan {
        let margin = self.margin + extra_margin.max(0.0);
        if let Some(why) = problem_fault(problem, margin) {
            return refusal(margin, why);
        }
        let checker = Checker::new(problem, margin);
        let (params, rng) = (&self.params, &mut self.rng);
        let found = match self.algorithm {
            Algorithm::Rrt => rrt::search(problem, &checker, params, rng),
            Algorithm::RrtConnect => rrt_connect::search(problem, &checker, params, rng),
            Algorithm::RrtStar => rrt_star::search(problem, &checker, params, rng),
        };
        finish(problem, margin, found)
    }

    fn fork(&self) -> Box<dyn PathPlanner> {
        Box::new(self.clone())
    }
}

impl SamplingPlanner {
    pub fn new(
        algorithm: Algorithm,
        margin: f64,
        params: BaselineParams,
        seed: u64,
    ) -> Result<Self, String> {
        params.validate()?;
        if !(margin > 0.0 && margin.is_finite()) {
            return Err("`margin` must be a positive length".into());
        }
        Ok(Self {
            algorithm,
            margin,
            params,
            rng: rand::SeedableRng::seed_from_u64(seed),
        })
    }
}

/// The plan for a search's outcome: the polyline, checked by the shared
/// rule, or the refusal.
fn finish(problem: &PlanningProblem, margin: f64, found: Result<Vec<Vec2>, Infeasibility>) -> Plan {
    let points = match found {
        Ok(points) => points,
        Err(why) => return refusal(margin, why),
    };
    let pieces: Vec<Bezier> = points
        .windows(2)
        .map(|w| Bezier::new(vec![w[0], w[1]]))
        .collect();
    let check = check_path(&pieces, problem, margin);
    if let Some(fault) = check.fault() {
        return refusal(
            margin,
            Infeasibility {
                blocking: vec![],
                reason: format!("the search's path failed the validity check: {fault}"),
            },
        );
    }
    let length = points.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let turns = points.windows(3).any(|w| {
        let (a, b) = (w[1] - w[0], w[2] - w[1]);
        crate::geometry::cross(a, b).abs() > 1e-12 * a.norm() * b.norm()
    });
    Plan {
        status: PlanStatus::Certified,
        method: PlanMethod::Sampling,
        margin,
        pieces,
        control_polygon: points,
        obstacles: vec![],
        repairs: vec![],
        groups: vec![],
        metrics: Metrics {
            length,
            certified_clearance: check.clearance,
            // A corner has no radius: a polyline that turns asks for zero.
            min_radius: if turns { 0.0 } else { f64::INFINITY },
            continuity: if turns {
                Continuity::G0
            } else {
                Continuity::G2
            },
            // Not measured here: between random paths it costs more
            // than the search, and would count as plan time. The
            // comparison measures it for every planner alike.
            change_from_previous: None,
        },
        infeasible: None,
    }
}

fn refusal(margin: f64, why: Infeasibility) -> Plan {
    Plan::refused(PlanMethod::Sampling, margin, vec![], why, f64::NAN)
}

/// Draw a goal-biased sample.
fn biased_sample(problem: &PlanningProblem, bias: f64, rng: &mut StdRng) -> Vec2 {
    if rng.gen_bool(bias) {
        problem.end
    } else {
        sample(&problem.bounds, rng)
    }
}
