//! `gtvp plan SCENE --at T --json`: one plan as JSON, in scene units.

use serde_json::{Value, json};

use crate::geometry::Vec2;
use crate::planner::{Plan, PlanStatus, Repair};

fn point(p: Vec2, k: f64) -> Value {
    json!([p.x * k, p.y * k])
}

fn opt_point(p: Option<Vec2>, k: f64) -> Value {
    p.map_or(Value::Null, |p| point(p, k))
}

fn finite(v: f64) -> Value {
    if v.is_finite() { json!(v) } else { Value::Null }
}

/// The plan's JSON; `k` converts metres to scene units, `units` names them.
pub fn plan_to_json(plan: &Plan, t: f64, k: f64, units: &str, plan_time_us: f64) -> Value {
    let status = match plan.status {
        PlanStatus::Certified => "certified",
        PlanStatus::Repaired => "repaired",
        PlanStatus::Infeasible => "infeasible",
    };
    let segments: Vec<Value> = plan
        .pieces
        .iter()
        .map(|b| json!({ "control_points": b.points.iter().map(|p| point(*p, k)).collect::<Vec<_>>() }))
        .collect();
    let obstacles: Vec<Value> = plan
        .obstacles
        .iter()
        .map(|o| {
            json!({
                "name": o.name,
                "class": o.class,
                "blocking": o.blocking,
                "x_left": opt_point(o.x_left, k),
                "x_right": opt_point(o.x_right, k),
                "center_point": opt_point(o.center_point, k),
                "feature_points": o.feature_points.iter().map(|p| point(*p, k)).collect::<Vec<_>>(),
                "fuzzy_center": point(o.fuzzy_center, k),
                "side": o.side,
                "scale": o.scale,
                "amplified_points": o.amplified_points.iter().map(|p| point(*p, k)).collect::<Vec<_>>(),
                "clearance": finite(o.clearance * k),
            })
        })
        .collect();
    let repairs: Vec<Value> = plan
        .repairs
        .iter()
        .map(|r| match r {
            Repair::RaiseScale { obstacle, scale } => json!({"kind": "raise_scale", "obstacle": obstacle, "scale": scale}),
            Repair::FlipSide { obstacle, side } => json!({"kind": "flip_side", "obstacle": obstacle, "side": side}),
            Repair::PushControlPoints { obstacle, points, distance } => {
                json!({"kind": "push_control_points", "obstacle": obstacle, "points": points, "distance": distance * k})
            }
        })
        .collect();
    let m = &plan.metrics;
    json!({
        "t": t,
        "units": units,
        "status": status,
        "method": plan.method.name(),
        "margin": plan.margin * k,
        "certified_clearance": finite(m.certified_clearance * k),
        "min_radius": finite(m.min_radius * k),
        "length": m.length * k,
        "continuity": m.continuity,
        "order": plan.pieces.first().map(|b| b.degree()),
        "plan_time_us": plan_time_us,
        "segments": segments,
        "control_polygon": plan.control_polygon.iter().map(|p| point(*p, k)).collect::<Vec<_>>(),
        "obstacles": obstacles,
        "repairs": repairs,
        "groups": plan.groups,
        "infeasible": plan.infeasible.as_ref().map(|i| json!({"blocking": i.blocking, "reason": i.reason})),
    })
}
