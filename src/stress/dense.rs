//! The independent check of a path's clearance: dense samples of the curve
//! and brute-force point-to-boundary distances with a winding-number inside
//! test, written apart from the planner's geometry (`geometry::distance`)
//! and certification (`planner::certify`), so that a bug in either shows up
//! as a disagreement instead of being repeated.
//!
//! The sampled minimum is an upper bound of the true clearance; a certified
//! lower bound above it is a certification bug (a silent violation).

use crate::geometry::{Vec2, WorldShape};
use crate::planner::{Bezier, Obstacle};

fn segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f64 {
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

/// Distance from a point to a shape (0 inside).
pub fn independent_distance(p: Vec2, shape: &WorldShape) -> f64 {
    match shape {
        WorldShape::Circle { center, radius } => ((p - center).norm() - radius).max(0.0),
        WorldShape::Polygon { vertices, .. } => {
            if winding_inside(p, vertices) {
                return 0.0;
            }
            (0..vertices.len())
                .map(|i| segment_distance(p, vertices[i], vertices[(i + 1) % vertices.len()]))
                .fold(f64::INFINITY, f64::min)
        }
    }
}

/// `per_piece` evenly spaced parameter samples of every piece, and the end.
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

/// Samples no farther apart along the curve than `spacing` (m): a piece's
/// arc length is at most its control polygon's, so that many samples suffice.
pub fn spaced_samples(pieces: &[Bezier], spacing: f64) -> Vec<Vec2> {
    let mut out = Vec::new();
    for b in pieces {
        let polygon: f64 = b.points.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
        let n = ((polygon / spacing).ceil() as usize).clamp(1, 100_000);
        out.extend((0..n).map(|i| b.eval(i as f64 / n as f64)));
    }
    if let Some(last) = pieces.last() {
        out.push(last.eval(1.0));
    }
    out
}

/// Smallest distance from the points to any obstacle.
pub fn points_clearance(points: &[Vec2], obstacles: &[Obstacle]) -> f64 {
    points
        .iter()
        .flat_map(|p| {
            obstacles
                .iter()
                .map(move |o| independent_distance(*p, &o.shape))
        })
        .fold(f64::INFINITY, f64::min)
}

/// The path's clearance sampled every `spacing` (m) along it: an upper bound
/// of the true clearance, within `spacing / 2` of it.
pub fn dense_clearance(pieces: &[Bezier], obstacles: &[Obstacle], spacing: f64) -> f64 {
    points_clearance(&spaced_samples(pieces, spacing), obstacles)
}
