//! The clearance the project reports, measured on the simulated bodies with
//! parry3d, agrees within 0.5 mm with an independent computation from the
//! trace: the links' capsules (axis end points and radius, as the trace gives
//! them) against the obstacle shapes built here from the numbers of
//! `five_obstacles_spec.md`, with planar distance code written for this test.

use std::process::Command;

type P = (f64, f64);

fn seg_point(p: P, a: P, b: P) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a.0 + t * dx - p.0).hypot(a.1 + t * dy - p.1)
}

fn orient(a: P, b: P, c: P) -> f64 {
    (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
}

fn crosses(a: P, b: P, c: P, d: P) -> bool {
    let (d1, d2, d3, d4) = (
        orient(c, d, a),
        orient(c, d, b),
        orient(a, b, c),
        orient(a, b, d),
    );
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

fn inside(p: P, poly: &[P]) -> bool {
    let mut c = false;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        if (a.1 > p.1) != (b.1 > p.1) && p.0 < a.0 + (p.1 - a.1) / (b.1 - a.1) * (b.0 - a.0) {
            c = !c;
        }
    }
    c
}

/// Distance from segment ab to a polygon (0 when they meet).
fn seg_poly(a: P, b: P, poly: &[P]) -> f64 {
    if inside(a, poly) || inside(b, poly) {
        return 0.0;
    }
    let mut best = f64::INFINITY;
    for i in 0..poly.len() {
        let (c, d) = (poly[i], poly[(i + 1) % poly.len()]);
        if crosses(a, b, c, d) {
            return 0.0;
        }
        best = best
            .min(seg_point(a, c, d))
            .min(seg_point(b, c, d))
            .min(seg_point(c, a, b))
            .min(seg_point(d, a, b));
    }
    best
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<P> {
    vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
}

/// The spec's shapes at reference point (x, y), in millimetres: (convex or simple) polygons,
/// several for a union; `None` for the circle.
fn spec_shape(name: &str, x: f64, y: f64) -> Option<Vec<Vec<P>>> {
    match name {
        "circle" => None,
        "rectangle" => Some(vec![rect(x - 150.0, y - 100.0, x + 150.0, y + 100.0)]),
        "triangle" => Some(vec![vec![
            (x, y + 173.205),
            (x - 150.0, y - 86.603),
            (x + 150.0, y - 86.603),
        ]]),
        "star" => Some(vec![
            (0..10)
                .map(|i| {
                    let a = std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * i as f64 / 5.0;
                    let r = if i % 2 == 0 { 150.0 } else { 57.295 };
                    (x + r * a.cos(), y + r * a.sin())
                })
                .collect(),
        ]),
        // The union of the upright bar and the foot.
        "L" => Some(vec![
            rect(x - 100.0, y - 100.0, x - 20.0, y + 100.0),
            rect(x - 100.0, y - 100.0, x + 100.0, y - 20.0),
        ]),
        other => panic!("unknown obstacle {other}"),
    }
}

#[test]
fn reported_clearance_matches_an_independent_computation_from_the_trace() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    let trace = dir.join("five_obstacles.jsonl");
    let summary = dir.join("five_obstacles_summary.json");
    let out = Command::new(env!("CARGO_BIN_EXE_gtvp"))
        .args([
            "scene",
            "five_obstacles",
            "--quiet",
            "--no-record",
            "--trace",
        ])
        .arg(&trace)
        .arg("--summary")
        .arg(&summary)
        .output()
        .expect("run gtvp");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    let text = std::fs::read_to_string(&trace).expect("trace");
    let mut steps = 0;
    let mut worst: f64 = 0.0;
    let mut overall = f64::INFINITY;
    for line in text.lines() {
        let v: serde_json::Value = serde_json::from_str(line).expect("one JSON object per line");
        let obstacles: Vec<(String, f64, f64)> = v["obstacles"]
            .as_array()
            .expect("obstacles")
            .iter()
            .map(|o| {
                (
                    o["name"].as_str().expect("name").to_string(),
                    o["x"].as_f64().expect("x"),
                    o["y"].as_f64().expect("y"),
                )
            })
            .collect();
        let mut independent = f64::INFINITY;
        for link in v["links"].as_array().expect("links") {
            let pt = |k: &str| {
                (
                    link[k][0].as_f64().expect("x"),
                    link[k][1].as_f64().expect("y"),
                )
            };
            let (a, b, r) = (pt("a"), pt("b"), link["radius"].as_f64().expect("radius"));
            for (name, x, y) in &obstacles {
                // The prisms extend 50 mm either side of the plane of the capsules, wider than their radius:
                // the 3-D distance is the planar one less the radius.
                let d = match spec_shape(name, *x, *y) {
                    None => seg_point((*x, *y), a, b) - 150.0,
                    Some(parts) => parts
                        .iter()
                        .map(|p| seg_poly(a, b, p))
                        .fold(f64::INFINITY, f64::min),
                };
                independent = independent.min((d - r).max(0.0));
            }
        }
        let reported = v["clearance"]["min"].as_f64().expect("clearance.min");
        worst = worst.max((reported - independent).abs());
        overall = overall.min(independent);
        steps += 1;
    }
    assert_eq!(steps, 6000, "one line per physics step");
    assert!(
        worst <= 0.5,
        "reported and independent clearance differ by {worst} mm"
    );

    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).expect("summary")).expect("JSON");
    let reported = s["min_clearance"]["value"]
        .as_f64()
        .expect("min_clearance.value");
    assert!(
        (reported - overall).abs() <= 0.5,
        "summary {reported} vs independent {overall}"
    );
    assert!(
        overall >= 15.0,
        "the independent check also keeps the safety distance: {overall}"
    );
    println!("6000 steps: largest difference {worst:.4} mm; minimum clearance {overall:.2} mm");

    // The time budget names every part of the step once, and its parts add
    // up to no more than the run's wall time (nothing counted twice) and to
    // nearly all of it (nothing left out: judging the plans once was, 46 %
    // of the wall time of this run).
    let timing = s["timing"].as_object().expect("timing");
    let parts: Vec<&str> = timing.keys().map(String::as_str).collect();
    let mut want = [
        "obstacles",
        "planning",
        "placing",
        "look_ahead",
        "judging",
        "controller",
        "physics",
        "measurement",
        "bookkeeping",
        "observers",
    ];
    want.sort();
    let mut got = parts.clone();
    got.sort();
    assert_eq!(got, want);
    for (name, p) in timing {
        let per = p["per"].as_str().expect("per");
        let replan = ["planning", "placing", "look_ahead", "judging"].contains(&name.as_str());
        assert_eq!(per, if replan { "replan" } else { "step" }, "{name}");
        let (median, p99) = (
            p["median_us"].as_f64().unwrap_or(-1.0),
            p["p99_us"].as_f64().unwrap_or(-1.0),
        );
        assert!(0.0 <= median && median <= p99, "{name}: {p}");
    }
    let total: f64 = timing.values().filter_map(|p| p["total_s"].as_f64()).sum();
    let wall = s["wall_seconds"].as_f64().expect("wall_seconds");
    assert!(
        0.9 * wall <= total && total <= wall,
        "parts {total} s against wall {wall} s"
    );
}
