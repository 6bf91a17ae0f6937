//! Property test over 10,000 random scenes: random convex and non-convex
//! polygons and circles at random poses, random start, end and directions,
//! random margin, scale and order. Every returned path meets its certified
//! clearance under an independent dense-sampling check, or the result is an
//! explicit refusal; never a silent violation.
//!
//! Runs through proptest's TestRunner with a fixed seed (deterministic), in
//! one test so that it can also count outcomes.

mod common;

use std::cell::Cell;
use std::f64::consts::{PI, TAU};

use common::{end_tangents, sampled_clearance};
use gtvp::geometry::{Pose2, Shape, ShapeClass, Vec2};
use gtvp::planner::{GtvpPlanner, Obstacle, PathPlanner, PlannerParams, PlanningProblem};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use proptest::test_runner::{Config, RngAlgorithm, RngSeed, TestRng, TestRunner};

fn shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        (0.02f64..0.3).prop_map(|radius| Shape::Circle { radius }),
        // Convex: the hull of random points.
        prop::collection::vec((-0.3f64..0.3, -0.3f64..0.3), 3..9).prop_filter_map(
            "degenerate hull",
            |pts| {
                let pts: Vec<Vec2> = pts.into_iter().map(|(x, y)| Vec2::new(x, y)).collect();
                let hull = gtvp::geometry::hull::convex_hull(&pts);
                (hull.len() >= 3 && gtvp::geometry::shape::signed_area(&hull) > 1e-4)
                    .then(|| Shape::polygon(hull, ShapeClass::Polygon))
            }
        ),
        // Non-convex: star-shaped, random radii at evenly spread angles.
        (prop::collection::vec(0.03f64..0.3, 5..12), any::<bool>()).prop_map(
            |(radii, irregular)| {
                let n = radii.len();
                let pts = radii.iter().enumerate().map(|(i, r)| {
                    let a = TAU * i as f64 / n as f64;
                    Vec2::new(r * a.cos(), r * a.sin())
                });
                Shape::polygon(
                    pts.collect(),
                    if irregular {
                        ShapeClass::Irregular
                    } else {
                        ShapeClass::Polygon
                    },
                )
            }
        ),
        (0.1f64..0.4, 0.2f64..0.8).prop_map(|(size, f)| Shape::l_shape(size, size * f * 0.9)),
    ]
}

#[derive(Debug, Clone)]
struct Case {
    problem: PlanningProblem,
    params: PlannerParams,
}

fn case() -> impl Strategy<Value = Case> {
    let obstacles = prop::collection::vec((shape(), 0.0f64..1.0, -0.6f64..0.6, -PI..PI), 0..6);
    (
        (-0.5f64..0.5, -0.5f64..0.5),
        (0.5f64..3.0, -PI..PI),
        -PI..PI,
        -PI..PI,
        obstacles,
        (
            0.01f64..0.06,
            1.0f64..2.0,
            prop::sample::select(vec![3usize, 5, 5, 7, 9]),
        ),
    )
        .prop_map(|(s, (len, heading), ds, de, obs, (margin, scale, order))| {
            let start = Vec2::new(s.0, s.1);
            let axis = Vec2::new(heading.cos(), heading.sin());
            let normal = Vec2::new(-axis.y, axis.x);
            let end = start + axis * len;
            let obstacles = obs
                .into_iter()
                .enumerate()
                .map(|(i, (shape, u, w, angle))| {
                    // Spread along and around the start-end line, so many block it.
                    let at = start + axis * (u * len) + normal * w;
                    Obstacle {
                        name: format!("o{i}"),
                        shape: shape.placed(&Pose2::new(at, angle)),
                    }
                })
                .collect();
            let params = PlannerParams {
                margin,
                scale,
                order,
                max_scale: 3.0f64.max(scale),
                ..Default::default()
            };
            Case {
                problem: PlanningProblem::new(
                    start,
                    heading + ds * 0.5,
                    end,
                    heading + de * 0.5,
                    obstacles,
                ),
                params,
            }
        })
}

#[test]
fn ten_thousand_random_scenes_are_certified_or_refused() {
    let config = Config {
        cases: 10_000,
        // Shrunk failures are kept and replayed first on every run (commit the file).
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "tests/proptest-regressions/planner_properties.txt",
        ))),
        rng_seed: RngSeed::Fixed(0x6774_7670),
        ..Config::default()
    };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[7u8; 32]);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let (feasible, refused, blocked) = (Cell::new(0usize), Cell::new(0usize), Cell::new(0usize));
    let at_ends = Cell::new(0usize);
    let result = runner.run(&case(), |case| {
        let mut planner = GtvpPlanner::new(case.params.clone()).expect("valid parameters");
        let plan = planner.plan(&case.problem, 0.0);
        if plan.is_feasible() {
            feasible.set(feasible.get() + 1);
            blocked.set(blocked.get() + usize::from(plan.obstacles.iter().any(|o| o.blocking)));
            let c = plan.certified_clearance;
            prop_assert!(
                c >= plan.margin,
                "certified {} below margin {}",
                c,
                plan.margin
            );
            let sampled = sampled_clearance(&plan.pieces, &case.problem.obstacles, 32);
            prop_assert!(
                sampled >= c - 1e-9,
                "sampled clearance {} below certified {}",
                sampled,
                c
            );
            let (a, b) = end_tangents(&plan.pieces);
            prop_assert!(
                (a - case.problem.start_direction).norm() < 1e-9,
                "start tangent {:?}",
                a
            );
            prop_assert!(
                (b - case.problem.end_direction).norm() < 1e-9,
                "end tangent {:?}",
                b
            );
            prop_assert!((plan.pieces[0].points[0] - case.problem.start).norm() < 1e-12);
            let last = plan
                .pieces
                .last()
                .and_then(|p| p.points.last())
                .copied()
                .unwrap_or_default();
            prop_assert!((last - case.problem.end).norm() < 1e-12);
        } else {
            refused.set(refused.get() + 1);
            let why = plan.infeasible.as_ref().expect("a refusal says why");
            prop_assert!(
                !why.reason.is_empty() && !why.blocking.is_empty(),
                "{:?}",
                why
            );
            prop_assert!(plan.pieces.is_empty(), "a refusal returns no path");
            at_ends.set(at_ends.get() + usize::from(why.reason.contains("is within the margin")));
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    println!(
        "10000 random scenes: {} certified or repaired ({} of them detouring around blocking obstacles), \
         {} refused ({} with x_start or x_end inside an obstacle's margin)",
        feasible.get(),
        blocked.get(),
        refused.get(),
        at_ends.get()
    );
    // A planner that refused everything would pass the checks above vacuously.
    assert!(
        feasible.get() > 5_000 && blocked.get() > 2_000,
        "too few feasible plans"
    );
}
