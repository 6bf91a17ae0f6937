//! Step 5 (Amplify): the feature points of the curve, P_i^0.
//!
//! * Each blocking obstacle's passing points are mapped by the homothety about
//!   its O0 with scale k: K = O0 + k (E - O0). The paper prints Eq. 6 (and
//!   Eq. 28) as K = k E - O0, a misprint: Eq. 7's segment ratios
//!   (|P O0| = k |E O0|) define the homothety used here.
//! * The start and end rays of Eq. 9 / Figure 3: the second point lies on the
//!   ray from x_start along d_start, the penultimate on the ray from x_end
//!   against d_end, so the curve leaves and arrives along the given directions
//!   whatever the order. Where Eq. 9 intersects that ray with the amplified
//!   boundary, we take the point halfway to the first amplified point's
//!   projection on the ray: an intersection may not exist (the ray can miss the
//!   amplified obstacle) and halfway leaves the curve room to turn.
//! * Multi-obstacle (Section 4): groups are chained in the order of their O0
//!   along the line. A homothety about O0 also stretches along the line, which
//!   for an obstacle near x_start (the L at t = 100 s) would throw points
//!   behind the start. So the component along the line is scaled by k capped
//!   to keep the group within the room between its neighbours' O0 (never
//!   below 1), while the component across the line keeps the full k. Where
//!   there is room (the cap does not bite) this is exactly Eq. 7's homothety.
//! * Legs longer than `leg` are subdivided: a B-spline follows a densely and
//!   evenly spaced polygon closely, so each feature shapes the curve locally
//!   (with a few widely spaced points a narrow feature such as a star tip is
//!   averaged away).

use super::features::ObstacleFeatures;
use super::problem::Side;
use crate::geometry::hull::chain;
use crate::geometry::{LineFrame, Vec2};

/// The homothety with its component along the line scaled by `along` instead of `k`.
#[inline]
pub fn capped_homothety(p: Vec2, center: Vec2, k: f64, along: f64, line: &LineFrame) -> Vec2 {
    let d = p - center;
    let u = d.dot(&line.axis);
    let w = d.dot(&line.normal);
    center + line.axis * (u * along) + line.normal * (w * k)
}

/// One blocking obstacle's contribution to the control polygon.
#[derive(Debug, Clone)]
pub struct Group {
    /// Index of the obstacle, or group of obstacles, this contributes for.
    pub unit: usize,
    pub features: ObstacleFeatures,
    /// The k asked for (state and repairs).
    pub requested_scale: f64,
    /// k, applied across the line.
    pub scale: f64,
    /// The k applied along the line: `scale` capped by the room (equal to it when there is room).
    pub along_scale: f64,
    /// K: the amplified passing points.
    pub amplified: Vec<Vec2>,
}

/// Amplify every group (sorted by O0 along the line) within its room.
pub fn amplify_groups(line: &LineFrame, groups: &mut [Group], gap: f64) {
    let centers: Vec<f64> = groups
        .iter()
        .map(|g| line.to_line(g.features.center_point).x)
        .collect();
    for (i, g) in groups.iter_mut().enumerate() {
        let o = centers[i];
        let lo = if i > 0 {
            (centers[i - 1] + o) / 2.0
        } else {
            gap
        };
        let hi = if i + 1 < centers.len() {
            (centers[i + 1] + o) / 2.0
        } else {
            line.length - gap
        };
        let (umin, umax) = g
            .features
            .passing_points
            .iter()
            .map(|p| line.to_line(*p).x)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), u| {
                (a.min(u), b.max(u))
            });
        let mut k = g.requested_scale;
        if umin < o {
            k = k.min((o - lo) / (o - umin));
        }
        if umax > o {
            k = k.min((hi - o) / (umax - o));
        }
        g.scale = g.requested_scale;
        g.along_scale = k.max(1.0).min(g.scale);
        let c = g.features.center_point;
        g.amplified = g
            .features
            .passing_points
            .iter()
            .map(|p| capped_homothety(*p, c, g.scale, g.along_scale, line))
            .collect();
    }
}

/// Consecutive groups (sorted along the line) passed on the same side are
/// bridged: their amplified points are replaced by the hull of them all as
/// seen from that side, so the path stays out there instead of returning to
/// the line between them (each group's chain starts and ends on the line).
/// `side_of(unit)` is the side of a group's unit.
pub fn bridge_same_side(line: &LineFrame, groups: &mut [Group], side_of: impl Fn(usize) -> Side) {
    let mut start = 0;
    while start < groups.len() {
        let side = side_of(groups[start].unit);
        let end = (start..groups.len())
            .find(|&j| side_of(groups[j].unit) != side)
            .unwrap_or(groups.len());
        if end - start > 1 {
            let sign = side.sign();
            let mut pts: Vec<Vec2> = groups[start..end]
                .iter()
                .flat_map(|g| g.amplified.iter())
                .map(|p| {
                    let q = line.to_line(*p);
                    Vec2::new(q.x, q.y * sign)
                })
                .collect();
            pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
            let hull: Vec<Vec2> = chain(pts.into_iter(), -1.0)
                .into_iter()
                .map(|q| line.to_world(Vec2::new(q.x, q.y * sign)))
                .collect();
            groups[start].amplified = hull;
            for g in &mut groups[start + 1..end] {
                g.amplified.clear();
            }
        }
        start = end;
    }
}

/// Subdivisions of one leg at most, whatever its length: work and memory per
/// plan stay bounded on any coordinates (legs are then longer than `leg`).
pub const MAX_LEG_POINTS: usize = 2048;

/// The control polygon P_1^0 .. P_N^0: x_start, the start-ray point, every
/// group's K, the end-ray point, x_end; densified to legs of at most `leg` and
/// to at least `min_points` points.
pub fn control_polygon(
    start: Vec2,
    start_direction: Vec2,
    end: Vec2,
    end_direction: Vec2,
    groups: &[Group],
    leg: f64,
    min_points: usize,
) -> Vec<Vec2> {
    let inner: Vec<Vec2> = groups
        .iter()
        .flat_map(|g| g.amplified.iter().copied())
        .collect();
    let length = (end - start).norm();
    let (a, b) = match (inner.first(), inner.last()) {
        (Some(first), Some(last)) => (
            0.5 * (first - start).dot(&start_direction).max(0.0),
            0.5 * (end - last).dot(&end_direction).max(0.0),
        ),
        _ => (length / 3.0, length / 3.0),
    };
    // A vanishing first leg would pin the curve's turn onto x_start.
    let floor = 0.05 * leg.min(length);
    let mut coarse = Vec::with_capacity(inner.len() + 4);
    coarse.push(start);
    coarse.push(start + start_direction * a.max(floor));
    coarse.extend(inner);
    coarse.push(end - end_direction * b.max(floor));
    coarse.push(end);

    let mut out = Vec::with_capacity(coarse.len() * 2);
    out.push(coarse[0]);
    for w in coarse.windows(2) {
        let pieces = ((w[1] - w[0]).norm() / leg)
            .ceil()
            .clamp(1.0, MAX_LEG_POINTS as f64) as usize;
        for i in 1..=pieces {
            out.push(w[0] + (w[1] - w[0]) * (i as f64 / pieces as f64));
        }
    }
    pad_to(&mut out, min_points);
    out
}

/// Split the longest leg in two until the polygon has `min_points` points
/// (a clamped B-spline of degree n needs n + 1).
pub fn pad_to(out: &mut Vec<Vec2>, min_points: usize) {
    while out.len() < min_points && out.len() >= 2 {
        let (i, _) = out
            .windows(2)
            .enumerate()
            .map(|(i, w)| (i, (w[1] - w[0]).norm()))
            .fold((0, -1.0), |best, x| if x.1 > best.1 { x } else { best });
        let mid = (out[i] + out[i + 1]) / 2.0;
        out.insert(i + 1, mid);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line() -> LineFrame {
        LineFrame::new(Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0)).expect("a line")
    }

    #[test]
    fn the_homothety_of_eq_7_when_along_equals_k() {
        // K = O0 + k (E - O0): the misprinted Eq. 6 (k E - O0) would give (0.9, 0.3).
        let (center, e) = (Vec2::new(0.5, 0.0), Vec2::new(0.7, 0.2));
        let k = capped_homothety(e, center, 1.5, 1.5, &line());
        assert!((k - Vec2::new(0.8, 0.3)).norm() < 1e-12, "{k:?}");
        // Capped along the line, full across it.
        let capped = capped_homothety(e, center, 1.5, 1.0, &line());
        assert!((capped - Vec2::new(0.7, 0.3)).norm() < 1e-12, "{capped:?}");
    }

    #[test]
    fn the_control_polygon_leaves_and_arrives_along_the_directions_with_short_legs() {
        let (start, end) = (Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0));
        let d_start = Vec2::new(0.0, 1.0);
        let d_end = Vec2::new(1.0, 0.0);
        let leg = 0.1;
        let p = control_polygon(start, d_start, end, d_end, &[], leg, 6);
        assert_eq!(p.first(), Some(&start));
        assert_eq!(p.last(), Some(&end));
        // The second point on the start ray, the penultimate on the end ray.
        let second = p[1] - start;
        assert!(second.x.abs() < 1e-12 && second.y > 0.0, "{second:?}");
        let before_end = end - p[p.len() - 2];
        assert!(
            before_end.y.abs() < 1e-12 && before_end.x > 0.0,
            "{before_end:?}"
        );
        assert!(p.windows(2).all(|w| (w[1] - w[0]).norm() <= leg + 1e-12));
    }

    #[test]
    fn padding_splits_the_longest_leg_until_there_are_enough_points() {
        let mut p = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(0.1, 0.0),
            Vec2::new(1.0, 0.0),
        ];
        pad_to(&mut p, 5);
        // 0.9 is split at 0.55, then the first of the two 0.45 legs at 0.325.
        let x: Vec<f64> = p.iter().map(|q| q.x).collect();
        let want = [0.0, 0.1, 0.325, 0.55, 1.0];
        assert!(
            x.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-12),
            "{x:?}"
        );
        assert!(p.windows(2).all(|w| w[1].x > w[0].x));
    }
}
