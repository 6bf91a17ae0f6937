//! `gtvp scene ... --summary FILE.json` and the summary table, in scene units.

use serde_json::{Value, json};

use crate::scene::Scene;
use crate::sim::run::{Minimum, RunSummary};

fn minimum(m: &Minimum, k: f64) -> Value {
    if m.value.is_finite() {
        json!({"value": m.value * k, "t": m.t})
    } else {
        Value::Null
    }
}

pub fn summary_json(s: &RunSummary, scene: &Scene) -> Value {
    let k = scene.units.from_si();
    json!({
        "scene": s.scene,
        "robot": s.robot,
        "planner": s.planner,
        "adoption": s.adoption,
        "prediction": s.prediction,
        "units": scene.units.symbol(),
        "duration": s.duration,
        "dt": s.dt,
        "replan_period": s.replan_period,
        "steps": s.steps,
        "replans": s.replans,
        "safety_distance": s.safety_distance * k,
        "margin": s.margin * k,
        "min_clearance": {
            "value": s.min_clearance.value * k,
            "t": s.min_clearance.t,
            "link": s.min_clearance_link,
            "obstacle": s.min_clearance_obstacle,
        },
        "node_min_clearance": s.node_min_clearance.iter().map(|m| minimum(m, k)).collect::<Vec<_>>(),
        "contacts": {"steps": s.contact_steps, "max_pairs": s.max_contacts, "deepest_penetration": s.deepest_penetration * k},
        "intervals": s.intervals,
        "holds": s.holds,
        "retreats": s.retreats,
        "infeasible_ticks": s.infeasible_ticks,
        "rejected_ticks": s.rejected_ticks,
        "plan_time_us": s.plan_time_us,
        "tracking": {
            "joint_error_max_rad": s.joint_error_max,
            "joint_error_rms_rad": s.joint_error_rms,
            "tip_error_max": s.tip_error_max * k,
        },
        "joint_limit_excess_rad": s.joint_limit_excess,
        "deployed_at": s.deployed_at,
        "tip_to_end_max": s.tip_to_end_max.map(|d| d * k),
        "largest_deflection_rad": s.largest_deflection,
        "clamped_steps": s.clamped_steps,
        "diverged_at": s.diverged_at,
        "unavoidable": s.unavoidable.iter().map(|e| json!({
            "t": e.t,
            "obstacle": e.obstacle,
            "predicted_clearance": e.predicted_clearance * k,
            "clearance": e.clearance * k,
            "closing_speed": e.closing_speed * k,
            "retract_speed": e.retract_speed * k,
            "time_to_safety": e.time_to_safety,
            "time_to_retract": e.time_to_retract,
            "first_observable": e.first_observable,
            "unavoidable": e.unavoidable,
        })).collect::<Vec<_>>(),
        "wall_seconds": s.wall_seconds,
        "sim_seconds_per_wall_second": s.sim_seconds_per_wall_second,
        "check_failures": s.check_failures(),
    })
}

/// The human-readable table printed at the end of a run.
pub fn summary_table(s: &RunSummary, scene: &Scene) -> String {
    let k = scene.units.from_si();
    let u = scene.units.symbol();
    let mut t = String::new();
    let mut line = |a: &str, b: String| t.push_str(&format!("  {a:<28} {b}\n"));
    line(
        "scene / robot / planner",
        format!(
            "{} / {} / {} (adoption: {})",
            s.scene,
            s.robot,
            s.planner,
            s.adoption.name()
        ),
    );
    line(
        "simulated",
        format!(
            "{:.1} s in {} steps of {:.4} s, {} replans every {:.4} s",
            s.duration, s.steps, s.dt, s.replans, s.replan_period
        ),
    );
    line(
        "min clearance",
        format!(
            "{:.1} {u} at t = {:.2} s ({} to {}); safety {:.1} {u}, path margin {:.1} {u}",
            s.min_clearance.value * k,
            s.min_clearance.t,
            s.min_clearance_link.as_deref().unwrap_or("-"),
            s.min_clearance_obstacle.as_deref().unwrap_or("-"),
            s.safety_distance * k,
            s.margin * k
        ),
    );
    let nodes: Vec<String> = s
        .node_min_clearance
        .iter()
        .enumerate()
        .map(|(i, m)| format!("d{}={:.0}@{:.1}", i + 1, m.value * k, m.t))
        .collect();
    for chunk in nodes.chunks(6) {
        line("key nodes (min, at s)", chunk.join("  "));
    }
    line(
        "contacts",
        format!(
            "{} steps, at most {} pairs, deepest {:.2} {u}",
            s.contact_steps,
            s.max_contacts,
            s.deepest_penetration * k
        ),
    );
    let intervals: Vec<String> = s
        .intervals
        .iter()
        .map(|i| {
            format!(
                "{:?} {:.1}-{:.1} s",
                i.mode,
                i.start,
                i.end.unwrap_or(s.duration)
            )
        })
        .collect();
    line(
        "holds / retreats",
        format!("{} / {}  {}", s.holds, s.retreats, intervals.join(", ")),
    );
    line(
        "infeasible / rejected ticks",
        format!("{} / {}", s.infeasible_ticks, s.rejected_ticks),
    );
    let events: Vec<String> = s
        .unavoidable
        .iter()
        .map(|e| {
            format!(
                "{:.2} s {} ({}: {:.0} {u}/s, {:.2} s left, retract {:.2} s)",
                e.t,
                e.obstacle,
                if e.unavoidable {
                    "unavoidable"
                } else {
                    "avoidable"
                },
                e.closing_speed * k,
                e.time_to_safety,
                e.time_to_retract
            )
        })
        .collect();
    line(
        "no safe command",
        if events.is_empty() {
            "never".to_string()
        } else {
            events.join(", ")
        },
    );
    line(
        "plan time",
        format!(
            "median {:.1} us, p99 {:.1} us, max {:.1} us",
            s.plan_time_us.median, s.plan_time_us.p99, s.plan_time_us.max
        ),
    );
    line(
        "tracking",
        format!(
            "joints max {:.4} rad, rms {:.4} rad; tip max {:.1} {u}",
            s.joint_error_max,
            s.joint_error_rms,
            s.tip_error_max * k
        ),
    );
    line(
        "deployed",
        match (s.deployed_at, s.tip_to_end_max) {
            (Some(t0), Some(d)) => format!(
                "at t = {t0:.1} s; tip within {:.2} {u} of x_end after",
                d * k
            ),
            _ => "never".into(),
        },
    );
    line(
        "largest deflection asked",
        format!(
            "{:.1} deg; clamped in {} steps",
            s.largest_deflection.to_degrees(),
            s.clamped_steps
        ),
    );
    if let Some(t0) = s.diverged_at {
        line(
            "PHYSICS DIVERGED",
            format!("at t = {t0:.2} s (body crushed or flung away); the run stopped there"),
        );
    }
    line(
        "speed",
        format!(
            "{:.1} simulated s per wall s ({:.2} s wall)",
            s.sim_seconds_per_wall_second, s.wall_seconds
        ),
    );
    t
}
