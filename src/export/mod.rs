//! Machine-readable outputs in scene units. Their formats are documented in
//! the README and kept stable: scripts outside the project read them.

pub mod plan_json;
pub mod summary;
pub mod trace;

use crate::planner::PlanStatus;

pub fn status_name(s: PlanStatus) -> &'static str {
    match s {
        PlanStatus::Certified => "certified",
        PlanStatus::Repaired => "repaired",
        PlanStatus::Infeasible => "infeasible",
    }
}
