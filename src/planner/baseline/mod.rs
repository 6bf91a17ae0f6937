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
//! outside them is never found. RRT finds nearest nodes with a k-d tree (it
//! also grows the guided fallback's corridors); RRT* scans its few thousand
//! nodes linearly, which is fine at its fixed sample budget.

mod rrt;
mod rrt_connect;
mod rrt_star;

use rand::Rng;
use rand::rngs::StdRng;

use super::bezier::Bezier;
use super::interface::PathPlanner;
use super::kind::PlannerKind;
use super::outcome::{Infeasibility, Plan, PlanMethod, PlanStatus};
use super::params::{ParamError, PlannerParams, Range};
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
    pub const RANGE: Range = Range::positive("range");
    pub const CONNECT_STEP: Range = Range::positive("connect_step");
    pub const GOAL_BIAS: Range = Range::between("goal_bias", 0.0, 1.0).below_max();
    pub const MAX_SAMPLES: Range = Range::between("max_samples", 1.0, 10_000_000.0);
    pub const STAR_SAMPLES: Range = Range::between("star_samples", 1.0, 10_000_000.0);
    pub const REWIRE_FACTOR: Range = Range::at_least("rewire_factor", 1.0);

    /// Check every field against its range.
    pub fn validate(&self) -> Result<(), ParamError> {
        if let Some(r) = self.range {
            Self::RANGE.check(r)?;
        }
        Self::CONNECT_STEP.check(self.connect_step)?;
        Self::GOAL_BIAS.check(self.goal_bias)?;
        Self::MAX_SAMPLES.check(self.max_samples as f64)?;
        Self::STAR_SAMPLES.check(self.star_samples as f64)?;
        Self::REWIRE_FACTOR.check(self.rewire_factor)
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

/// One search: the problem, the validity checker of its margin and the
/// settings (OMPL's problem definition and space information), with the
/// tree-growing steps RRT and RRT* share.
struct Search<'a> {
    problem: &'a PlanningProblem,
    checker: &'a Checker<'a>,
    params: &'a BaselineParams,
    /// Longest edge (m).
    range: f64,
}

impl<'a> Search<'a> {
    fn new(
        problem: &'a PlanningProblem,
        checker: &'a Checker<'a>,
        params: &'a BaselineParams,
    ) -> Self {
        Self {
            problem,
            checker,
            params,
            range: params.range_for(&problem.bounds),
        }
    }

    /// The extend step: `from` moved towards `q` by at most `range`, when
    /// that moves it and the edge is free.
    fn extend(&self, from: Vec2, q: Vec2) -> Option<Vec2> {
        let d = q - from;
        let n = d.norm();
        let new = if n <= self.range {
            q
        } else {
            from + d * (self.range / n)
        };
        ((new - from).norm_squared() > 0.0 && self.checker.segment_free(from, new)).then_some(new)
    }

    /// x_end is within `range` of `p` along a free edge.
    fn sees_goal(&self, p: Vec2) -> bool {
        let goal = self.problem.end;
        (goal - p).norm() <= self.range && self.checker.segment_free(p, goal)
    }

    /// The path from the root to `leaf` through `parent` links, then x_end.
    fn path_to_goal(&self, points: &[Vec2], parent: &[usize], leaf: usize) -> Vec<Vec2> {
        let mut path = vec![points[leaf]];
        let mut i = leaf;
        while parent[i] != i {
            i = parent[i];
            path.push(points[i]);
        }
        path.reverse();
        if points[leaf] != self.problem.end {
            path.push(self.problem.end);
        }
        path
    }

    /// A goal-biased sample.
    fn sample(&self, rng: &mut StdRng) -> Vec2 {
        if rng.gen_bool(self.params.goal_bias) {
            self.problem.end
        } else {
            sample(&self.problem.bounds, rng)
        }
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

/// A corridor from x_start to x_end for GTVP's guided fallback: RRT's path
/// (every edge exact against the checker's margin), shortcut greedily.
pub(crate) fn corridor(
    problem: &PlanningProblem,
    checker: &Checker<'_>,
    params: &BaselineParams,
    rng: &mut StdRng,
) -> Result<Vec<Vec2>, Infeasibility> {
    rrt::search(&Search::new(problem, checker, params), rng).map(|path| shortcut(&path, checker))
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

impl Algorithm {
    /// The algorithm's entry in the one list of planners.
    pub fn kind(self) -> PlannerKind {
        match self {
            Algorithm::Rrt => PlannerKind::Rrt,
            Algorithm::RrtConnect => PlannerKind::RrtConnect,
            Algorithm::RrtStar => PlannerKind::RrtStar,
        }
    }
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
    fn name(&self) -> &'static str {
        self.algorithm.kind().name()
    }

    fn plan(&mut self, problem: &PlanningProblem, extra_margin: f64) -> Plan {
        let margin = self.margin + extra_margin.max(0.0);
        if let Some(why) = problem_fault(problem, margin) {
            return refusal(margin, why);
        }
        let checker = Checker::new(problem, margin);
        let search = Search::new(problem, &checker, &self.params);
        let rng = &mut self.rng;
        let found = match self.algorithm {
            Algorithm::Rrt => rrt::search(&search, rng),
            Algorithm::RrtConnect => rrt_connect::search(&search, rng),
            Algorithm::RrtStar => rrt_star::search(&search, rng),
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
    ) -> Result<Self, ParamError> {
        params.validate()?;
        PlannerParams::MARGIN.check(margin)?;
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
    Plan {
        status: PlanStatus::Certified,
        method: PlanMethod::Sampling,
        margin,
        pieces,
        control_polygon: points,
        obstacles: vec![],
        repairs: vec![],
        groups: vec![],
        certified_clearance: check.clearance,
        infeasible: None,
    }
}

fn refusal(margin: f64, why: Infeasibility) -> Plan {
    Plan::refused(PlanMethod::Sampling, margin, vec![], why, f64::NAN)
}
