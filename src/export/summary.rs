//! `gtvp scene ... --summary FILE.json` and the summary table, in scene units.

use serde_json::{Value, json};

use crate::scene::Scene;
use crate::sim::run::{Minimum, RunSummary};

fn minimum(m: &Minimum, per_metre: f64) -> Value {
    if m.value.is_finite() {
        json!({"value": m.value * per_metre, "t": m.t})
    } else {
        Value::Null
    }
}

/// How the run kept the distance and did the task (added after the main
/// object, whose `json!` is at the macro's recursion limit).
fn task_json(summary: &RunSummary) -> Value {
    json!({
        "below_safety_steps": summary.below_safety_steps,
        "unavoidable_below_safety_steps": summary.unavoidable_below_safety_steps,
        "tip_at_end_fraction": summary.tip_at_end_fraction,
        "side_switches": summary.side_switches,
        "deformations": summary.deformations,
    })
}

pub fn summary_json(summary: &RunSummary, scene: &Scene) -> Value {
    let per_metre = scene.units.from_si();
    let rejected: serde_json::Map<String, Value> = summary
        .rejected_by
        .iter()
        .map(|(w, n)| (w.name().to_string(), json!(n)))
        .collect();
    let mut value = json!({
        "scene": summary.scene,
        "robot": summary.robot,
        "planner": summary.planner,
        "adoption": summary.adoption,
        "prediction": summary.prediction,
        "units": scene.units.symbol(),
        "duration": summary.duration,
        "dt": summary.dt,
        "replan_period": summary.replan_period,
        "steps": summary.steps,
        "replans": summary.replans,
        "safety_distance": summary.safety_distance * per_metre,
        "margin": summary.margin * per_metre,
        "min_clearance": {
            "value": summary.min_clearance.value * per_metre,
            "t": summary.min_clearance.t,
            "link": summary.min_clearance_link,
            "obstacle": summary.min_clearance_obstacle,
        },
        "node_min_clearance": summary.node_min_clearance.iter().map(|m| minimum(m, per_metre)).collect::<Vec<_>>(),
        "contacts": {"steps": summary.contact_steps, "max_pairs": summary.max_contacts, "deepest_penetration": summary.deepest_penetration * per_metre},
        "intervals": summary.intervals,
        "holds": summary.holds,
        "retreats": summary.retreats,
        "infeasible_ticks": summary.infeasible_ticks,
        "rejected_ticks": summary.rejected_ticks,
        "plan_time_us": summary.plan_time_us,
        "tracking": {
            "joint_error_max_rad": summary.joint_error_max,
            "joint_error_rms_rad": summary.joint_error_rms,
            "tip_error_max": summary.tip_error_max * per_metre,
        },
        "joint_limit_excess_rad": summary.joint_limit_excess,
        "deployed_at": summary.deployed_at,
        "tip_to_end_max": summary.tip_to_end_max.map(|d| d * per_metre),
        "largest_deflection_rad": summary.largest_deflection,
        "clamped_steps": summary.clamped_steps,
        "diverged_at": summary.diverged_at,
        "unavoidable": summary.unavoidable.iter().map(|e| json!({
            "t": e.t,
            "obstacle": e.obstacle,
            "predicted_clearance": e.predicted_clearance * per_metre,
            "clearance": e.clearance * per_metre,
            "closing_speed": e.closing_speed * per_metre,
            "retract_speed": e.retract_speed * per_metre,
            "time_to_safety": e.time_to_safety,
            "time_to_retract": e.time_to_retract,
            "first_observable": e.first_observable,
            "unavoidable": e.unavoidable,
        })).collect::<Vec<_>>(),
        "timing": summary.timing.iter().map(|p| (p.part.name().to_string(), json!({
            "per": if p.part.per_replan() { "replan" } else { "step" },
            "median_us": p.us.median,
            "p99_us": p.us.p99,
            "max_us": p.us.max,
            "total_s": p.total_s,
        }))).collect::<serde_json::Map<_, _>>(),
        "wall_seconds": summary.wall_seconds,
        "sim_seconds_per_wall_second": summary.sim_seconds_per_wall_second,
        "check_failures": summary.check_failures(),
    });
    // Beside the macro: one more key in it passes serde_json's recursion limit.
    value["rejected_by"] = Value::Object(rejected);
    value["leap_hold_steps"] = json!(summary.leap_hold_steps);
    value["task"] = task_json(summary);
    value
}

/// The human-readable table printed at the end of a run.
pub fn summary_table(summary: &RunSummary, scene: &Scene) -> String {
    let per_metre = scene.units.from_si();
    let u = scene.units.symbol();
    let mut t = String::new();
    let mut line = |a: &str, b: String| t.push_str(&format!("  {a:<28} {b}\n"));
    line(
        "scene / robot / planner",
        format!(
            "{} / {} / {} (adoption: {}{})",
            summary.scene,
            summary.robot,
            summary.planner,
            summary.adoption.name(),
            if summary.anticipation > 0.0 {
                format!(", plans round {} s of forecast sweep", summary.anticipation)
            } else {
                String::new()
            }
        ),
    );
    line(
        "simulated",
        format!(
            "{:.1} s in {} steps of {:.4} s, {} replans every {:.4} s",
            summary.duration, summary.steps, summary.dt, summary.replans, summary.replan_period
        ),
    );
    let length = |metres: f64| scene.units.length(metres);
    line(
        "min clearance",
        format!(
            "{} at t = {:.2} s ({} to {}); safety {}, path margin {}",
            length(summary.min_clearance.value),
            summary.min_clearance.t,
            summary.min_clearance_link.as_deref().unwrap_or("-"),
            summary.min_clearance_obstacle.as_deref().unwrap_or("-"),
            length(summary.safety_distance),
            length(summary.margin)
        ),
    );
    // Key nodes to a millimetre, the deepest contact to a hundredth of one,
    // whatever the scene's units (one decimal less and one more than a length).
    let node_decimals = scene.units.decimals() - 1;
    let contact_decimals = scene.units.decimals() + 1;
    let nodes: Vec<String> = summary
        .node_min_clearance
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let value = m.value * per_metre;
            format!("d{}={value:.node_decimals$}@{:.1}", i + 1, m.t)
        })
        .collect();
    for chunk in nodes.chunks(6) {
        line("key nodes (min, at s)", chunk.join("  "));
    }
    line(
        "below safety / tip at x_end",
        format!(
            "{} steps ({} during unavoidable approaches) / {} ({} side switches)",
            summary.below_safety_steps,
            summary.unavoidable_below_safety_steps,
            summary
                .tip_at_end_fraction
                .map_or("never reached".to_string(), |f| format!(
                    "{:.1} % of the feasible time after it first got there",
                    f * 100.0
                )),
            summary.side_switches
        ),
    );
    line(
        "contacts",
        format!(
            "{} steps, at most {} pairs, deepest {:.*} {u}",
            summary.contact_steps,
            summary.max_contacts,
            contact_decimals,
            summary.deepest_penetration * per_metre
        ),
    );
    let intervals: Vec<String> = summary
        .intervals
        .iter()
        .map(|i| {
            format!(
                "{:?} {:.1}-{:.1} s",
                i.mode,
                i.start,
                i.end.unwrap_or(summary.duration)
            )
        })
        .collect();
    line(
        "holds / retreats",
        format!(
            "{} / {}  {}",
            summary.holds,
            summary.retreats,
            intervals.join(", ")
        ),
    );
    line(
        "infeasible / rejected ticks",
        format!(
            "{} / {}{}; {} adopted as deformations",
            summary.infeasible_ticks,
            summary.rejected_ticks,
            rejected_by(summary),
            summary.deformations
        ),
    );
    let events: Vec<String> = summary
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
                e.closing_speed * per_metre,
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
            summary.plan_time_us.median, summary.plan_time_us.p99, summary.plan_time_us.max
        ),
    );
    line(
        "tracking",
        format!(
            "joints max {:.4} rad, rms {:.4} rad; tip max {:.1} {u}",
            summary.joint_error_max,
            summary.joint_error_rms,
            summary.tip_error_max * per_metre
        ),
    );
    line(
        "deployed",
        match (summary.deployed_at, summary.tip_to_end_max) {
            (Some(t0), Some(d)) => format!(
                "at t = {t0:.1} s; tip within {:.2} {u} of x_end after",
                d * per_metre
            ),
            _ => "never".into(),
        },
    );
    line(
        "largest deflection asked",
        format!(
            "{:.1} deg; clamped in {} steps; held {} steps before a leap",
            summary.largest_deflection.to_degrees(),
            summary.clamped_steps,
            summary.leap_hold_steps
        ),
    );
    if let Some(t0) = summary.diverged_at {
        line(
            "PHYSICS DIVERGED",
            format!("at t = {t0:.2} s (body crushed or flung away); the run stopped there"),
        );
    }
    line(
        "speed",
        format!(
            "{:.1} simulated s per wall s ({:.2} s wall)",
            summary.sim_seconds_per_wall_second, summary.wall_seconds
        ),
    );
    for p in &summary.timing {
        line(
            &format!("time: {}", p.part.name()),
            format!(
                "median {:.1} us, p99 {:.1} us per {}; {:.3} s in all",
                p.us.median,
                p.us.p99,
                if p.part.per_replan() {
                    "replan"
                } else {
                    "step"
                },
                p.total_s
            ),
        );
    }
    t
}

/// The rejected ticks by why, e.g. " (jump 10, foreseen 7)"; empty when none.
fn rejected_by(summary: &RunSummary) -> String {
    let reasons: Vec<String> = summary
        .rejected_by
        .iter()
        .filter(|(_, n)| *n > 0)
        .map(|(w, n)| format!("{} {n}", w.name().replace('_', " ")))
        .collect();
    if reasons.is_empty() {
        String::new()
    } else {
        format!(" ({})", reasons.join(", "))
    }
}
