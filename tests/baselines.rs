//! The sampling baselines (RRT, RRT-Connect, RRT*) against the shared
//! validity rule, on the single-obstacle scenes and on five_obstacles over
//! t = 90..100 s; the rule itself refuses what it must; seeds repeat.

mod common;

use common::{independent_distance, samples};
use gtvp::geometry::Vec2;
use gtvp::planner::validity::check_path;
use gtvp::planner::{
    BaselineParams, Bezier, PathPlanner, PlanStatus, PlannerKind, PlanningProblem,
};
use gtvp::scene::{Scene, Setup};

const BASELINES: [PlannerKind; 3] = [
    PlannerKind::Rrt,
    PlannerKind::RrtConnect,
    PlannerKind::RrtStar,
];

fn planner(scene: &Scene, kind: PlannerKind, seed: u64) -> Box<dyn PathPlanner> {
    Setup::new(scene.clone(), None)
        .unwrap_or_else(|e| panic!("{e}"))
        .planner(kind, &BaselineParams::default(), seed)
        .expect("valid parameters")
}

/// A baseline's plan is valid by the shared rule, and an independent dense
/// check of its polyline (1 mm samples, separately written distances) agrees.
fn assert_valid(planner: &mut dyn PathPlanner, problem: &PlanningProblem, what: &str) {
    let plan = planner.plan(problem, 0.0);
    assert_eq!(
        plan.status,
        PlanStatus::Certified,
        "{what}: {:?}",
        plan.infeasible
    );
    let check = check_path(&plan.pieces, problem, plan.margin);
    assert!(check.is_valid(), "{what}: {:?}", check.fault());
    assert!(
        plan.pieces.iter().all(|p| p.degree() == 1),
        "{what}: a polyline"
    );
    let length: f64 = plan
        .pieces
        .iter()
        .map(|p| (p.points[1] - p.points[0]).norm())
        .sum();
    let per_piece = |b: &Bezier| ((b.points[1] - b.points[0]).norm() / 0.001).ceil() as usize;
    let dense: Vec<Vec2> = plan
        .pieces
        .iter()
        .flat_map(|b| samples(std::slice::from_ref(b), per_piece(b).max(1)))
        .collect();
    let sampled = dense
        .iter()
        .flat_map(|p| {
            problem
                .obstacles
                .iter()
                .map(move |o| independent_distance(*p, &o.shape))
        })
        .fold(f64::INFINITY, f64::min);
    assert!(
        sampled >= plan.margin - 1e-9,
        "{what}: a sample of the path is {sampled} m from an obstacle, margin {}",
        plan.margin
    );
    assert!(
        sampled >= check.clearance - 1e-9,
        "{what}: the rule's clearance {} exceeds a sampled distance {sampled}",
        check.clearance
    );
    assert!(
        dense.iter().all(|p| problem.bounds.contains(*p)),
        "{what}: leaves the bounds"
    );
    assert!(
        (plan.metrics().length - length).abs() < 1e-9,
        "{what}: length"
    );
}

#[test]
fn baselines_pass_the_validity_rule_on_single_obstacle_scenes() {
    for name in ["rectangle", "circle", "parallelogram", "irregular"] {
        let scene = Scene::load(name).unwrap_or_else(|e| panic!("{e}"));
        for kind in BASELINES {
            let mut p = planner(&scene, kind, 7);
            for i in 0..=8 {
                let t = scene.duration * i as f64 / 8.0;
                assert_valid(
                    p.as_mut(),
                    &scene.problem_at(t),
                    &format!("{name} {} t = {t}", kind.name()),
                );
            }
        }
    }
}

#[test]
fn baselines_pass_the_validity_rule_on_five_obstacles_from_90_to_100_s() {
    let scene = Scene::load("five_obstacles").unwrap_or_else(|e| panic!("{e}"));
    for kind in BASELINES {
        let mut p = planner(&scene, kind, 3);
        // Every replan tick of the window.
        for i in 0..=100 {
            let t = 90.0 + i as f64 * 0.1;
            assert_valid(
                p.as_mut(),
                &scene.problem_at(t),
                &format!("five_obstacles {} t = {t:.1}", kind.name()),
            );
        }
    }
}

#[test]
fn the_validity_rule_refuses_collisions_detours_outside_the_bounds_and_wrong_ends() {
    let scene = Scene::load("five_obstacles").unwrap_or_else(|e| panic!("{e}"));
    let problem = scene.problem_at(100.0);
    let margin = 0.0671;
    let line = |pts: &[Vec2]| -> Vec<Bezier> {
        pts.windows(2)
            .map(|w| Bezier::new(vec![w[0], w[1]]))
            .collect()
    };
    let (s, e) = (problem.start, problem.end);
    // The straight line: the star's top point touches y = 0 at t = 100 s.
    let straight = check_path(&line(&[s, e]), &problem, margin);
    assert!(!straight.is_valid());
    assert!(straight.clearance < 1e-9, "{}", straight.clearance);
    // Far above everything, but outside the default bounds (1 m above and below the line).
    let high = [s, Vec2::new(0.0, 1.5), Vec2::new(2.0, 1.5), e];
    let outside = check_path(&line(&high), &problem, margin);
    assert!(outside.clearance > margin && !outside.inside_bounds && !outside.is_valid());
    // Inside the bounds and clear, but stopping short of x_end.
    let short = [s, Vec2::new(0.0, 0.9), Vec2::new(1.9, 0.9)];
    let unfinished = check_path(&line(&short), &problem, margin);
    assert!(unfinished.clearance > margin && !unfinished.connects && !unfinished.is_valid());
    // The same detour finished is valid.
    let detour = [s, Vec2::new(0.0, 0.9), Vec2::new(2.0, 0.9), e];
    assert!(check_path(&line(&detour), &problem, margin).is_valid());
    // An empty path is never valid.
    assert!(!check_path(&[], &problem, margin).is_valid());
}

#[test]
fn same_seed_same_path_and_another_seed_another() {
    let scene = Scene::load("five_obstacles").unwrap_or_else(|e| panic!("{e}"));
    let problem = scene.problem_at(95.0);
    for kind in BASELINES {
        let plan = |seed| {
            planner(&scene, kind, seed)
                .plan(&problem, 0.0)
                .control_polygon
        };
        assert_eq!(plan(11), plan(11), "{}", kind.name());
        assert_ne!(plan(11), plan(12), "{}", kind.name());
    }
}

#[test]
fn baselines_refuse_when_an_obstacle_covers_the_end_and_name_it() {
    let scene = Scene::load("parked_on_end").unwrap_or_else(|e| panic!("{e}"));
    let problem = scene.problem_at(scene.duration);
    for kind in BASELINES {
        let plan = planner(&scene, kind, 1).plan(&problem, 0.0);
        assert_eq!(plan.status, PlanStatus::Infeasible, "{}", kind.name());
        let why = plan.infeasible.expect("a reason");
        assert!(!why.blocking.is_empty(), "{}: {}", kind.name(), why.reason);
        assert!(why.reason.contains("x_end"), "{}", why.reason);
    }
}

#[test]
fn rrt_star_is_no_longer_than_rrt_on_the_same_seeds() {
    // RRT* keeps improving the tree RRT would stop at: over 20 seeds its
    // median path at t = 100 s is shorter.
    let scene = Scene::load("five_obstacles").unwrap_or_else(|e| panic!("{e}"));
    let problem = scene.problem_at(100.0);
    let median = |kind| {
        let mut v: Vec<f64> = (0..20)
            .map(|seed| {
                planner(&scene, kind, seed)
                    .plan(&problem, 0.0)
                    .metrics()
                    .length
            })
            .collect();
        v.sort_by(f64::total_cmp);
        v[10]
    };
    let (rrt, star) = (median(PlannerKind::Rrt), median(PlannerKind::RrtStar));
    assert!(star < rrt, "RRT* {star} m, RRT {rrt} m");
    // And within 15 % of the spec's shortest 35 mm-clearance paths (2.08-2.12 m),
    // with this robot's larger 67.1 mm margin.
    assert!(star < 2.12 * 1.15, "RRT* {star} m");
}
