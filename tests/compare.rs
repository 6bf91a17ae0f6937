//! `gtvp compare` end to end on a short scene: every file is written, the
//! tables hold what the experiments measured, and the same seed gives the
//! same results apart from times.

use std::process::Command;

use gtvp::compare::{CompareOptions, FILES, compare, file};
use gtvp::planner::{BaselineParams, PlannerKind};
use gtvp::scene::Setup;
use serde_json::Value;

fn options(out: &std::path::Path, seed: u64) -> CompareOptions {
    CompareOptions {
        window: (30.0, 40.0),
        runs: 5,
        seed,
        out: out.to_path_buf(),
        baseline: BaselineParams {
            star_samples: 400,
            ..BaselineParams::default()
        },
    }
}

/// The results without anything measured by the clock.
fn untimed(v: &Value) -> Value {
    match v {
        Value::Object(m) => Value::Object(
            m.iter()
                .filter(|(k, _)| {
                    !(k.contains("time") || k.contains("timing") || k.contains("wall"))
                })
                .map(|(k, v)| (k.clone(), untimed(v)))
                .collect(),
        ),
        Value::Array(a) => Value::Array(a.iter().map(untimed).collect()),
        other => other.clone(),
    }
}

#[test]
fn compare_writes_every_file_and_repeats_with_the_same_seed() {
    let setup = Setup::load("circle", None).unwrap_or_else(|e| panic!("{e}"));
    let dir = std::env::temp_dir().join(format!("gtvp-compare-{}", std::process::id()));
    let (a, b) = (dir.join("a"), dir.join("b"));
    let ra = compare(&setup, &options(&a, 4), &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
    compare(&setup, &options(&b, 4), &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
    for f in FILES {
        let text = std::fs::read_to_string(a.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        if f.ends_with(".svg") {
            // A person can read it: a title and labelled axes.
            assert!(text.contains("<svg") && text.contains("<text"), "{f}");
        }
    }
    // Each table has a row per measure and a column per method.
    for f in [file::TABLE1, file::TABLE2] {
        let text = std::fs::read_to_string(a.join(f)).unwrap_or_default();
        assert!(
            text.lines().filter(|l| l.starts_with('|')).count() >= 6,
            "{f}: {text}"
        );
    }
    let table1 = std::fs::read_to_string(a.join(file::TABLE1)).unwrap_or_default();
    for kind in PlannerKind::ALL {
        assert!(
            table1.contains(&format!(" {} |", kind.label())),
            "table1 names {}",
            kind.label()
        );
    }
    let table2 = std::fs::read_to_string(a.join(file::TABLE2)).unwrap_or_default();
    for order in [3, 5, 7, 9] {
        assert!(
            table2.contains(&format!("| {order} |")),
            "table2 has order {order}: {table2}"
        );
    }
    let fig14 = std::fs::read_to_string(a.join("fig14_plan_time.svg")).unwrap_or_default();
    assert!(fig14.contains("plan time (µs, log scale)") && fig14.contains("RRT-Connect"));
    let report = std::fs::read_to_string(a.join("report.md")).unwrap_or_default();
    for f in FILES.iter().filter(|f| **f != "report.md") {
        assert!(report.contains(&format!("({f})")), "report.md links {f}");
    }

    let json = |dir: &std::path::Path| -> Value {
        let text = std::fs::read_to_string(dir.join("results.json")).unwrap_or_default();
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("results.json: {e}"))
    };
    assert_eq!(
        untimed(&json(&a)),
        untimed(&json(&b)),
        "same seed, same results"
    );

    // The figures behind the tables: 101 window plans a method, 5 runs, 4 orders over 0..40 s.
    assert_eq!(ra.methods.len(), 4);
    for m in &ra.methods {
        assert_eq!(m.ticks.len(), 101, "{}", m.label);
        assert_eq!(m.end_plan_times_us.len(), 5);
        assert_eq!(m.snapshots.len(), 6);
        assert_eq!(
            m.window.feasible, 101,
            "{}: every window plan valid",
            m.label
        );
        assert!(
            m.window.min_clearance_mm >= ra.margin_mm - 1e-6,
            "{}",
            m.label
        );
    }
    let gtvp = &ra.methods[0];
    assert_eq!(gtvp.method, PlannerKind::Gtvp);
    assert_eq!(gtvp.window.clamped_ticks, 0);
    assert_eq!(gtvp.sim.summary.contact_steps, 0);
    assert!(gtvp.sim.summary.min_clearance.value * 1e3 >= ra.safety_distance_mm);
    assert_eq!(gtvp.sim_always.summary.contact_steps, 0);
    assert_eq!(ra.fig9.nodes.len(), setup.robot.key_node_count());
    assert_eq!(ra.fig9.t.len(), ra.fig9.nodes[0].len());
    assert!(ra.fig9.t.len() >= 599);
    let orders: Vec<usize> = ra.orders.iter().map(|o| o.order).collect();
    assert_eq!(orders, [3, 5, 7, 9]);
    for o in &ra.orders {
        assert_eq!(o.ticks, 401);
        assert_eq!(o.certified + o.repaired + o.infeasible, o.ticks);
    }
    let table2 = std::fs::read_to_string(a.join("table2.md")).unwrap_or_default();
    assert!(table2.contains("| 5 | 401 |"), "{table2}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn compare_refuses_a_window_outside_the_scene() {
    let out = Command::new(env!("CARGO_BIN_EXE_gtvp"))
        .args(["compare", "circle", "--window", "30..50", "--out"])
        .arg(std::env::temp_dir().join("gtvp-compare-bad"))
        .output()
        .expect("runs");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--window 30..50") && err.contains("0..40"),
        "{err}"
    );
    let out = Command::new(env!("CARGO_BIN_EXE_gtvp"))
        .args(["compare", "circle", "--window", "30-40"])
        .output()
        .expect("runs");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("START..END"));
}
