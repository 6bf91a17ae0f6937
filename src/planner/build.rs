//! Building a planner by kind: the one place that knows every planner's
//! type (above them in the planner layer; nothing below imports it).

use super::baseline::{Algorithm, BaselineParams, SamplingPlanner};
use super::gtvp::GtvpPlanner;
use super::interface::PathPlanner;
use super::kind::PlannerKind;
use super::params::{ParamError, PlannerParams};

impl PlannerKind {
    /// A planner of this kind. `params` gives the margin to all, and
    /// everything else to GTVP; `seed` starts a sampling planner's generator.
    pub fn build(
        self,
        params: &PlannerParams,
        baseline: &BaselineParams,
        seed: u64,
    ) -> Result<Box<dyn PathPlanner>, ParamError> {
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
