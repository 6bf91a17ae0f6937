//! `gtvp plan SCENE --at T --json`: one plan as JSON, in scene units.

use serde_json::{Value, json};

use crate::geometry::{Units, Vec2};
use crate::planner::{Plan, Repair};

fn point(p: Vec2, per_metre: f64) -> Value {
    json!([p.x * per_metre, p.y * per_metre])
}

fn opt_point(p: Option<Vec2>, per_metre: f64) -> Value {
    p.map_or(Value::Null, |p| point(p, per_metre))
}

fn finite(v: f64) -> Value {
    if v.is_finite() { json!(v) } else { Value::Null }
}

/// The plan's JSON, lengths in `units`.
pub fn plan_to_json(plan: &Plan, t: f64, units: Units, plan_time_us: f64) -> Value {
    let per_metre = units.from_si();
    let segments: Vec<Value> = plan
        .pieces
        .iter()
        .map(|b| json!({ "control_points": b.points.iter().map(|p| point(*p, per_metre)).collect::<Vec<_>>() }))
        .collect();
    let obstacles: Vec<Value> = plan
        .obstacles
        .iter()
        .map(|o| {
            json!({
                "name": o.name,
                "class": o.class,
                "blocking": o.blocking,
                "x_left": opt_point(o.x_left, per_metre),
                "x_right": opt_point(o.x_right, per_metre),
                "center_point": opt_point(o.center_point, per_metre),
                "feature_points": o.feature_points.iter().map(|p| point(*p, per_metre)).collect::<Vec<_>>(),
                "fuzzy_center": point(o.fuzzy_center, per_metre),
                "side": o.side,
                "scale": o.scale,
                "amplified_points": o.amplified_points.iter().map(|p| point(*p, per_metre)).collect::<Vec<_>>(),
                "clearance": finite(o.clearance * per_metre),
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
                json!({"kind": "push_control_points", "obstacle": obstacle, "points": points, "distance": distance * per_metre})
            }
        })
        .collect();
    let m = plan.metrics();
    json!({
        "t": t,
        "units": units.symbol(),
        "status": plan.status.name(),
        "method": plan.method.name(),
        "margin": plan.margin * per_metre,
        "certified_clearance": finite(plan.certified_clearance * per_metre),
        "min_radius": finite(m.min_radius * per_metre),
        "length": m.length * per_metre,
        "continuity": m.continuity,
        "order": plan.pieces.first().map(|b| b.degree()),
        "plan_time_us": plan_time_us,
        "segments": segments,
        "control_polygon": plan.control_polygon.iter().map(|p| point(*p, per_metre)).collect::<Vec<_>>(),
        "obstacles": obstacles,
        "repairs": repairs,
        "groups": plan.groups,
        "infeasible": plan.infeasible.as_ref().map(|i| json!({"blocking": i.blocking, "reason": i.reason})),
    })
}
