//! Step 3, Algorithm 2 (Mid): the center point O0 of an obstacle.
//!
//! x_left is the first point of the segment x_start-x_end "in the obstacle",
//! x_right the last, and O0 their midpoint (Eq. 4). "Global" means the whole
//! path keeps the margin, so "in the obstacle" here means closer than the
//! margin to it: an obstacle blocks when the line passes within the margin,
//! not only when it crosses it. (The paper's pseudo-code also ends with
//! "Output: Bezier_Curve", a misprint for Central_Point.)

use super::problem::MidMethod;
use crate::geometry::{LineFrame, WorldShape, point_shape_distance};

/// x_left and x_right as line parameters u, or `None` when the line keeps the margin.
pub fn mid(
    line: &LineFrame,
    shape: &WorldShape,
    margin: f64,
    method: MidMethod,
) -> Option<(f64, f64)> {
    match method {
        MidMethod::Exact => line.near_interval(shape, margin),
        MidMethod::Stepping { delta } => {
            let inside = |u: f64| point_shape_distance(line.point_at(u), shape) < margin;
            let steps = (line.length / delta).ceil() as usize;
            // Eq. 2: x_left = x_start + n delta, scanning forwards.
            let left = (0..=steps)
                .map(|n| (n as f64 * delta).min(line.length))
                .find(|&u| inside(u))?;
            // Eq. 3: x_right = x_end - n delta, scanning backwards.
            let right = (0..=steps)
                .map(|n| (line.length - n as f64 * delta).max(0.0))
                .find(|&u| inside(u))
                .unwrap_or(left);
            Some((left, right))
        }
    }
}
