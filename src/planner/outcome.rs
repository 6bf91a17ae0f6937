//! What a plan returns: the path, everything that explains it, and its status
//! (certified, repaired or infeasible, after OMPL's exact / approximate /
//! infeasible planner status).

use super::bezier::Bezier;
use super::measure::{Metrics, measure};
use super::problem::Side;
use crate::geometry::{ShapeClass, Vec2};

/// Outcome of one plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanStatus {
    /// The construction met the margin as built.
    Certified,
    /// The margin is met after the repairs listed in the plan.
    Repaired,
    /// No path is returned: see `Plan::infeasible`.
    Infeasible,
}

impl PlanStatus {
    /// The name in plan JSON, traces and tables.
    pub fn name(self) -> &'static str {
        match self {
            PlanStatus::Certified => "certified",
            PlanStatus::Repaired => "repaired",
            PlanStatus::Infeasible => "infeasible",
        }
    }
}

/// How the path was made.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanMethod {
    /// GTVP's construction from the obstacles' feature points (Algorithm 1).
    Gtvp,
    /// GTVP's curve through the waypoints of a sampling search's corridor
    /// (the fallback when no side assignment certifies).
    Guided,
    /// A sampling planner's polyline (the baselines).
    Sampling,
}

impl PlanMethod {
    pub fn name(self) -> &'static str {
        match self {
            PlanMethod::Gtvp => "gtvp",
            PlanMethod::Guided => "guided",
            PlanMethod::Sampling => "sampling",
        }
    }
}

/// A repair step taken within one plan.
#[derive(Debug, Clone, PartialEq)]
pub enum Repair {
    /// The scale coefficient of an obstacle was raised.
    RaiseScale { obstacle: String, scale: f64 },
    /// The obstacle is now passed on the other side.
    FlipSide { obstacle: String, side: Side },
    /// Control points near the closest approach were moved away from it.
    PushControlPoints {
        obstacle: String,
        points: usize,
        distance: f64,
    },
}

/// Why no path is returned.
#[derive(Debug, Clone, PartialEq)]
pub struct Infeasibility {
    /// The obstacles that block.
    pub blocking: Vec<String>,
    pub reason: String,
}

/// Per-obstacle explanation (Algorithms 2 and 3, Step 5).
#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleReport {
    pub name: String,
    pub class: ShapeClass,
    /// The start-end line passes within the margin of it.
    pub blocking: bool,
    pub x_left: Option<Vec2>,
    pub x_right: Option<Vec2>,
    /// O0.
    pub center_point: Option<Vec2>,
    /// E_i (empty when not blocking).
    pub feature_points: Vec<Vec2>,
    /// C.
    pub fuzzy_center: Vec2,
    pub side: Option<Side>,
    /// k used for this obstacle.
    pub scale: Option<f64>,
    /// K: amplified points entering the control polygon.
    pub amplified_points: Vec<Vec2>,
    /// Certified lower bound of the path's clearance to this obstacle.
    pub clearance: f64,
}

/// One plan: the path as Bezier pieces, and its explanation.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub status: PlanStatus,
    pub method: PlanMethod,
    /// Required clearance of the centre line (m).
    pub margin: f64,
    /// The path; empty when infeasible.
    pub pieces: Vec<Bezier>,
    /// The B-spline control polygon the pieces come from (P_i^0).
    pub control_polygon: Vec<Vec2>,
    pub obstacles: Vec<ObstacleReport>,
    pub repairs: Vec<Repair>,
    /// Obstacles passed as one group (on one side), by name.
    pub groups: Vec<Vec<String>>,
    /// Rigorous lower bound of the clearance over the whole curve (m); for a
    /// refusal, what the best attempt reached (NaN when nothing was tried).
    pub certified_clearance: f64,
    pub infeasible: Option<Infeasibility>,
}

impl Plan {
    pub fn is_feasible(&self) -> bool {
        self.status != PlanStatus::Infeasible
    }

    /// The path's length, smallest radius and continuity, measured now.
    pub fn metrics(&self) -> Metrics {
        measure(&self.pieces)
    }

    /// The one refused plan: no path, the obstacles' reports (possibly
    /// none), and why. `clearance` is what the best attempt reached (NaN
    /// when nothing was tried).
    pub fn refused(
        method: PlanMethod,
        margin: f64,
        obstacles: Vec<ObstacleReport>,
        why: Infeasibility,
        clearance: f64,
    ) -> Plan {
        Plan {
            status: PlanStatus::Infeasible,
            method,
            margin,
            pieces: vec![],
            control_polygon: vec![],
            obstacles,
            repairs: vec![],
            groups: vec![],
            certified_clearance: clearance,
            infeasible: Some(why),
        }
    }
}
