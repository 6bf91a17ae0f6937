//! A short run recorded to an .rrd file and read back with Rerun's own
//! decoder: the entity paths, the number of `sim_time` points, and the
//! clearance values against the run's summary; and recording does not change
//! the run.

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};

fn gtvp(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_gtvp"))
        .args(args)
        .output()
        .expect("run gtvp");
    assert!(
        out.status.success(),
        "gtvp {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn recording_reads_back_with_entities_timeline_and_summary_values() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    let rrd = dir.join("rectangle.rrd");
    let summary = dir.join("rectangle_recorded.json");
    let (rrd_s, summary_s) = (
        rrd.to_str().expect("utf-8"),
        summary.to_str().expect("utf-8"),
    );
    gtvp(&[
        "scene",
        "rectangle",
        "--duration",
        "5",
        "--quiet",
        "--save",
        rrd_s,
        "--summary",
        summary_s,
    ]);

    let reader = std::io::BufReader::new(std::fs::File::open(&rrd).expect("the recording exists"));
    let mut entities = BTreeSet::new();
    let mut blueprint = String::new();
    let mut blueprint_entities: BTreeMap<String, String> = BTreeMap::new();
    let mut scalars: BTreeMap<String, Vec<(i64, f64)>> = BTreeMap::new();
    let mut components: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for msg in DecoderApp::decode_lazy(reader) {
        let msg = msg.expect("a valid message");
        let LogMsg::ArrowMsg(store, arrow) = msg else {
            continue;
        };
        let chunk = Chunk::from_arrow_msg(&arrow).expect("a chunk");
        if store.kind() == rerun::StoreKind::Blueprint {
            blueprint.push_str(&format!("{chunk}"));
            blueprint_entities
                .entry(chunk.entity_path().to_string())
                .or_default()
                .push_str(&format!("{chunk}"));
            continue;
        }
        let path = chunk.entity_path().to_string();
        entities.insert(path.clone());
        components
            .entry(path.clone())
            .or_default()
            .extend(chunk.components().keys().map(|c| c.as_str().to_string()));
        if !path.starts_with("/plots/") {
            continue;
        }
        let Some(times) = chunk.timelines().get(&"sim_time".into()) else {
            continue;
        };
        let component = chunk
            .components()
            .keys()
            .find(|c| c.as_str().contains("scalars"))
            .copied()
            .expect("a scalar component");
        let values: Vec<f64> = chunk
            .iter_slices::<f64>(component)
            .flat_map(|s| s.to_vec())
            .collect();
        let ts: Vec<i64> = times.times_raw().to_vec();
        if path == "/plots/plan_time/decades" {
            // The log scale's lines: 10 µs, 100 µs and 1 ms at every replan.
            assert_eq!(values.len(), 3 * ts.len(), "{path}");
            assert!(values.chunks(3).all(|d| d == [1.0, 2.0, 3.0]), "{path}");
            continue;
        }
        assert_eq!(ts.len(), values.len(), "{path}");
        scalars
            .entry(path)
            .or_default()
            .extend(ts.into_iter().zip(values));
    }

    let mut expected: Vec<String> = [
        "/world/obstacles/rectangle",
        "/world/path",
        "/world/path/control_points",
        "/world/robot/key_nodes",
        "/world/task",
        "/plots/clearance/min",
        "/plots/plan_time/log10_us",
        "/plots/plan_time/decades",
        "/plots/tracking_error",
        "/plots/min_radius",
        "/plots/clearance/safety",
        "/events/mode",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for part in [
        "trail",
        "feature_points",
        "amplified_points",
        "center_point",
        "fuzzy_center",
    ] {
        expected.push(format!("/world/obstacles/rectangle/{part}"));
    }
    // The top view: the obstacle drawn once in its frame, the frame moved.
    for part in ["body", "body/fill", "body/margin", "trail"] {
        expected.push(format!("/top/obstacles/rectangle/{part}"));
    }
    expected.extend(["/top/path", "/top/robot", "/top/task"].map(String::from));
    expected.extend((1..=18).map(|i| format!("/world/robot/link{i}")));
    expected.extend((1..=19).map(|i| format!("/plots/clearance/d{i}")));
    for e in &expected {
        assert!(entities.contains(e), "missing {e}; have {entities:?}");
    }
    // What stays the same from replan to replan is logged once, in an
    // entity's first row (record::rows): it must still be there.
    for (entity, parts) in [
        (
            "/world/robot/link1",
            &["colors", "radii", "lengths", "translations"][..],
        ),
        ("/world/robot/key_nodes", &["labels", "radii", "positions"]),
        ("/world/path", &["colors", "radii", "strips"]),
        ("/world/obstacles/rectangle", &["colors", "radii", "strips"]),
        (
            "/world/obstacles/rectangle/feature_points",
            &["colors", "radii", "positions"],
        ),
        ("/top/robot", &["colors", "radii", "strips"]),
        ("/top/path", &["colors", "radii", "strips"]),
    ] {
        for part in parts {
            assert!(
                components[entity].iter().any(|c| c.contains(part)),
                "{entity} has no {part}: {:?}",
                components[entity]
            );
        }
    }
    // The blueprint's views: the world, Figure 9 and the other plots, the
    // controller's mode as a state lane, the event log.
    for view in [
        "[2D]",
        "[Top view]",
        "[3D]",
        "[World (3-D)]",
        "[TimeSeries]",
        "[Clearance per key node (Figure 9)]",
        "[StateTimeline]",
        "[Controller mode]",
        "[TextLog]",
        "[Events]",
    ] {
        assert!(
            blueprint.contains(view),
            "the blueprint has no `{view}`: {}",
            blueprint.chars().take(4000).collect::<String>()
        );
    }

    // The views' axes (record::blueprint): Figure 9 from 0 to ten safety
    // distances without a legend, the plan time from 1 µs to 10 ms (log10),
    // every plot over the whole run, the mode lane on the global time axis.
    let property = |view_name: &str, archetype: &str| -> String {
        let view = blueprint_entities
            .iter()
            .find(|(path, chunk)| {
                path.matches('/').count() == 2 && chunk.contains(&format!("[{view_name}]"))
            })
            .map(|(path, _)| path.clone())
            .unwrap_or_else(|| panic!("no view named {view_name}"));
        blueprint_entities
            .get(&format!("{view}/{archetype}"))
            .cloned()
            .unwrap_or_else(|| panic!("the view {view_name} has no {archetype}"))
    };
    let figure9 = "Clearance per key node (Figure 9)";
    assert!(property(figure9, "ScalarAxis").contains("[[0.0, 150.0]]"));
    assert!(property(figure9, "PlotLegend").contains("[false]"));
    let plan_time = "Plan time (log10 µs: 1 = 10 µs, 2 = 100 µs, 3 = 1 ms)";
    assert!(property(plan_time, "ScalarAxis").contains("[[0.0, 4.0]]"));
    for plot in [
        figure9,
        plan_time,
        "Tracking error (rad)",
        "Min radius of curvature",
    ] {
        assert!(
            property(plot, "TimeAxis").contains("TimeAxis:view_range"),
            "{plot}"
        );
    }
    // LinkAxis::LinkToGlobal is 2.
    let lane = property("Controller mode", "TimeAxis");
    assert!(
        lane.contains("TimeAxis:link") && lane.contains("[2]"),
        "{lane}"
    );

    // One sim_time point per physics step for the per-step series.
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).expect("summary")).expect("JSON");
    let steps = s["steps"].as_u64().expect("steps") as usize;
    assert_eq!(steps, 300);
    let min = &scalars["/plots/clearance/min"];
    assert_eq!(min.len(), steps);
    let mut times: Vec<i64> = min.iter().map(|(t, _)| *t).collect();
    times.dedup();
    assert_eq!(times.len(), steps, "distinct sim_time points");
    // The logged clearance is the summary's, to the last bit.
    let logged = min.iter().map(|(_, v)| *v).fold(f64::INFINITY, f64::min);
    let reported = s["min_clearance"]["value"].as_f64().expect("min_clearance");
    assert_eq!(logged, reported);
    for (i, node) in s["node_min_clearance"]
        .as_array()
        .expect("nodes")
        .iter()
        .enumerate()
    {
        let series = &scalars[&format!("/plots/clearance/d{}", i + 1)];
        let logged = series.iter().map(|(_, v)| *v).fold(f64::INFINITY, f64::min);
        assert_eq!(logged, node["value"].as_f64().expect("value"), "d{}", i + 1);
    }
    // Figure 9's safety line: the scene's safety distance at every step.
    let safety = &scalars["/plots/clearance/safety"];
    assert_eq!(safety.len(), steps);
    assert!(safety.iter().all(|(_, v)| *v == 15.0), "{:?}", &safety[..3]);
    // The plan time on its log scale: log10 of the summary's microseconds.
    let log_plan = &scalars["/plots/plan_time/log10_us"];
    assert_eq!(
        log_plan.len(),
        s["replans"].as_u64().expect("replans") as usize
    );
    let median = s["plan_time_us"]["median"]
        .as_f64()
        .expect("median plan time");
    let mut logs: Vec<f64> = log_plan.iter().map(|(_, v)| *v).collect();
    logs.sort_by(f64::total_cmp);
    let logged_median = 10f64.powf(logs[logs.len() / 2]);
    assert!(
        (logged_median / median - 1.0).abs() < 0.5,
        "logged median {logged_median} µs against the summary's {median} µs"
    );
}

#[test]
fn recording_does_not_change_the_run() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    let (a, b, rrd) = (
        dir.join("with.json"),
        dir.join("without.json"),
        dir.join("with.rrd"),
    );
    let crossing = |recording: &[&str], summary: &std::path::Path| {
        let mut args = vec![
            "scene",
            "crossing",
            "--duration",
            "50",
            "--quiet",
            "--summary",
            summary.to_str().expect("utf-8"),
        ];
        args.extend_from_slice(recording);
        gtvp(&args);
    };
    crossing(&["--save", rrd.to_str().expect("utf-8")], &a);
    crossing(&["--no-record"], &b);
    let read = |p: &std::path::Path| {
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(p).expect("summary")).expect("JSON");
        // Only the timings may differ.
        for k in [
            "wall_seconds",
            "sim_seconds_per_wall_second",
            "plan_time_us",
            "timing",
        ] {
            v[k] = serde_json::Value::Null;
        }
        v
    };
    assert_eq!(read(&a), read(&b));

    // The crossing's retreat is on the timeline: the mode lane and the event
    // log; and the planner's log says the disc is now passed on the other side.
    let events = events(&rrd);
    for expect in ["retreating", "deploying", "plan not adopted"] {
        assert!(events.contains(expect), "no `{expect}` on the timeline");
    }
    let planner = text_under(&rrd, "/planner");
    assert!(
        planner.contains("sides changed: disc"),
        "no side change in the planner's log"
    );
}

/// The recording's `events` entities (mode lane and event log), as text.
fn events(rrd: &std::path::Path) -> String {
    text_under(rrd, "/events")
}

/// The recording's entities under `prefix`, as text.
fn text_under(rrd: &std::path::Path, prefix: &str) -> String {
    let reader = std::io::BufReader::new(std::fs::File::open(rrd).expect("the recording"));
    let mut events = String::new();
    for msg in DecoderApp::decode_lazy(reader) {
        let Ok(LogMsg::ArrowMsg(store, arrow)) = msg else {
            continue;
        };
        let Ok(chunk) = Chunk::from_arrow_msg(&arrow) else {
            continue;
        };
        if store.kind() == rerun::StoreKind::Recording
            && chunk.entity_path().to_string().starts_with(prefix)
        {
            events.push_str(&format!("{chunk}"));
        }
    }
    events
}

#[test]
fn a_hold_before_a_leap_is_on_the_timeline() {
    // The deploying tip holds inside its mode (the lane stays "deploying")
    // where its next step would clamp a joint: the event log says so, and
    // the summary counts the steps.
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    let (rrd, summary) = (dir.join("leap.rrd"), dir.join("leap.json"));
    gtvp(&[
        "scene",
        "placement_leap_polygons",
        "--duration",
        "30",
        "--quiet",
        "--save",
        rrd.to_str().expect("utf-8"),
        "--summary",
        summary.to_str().expect("utf-8"),
    ]);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).expect("summary")).expect("JSON");
    let steps = v["leap_hold_steps"].as_u64().expect("leap_hold_steps");
    assert!(steps > 0, "{v}");
    let events = events(&rrd);
    let entries = events.matches("deploying tip holds").count();
    assert!(
        (1..=steps as usize).contains(&entries),
        "{entries} entries for {steps} steps"
    );
}

#[test]
fn an_interval_without_a_plan_is_on_the_timeline_once() {
    // The box parks on x_end from t = 5 s: one entry where the planner
    // starts refusing, naming the box, not one per refused replan.
    let rrd = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("parked_on_end.rrd");
    gtvp(&[
        "scene",
        "parked_on_end",
        "--quiet",
        "--save",
        rrd.to_str().expect("utf-8"),
    ]);
    let events = events(&rrd);
    assert_eq!(
        events.matches("no plan from here").count(),
        1,
        "{}",
        events
            .lines()
            .filter(|l| l.contains("plan"))
            .collect::<Vec<_>>()
            .join("\n")
    );
    assert!(
        events.contains("no plan from here: x_end is within the margin of box"),
        "the entry gives the planner's reason, naming the box"
    );
}

#[test]
fn a_baseline_recording_shows_the_obstacles_too() {
    // A sampling planner's plan has no GTVP points; the obstacles are drawn all the same.
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    let rrd = dir.join("five_obstacles_rrt.rrd");
    let rrd_s = rrd.to_str().expect("utf-8");
    gtvp(&[
        "scene",
        "five_obstacles",
        "--planner",
        "rrt",
        "--duration",
        "1",
        "--quiet",
        "--save",
        rrd_s,
    ]);
    let reader = std::io::BufReader::new(std::fs::File::open(&rrd).expect("the recording exists"));
    let mut entities = BTreeSet::new();
    for msg in DecoderApp::decode_lazy(reader) {
        if let LogMsg::ArrowMsg(_, arrow) = msg.expect("a valid message") {
            let chunk = Chunk::from_arrow_msg(&arrow).expect("a chunk");
            entities.insert(chunk.entity_path().to_string());
        }
    }
    for name in ["circle", "rectangle", "triangle", "star", "L"] {
        let path = format!("/world/obstacles/{name}");
        assert!(entities.contains(&path), "{path} missing: {entities:?}");
        assert!(!entities.contains(&format!("{path}/feature_points")));
    }
    assert!(entities.contains("/world/path"));
}
