//! Shared helpers for the integration tests, including an independent check of
//! clearance: brute-force point-to-boundary distances with a winding-number
//! inside test, written separately from the library's geometry.
#![allow(dead_code)]

use gtvp::geometry::{Vec2, WorldShape};
use gtvp::planner::{Bezier, GtvpPlanner, Obstacle, Plan};
use gtvp::robot::SnakeModel;
use gtvp::scene::Scene;

/// The scene with the planner its robot implies.
pub fn scene_and_planner(name: &str) -> (Scene, GtvpPlanner) {
    let scene = Scene::load(name).unwrap_or_else(|e| panic!("{e}"));
    let robot = SnakeModel::load(&scene.robot_urdf).unwrap_or_else(|e| panic!("{e}"));
    let params = scene.planner_params_for(&robot);
    (scene, GtvpPlanner::new(params).expect("valid parameters"))
}

fn seg_dist(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let l2 = dx * dx + dy * dy;
    let t = if l2 == 0.0 {
        0.0
    } else {
        (((p.x - a.x) * dx + (p.y - a.y) * dy) / l2).clamp(0.0, 1.0)
    };
    ((a.x + t * dx - p.x).powi(2) + (a.y + t * dy - p.y).powi(2)).sqrt()
}

fn winding_inside(p: Vec2, v: &[Vec2]) -> bool {
    let mut wn = 0i32;
    for i in 0..v.len() {
        let (a, b) = (v[i], v[(i + 1) % v.len()]);
        let side = (b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y);
        if a.y <= p.y {
            if b.y > p.y && side > 0.0 {
                wn += 1;
            }
        } else if b.y <= p.y && side < 0.0 {
            wn -= 1;
        }
    }
    wn != 0
}

/// Independent distance from a point to a shape (0 inside).
pub fn independent_distance(p: Vec2, shape: &WorldShape) -> f64 {
    match shape {
        WorldShape::Circle { center, radius } => ((p - center).norm() - radius).max(0.0),
        WorldShape::Polygon { vertices, .. } => {
            if winding_inside(p, vertices) {
                return 0.0;
            }
            (0..vertices.len())
                .map(|i| seg_dist(p, vertices[i], vertices[(i + 1) % vertices.len()]))
                .fold(f64::INFINITY, f64::min)
        }
    }
}

/// Dense samples of a piecewise Bezier path.
pub fn samples(pieces: &[Bezier], per_piece: usize) -> Vec<Vec2> {
    let mut out = Vec::with_capacity(pieces.len() * per_piece + 1);
    for b in pieces {
        for i in 0..per_piece {
            out.push(b.eval(i as f64 / per_piece as f64));
        }
    }
    if let Some(last) = pieces.last() {
        out.push(last.eval(1.0));
    }
    out
}

/// Smallest distance from the sampled path to any obstacle (an upper bound of the true clearance).
pub fn sampled_clearance(pieces: &[Bezier], obstacles: &[Obstacle], per_piece: usize) -> f64 {
    samples(pieces, per_piece)
        .iter()
        .flat_map(|p| {
            obstacles
                .iter()
                .map(move |o| independent_distance(*p, &o.shape))
        })
        .fold(f64::INFINITY, f64::min)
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
    let c = plan.metrics.certified_clearance;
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
