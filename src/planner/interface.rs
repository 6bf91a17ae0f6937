//! The one interface through which the simulation and the comparison know a
//! planner (OMPL's `Planner`: a problem in, a plan with its status out).
//!
//! Every planner plans the same [`PlanningProblem`] (obstacles at one
//! instant, the same bounds) with the same margin, and its path is judged by
//! the same rule ([`validity`](super::validity)). A planner may keep state
//! between calls (GTVP remembers sides and scales; the sampling planners
//! carry their random-number generator, so a seeded run is reproducible).

use super::outcome::Plan;
use super::problem::PlanningProblem;

/// A planner the controller can replan with.
pub trait PathPlanner {
    /// The planner's name on the command line and in reports.
    fn name(&self) -> &'static str;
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
