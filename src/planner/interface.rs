//! The one interface through which the simulation and the comparison know a
//! planner, and the choice of planner by name.
//!
//! Every planner plans the same [`PlanningProblem`] (obstacles at one
//! instant, the same bounds) with the same margin, and its path is judged by
//! the same rule ([`validity`](super::validity)). A planner may keep state
//! between calls (GTVP remembers sides and scales; the sampling planners
//! carry their random-number generator, so a seeded run is reproducible).

use super::baseline::{Algorithm, BaselineParams, SamplingPlanner};
use super::gtvp::GtvpPlanner;
use super::outcome::Plan;
use super::problem::{PlannerParams, PlanningProblem};

/// A planner the controller can replan with.
pub trait PathPlanner {
    fn name(&self) -> &str;
    /// A plan for the problem at the current instant (certified, repaired or
    /// infeasible), keeping `extra_margin` (m) more than the planner's own margin.
    fn plan(&mut self, problem: &PlanningProblem, extra_margin: f64) -> Plan;
    /// A copy with the same state, to plan ahead on predicted obstacles
    /// without changing what this planner remembers.
    fn fork(&self) -> Box<dyn PathPlanner>;
    /// A quick plan on predicted obstacles, for looking ahead: `None` when
    /// this planner does not offer one (the sampling planners: a search per
    /// predicted instant would cost more than the replan period).
    fn plan_ahead(&mut self, _problem: &PlanningProblem) -> Option<Plan> {
        None
    }
}

impl PathPlanner for GtvpPlanner {
    fn name(&self) -> &str {
        "gtvp"
    }

    fn plan(&mut self, problem: &PlanningProblem, extra_margin: f64) -> Plan {
        self.plan_with_extra_margin(problem, extra_margin)
    }

    fn fork(&self) -> Box<dyn PathPlanner> {
        Box::new(self.clone())
    }

    fn plan_ahead(&mut self, problem: &PlanningProblem) -> Option<Plan> {
        Some(self.plan_construction(problem))
    }
}

/// The planners the workbench ships.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlannerKind {
    /// GTVP: Bezier curves from obstacles' feature points (the paper).
    #[default]
    Gtvp,
    /// RRT (LaValle 1998), goal-biased, one tree from x_start.
    Rrt,
    /// RRT-Connect (Kuffner and LaValle 2000): two trees, by the `rrt` crate.
    RrtConnect,
    /// RRT* (Karaman and Frazzoli 2011), a fixed sample budget.
    RrtStar,
}

impl PlannerKind {
    pub const ALL: [PlannerKind; 4] = [
        PlannerKind::Gtvp,
        PlannerKind::Rrt,
        PlannerKind::RrtConnect,
        PlannerKind::RrtStar,
    ];

    /// The name on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::Gtvp => "gtvp",
            PlannerKind::Rrt => "rrt",
            PlannerKind::RrtConnect => "rrt-connect",
            PlannerKind::RrtStar => "rrt-star",
        }
    }

    /// The name in tables and legends.
    pub fn label(self) -> &'static str {
        match self {
            PlannerKind::Gtvp => "GTVP",
            PlannerKind::Rrt => "RRT",
            PlannerKind::RrtConnect => "RRT-Connect",
            PlannerKind::RrtStar => "RRT*",
        }
    }

    pub fn is_sampling(self) -> bool {
        self != PlannerKind::Gtvp
    }

    /// A planner of this kind. `params` gives the margin to all, and
    /// everything else to GTVP; `seed` starts a sampling planner's generator.
    pub fn build(
        self,
        params: &PlannerParams,
        baseline: &BaselineParams,
        seed: u64,
    ) -> Result<Box<dyn PathPlanner>, String> {
        let margin = params.margin;
        Ok(match self {
            PlannerKind::Gtvp => Box::new(GtvpPlanner::new(params.clone())?),
            PlannerKind::Rrt => Box::new(SamplingPlanner::new(
                Algorithm::Rrt,
                margin,
                baseline.clone(),
                seed,
            )?),
            PlannerKind::RrtConnect => Box::new(SamplingPlanner::new(
                Algorithm::RrtConnect,
                margin,
                baseline.clone(),
                seed,
            )?),
            PlannerKind::RrtStar => Box::new(SamplingPlanner::new(
                Algorithm::RrtStar,
                margin,
                baseline.clone(),
                seed,
            )?),
        })
    }
}

impl std::str::FromStr for PlannerKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        PlannerKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = PlannerKind::ALL.iter().map(|k| k.name()).collect();
                format!("unknown planner `{s}`: use one of {}", names.join(", "))
            })
    }
}
