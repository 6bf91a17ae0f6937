//! Headless runs of the full scenes with the default robot: the clearance of
//! the simulated links, contacts, joint limits and the tip at x_end; the
//! controller's hold and retreat; an infeasible scene handled safely.

use std::process::Command;

use gtvp::scene::Setup;
use gtvp::sim::controller::Mode;
use gtvp::sim::run::{RunOptions, RunSummary, run};

/// The simulated body kept the safety distance at every step.
fn assert_keeps_safety(s: &RunSummary) {
    assert!(
        s.min_clearance.value >= s.safety_distance,
        "{}: clearance {} at t = {}",
        s.scene,
        s.min_clearance.value,
        s.min_clearance.t
    );
}

/// No contact, no step below the safety distance (the closest one reported).
fn assert_kept_the_distance(s: &RunSummary) {
    assert_eq!(s.contact_steps, 0, "{}: contacts", s.scene);
    assert_keeps_safety(s);
    assert_eq!(s.below_safety_steps, 0, "{}", s.scene);
}

/// [`assert_kept_the_distance`], with no approach listed as unavoidable.
fn assert_kept_the_distance_with_none_unavoidable(s: &RunSummary) {
    assert_kept_the_distance(s);
    assert!(s.unavoidable.is_empty(), "{:?}", s.unavoidable);
}

/// The task's share: of the time with a plan after the tip first reached
/// x_end, at least `share` with the tip there (0 when it never got there).
fn assert_tip_at_end_at_least(s: &RunSummary, share: f64) {
    let at_end = s.tip_at_end_fraction.unwrap_or(0.0);
    assert!(at_end >= share, "{}: tip at x_end {at_end}", s.scene);
}

/// Every shipped scene names its robot relative to its own file, so a clone
/// anywhere runs it (four written by `gtvp stress` named the absolute path
/// of the machine they were found on).
#[test]
fn shipped_scenes_name_their_robot_relative_to_themselves() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut scenes = 0;
    for entry in std::fs::read_dir(&dir).expect("scenes/").flatten() {
        let path = entry.path();
        if path.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).expect("a scene");
        let scene: toml::Table = toml::from_str(&text).expect("a TOML scene");
        let urdf = scene
            .get("robot")
            .and_then(|r| r.get("urdf"))
            .and_then(|u| u.as_str())
            .unwrap_or_else(|| panic!("{}: no [robot] urdf", path.display()));
        assert!(
            std::path::Path::new(urdf).is_relative() && dir.join(urdf).is_file(),
            "{}: urdf = {urdf:?}",
            path.display()
        );
        scenes += 1;
    }
    assert!(scenes >= 30, "{scenes} scenes");
}

/// A shipped scene run with `anticipation` seconds of forecast sweep.
fn run_anticipating(name: &str, anticipation: f64) -> RunSummary {
    let setup = Setup::load(name, None).unwrap_or_else(|e| panic!("{e}"));
    let options = RunOptions {
        anticipation,
        ..RunOptions::default()
    };
    run(&setup, &options, &mut []).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// A shipped scene run with the default options (no anticipation).
fn run_scene(name: &str) -> RunSummary {
    run_anticipating(name, RunOptions::default().anticipation)
}

/// The acceptance of a scene the snake must complete: clearance at every
/// physics step at least the safety distance, no contact, joints within their
/// limits, the tip within 5 mm of x_end once deployed.
fn assert_completed(s: &RunSummary) {
    let what = &s.scene;
    assert!(
        s.min_clearance.value >= s.safety_distance,
        "{what}: clearance {} at t = {}",
        s.min_clearance.value,
        s.min_clearance.t
    );
    assert_eq!(s.contact_steps, 0, "{what}: contacts");
    assert!(
        s.joint_limit_excess <= 1e-3,
        "{what}: joint limits exceeded by {}",
        s.joint_limit_excess
    );
    assert!(
        s.deployed_at.is_some(),
        "{what}: the tip never reached x_end"
    );
    let tip = s.tip_to_end_max.expect("deployed");
    assert!(tip <= 0.005, "{what}: the tip strayed {tip} m from x_end");
    assert_eq!(s.infeasible_ticks, 0, "{what}");
    assert!(
        s.check_failures().is_empty(),
        "{what}: {:?}",
        s.check_failures()
    );
    // Every step was measured and every period replanned.
    assert_eq!(s.steps, (s.duration / s.dt).round() as usize);
    let setup = Setup::load(what, None).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.node_min_clearance.len(), setup.robot.key_node_count());
}

#[test]
fn five_obstacles_full_100_s_keeps_the_safety_distance() {
    let s = run_scene("five_obstacles");
    assert_completed(&s);
    assert_eq!(s.replans, 1000);
    // The tightest moments are in the active window, where the line is blocked.
    assert!(
        s.min_clearance.t > 83.0,
        "minimum at t = {}",
        s.min_clearance.t
    );
    // Joint targets are tracked closely (springs with velocity feed-forward).
    assert!(s.joint_error_max < 0.02, "{}", s.joint_error_max);
}

#[test]
fn single_obstacle_scenes_keep_the_safety_distance() {
    for name in ["rectangle", "circle", "parallelogram", "irregular"] {
        assert_completed(&run_scene(name));
    }
}

#[test]
fn crossing_obstacle_makes_the_body_retreat_without_contact() {
    let s = run_scene("crossing");
    assert_eq!(s.contact_steps, 0);
    assert_keeps_safety(&s);
    assert!(s.retreats >= 1, "no retreat: {:?}", s.intervals);
    // The retreat starts when the disc switches the path to its other side, near the line crossing at 41.7 s.
    let retreat = s
        .intervals
        .iter()
        .find(|i| i.mode == Mode::Retreating)
        .expect("a retreat");
    assert!(retreat.start > 38.0 && retreat.start < 45.0, "{retreat:?}");
    assert!(
        retreat.end.is_some_and(|e| e < s.duration),
        "the body redeploys after retreating"
    );
}

#[test]
fn obstacle_parked_on_x_end_is_refused_handled_safely_and_fails_check() {
    let s = run_scene("parked_on_end");
    assert!(
        s.infeasible_ticks > 100,
        "{} infeasible ticks",
        s.infeasible_ticks
    );
    assert_eq!(s.contact_steps, 0);
    assert!(s.min_clearance.value >= s.safety_distance);
    assert!(s.holds + s.retreats >= 1);
    assert!(
        s.deployed_at.is_none(),
        "the tip cannot rest at x_end under the box"
    );

    let out = Command::new(env!("CARGO_BIN_EXE_gtvp"))
        .args([
            "scene",
            "parked_on_end",
            "--check",
            "--quiet",
            "--no-record",
        ])
        .output()
        .expect("run gtvp");
    assert_eq!(out.status.code(), Some(3), "--check fails");
    assert!(String::from_utf8_lossy(&out.stderr).contains("check failed: "));

    let out = Command::new(env!("CARGO_BIN_EXE_gtvp"))
        .args(["scene", "rectangle", "--check", "--quiet", "--no-record"])
        .output()
        .expect("run gtvp");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Issue 9's fast crossing: a disc crosses the deployed body at 40 mm/s.
/// Planning ahead on the predicted disc starts the retreat before the path
/// switches sides, and the body keeps the safety distance at every step
/// (before the look-ahead it came within 1.9 mm).
#[test]
fn fast_crossing_retreats_early_and_keeps_the_safety_distance() {
    let s = run_scene("fast_crossing");
    assert_keeps_safety(&s);
    assert_eq!(s.contact_steps, 0);
    assert_eq!(s.infeasible_ticks, 0);
    assert!(s.diverged_at.is_none());
    // The retreat starts well before the crossing at t = 32.5 s.
    let first = s
        .intervals
        .iter()
        .find(|i| i.mode == Mode::Retreating)
        .expect("a retreat");
    assert!(first.start < 30.0, "retreat from {}", first.start);
    assert!(s.deployed_at.is_some());
}

/// Issue 9's 200 s continuation of the five motion laws, run in full. GTVP
/// finds a plan at every replan (the side search and the guided fallback),
/// and the body keeps the safety distance at every step: the star moves onto
/// the path after 100 s, and the controller leaves before it does (every
/// command keeps a full retreat open in the forecast). Before that rule the
/// body came within 6.0 mm, retreating along its old path at t = 103.3 s.
#[test]
fn five_obstacles_200_plans_throughout_and_keeps_the_safety_distance() {
    let s = run_scene("five_obstacles_200");
    assert_eq!(s.infeasible_ticks, 0);
    assert_eq!(s.contact_steps, 0);
    assert!(s.diverged_at.is_none());
    assert_keeps_safety(&s);
    assert_eq!(s.below_safety_steps, 0);
    assert!(s.unavoidable.is_empty(), "{:?}", s.unavoidable);
}

/// Regression from `gtvp stress --seed 1` (stress_circles_1_40): the adopted
/// paths bent sharper than the joints can (1.84 rad against 1.57 rad), and
/// the clamped body touched an obstacle at t = 48.7 s. Plans the body cannot
/// follow are refused now: no joint is ever clamped, and the body keeps the
/// safety distance (it does not reach x_end: most plans here stay too sharp
/// near x_start even with the margin raised).
#[test]
fn kinked_circles_refuses_paths_the_joints_cannot_follow() {
    let s = run_scene("kinked_circles");
    assert_eq!(s.clamped_steps, 0);
    assert!(s.largest_deflection <= std::f64::consts::FRAC_PI_2 + 1e-9);
    assert_eq!(s.contact_steps, 0);
    assert_keeps_safety(&s);
    let unfollowable = s
        .rejected_by
        .iter()
        .find(|(w, _)| *w == gtvp::sim::controller::Rejection::Unfollowable)
        .map_or(0, |(_, n)| *n);
    assert!(unfollowable > 0, "{:?}", s.rejected_by);
}

/// Regression from `gtvp stress --seed 1` (stress_crossing_1_16): a star
/// crosses the line near x_end; the body stayed deployed until the side
/// switched and came within 0.5 mm at t = 13.70 s. Keeping a full retreat
/// open in the forecast makes it leave in time.
#[test]
fn star_crossing_late_leaves_before_the_switch() {
    let s = run_scene("star_crossing_late");
    assert_kept_the_distance_with_none_unavoidable(&s);
    assert!(s.deployed_at.is_some());
    assert_eq!(s.clamped_steps, 0);
}

/// Regression from `gtvp stress --seed 7` (stress_circles_7_60): a plan
/// moved the body by 125 mm with every obstacle on its side; refused as a
/// jump, the body retreated along its old path into an orbiting disc
/// (0.1 mm at t = 57.78 s). The deformation, blended and checked part-way,
/// is taken when the retreat no longer keeps the distance.
#[test]
fn orbit_jump_circles_deforms_when_the_retreat_would_touch() {
    let s = run_scene("orbit_jump_circles");
    assert_kept_the_distance(&s);
    assert_eq!(s.clamped_steps, 0);
}

/// Regression from `gtvp stress --seed 2417` (stress_tilted_2417_7): near
/// the end of the run a circling octagon pushes the deployed body's path;
/// a plan moves the body by 69 mm with every obstacle on its side. The
/// retreat along the held path was forecast inside the buffer (under
/// 20.6 mm) but above the bare safety distance, so the deformation was
/// refused and the body retreated to 14.9 mm at t = 57.65 s. The
/// deformation rule now judges the retreat against the same floor as
/// every other command (25.9 mm, one deformation). Since a body short of
/// x_end takes the plans ahead as its way out only once a full retreat
/// would outlast the run, it goes back earlier and is not at that moment
/// (26.3 mm, no deformation); the limit inside the buffer keeps its
/// controller test
/// (`inside_the_buffer_only_a_body_on_the_plans_alone_takes_large_deformations`).
#[test]
fn orbiting_octagon_near_the_end_keeps_the_distance() {
    let s = run_scene("orbiting_octagon_near_the_end");
    assert_kept_the_distance_with_none_unavoidable(&s);
    assert!(s.min_clearance.value >= 0.02, "{:?}", s.min_clearance);
    assert_eq!(s.clamped_steps, 0);
}

/// Regression from `gtvp stress --seed 2` (stress_polygons_2_51): a polygon
/// comes to block the line and the plan bulges round it by 140-240 mm on
/// the same side. Refused as a jump, it sent the deployed body back as a
/// side switch does (the tip at x_end 38 % of the time). A body at x_end
/// holds for a refused deformation while the way out keeps the hold buffer.
#[test]
fn bulge_at_the_end_polygons_holds_at_x_end() {
    let s = run_scene("bulge_at_the_end_polygons");
    assert_kept_the_distance(&s);
    assert_eq!(s.side_switches, 0);
    assert_tip_at_end_at_least(&s, 0.85);
}

/// Regression from `gtvp stress --seed 2417` (stress_stars_2417_12): the
/// plan moves the deployed body by 290-340 mm with every obstacle on its
/// side. Beyond the 250 mm of a deformation it was handled as a side
/// switch, and the body went back to 270 mm (the tip at x_end 78 % of the
/// time). Holding at x_end does not depend on the size of the move.
#[test]
fn large_bulge_at_the_end_stars_holds_at_x_end() {
    let s = run_scene("large_bulge_at_the_end_stars");
    assert_kept_the_distance(&s);
    assert_tip_at_end_at_least(&s, 0.95);
}

/// Regression from `gtvp stress --seed 31337` (stress_tilted_31337_447):
/// 2 s before the end of the run a plan placed the body 34.7 mm from an
/// obstacle, under the 35 mm a plan is adopted with, and was refused, while
/// holding and retreating along the held path both went through two
/// obstacles in the forecast; the retreat came to 12.1 mm. A plan above the
/// floor of every command is taken when neither keeps that floor.
#[test]
fn close_plan_near_the_end_tilted_is_taken_over_a_retreat_through_obstacles() {
    let s = run_scene("close_plan_near_the_end_tilted");
    assert_kept_the_distance(&s);
}

/// Regression from `gtvp stress --seed 31337` (stress_tilted_31337_7), once
/// the test above's rule was in: a retreat forecast inside the buffer made
/// a 156 mm deformation the way out, and the body came to 12.6 mm during
/// its blend, where retreating kept 21.5 mm. Inside the buffer only
/// deformations up to 90 mm are taken (tested on the controller:
/// `inside_the_buffer_only_a_body_on_the_plans_alone_takes_large_deformations`).
/// Since the look-ahead takes sides from the whole paths the body no longer
/// comes to that moment: it went back 20 times for switches foreseen by
/// mistake and now once, and keeps 33.7 mm (21.5 mm before).
#[test]
fn large_deformation_in_the_buffer_tilted_keeps_the_distance() {
    let s = run_scene("large_deformation_in_the_buffer_tilted");
    assert_kept_the_distance(&s);
    assert!(s.min_clearance.value >= 0.03, "{:?}", s.min_clearance);
    assert!(s.retreats <= 2, "{:?}", s.intervals);
}

/// Regression from `gtvp stress --seed 777` (stress_rotating_777_375), found
/// once the look-ahead took sides from the whole paths: a body on the plans
/// ahead alone in the run's last seconds, its retreat forecast inside the
/// buffer, was refused a 158.6 mm same-side move that placed it 139.8 mm
/// clear, and retreated onto a swinging L shape: 14.1 mm. Its retreat was
/// never the way out, so it takes moves up to 250 mm there (26.6 mm).
#[test]
fn plans_alone_in_the_buffer_rotating_takes_the_move() {
    let s = run_scene("plans_alone_in_the_buffer_rotating");
    assert_kept_the_distance_with_none_unavoidable(&s);
    assert!(s.min_clearance.value >= 0.02, "{:?}", s.min_clearance);
    assert!(s.deformations >= 2, "{} deformations", s.deformations);
}

/// Regression from `gtvp stress --seed 5151` (stress_mixed_5151_69), found
/// once the look-ahead took sides from the whole paths: on the plans ahead
/// alone near the end, the tip link lay across a 79° bend round a corner,
/// and one period of deploying swept its chord over the corner (41.7 mm at
/// the replan, 15.4 mm 0.08 s later). That period is now checked (30.6 mm).
#[test]
fn deploying_round_a_corner_on_the_plans_alone_mixed_keeps_room() {
    let s = run_scene("deploying_round_a_corner_on_the_plans_alone_mixed");
    assert_kept_the_distance_with_none_unavoidable(&s);
    assert!(s.min_clearance.value >= 0.025, "{:?}", s.min_clearance);
}

/// Regression from `gtvp stress --seed 4096` (stress_tilted_4096_187), a
/// seed first run on 2026-12-25: near the end of the run, a body at x_end
/// rested on the plans ahead alone while those for the last 1.4 s took a
/// route 296 mm from its own, a move no blend the controller takes (250 mm
/// at most). The plan that came was refused as a jump and the retreat begun
/// then came to 0.0 mm (contacts). Such a plan ahead leaves the plans no
/// way out, and the body retreats a second earlier (20.4 mm).
#[test]
fn route_change_ahead_near_the_end_tilted_retreats_in_time() {
    let s = run_scene("route_change_ahead_near_the_end_tilted");
    assert_kept_the_distance_with_none_unavoidable(&s);
    assert!(s.min_clearance.value >= 0.018, "{:?}", s.min_clearance);
}

/// Regression from `gtvp stress --seed 1234` (stress_polygons_1234_321): a
/// plan followable by its joint sweep bends back within a link length, and
/// a node's chord point leapt to a farther stretch as the tip deployed (the
/// feed's target 278 mm in one step, a joint asked for 138 degrees and
/// clamped, the links swung into the triangle: 0.0 mm, contacts). A
/// deploying tip holds where its next step would clamp a joint the present
/// targets do not: 32.4 mm and no clamped step.
#[test]
fn placement_leap_polygons_holds_before_the_leap() {
    let s = run_scene("placement_leap_polygons");
    assert_kept_the_distance_with_none_unavoidable(&s);
    assert_eq!(s.clamped_steps, 0);
    // The holds are counted, though the mode stays deploying.
    assert!(s.leap_hold_steps > 0, "{}", s.leap_hold_steps);
    assert!(s.min_clearance.value >= 0.02, "{:?}", s.min_clearance);
}

/// Regression from `gtvp stress --seed 6006` (stress_stars_6006_112): a
/// body deploying on the plans ahead alone, its retreat along the
/// held path forecast into the stars, follows fresh plans until one passes
/// the circling star on the other side (a 479 mm move, refused); the
/// retreat then comes to 3.2 mm at t = 59.92 s. The star blocks the line
/// only from 59.0 s: before, the planner remembers no side for it and the
/// repair passes it on either, which the plans ahead do not show. A body
/// short of x_end takes the plans ahead as its way out only once a full
/// retreat would outlast the run: 28.1 mm.
#[test]
fn switch_on_the_plans_alone_stars_keeps_the_distance() {
    let s = run_scene("switch_on_the_plans_alone_stars");
    assert_kept_the_distance_with_none_unavoidable(&s);
    assert!(s.min_clearance.value >= 0.025, "{:?}", s.min_clearance);
}

/// Regression from `gtvp stress --seed 7007` (stress_stars_7007_222): in
/// the run's last 4 s a body deploys on the plans ahead alone
/// while its retreat along the held path is forecast into a star; at
/// 57.7 s a plan 26.9 mm from the star is refused (deploying on it for a
/// period falls below the floor) and the retreat comes to 8.8 mm at
/// t = 58.02 s. With the narrower window of the test above: 23.7 mm.
#[test]
fn closing_in_on_the_plans_alone_stars_keeps_the_distance() {
    let s = run_scene("closing_in_on_the_plans_alone_stars");
    assert_kept_the_distance_with_none_unavoidable(&s);
    assert!(s.min_clearance.value >= 0.02, "{:?}", s.min_clearance);
}

/// Regression from `gtvp stress --seed 9001` (stress_stars_9001_12): a star
/// closes on a body part-way, which turned back every 0.1 s between a plan
/// and a retreat. Each reversal whipped the links further off their targets
/// (18.2 mm), where the forecast allowed for at most 10 mm: 14.99 mm at
/// t = 38.30 s. The measured lag is allowed for up to 20 mm.
#[test]
fn whipping_reversals_stars_allows_for_the_lag_it_measures() {
    let s = run_scene("whipping_reversals_stars");
    assert_kept_the_distance(&s);
    assert!(s.min_clearance.value >= 0.018, "{}", s.min_clearance.value);
}

/// Regression from `gtvp stress --seed 9001` (stress_circles_9001_30): a
/// body retreating for a side switch blended onto a 90 mm deformation as
/// it turned to deploy, one second before the end: 14.7 mm at t = 59.03 s.
/// Fixed with the 20 mm lag cap above, by other decisions earlier in the
/// run (the lag at that decision was 2.5 mm): a scene the rule did not aim at.
#[test]
fn deformation_after_a_retreat_circles_keeps_the_distance() {
    let s = run_scene("deformation_after_a_retreat_circles");
    assert_kept_the_distance(&s);
}

/// Regression from `gtvp stress --seed 31337` (stress_tilted_31337_197): a
/// hold at x_end was judged with the lag of a body at rest (0.7 mm), and
/// the retreat it ended in lagged its targets by 13 mm over a bend: 13.5 mm
/// at t = 25.72 s. A hold allows for the lag measured in retreats.
#[test]
fn lagging_retreat_after_a_hold_tilted_keeps_the_distance() {
    let s = run_scene("lagging_retreat_after_a_hold_tilted");
    assert_kept_the_distance(&s);
}

/// Regression from `gtvp stress --seed 2417` (stress_polygons_2417_311):
/// in the last five seconds the plans ahead alone brought the body where
/// retreating along its path went through an obstacle. Once one plan ahead
/// came close, the next plans were refused and the body retreated: 2.3 mm
/// at t = 57.3 s (with the rule of the test above; without it the run's
/// history avoided the trap). Such a body keeps following fresh plans.
#[test]
fn plans_alone_near_the_end_polygons_keeps_following_them() {
    let s = run_scene("plans_alone_near_the_end_polygons");
    assert_kept_the_distance(&s);
}

/// Regression from `gtvp stress --seed 4242` (stress_blocked_4242_48): a
/// 240 mm deformation, blended over 0.8 s, was replaced a tick later by a
/// 6 mm move blended over 0.1 s, which squeezed the rest of the deformation
/// into it: the links whipped up to 62 mm off their targets, 12.1 mm at
/// t = 14.67 s. A new blend covers what the old one had left, at its pace.
#[test]
fn blend_replaced_mid_way_blocked_keeps_the_distance() {
    let s = run_scene("blend_replaced_mid_way_blocked");
    assert_kept_the_distance(&s);
}

/// Regression from `gtvp stress --seed 2417` (stress_circles_2417_310): a
/// disc comes down onto the start-end line above a curve that runs 160 mm
/// below it (start direction -19.8 degrees). The tick its margin region
/// touched the line, framing it there pulled the curve 152 mm up, the
/// deployed body held for the refused jump and then retreated: the tip at
/// x_end 80 % of the time. The planner leaves a newcomer out while the
/// curve without it certifies and is closer to the previous plan.
#[test]
fn newcomer_beside_the_tilted_curve_circles_stays_at_x_end() {
    let s = run_scene("newcomer_beside_the_tilted_curve_circles");
    assert_kept_the_distance(&s);
    assert_eq!(s.side_switches, 0);
    assert_tip_at_end_at_least(&s, 0.95);
}

/// Regression from `gtvp stress --seed 2417` (stress_stars_2417_202): the
/// same with a star that comes to block the line beside a curve bent round
/// the other stars; passing it moved the deployed body by 78 mm (the tip at
/// x_end 85 % of the time, one retreat).
#[test]
fn newcomer_beside_the_bent_curve_stars_stays_at_x_end() {
    let s = run_scene("newcomer_beside_the_bent_curve_stars");
    assert_kept_the_distance(&s);
    assert_tip_at_end_at_least(&s, 0.95);
}

/// Regression from `gtvp stress --seed 2` (stress_l_shapes_2_393): two
/// points of an L shape's passing chain leave its hull, and the plan on the
/// same side moves the body at x_end by 31.5 mm. Refused as a jump (over
/// 30 mm), the body held, then retreated, twice: the tip at x_end 75 % of
/// the time. A body at x_end blends onto a same-side move up to 60 mm
/// while the retreat keeps the floor of every command.
#[test]
fn vertex_leaving_the_hull_l_shapes_blends_at_x_end() {
    let s = run_scene("vertex_leaving_the_hull_l_shapes");
    assert_kept_the_distance(&s);
    assert_eq!(s.side_switches, 0);
    assert_tip_at_end_at_least(&s, 0.95);
}

/// Regression from `gtvp stress --seed 2` (stress_tilted_2_417): at 9.7 s
/// the plan, on the same sides, would move the body at x_end by 106.8 mm.
/// Refused as a jump while a body at x_end took same-side moves up to
/// 60 mm, the body retreated and redeployed (82.2 % of the time at x_end).
/// With its retreat clear and no side switch foreseen, it blends onto the
/// move (up to 120 mm, checked every 30 mm of it) and stays at x_end.
#[test]
fn same_side_move_at_x_end_tilted_blends_at_x_end() {
    let s = run_scene("same_side_move_at_x_end_tilted");
    assert_kept_the_distance(&s);
    assert_eq!(s.side_switches, 0);
    assert!(s.deformations >= 1, "{} deformations", s.deformations);
    assert_eq!(s.retreats, 0, "{:?}", s.intervals);
    assert_tip_at_end_at_least(&s, 0.95);
}

/// Regression from `gtvp stress --seed 777` (stress_stars_777_302): a star
/// ahead of the deploying tip, nearest the tip itself. Its side of the held
/// path was taken from the deployed part's last segment, a switch the plans
/// never made was foreseen, and the body went back 82 times without ever
/// reaching x_end. With the sides of the whole paths it deploys once.
#[test]
fn obstacle_ahead_of_the_tip_stars_deploys_once() {
    let s = run_scene("obstacle_ahead_of_the_tip_stars");
    assert_kept_the_distance(&s);
    assert_eq!(s.side_switches, 0);
    assert_eq!(s.retreats, 0, "{:?}", s.intervals);
    assert_tip_at_end_at_least(&s, 0.95);
}

/// Regressions from `gtvp stress` (seeds 2417, 9001 and 31337) found with a
/// build, not kept, that let a body at x_end take same-side moves up to
/// 250 mm while its retreat kept the floor: a 161 mm move taken on the plans
/// ahead 5.5 s before the end (12.4 mm), a 248 mm one with a side switch
/// already foreseen, left mid-blend for the urgent retreat (8.6 mm), and a
/// body resting on the plans ahead alone until a 302 mm move it could not
/// take (1.3 mm). Moves up to 120 mm, not while a switch is foreseen, and
/// a last way out checked at its three bodies only: 45.0, 29.6 and 17.6 mm
/// (32.9, 29.6 and 17.6 mm with 60 mm).
#[test]
fn large_deformations_at_x_end_keep_the_distance() {
    for (name, closest) in [
        ("deformation_near_the_end_l_shapes", 0.025),
        ("deformation_with_a_switch_ahead_l_shapes", 0.025),
        ("plans_alone_before_a_large_move_rotating", 0.016),
    ] {
        let s = run_scene(name);
        assert_kept_the_distance(&s);
        assert!(
            s.min_clearance.value >= closest,
            "{name}: {:?}",
            s.min_clearance
        );
    }
}

/// Regression from `gtvp stress --seed 2` (stress_random_polygons_2_454):
/// refused a 115-125 mm move on the same side near x_end, the body retreated
/// and took three times as long to get back (24.7 % of the time at x_end).
/// Within 150 mm of x_end it goes on along the held path and holds there.
#[test]
fn deformation_refused_near_x_end_random_polygons_goes_on_to_x_end() {
    let s = run_scene("deformation_refused_near_x_end_random_polygons");
    assert_kept_the_distance(&s);
    assert_eq!(s.side_switches, 0);
    assert_tip_at_end_at_least(&s, 0.5);
}

/// Regression from `gtvp stress --seed 31337` (stress_crossing_31337_26),
/// found with a build (not kept) in which a body at x_end held while a
/// retreat taking the plans ahead kept the hold's room: it waited for a
/// triangle crossing at 21 mm/s until it was 35 mm away and retreated to
/// 11.5 mm. The way out is the retreat along the held path.
#[test]
fn triangle_crossing_onto_the_body_at_x_end_keeps_the_distance() {
    let s = run_scene("triangle_crossing_onto_the_body_at_x_end");
    assert_kept_the_distance(&s);
}

/// Regression from `gtvp stress --seed 31337` (stress_polygons_31337_161),
/// found with the same build: holding at x_end on the plans ahead, the body
/// was offered a 123 mm move on the same side, refused it, and its retreat
/// from rest whipped the links to 10.9 mm.
#[test]
fn plan_jump_at_x_end_polygons_keeps_the_distance() {
    let s = run_scene("plan_jump_at_x_end_polygons");
    assert_kept_the_distance(&s);
}

/// Regression from `gtvp stress --seed 2` (stress_random_polygons_2_64):
/// the predicted switch time jumped between 0.5 s and 6 s ahead, the body
/// alternated between retreating and deploying, and came within 13.8 mm
/// (t = 27.27 s). An urgent retreat now goes on until the tip is behind
/// the switch.
#[test]
fn jittery_switch_polygons_retreats_without_turning_back() {
    let s = run_scene("jittery_switch_polygons");
    assert_kept_the_distance(&s);
}

/// Regression from `gtvp stress --seed 5` (stress_l_shapes_5_53): a side
/// switch predicted in a short window about 3 s ahead fell between the
/// look-ahead's instants at the next tick (offsets from now), the body
/// deployed on near the end of the run and retreated too late: 9.4 mm at
/// t = 58.33 s. The look-ahead's instants are fixed on the clock.
#[test]
fn brief_switch_l_shapes_is_not_lost_between_look_ahead_instants() {
    let s = run_scene("brief_switch_l_shapes");
    assert_kept_the_distance(&s);
}

/// Regressions from `gtvp stress`: an obstacle closes in on the tip at
/// 45 mm/s with a side switch foreseen ahead (stress_stars_2_42, seed 2:
/// at the end of the run; stress_polygons_5_21, seed 5: 5 s ahead).
/// Retreating for it along the held path drew the last links past the
/// obstacle (1.2 mm at t = 57.27 s, 5.5 mm at t = 55.72 s). A plan refused
/// for what is foreseen becomes the path the body retreats along when the
/// held path's retreat would not keep the distance: 21.3 and 19.4 mm.
#[test]
fn closing_obstacles_are_left_along_the_fresh_path() {
    for name in ["closing_star_at_the_end", "closing_polygon_switch_ahead"] {
        let s = run_scene(name);
        assert_kept_the_distance(&s);
    }
}

/// Regression from `gtvp stress --seed 1` (stress_stars_1_12): during
/// seconds of guided plans a fresh random corridor each tick went round the
/// stars on either side at random: 69 side switches in 60 s. The guided
/// fallback keeps its corridor while it is free (10 switches).
#[test]
fn guided_stars_keeps_its_corridor() {
    let s = run_scene("guided_stars");
    assert!(s.side_switches <= 15, "{} side switches", s.side_switches);
    assert_eq!(s.contact_steps, 0);
    assert_keeps_safety(&s);
}

/// Regression from `gtvp stress --seed 2` (stress_blocked_2_38): a wall at
/// rest 46 mm from the body starts moving onto it at 45 mm/s; retracting
/// takes 3.5 s. The summary lists the approach once, as unavoidable (the
/// forecast at its onset finds no command that keeps the distance), with
/// the closing speed observed then (the bound had extrapolated the onset's
/// acceleration to 1055 mm/s), and `--check` fails. Retreating along the
/// fresh plans rather than the held path, the body keeps the distance all
/// the same (it was touched in 44 steps when it retreated along the held
/// path, 0.0 mm).
#[test]
fn sudden_wall_is_listed_once_as_unavoidable_and_retreated_from_clear() {
    let s = run_scene("sudden_wall");
    assert_listed_once_as_unavoidable(&s, "o1", (23.19, 24.0), (0.040, 0.070));
    assert_kept_the_distance(&s);
}

/// The run lists one approach, of `obstacle`, as unavoidable: first
/// observable within `t` (s), closing within `closing` (m/s), reaching the
/// safety distance before the body could retract; `--check` fails.
fn assert_listed_once_as_unavoidable(
    s: &RunSummary,
    obstacle: &str,
    t: (f64, f64),
    closing: (f64, f64),
) {
    assert_eq!(s.unavoidable.len(), 1, "{:?}", s.unavoidable);
    let e = &s.unavoidable[0];
    assert_eq!(e.obstacle, obstacle);
    assert!(e.unavoidable && e.first_observable, "{e:?}");
    assert!(e.t > t.0 && e.t < t.1, "{e:?}");
    assert!(
        e.closing_speed > closing.0 && e.closing_speed < closing.1,
        "{e:?}"
    );
    assert!(e.time_to_safety < e.time_to_retract, "{e:?}");
    assert!(!s.check_failures().is_empty());
}

/// Two walls close the way at 47.8 mm/s from 26.49 s. The default
/// controller's path crosses the gap near the line and keeps the distance.
/// With `--anticipate 4` the body rests on a path round o4's sweep that dips
/// to 210 mm below the line between the walls, 36 mm from o2 at rest. Once
/// o2 starts, no retreat keeps the distance (0.45 s to the safety distance,
/// 2.7 s to retract): the approach is listed once, when first observable, as
/// unavoidable. The links touch o2 (5.8 mm deep) and `--check` fails.
#[test]
fn wall_closing_on_a_dipping_path_blocked_is_unavoidable_only_with_anticipation() {
    let name = "wall_closing_on_a_dipping_path_blocked";
    assert_kept_the_distance_with_none_unavoidable(&run_scene(name));
    let s = run_anticipating(name, 4.0);
    assert_listed_once_as_unavoidable(&s, "o2", (26.48, 27.0), (0.040, 0.060));
}

/// The circle scene written in metres runs as the shipped one in
/// millimetres, and its table speaks metres to a tenth of a millimetre
/// (it printed "safety 0.0 m, path margin 0.1 m" before).
#[test]
fn a_scene_in_metres_runs_as_in_millimetres_and_its_table_speaks_metres() {
    let urdf = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/snake.urdf");
    let text = format!(
        r#"name = "circle_in_metres"
description = "scenes/circle.toml in metres"
units = "m"
duration = 40.0
replan_period = 0.1
dt = 0.016666666666666666
[task]
start = [0.0, 0.0]
start_direction = 0.0
end = [2.0, 0.0]
end_direction = 0.0
safety_distance = 0.015
deploy_speed = 0.2
[robot]
urdf = {:?}
[[obstacles]]
name = "circle"
shape = {{ type = "circle", radius = 0.2 }}
x = "1"
y = "-0.1 + 0.06*sin(π*t/20)"
"#,
        urdf.display().to_string()
    );
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("scene_runs");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("circle_in_metres.toml");
    std::fs::write(&path, text).expect("write the scene");
    let path = path.to_str().expect("utf-8 path");

    let metres = run_scene(path);
    let millimetres = run_scene("circle");
    assert!(
        (metres.min_clearance.value - millimetres.min_clearance.value).abs() < 1e-6,
        "{} m against {} m",
        metres.min_clearance.value,
        millimetres.min_clearance.value
    );
    assert_eq!(metres.contact_steps, millimetres.contact_steps);

    let table = |name: &str, s: &RunSummary| {
        let setup = Setup::load(name, None).unwrap_or_else(|e| panic!("{e}"));
        gtvp::export::summary::summary_table(s, &setup.scene)
    };
    let in_metres = table(path, &metres);
    assert!(
        in_metres.contains("safety 0.0150 m, path margin 0.0671 m"),
        "{in_metres}"
    );
    assert!(in_metres.contains("deepest 0.00000 m"), "{in_metres}");
    let in_millimetres = table("circle", &millimetres);
    assert!(
        in_millimetres.contains("safety 15.0 mm, path margin 67.1 mm"),
        "{in_millimetres}"
    );
    assert!(
        in_millimetres.contains("deepest 0.00 mm"),
        "{in_millimetres}"
    );
}

/// Regression from `gtvp stress --seed 4242` (stress_stars_4242_342), the
/// one scene of 3000 below the safety distance: near the end of the run a
/// retreating body deployed again on the plans ahead alone, met a side
/// switch they had not shown yet and came to 8.8 mm. A retreating body
/// deploys again only with its retreat checked: no moment without a safe
/// command, and the check passes.
#[test]
fn retreat_turned_back_near_the_end_stars_keeps_a_safe_command() {
    let s = run_scene("retreat_turned_back_near_the_end_stars");
    assert_kept_the_distance_with_none_unavoidable(&s);
    assert_eq!(s.check_failures(), Vec::<String>::new());
}

/// Regression from `gtvp stress --seed 4242` (stress_rotating_4242_35):
/// main's closest approach on that seed, 15.9 mm, where a deploying body
/// turned back for an urgent switch and the tip swung about 7 mm nearer
/// than its retreat's forecast (13.6 mm with the deformations of the branch
/// try/clear2). A change to the forecast or the retreat shows here first.
#[test]
fn reversal_after_an_urgent_switch_rotating_keeps_the_distance() {
    let s = run_scene("reversal_after_an_urgent_switch_rotating");
    assert_kept_the_distance_with_none_unavoidable(&s);
}

/// Regression from `gtvp stress --seed 2` (stress_circles_2_160): a disc
/// circling beside a bowed curve. Replanned on the disc as it is, the path
/// moved with it and the body at x_end retreated twice (the tip there 77 %
/// of the time). With anticipation the plans go round the disc's forecast
/// sweep: the body stays at x_end.
#[test]
fn circling_disc_beside_the_bowed_curve_circles_stays_at_x_end_with_anticipation() {
    let s = run_anticipating("circling_disc_beside_the_bowed_curve_circles", 4.0);
    assert_kept_the_distance(&s);
    assert_eq!(s.retreats, 0, "{:?}", s.intervals);
    assert_tip_at_end_at_least(&s, 0.99);
}

/// Regression from `gtvp stress --seed 4242 --anticipate 4`
/// (stress_blocked_4242_298): the walls stop at 53.85 s, and the finite
/// differences across the stop read as an acceleration that turned o2
/// back at the body in the forecast; no command kept the distance there,
/// and the body, deployed on plans round the sweeps, retreated past o4 to
/// 11.1 mm. With the manoeuvre seen as one, both controllers keep it.
#[test]
fn wall_stopping_read_as_turning_back_blocked_keeps_the_distance() {
    for s in [
        run_anticipating("wall_stopping_read_as_turning_back_blocked", 4.0),
        run_scene("wall_stopping_read_as_turning_back_blocked"),
    ] {
        assert_kept_the_distance_with_none_unavoidable(&s);
    }
}

/// Regression from `gtvp stress --seed 2417 --anticipate 4`
/// (stress_blocked_2417_138): a wall at rest beside the body starts at
/// 42 mm/s; read across the start as accelerating at 0.8 m/s², it was
/// forecast too fast to retract from, and the retreat came to 0.0 mm. At
/// its own speed it leaves the anticipating body time to move onto a new
/// plan. The default controller, elsewhere when the wall starts, still
/// finds no command that keeps the distance in the forecast and lists it;
/// it keeps the distance all the same.
#[test]
fn wall_starting_beside_the_body_blocked_keeps_the_distance() {
    let s = run_anticipating("wall_starting_beside_the_body_blocked", 4.0);
    assert_kept_the_distance_with_none_unavoidable(&s);
    assert_kept_the_distance(&run_scene("wall_starting_beside_the_body_blocked"));
}

/// Regression from `gtvp stress --seed 5151` (stress_l_shapes_5151_233)
/// with a build, not kept, that deployed again at twice the task's speed
/// once the tip had reached x_end: turning from a retreat straight to
/// 0.4 m/s, the body turned back and forth 40 mm at a time and its links
/// whipped to 11.3 mm at t = 42.50 s. Back at the task's speed it keeps
/// 31.1 mm, and no moment is left without a safe command.
#[test]
fn turning_back_on_a_fast_return_l_shapes_keeps_the_distance() {
    let s = run_scene("turning_back_on_a_fast_return_l_shapes");
    assert_kept_the_distance_with_none_unavoidable(&s);
}

/// Regression from `gtvp stress --seed 31337 --anticipate 4`
/// (stress_circles_31337_350). The default controller keeps its distance
/// here (41.8 mm).
#[test]
fn retreat_with_anticipation_circles_keeps_the_distance_by_default() {
    let s = run_scene("retreat_with_anticipation_circles");
    assert_kept_the_distance_with_none_unavoidable(&s);
}

/// With `--anticipate 4` the body at x_end lies on a path round o3's sweep
/// with sharp bends; at rest it lags nothing, and its retreat was forecast
/// 21.1 mm clear with no lag allowed for. Retreating, the nodes whipped
/// round the bends, lagged by up to 17.8 mm, and link18 came to 12.6 mm of
/// o3 at t = 43.00 s. The forecast now allows for the lag of the sharpest
/// turn (`WHIP_LAG`): the retreat starts at 40.92 s, not 41.32, and keeps 31.0 mm.
#[test]
fn retreat_with_anticipation_circles_keeps_the_distance_with_anticipation() {
    assert_kept_the_distance(&run_anticipating("retreat_with_anticipation_circles", 4.0));
}
