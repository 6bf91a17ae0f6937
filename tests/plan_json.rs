//! `gtvp plan SCENE --at T --json`: the documented, stable format (README).

use std::process::Command;

use serde_json::Value;

fn plan_json(scene: &str, at: &str) -> (Value, i32) {
    let out = Command::new(env!("CARGO_BIN_EXE_gtvp"))
        .args(["plan", scene, "--at", at, "--json"])
        .output()
        .expect("run gtvp");
    let v: Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("not JSON ({e}): {}", String::from_utf8_lossy(&out.stdout)));
    (v, out.status.code().unwrap_or(-1))
}

fn point(v: &Value) -> (f64, f64) {
    let a = v.as_array().expect("a point is [x, y]");
    assert_eq!(a.len(), 2);
    (a[0].as_f64().expect("x"), a[1].as_f64().expect("y"))
}

#[test]
fn five_obstacles_at_100_s_in_millimetres() {
    let (v, code) = plan_json("five_obstacles", "100");
    assert_eq!(code, 0);
    assert_eq!(v["units"], "mm");
    assert!(
        v["status"] == "certified" || v["status"] == "repaired",
        "{}",
        v["status"]
    );
    let margin = v["margin"].as_f64().expect("margin");
    // 15 mm safety + the default snake's link radius (20 mm) and chord allowance.
    let robot = gtvp::robot::SnakeModel::load(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/snake.urdf"),
    )
    .expect("the default robot loads");
    let expected = 15.0 + 1e3 * (robot.link_radius() + robot.chord_allowance());
    assert!(
        (margin - expected).abs() < 1e-9 && margin > 35.0,
        "{margin} vs {expected}"
    );
    assert!(v["certified_clearance"].as_f64().expect("clearance") >= margin);
    assert!(v["min_radius"].as_f64().expect("min_radius") > 0.0);
    assert_eq!(v["continuity"], "G2");

    let segments = v["segments"].as_array().expect("segments");
    assert!(segments.len() > 5);
    let first = point(&segments[0]["control_points"][0]);
    assert_eq!(first, (0.0, 0.0));
    for s in segments {
        assert_eq!(
            s["control_points"]
                .as_array()
                .expect("control points")
                .len(),
            6,
            "order 5 pieces"
        );
    }
    let last = segments.last().expect("a segment")["control_points"]
        .as_array()
        .expect("points")
        .last()
        .cloned();
    let (x, y) = point(&last.expect("an end point"));
    assert!((x - 2000.0).abs() < 1e-9 && y.abs() < 1e-9);

    let obstacles = v["obstacles"].as_array().expect("obstacles");
    let names: Vec<&str> = obstacles
        .iter()
        .map(|o| o["name"].as_str().expect("name"))
        .collect();
    assert_eq!(names, ["circle", "rectangle", "triangle", "star", "L"]);
    let by_name = |n: &str| obstacles.iter().find(|o| o["name"] == n).expect("obstacle");
    // At t = 100 s the L, the circle and the star block the line; the L is passed below, the others above.
    for (name, side) in [("L", "right"), ("circle", "left"), ("star", "left")] {
        let o = by_name(name);
        assert_eq!(o["side"], side, "{name}");
        assert!(!o["feature_points"].as_array().expect("E").is_empty());
        let (_, cy) = point(&o["center_point"]);
        assert!(cy.abs() < 1e-9, "O0 lies on the start-end line");
        point(&o["fuzzy_center"]);
    }
    let rect = by_name("rectangle");
    assert!(
        rect["center_point"].is_null() && rect["side"].is_null(),
        "the rectangle does not block at t = 100 s"
    );
    // The star's tip touches the line: its fuzzy centre is its centre, 150 mm below.
    let (_, sy) = point(&by_name("star")["fuzzy_center"]);
    assert!((sy + 150.0).abs() < 1e-6);
}

#[test]
fn infeasible_plan_names_the_blocking_obstacle() {
    let (v, code) = plan_json("parked_on_end", "10");
    assert_eq!(code, 2, "an infeasible plan exits with 2");
    assert_eq!(v["status"], "infeasible");
    assert_eq!(v["segments"].as_array().expect("segments").len(), 0);
    assert_eq!(v["infeasible"]["blocking"][0], "box");
    assert!(
        v["infeasible"]["reason"]
            .as_str()
            .expect("reason")
            .contains("x_end")
    );
}

#[test]
fn scenes_lists_every_scene_with_its_description() {
    let out = Command::new(env!("CARGO_BIN_EXE_gtvp"))
        .arg("scenes")
        .output()
        .expect("run gtvp");
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for name in [
        "circle",
        "five_obstacles",
        "irregular",
        "parallelogram",
        "parked_on_end",
        "rectangle",
    ] {
        assert!(
            text.lines()
                .any(|l| l.starts_with(name) && l.len() > name.len() + 10),
            "{name} in:\n{text}"
        );
    }
}
