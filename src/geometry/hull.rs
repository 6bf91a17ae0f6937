//! Convex hulls (Andrew's monotone chain).

use super::{Vec2, cross};

/// Convex hull of `points`, counter-clockwise, without collinear points.
pub fn convex_hull(points: &[Vec2]) -> Vec<Vec2> {
    let mut pts: Vec<Vec2> = points.to_vec();
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let mut lower = chain(pts.iter().copied(), 1.0);
    let mut upper = chain(pts.iter().rev().copied(), 1.0);
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// One monotone chain over points in the order given, keeping left turns when
/// `turn` is 1 and right turns when it is -1.
pub fn chain(points: impl Iterator<Item = Vec2>, turn: f64) -> Vec<Vec2> {
    let mut out: Vec<Vec2> = Vec::new();
    for p in points {
        while out.len() >= 2
            && turn
                * cross(
                    out[out.len() - 1] - out[out.len() - 2],
                    p - out[out.len() - 2],
                )
                <= 0.0
        {
            out.pop();
        }
        out.push(p);
    }
    out
}

/// True when `p` is inside or on the counter-clockwise convex polygon `hull`.
pub fn in_convex(p: Vec2, hull: &[Vec2]) -> bool {
    let n = hull.len();
    (0..n).all(|i| cross(hull[(i + 1) % n] - hull[i], p - hull[i]) >= -1e-9)
}
