//! Step 3, Algorithm 2 (Mid): the center point O0 of an obstacle.
//!
//! x_left is the first point of the segment x_start-x_end "in the obstacle",
//! x_right the last, and O0 their midpoint (Eq. 4). "Global" means the whole
//! path keeps the margin, so "in the obstacle" here means closer than the
//! margin to it: an obstacle blocks when the line passes within the margin,
//! not only when it crosses it. (The paper's pseudo-code also ends with
//! "Output: Bezier_Curve", a misprint for Central_Point.)

use super::params::MidMethod;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Pose2, Shape, Vec2};

    fn line() -> LineFrame {
        LineFrame::new(Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0)).expect("a line")
    }

    fn disc(x: f64, y: f64, r: f64) -> WorldShape {
        Shape::Circle { radius: r }.placed(&Pose2::new(Vec2::new(x, y), 0.0))
    }

    #[test]
    fn a_disc_on_the_line_blocks_from_x_left_to_x_right() {
        // Radius 0.1 plus margin 0.05 meets the line on 0.5 +- 0.15.
        let (l, r) = mid(&line(), &disc(0.5, 0.0, 0.1), 0.05, MidMethod::Exact).expect("blocks");
        assert!(
            (l - 0.35).abs() < 1e-9 && (r - 0.65).abs() < 1e-9,
            "{l} {r}"
        );
    }

    #[test]
    fn a_disc_beside_the_line_blocks_only_within_the_margin() {
        // Centre 0.12 from the line, surface 0.02: blocks with margin 0.05 (the region
        // reaches 0.15 from the centre), not with 0.01.
        let shape = disc(0.5, 0.12, 0.1);
        let (l, r) = mid(&line(), &shape, 0.05, MidMethod::Exact).expect("within the margin");
        let half = (0.15f64.powi(2) - 0.12f64.powi(2)).sqrt();
        assert!((l - (0.5 - half)).abs() < 1e-9 && (r - (0.5 + half)).abs() < 1e-9);
        assert_eq!(mid(&line(), &shape, 0.01, MidMethod::Exact), None);
    }

    #[test]
    fn the_papers_stepping_lands_within_one_step_inside_the_exact_interval() {
        let shape = disc(0.3, 0.05, 0.08);
        let delta = 0.01;
        let exact = mid(&line(), &shape, 0.03, MidMethod::Exact).expect("blocks");
        let stepped = mid(&line(), &shape, 0.03, MidMethod::Stepping { delta }).expect("blocks");
        // Eq. 2 scans forwards, Eq. 3 backwards: both stop at the first step inside.
        assert!(stepped.0 >= exact.0 && stepped.0 - exact.0 <= delta + 1e-12);
        assert!(stepped.1 <= exact.1 && exact.1 - stepped.1 <= delta + 1e-12);
    }
}
