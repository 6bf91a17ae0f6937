//! Shared helpers for the integration tests, including the independent check
//! of clearance (`gtvp::stress::dense`: brute-force point-to-boundary
//! distances with a winding-number inside test, written apart from the
//! planner's geometry and certification).
#![allow(dead_code)]

use gtvp::geometry::Vec2;
use gtvp::planner::{Bezier, GtvpPlanner, Obstacle, Plan};
use gtvp::scene::{Scene, Setup};

/// The scene with its robot and the planner parameters that robot implies.
pub fn setup(name: &str) -> Setup {
    Setup::load(name, None).unwrap_or_else(|e| panic!("{e}"))
}

/// The scene with the planner its robot implies.
pub fn scene_and_planner(name: &str) -> (Scene, GtvpPlanner) {
    let setup = setup(name);
    let planner = setup.gtvp().expect("valid parameters");
    (setup.scene, planner)
}

/// The independent distance and dense samples live in the library (used by
/// `gtvp stress` too), apart from the planner's geometry and certification.
#[allow(unused_imports)]
pub use gtvp::stress::dense::{independent_distance, points_clearance, samples};

/// Smallest distance from the sampled path to any obstacle (an upper bound of the true clearance).
pub fn sampled_clearance(pieces: &[Bezier], obstacles: &[Obstacle], per_piece: usize) -> f64 {
    points_clearance(&samples(pieces, per_piece), obstacles)
}

/// Unit tangent at the start and at the end.
pub fn end_tangents(pieces: &[Bezier]) -> (Vec2, Vec2) {
    let first = pieces.first().expect("a path").derivative().eval(0.0);
    let last = pieces.last().expect("a path").derivative().eval(1.0);
    (first.normalize(), last.normalize())
}

/// The plan's path is certified and the independent check agrees: the sampled
/// clearance is never below the certified bound, which is at least the margin.
pub fn assert_certified_and_checked(plan: &Plan, obstacles: &[Obstacle], what: &str) {
    assert!(plan.is_feasible(), "{what}: refused: {:?}", plan.infeasible);
    let c = plan.certified_clearance;
    assert!(
        c >= plan.margin,
        "{what}: certified clearance {c} below margin {}",
        plan.margin
    );
    let sampled = sampled_clearance(&plan.pieces, obstacles, 64);
    assert!(
        sampled >= c - 1e-9,
        "{what}: sampled clearance {sampled} below the certified bound {c}"
    );
}
