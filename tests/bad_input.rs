//! Bad scene, URDF and CLI input: a clear error naming the file, the item and
//! the field (line and column where the parser has them), a non-zero exit,
//! never a panic. Run through the real binary.

use std::path::{Path, PathBuf};
use std::process::Command;

fn project() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str, text: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bad_input");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write");
    p
}

/// The rectangle scene with one textual change and the robot path made absolute.
fn scene_with(name: &str, from: &str, to: &str) -> PathBuf {
    let base = std::fs::read_to_string(project().join("scenes/rectangle.toml")).expect("scene");
    assert!(base.contains(from), "the base scene has `{from}`");
    let urdf = project().join("robots/snake.urdf");
    let text = base.replace(from, to).replace(
        "\"../robots/snake.urdf\"",
        &format!("{:?}", urdf.display().to_string()),
    );
    tmp(name, &text)
}

/// Run `gtvp ARGS`; expect failure and return stderr.
fn fails(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_gtvp"))
        .args(args)
        .output()
        .expect("run gtvp");
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!out.status.success(), "`gtvp {}` succeeded", args.join(" "));
    assert!(!err.contains("panicked"), "panic: {err}");
    assert!(err.starts_with("error: "), "{err}");
    err
}

fn plan_fails(path: &Path) -> String {
    fails(&["plan", path.to_str().expect("utf-8 path"), "--at", "1"])
}

#[test]
fn unknown_shape_names_obstacle_field_and_position() {
    let p = scene_with(
        "unknown_shape.toml",
        "type = \"rectangle\"",
        "type = \"hexagon\"",
    );
    let e = plan_fails(&p);
    assert!(e.contains("unknown_shape.toml:22:18: obstacle `rectangle`, field `shape`: unknown variant `hexagon`"), "{e}");
}

#[test]
fn bad_expression_names_obstacle_and_field() {
    let p = scene_with("bad_expr.toml", "x = \"1000\"", "x = \"1000 + (3*\"");
    let e = plan_fails(&p);
    assert!(
        e.contains("bad_expr.toml:23:5: obstacle `rectangle`, field `x`: cannot parse expression"),
        "{e}"
    );
}

#[test]
fn missing_field_names_obstacle_and_field() {
    let p = scene_with("missing_y.toml", "y = \"-60 + 40*sin(π*t/20)\"", "");
    let e = plan_fails(&p);
    assert!(
        e.contains("missing_y.toml:20:1: obstacle `rectangle`, field `y`: missing field `y`"),
        "{e}"
    );
}

#[test]
fn expression_undefined_during_the_span_is_caught_at_load() {
    let p = scene_with("nan_expr.toml", "x = \"1000\"", "x = \"1000 + ln(t - 20)\"");
    let e = plan_fails(&p);
    assert!(
        e.contains(
            "obstacle `rectangle`, field `x`: `1000 + ln(t - 20)` is not a finite number at t = 0 s"
        ),
        "{e}"
    );
}

#[test]
fn nan_size_is_refused() {
    let p = scene_with("nan_width.toml", "width = 300.0", "width = nan");
    let e = plan_fails(&p);
    assert!(e.contains("nan_width.toml:22:9: obstacle `rectangle`, field `shape`: `width` must be a positive number"), "{e}");
}

/// Found by the fuzz test: an L 1e-300 mm thick passed the load and reached
/// the collider's triangulation with no area.
#[test]
fn a_shape_thinner_than_a_micrometre_is_refused() {
    let p = scene_with("thin_width.toml", "width = 300.0", "width = 1e-300");
    let e = plan_fails(&p);
    assert!(e.contains("thin_width.toml:22:9: obstacle `rectangle`, field `shape`: `width` must be at least 0.001 mm"), "{e}");
    let p = scene_with(
        "thin_polygon.toml",
        "type = \"rectangle\", width = 300.0, height = 200.0",
        "type = \"polygon\", vertices = [[0.0, 0.0], [300.0, 0.0], [300.0, 1e-9]]",
    );
    let e = plan_fails(&p);
    assert!(
        e.contains("field `shape`: the polygon has no area (less than 0.001 mm squared)"),
        "{e}"
    );
}

#[test]
fn lowercase_pi_gets_a_hint() {
    let p = scene_with("pi.toml", "x = \"1000\"", "x = \"1000*sin(pi*t)\"");
    let e = plan_fails(&p);
    assert!(
        e.contains("field `x`: unknown variable `pi`") && e.contains("write π or PI"),
        "{e}"
    );
}

#[test]
fn wrong_type_and_unknown_units() {
    let e = plan_fails(&scene_with(
        "wrong_type.toml",
        "duration = 40.0",
        "duration = \"long\"",
    ));
    assert!(
        e.contains(
            "wrong_type.toml:5:12: field `duration`: invalid type: string \"long\", expected f64"
        ),
        "{e}"
    );
    let e = plan_fails(&scene_with(
        "units.toml",
        "units = \"mm\"",
        "units = \"inch\"",
    ));
    assert!(
        e.contains("units.toml:4:9: field `units`: unknown unit `inch`"),
        "{e}"
    );
}

#[test]
fn duplicate_obstacle_names() {
    let base = std::fs::read_to_string(project().join("scenes/rectangle.toml")).expect("scene");
    let obstacle = &base[base.find("[[obstacles]]").expect("an obstacle")..];
    let p = scene_with(
        "dup.toml",
        "[[obstacles]]",
        &format!("{obstacle}\n[[obstacles]]"),
    );
    let e = plan_fails(&p);
    assert!(
        e.contains("obstacle `rectangle`, field `name`: another obstacle has this name"),
        "{e}"
    );
}

#[test]
fn missing_and_broken_urdf() {
    let e = plan_fails(&scene_with(
        "no_urdf.toml",
        "[robot]\nurdf = \"../robots/snake.urdf\"",
        "[robot]\nurdf = \"nowhere.urdf\"",
    ));
    assert!(
        e.contains("no_urdf.toml:18:8: [robot], field `urdf`: no URDF at"),
        "{e}"
    );

    let good = std::fs::read_to_string(project().join("robots/snake.urdf")).expect("urdf");
    // The first revolute joint's lower limit (after the feed's).
    let joint1 = good.find("<joint name=\"joint1\"").expect("joint1");
    let at = joint1 + good[joint1..].find("lower=\"").expect("a revolute limit") + "lower=\"".len();
    let end = at + good[at..].find('"').expect("closing quote");
    let mut broken = good.clone();
    broken.replace_range(at..end, "2.0");
    let urdf = tmp("inverted_limit.urdf", &broken);
    let e = fails(&[
        "plan",
        "rectangle",
        "--at",
        "1",
        "--robot",
        urdf.to_str().expect("utf-8"),
    ]);
    assert!(
        e.contains(
            "inverted_limit.urdf: joint `joint1`: field `limit`: `lower` must be below `upper`"
        ),
        "{e}"
    );

    let urdf = tmp(
        "not_xml.urdf",
        "<robot name=\"x\"><link name=\"a\"></robot>",
    );
    let e = fails(&[
        "plan",
        "rectangle",
        "--at",
        "1",
        "--robot",
        urdf.to_str().expect("utf-8"),
    ]);
    assert!(e.contains("not_xml.urdf: not a valid URDF"), "{e}");
}

#[test]
fn bad_cli_flags() {
    let e = fails(&["plan", "rectangle", "--at", "1000"]);
    assert!(
        e.contains("--at 1000: must be within the scene's span 0..40 s"),
        "{e}"
    );
    let e = fails(&["plan", "no_such_scene"]);
    assert!(e.contains("no scene of that name"), "{e}");
    let out = Command::new(env!("CARGO_BIN_EXE_gtvp"))
        .args(["plan", "rectangle", "--at", "soon"])
        .output()
        .expect("run");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("invalid value 'soon' for '--at <AT>'"));
}

#[test]
fn bad_scene_flags_and_robots_for_a_run() {
    for (flag, value) in [
        ("--dt", "-0.01"),
        ("--duration", "0"),
        ("--replan-period", "nan"),
    ] {
        let e = fails(&[
            "scene",
            "rectangle",
            "--quiet",
            "--no-record",
            &format!("{flag}={value}"),
        ]);
        assert!(
            e.contains(&format!("{flag} ")) && e.contains("must be a positive number of seconds"),
            "{e}"
        );
    }
    // A robot that is not a snake: the feed joint turns.
    let good = std::fs::read_to_string(project().join("robots/snake.urdf")).expect("urdf");
    let urdf = tmp(
        "turning_feed.urdf",
        &good.replacen("type=\"prismatic\"", "type=\"revolute\"", 1),
    );
    let e = fails(&[
        "scene",
        "rectangle",
        "--quiet",
        "--no-record",
        "--robot",
        urdf.to_str().expect("utf-8"),
    ]);
    assert!(
        e.contains(
            "turning_feed.urdf: joint `feed`: the first joint must be the prismatic feed joint"
        ),
        "{e}"
    );
    // A link without a collision capsule.
    let start = good.find("<collision>").expect("a collision");
    let end = good[start..].find("</collision>").expect("its end") + start + "</collision>".len();
    let mut bare = good.clone();
    bare.replace_range(start..end, "");
    let urdf = tmp("bare_link.urdf", &bare);
    let e = fails(&[
        "scene",
        "rectangle",
        "--quiet",
        "--no-record",
        "--robot",
        urdf.to_str().expect("utf-8"),
    ]);
    assert!(
        e.contains("bare_link.urdf: link `link1`: field `collision`"),
        "{e}"
    );
    // An unwritable trace.
    let e = fails(&[
        "scene",
        "rectangle",
        "--quiet",
        "--no-record",
        "--trace",
        "/nonexistent/dir/t.jsonl",
    ]);
    assert!(
        e.contains("cannot create the trace file /nonexistent/dir/t.jsonl"),
        "{e}"
    );
}

#[test]
fn an_unknown_planner_or_adoption_names_the_choices_and_exits_with_1() {
    for (args, expect) in [
        (
            vec!["scene", "five_obstacles", "--planner", "prm"],
            "use one of gtvp, rrt, rrt-connect, rrt-star",
        ),
        (
            vec!["plan", "five_obstacles", "--planner", "rrt*"],
            "use one of gtvp, rrt, rrt-connect, rrt-star",
        ),
        (
            vec!["scene", "five_obstacles", "--adopt", "sometimes"],
            "unknown adoption `sometimes`: use one of checked, always",
        ),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_gtvp"))
            .args(&args)
            .output()
            .expect("runs");
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(expect), "{args:?}: {err}");
    }
}
