//! The comparison's Markdown: Table 1, Table 2 and the report linking them.

use std::fmt::Write;

use super::{CompareResults, MethodResults, SimRun, Stats};
use crate::planner::PlannerKind;

fn yes(ok: bool) -> &'static str {
    if ok { "✓" } else { "✗" }
}

fn num(v: f64, digits: usize) -> String {
    if v.is_finite() {
        format!("{v:.digits$}")
    } else {
        "–".into()
    }
}

/// A duration in µs, as µs or ms.
pub(super) fn time(us: f64) -> String {
    if !us.is_finite() {
        "–".into()
    } else if us >= 1e4 {
        format!("{:.1} ms", us / 1e3)
    } else if us >= 1e3 {
        format!("{:.2} ms", us / 1e3)
    } else {
        format!("{us:.1} µs")
    }
}

fn spread(s: &Stats, digits: usize) -> String {
    format!(
        "{} [{}, {}]",
        num(s.median, digits),
        num(s.min, digits),
        num(s.max, digits)
    )
}

fn path_type(m: &MethodResults, r: &CompareResults) -> String {
    match m.method {
        PlannerKind::Gtvp => format!("Bezier pieces of order {} (clamped B-spline), G2", r.order),
        _ => "polyline (G0 corners)".into(),
    }
}

/// Real-time: the window's p99 plan time is within the replan period.
pub fn real_time(m: &MethodResults, period_s: f64) -> bool {
    m.window.plan_time_us.p99 <= period_s * 1e6
}

/// Global: following every plan (the paper's protocol), the simulated body
/// kept the safety distance, touched nothing, and the tip reached x_end.
pub fn global(m: &MethodResults, safety_mm: f64) -> bool {
    let r = &m.sim_always.summary;
    r.min_clearance.value * 1e3 >= safety_mm
        && r.contact_steps == 0
        && r.deployed_at.is_some()
        && r.diverged_at.is_none()
}

/// Multi-obstacle: every plan of the window met the shared validity rule.
pub fn multi_obstacle(m: &MethodResults) -> bool {
    m.window.feasible == m.window.ticks
}

pub fn table1(r: &CompareResults) -> String {
    let mut s = String::new();
    let (w0, w1) = (r.window[0], r.window[1]);
    let _ = writeln!(
        s,
        "# Table 1: the methods on `{}`, t = {w0}..{w1} s\n",
        r.scene
    );
    let _ = writeln!(
        s,
        "Centre-line margin {:.1} mm (robot `{}`: safety distance {:.0} mm + link radius + chord allowance); \
         replan period {} s; seed {}; {}. The paper's Table 1 marks each method real-time / global / \
         multi-obstacle; the rows marked with those words give the test behind the mark.\n",
        r.margin_mm, r.robot, r.safety_distance_mm, r.replan_period, r.seed, r.machine
    );
    let mut head = String::from("| |");
    let mut rule = String::from("|---|");
    for m in &r.methods {
        let _ = write!(head, " {} |", m.label);
        rule.push_str("---|");
    }
    let _ = writeln!(s, "{head}\n{rule}");
    let row = |s: &mut String, name: &str, f: &dyn Fn(&MethodResults) -> String| {
        let _ = write!(s, "| {name} |");
        for m in &r.methods {
            let _ = write!(s, " {} |", f(m));
        }
        s.push('\n');
    };
    let period = r.replan_period;
    let safety = r.safety_distance_mm;
    row(
        &mut s,
        &format!("Plan time at t = {w1} s, median (p99) over {} runs", r.runs),
        &|m| {
            format!(
                "{} ({})",
                time(m.end_plan_time_us.median),
                time(m.end_plan_time_us.p99)
            )
        },
    );
    row(
        &mut s,
        &format!(
            "Plan time over the window, median / p99 / max ({} plans)",
            r.methods.first().map_or(0, |m| m.window.ticks)
        ),
        &|m| {
            let t = &m.window.plan_time_us;
            format!("{} / {} / {}", time(t.median), time(t.p99), time(t.max))
        },
    );
    row(
        &mut s,
        &format!("**Real-time**: window p99 within the replan period {period} s"),
        &|m| {
            format!(
                "{} ({:.2} % of it)",
                yes(real_time(m, period)),
                m.window.plan_time_us.p99 / (period * 1e6) * 100.0
            )
        },
    );
    row(
        &mut s,
        "**Multi-obstacle**: window plans valid by the shared rule",
        &|m| {
            format!(
                "{} {}/{}",
                yes(multi_obstacle(m)),
                m.window.feasible,
                m.window.ticks
            )
        },
    );
    row(&mut s, "Path type", &|m| path_type(m, r));
    row(&mut s, "Path length, median [min, max] (mm)", &|m| {
        spread(&m.window.length_mm, 0)
    });
    row(
        &mut s,
        &format!(
            "Smallest centre-line clearance (mm; margin {:.1})",
            r.margin_mm
        ),
        &|m| num(m.window.min_clearance_mm, 1),
    );
    row(
        &mut s,
        &format!(
            "Smallest radius of curvature (mm; the snake bends to {:.0})",
            r.robot_min_radius_mm
        ),
        &|m| {
            if m.method.is_sampling() {
                "0 (corners)".into()
            } else {
                num(m.window.min_radius_mm, 1)
            }
        },
    );
    row(&mut s, "Sharpest turn at a corner (deg)", &|m| {
        num(m.window.largest_turn_deg, 1)
    });
    row(
        &mut s,
        &format!(
            "Largest joint deflection the snake needs (deg; limit {:.0})",
            r.joint_limit_deg
        ),
        &|m| num(m.window.largest_deflection_deg, 1),
    );
    row(&mut s, "Window plans that need a joint clamped", &|m| {
        format!("{}/{}", m.window.clamped_ticks, m.window.feasible)
    });
    row(
        &mut s,
        &format!("Snake placed on each plan: smallest clearance (mm; safety {safety:.0})"),
        &|m| num(m.window.body_min_clearance_mm, 1),
    );
    row(
        &mut s,
        "Snake placed on each plan: plans below safety / penetrating",
        &|m| {
            format!(
                "{} / {}",
                m.window.body_below_safety_ticks, m.window.body_penetrating_ticks
            )
        },
    );
    row(
        &mut s,
        "Change between consecutive plans, median / max (mm)",
        &|m| {
            format!(
                "{} / {}",
                num(m.window.change_mm.median, 1),
                num(m.window.change_mm.max, 1)
            )
        },
    );
    for (title, pick) in [
        (
            "Following every plan (the paper's protocol)",
            (|m: &MethodResults| &m.sim_always) as fn(&MethodResults) -> &SimRun,
        ),
        ("Checked controller", |m: &MethodResults| &m.sim),
    ] {
        row(
            &mut s,
            &format!("{title}: smallest clearance, whole run / window (mm)"),
            &|m| {
                let r = pick(m);
                format!(
                    "{} / {}",
                    num(r.summary.min_clearance.value * 1e3, 1),
                    num(r.window_min_clearance_mm, 1)
                )
            },
        );
        row(
            &mut s,
            &format!("{title}: steps with a contact, whole run / window"),
            &|m| {
                let r = pick(m);
                format!("{} / {}", r.summary.contact_steps, r.window_contact_steps)
            },
        );
        row(
            &mut s,
            &format!("{title}: steps with clamped joints; physics diverged"),
            &|m| {
                let r = pick(m);
                format!(
                    "{}; {}",
                    r.summary.clamped_steps,
                    r.summary
                        .diverged_at
                        .map_or("no".into(), |t| format!("at t = {t:.1} s"))
                )
            },
        );
        row(&mut s, &format!("{title}: tip at x_end from (s)"), &|m| {
            pick(m)
                .summary
                .deployed_at
                .map_or("never".into(), |t| format!("{t:.1}"))
        });
    }
    row(
        &mut s,
        "Checked controller: plans adopted / rejected (jump or too close) / infeasible; holds / retreats",
        &|m| {
            let r = &m.sim.summary;
            let adopted = r.replans - r.rejected_ticks - r.infeasible_ticks;
            format!(
                "{adopted} / {} / {}; {} / {}",
                r.rejected_ticks, r.infeasible_ticks, r.holds, r.retreats
            )
        },
    );
    row(
        &mut s,
        "**Global**: following every plan, the simulated body kept the safety distance, touched nothing, tip reached x_end",
        &|m| yes(global(m, safety)).into(),
    );
    let _ = writeln!(
        s,
        "\n\"Placed on each plan\": the snake fully deployed on the window's plan by the \
         follow-the-leader mapping (joint targets clamped at the limits), its links as capsules, \
         exact distances. \"Following every plan\": `gtvp scene {} --planner NAME --seed {} --adopt always`; \
         \"checked controller\": the same with `--adopt checked` (the default: a plan is adopted only \
         when the body can move onto it without a key node jumping more than {:.0} mm and stays clear, \
         else the body holds or retreats). Same controller and physics for every planner.",
        r.scene,
        r.seed,
        crate::sim::controller::JUMP_LIMIT * 1e3
    );
    s
}

pub fn table2(r: &CompareResults) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Table 2: GTVP with Bezier curves of different orders on `{}`\n",
        r.scene
    );
    let _ = writeln!(
        s,
        "A plan every {} s over the whole scene, each judged by the shared validity rule; \
         the change is the largest distance between consecutive paths (the paper's \
         \"trajectory mutation\"). {}.\n",
        r.replan_period, r.machine
    );
    let _ = writeln!(
        s,
        "| Order n | Plans | Total plan time (s) | Plan time median / max | Certified | Repaired | Infeasible | Largest change (mm, at t) | Median change (mm) | Smallest clearance (mm) | Median length (mm) | Paper: t_n (s), characteristics |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for o in &r.orders {
        let paper = match o.order {
            9 => "71.552, trajectory mutation",
            7 => "44.491, feasible",
            5 => "20.313, feasible",
            3 => "–, infeasible",
            _ => "",
        };
        let _ = writeln!(
            s,
            "| {} | {} | {:.4} | {} / {} | {} | {} | {} | {:.1} (t = {:.1} s) | {:.2} | {:.1} | {:.0} | {} |",
            o.order,
            o.ticks,
            o.total_plan_time_s,
            time(o.plan_time_us.median),
            time(o.plan_time_us.max),
            o.certified,
            o.repaired,
            if o.infeasible_t.is_empty() {
                "0".to_string()
            } else {
                let at: Vec<String> = o.infeasible_t.iter().map(|t| format!("{t:.1}")).collect();
                format!("{} (t = {} s)", o.infeasible, at.join(", "))
            },
            o.largest_change_mm,
            o.largest_change_t,
            o.median_change_mm,
            o.min_clearance_mm,
            o.median_length_mm,
            paper
        );
    }
    let _ = writeln!(
        s,
        "\nThe paper's order-n curve is one Bezier curve through its control points, so order 3 \
         cannot take six feature points plus the end directions; here every order composes \
         degree-n pieces of a clamped B-spline (C^(n-1)), so order 3 works too."
    );
    s
}

pub fn report(r: &CompareResults) -> String {
    let mut s = String::new();
    let (w0, w1) = (r.window[0], r.window[1]);
    let _ = writeln!(
        s,
        "# GTVP against RRT, RRT-Connect and RRT* on `{}`\n",
        r.scene
    );
    let _ = writeln!(
        s,
        "Reproduce: `cargo run --release -- compare {} --window {w0}..{w1} --runs {} --seed {}`. \
         Machine: {}. The whole comparison took {:.1} s.\n",
        r.scene, r.runs, r.seed, r.machine, r.wall_seconds
    );
    let _ = writeln!(s, "- [Table 1](table1.md): the methods side by side");
    let _ = writeln!(s, "- [Table 2](table2.md): GTVP of orders 3, 5, 7, 9");
    let _ = writeln!(
        s,
        "- [results.json](results.json): every figure behind the tables and plots\n"
    );
    let find = |k: PlannerKind| r.methods.iter().find(|m| m.method == k);
    let _ = writeln!(s, "## Findings\n");
    if let (Some(g), Some(c)) = (find(PlannerKind::Gtvp), find(PlannerKind::RrtConnect)) {
        let _ = writeln!(
            s,
            "- Plan time at t = {w1} s (median of {} runs): GTVP {}, RRT-Connect {}; \
             GTVP / RRT-Connect = {:.2} at the window's end and {:.2} (median per tick) over the window.",
            r.runs,
            time(g.end_plan_time_us.median),
            time(c.end_plan_time_us.median),
            r.plan_time_ratio_gtvp_over_rrt_connect.at_end,
            r.plan_time_ratio_gtvp_over_rrt_connect.window_median
        );
    }
    for m in &r.methods {
        let _ = writeln!(
            s,
            "- {}: real-time {}, multi-obstacle {}, global {}; path {} mm (median), \
             largest deflection {:.0} deg, consecutive plans differ by up to {} mm; simulated: \
             smallest clearance {} mm, {} contact steps, tip at x_end {} (following every plan).",
            m.label,
            yes(real_time(m, r.replan_period)),
            yes(multi_obstacle(m)),
            yes(global(m, r.safety_distance_mm)),
            num(m.window.length_mm.median, 0),
            m.window.largest_deflection_deg,
            num(m.window.change_mm.max, 0),
            num(m.sim_always.summary.min_clearance.value * 1e3, 1),
            m.sim_always.summary.contact_steps,
            m.sim_always
                .summary
                .deployed_at
                .map_or("never".into(), |t| format!("from t = {t:.1} s"))
        );
    }
    let _ = writeln!(
        s,
        "\nThe paper (Section 6.2, Figure 14; an i5-6500 with 4 GB) reports mean plan times at t = 100 s of \
         0.008 s (RRT), 0.5992 s (Q-RRT*), 1.6136 s (MDA+RRT) and 0.0934 s (GTVP). Its Q-RRT* and \
         MDA+RRT are represented here by RRT* and RRT-Connect, their well-documented relatives.\n"
    );
    let _ = writeln!(s, "## Figures\n");
    for (file, what) in super::FIGURES {
        let _ = writeln!(s, "### {what}\n\n![{what}]({file})\n");
    }
    let _ = writeln!(s, "## Protocol\n");
    let _ = writeln!(
        s,
        "- Every planner plans the same problem: the obstacles at the instant, x_start, x_end, the \
         same bounds and the centre-line margin {:.1} mm; a path is valid when it connects x_start \
         to x_end inside the bounds with a certified clearance of at least the margin (exact for polylines).",
        r.margin_mm
    );
    let _ = writeln!(
        s,
        "- Sampling planners: seeded generators (run i of Figure 14 uses seed {} + i); RRT and RRT* \
         edges up to {}, RRT-Connect steps of {:.0} mm through the `rrt` crate, goal bias {}, \
         RRT* draws {} samples per plan (a fixed budget, not a time limit, so that the tables repeat). \
         Raw paths, no shortcutting. GTVP is warmed over the ticks before the window, as in a run.",
        r.seed,
        r.baseline.range.map_or(
            "0.2 of the bounds' diagonal (OMPL's default)".into(),
            |v| format!("{:.0} mm", v * 1e3)
        ),
        r.baseline.connect_step * 1e3,
        r.baseline.goal_bias,
        r.baseline.star_samples
    );
    let _ = writeln!(
        s,
        "- Times are single plans, wall clock, on a shared machine: compare them within this report."
    );
    s
}
