//! The four single-obstacle cases of the paper's Figures 1-4, over their whole
//! span: every plan certified, independently checked, leaving and arriving
//! along d_start and d_end.

mod common;

use common::{assert_certified_and_checked, end_tangents, scene_and_planner};
use gtvp::geometry::Vec2;
use gtvp::planner::{GtvpPlanner, MidMethod, PathPlanner, PlannerParams};

fn check_scene(name: &str) -> usize {
    let (scene, mut planner) = scene_and_planner(name);
    let d_start = Vec2::new(
        scene.task.start_direction.cos(),
        scene.task.start_direction.sin(),
    );
    let d_end = Vec2::new(
        scene.task.end_direction.cos(),
        scene.task.end_direction.sin(),
    );
    let ticks = (scene.duration / scene.replan_period).round() as usize;
    let mut blocked = 0;
    for i in 0..=ticks {
        let t = i as f64 * scene.replan_period;
        let problem = scene.problem_at(t);
        let plan = planner.plan(&problem, 0.0);
        let what = format!("{name} at t = {t:.1}");
        assert_certified_and_checked(&plan, &problem.obstacles, &what);
        let (a, b) = end_tangents(&plan.pieces);
        assert!(
            (a - d_start).norm() < 1e-9,
            "{what}: leaves along {a:?}, not d_start"
        );
        assert!(
            (b - d_end).norm() < 1e-9,
            "{what}: arrives along {b:?}, not d_end"
        );
        assert!((plan.pieces[0].points[0] - scene.task.start).norm() < 1e-12);
        blocked += usize::from(plan.obstacles.iter().any(|o| o.blocking));
    }
    blocked
}

#[test]
fn rectangle_figure_1() {
    assert!(
        check_scene("rectangle") > 300,
        "the rectangle blocks the line for most of the span"
    );
}

#[test]
fn circle_figure_2() {
    assert!(check_scene("circle") > 300);
}

#[test]
fn parallelogram_figure_3_with_minus_30_degree_directions() {
    check_scene("parallelogram");
}

#[test]
fn irregular_figure_4_bounding_construction() {
    let (scene, mut planner) = scene_and_planner("irregular");
    assert!(check_scene("irregular") > 300);
    // Eq. 10: four curve points, the corners of the amplified bounding box.
    let plan = planner.plan(&scene.problem_at(10.0), 0.0);
    let blob = plan
        .obstacles
        .iter()
        .find(|o| o.blocking)
        .expect("blocking");
    assert_eq!(blob.amplified_points.len(), 4);
    let k = &blob.amplified_points;
    assert!((k[0].x - k[1].x).abs() < 1e-12 && (k[2].x - k[3].x).abs() < 1e-12);
    assert!((k[1].y - k[2].y).abs() < 1e-12 && k[0].y.abs() < 1e-12 && k[3].y.abs() < 1e-12);
}

#[test]
fn stepping_mid_agrees_with_the_exact_mid_within_delta() {
    for name in [
        "rectangle",
        "circle",
        "parallelogram",
        "irregular",
        "five_obstacles",
    ] {
        let (scene, exact) = scene_and_planner(name);
        let delta = 0.002;
        let stepping = GtvpPlanner::new(PlannerParams {
            mid: MidMethod::Stepping { delta },
            ..exact.params().clone()
        })
        .expect("valid parameters");
        for t in [0.0, 10.0, 20.0, 30.0, 40.0, 90.0, 95.0, 100.0] {
            if t > scene.duration {
                continue;
            }
            let line =
                gtvp::geometry::LineFrame::new(scene.task.start, scene.task.end).expect("a line");
            for o in scene.obstacles_at(t) {
                let a = gtvp::planner::center::mid(
                    &line,
                    &o.shape,
                    exact.params().margin,
                    MidMethod::Exact,
                );
                let b = gtvp::planner::center::mid(
                    &line,
                    &o.shape,
                    exact.params().margin,
                    stepping.params().mid,
                );
                match (a, b) {
                    (None, None) => {}
                    (Some((l1, r1)), Some((l2, r2))) => {
                        assert!(
                            (l1 - l2).abs() <= delta && (r1 - r2).abs() <= delta,
                            "{name} {} at {t}",
                            o.name
                        );
                    }
                    // Stepping can miss a near interval shorter than delta.
                    (Some((l1, r1)), None) => assert!(r1 - l1 < delta, "{name} {} at {t}", o.name),
                    (None, Some(_)) => panic!("stepping found an interval the exact Mid did not"),
                }
            }
        }
    }
}
