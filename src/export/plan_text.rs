//! `gtvp plan SCENE --at T`: one plan as text for a person, in scene units.

use std::fmt::Write as _;

use crate::planner::{Plan, PlannerKind, Side};
use crate::scene::Scene;

/// The plan's status, margin, clearance, shape, blocking obstacles, repairs
/// and refusal, one fact a line.
pub fn plan_text(plan: &Plan, scene: &Scene, t: f64, kind: PlannerKind, micros: f64) -> String {
    let units = scene.units;
    let m = plan.metrics();
    let mut out = String::new();
    // Writing into a String cannot fail.
    let _ = writeln!(
        out,
        "scene {} at t = {t} s, {}: {}",
        scene.name,
        kind.label(),
        plan.status.name()
    );
    let _ = writeln!(
        out,
        "  method {}, margin {}, certified clearance {}",
        plan.method.name(),
        units.length(plan.margin),
        units.length(plan.certified_clearance)
    );
    if plan.is_feasible() {
        let _ = writeln!(
            out,
            "  length {}, min radius {}, {:?}, {} pieces of order {}",
            units.length(m.length),
            units.length(m.min_radius),
            m.continuity,
            plan.pieces.len(),
            plan.pieces.first().map_or(0, |p| p.degree())
        );
    }
    for o in plan.obstacles.iter().filter(|o| o.blocking) {
        let side = match o.side {
            Some(Side::Left) => "left",
            Some(Side::Right) => "right",
            None => "none",
        };
        let _ = writeln!(
            out,
            "  {:<10} blocking, side {side}, k = {:.2}",
            o.name,
            o.scale.unwrap_or(f64::NAN)
        );
    }
    for r in &plan.repairs {
        let _ = writeln!(out, "  repair: {r:?}");
    }
    if let Some(i) = &plan.infeasible {
        let _ = writeln!(
            out,
            "  infeasible: {} (blocking: {})",
            i.reason,
            i.blocking.join(", ")
        );
    }
    let _ = write!(out, "  planned in {micros:.0} us");
    out
}
