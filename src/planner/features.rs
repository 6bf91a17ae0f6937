//! Step 4, Algorithm 3 (Extract): obstacle feature points E_i, the fuzzy center
//! C (Eq. 5 / Eq. 27) and Judge_Side; plus the passing-side points that Step 5
//! amplifies.
//!
//! Feature points by shape class (Obs_Feature):
//! * polygons (rectangle, triangle, N-gon, the non-convex star and L): their
//!   turning points, the vertices;
//! * circles: the ray construction of Figure 2 / Eq. 34, `circle_rays` rays
//!   through O0 at equal angles over the passing half-plane (4 rays are the
//!   paper's 60 degrees apart), hitting the margin-inflated circle;
//! * irregular polygons: their vertices, reduced by the bounding construction
//!   of Eq. 10 when the curve points are formed.
//!
//! Judge_Side: the path passes on the side of the start-end line opposite C
//! (the geometry of Section 5's proof, where C lies y0 beyond O0 and the curve
//! goes round the far side). For a circle C is its centre, the limit of Eq. 5
//! over evenly spread boundary points (the rays depend on the side, so they
//! cannot define it).
//!
//! What the paper leaves vague, fixed here: the curve must keep a margin, so
//! the points that Step 5 amplifies are those of the margin-inflated obstacle
//! (conservative offset points, see `geometry::offset`) on the passing side,
//! reduced to their hull as seen from that side ("it is not necessary to
//! consider multiple adjacent feature points repeatedly", Section 4, Step 5),
//! and framed by x_left and x_right, which Eq. 7 amplifies too.

use super::params::SidePolicy;
use super::problem::Side;
use crate::geometry::hull::chain;
use crate::geometry::offset::offset_points;
use crate::geometry::{LineFrame, ShapeClass, Vec2, WorldShape};

/// What Algorithm 3 extracts for one blocking obstacle.
#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleFeatures {
    /// x_left and x_right as line parameters.
    pub x_left: f64,
    pub x_right: f64,
    /// O0, midpoint of x_left and x_right (Eq. 4).
    pub center_point: Vec2,
    /// E_i.
    pub feature_points: Vec<Vec2>,
    /// C (Eq. 5).
    pub fuzzy_center: Vec2,
    pub side: Side,
    /// Points of the curve before amplification, ordered along the line from
    /// x_left to x_right, on the passing side.
    pub passing_points: Vec<Vec2>,
}

/// Judge_Side with hysteresis: keep `previous` while C is within the band.
pub fn judge_side(
    line: &LineFrame,
    fuzzy_center: Vec2,
    previous: Option<Side>,
    policy: SidePolicy,
) -> Side {
    match policy {
        SidePolicy::Fixed { side } => side,
        SidePolicy::OppositeFuzzyCenter { hysteresis } => {
            let w = line.side_of(fuzzy_center);
            match previous {
                Some(side) if w.abs() <= hysteresis => side,
                _ if w > 0.0 => Side::Right,
                _ => Side::Left,
            }
        }
    }
}

/// The fuzzy center C of a shape (Eq. 5; the centre for circles).
pub fn fuzzy_center(shape: &WorldShape) -> Vec2 {
    match shape {
        WorldShape::Circle { center, .. } => *center,
        WorldShape::Polygon { vertices, .. } => {
            vertices.iter().sum::<Vec2>() / vertices.len() as f64
        }
    }
}

/// Algorithm 3 for a group of obstacles passed as one: obstacles whose
/// margin regions overlap or leave a gap too narrow for the margin, so the
/// path cannot pass between them. Their feature points are the members'
/// (vertices; the circumscribed points of circles), and the passing points
/// are the hull, seen from the passing side, of all their margin regions'
/// offset points, framed by the group's x_left and x_right. Members that lie
/// wholly on the other side of the line drop out of the hull, as they should:
/// the path does not go round them.
pub fn extract_group(
    line: &LineFrame,
    shapes: &[&WorldShape],
    margin: f64,
    (x_left, x_right): (f64, f64),
    side: Side,
    scratch: &mut Vec<Vec2>,
) -> ObstacleFeatures {
    scratch.clear();
    let mut feature_points = Vec::new();
    for shape in shapes {
        offset_points(shape, margin, scratch);
        match shape {
            WorldShape::Polygon { vertices, .. } => feature_points.extend_from_slice(vertices),
            WorldShape::Circle { center, radius } => {
                feature_points.extend((0..8).map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / 8.0;
                    center + Vec2::new(a.cos(), a.sin()) * *radius
                }));
            }
        }
    }
    let passing = passing_chain(line, scratch, (x_left, x_right), side, false);
    let fuzzy_center = shapes.iter().map(|s| fuzzy_center(s)).sum::<Vec2>() / shapes.len() as f64;
    ObstacleFeatures {
        x_left,
        x_right,
        center_point: line.point_at((x_left + x_right) / 2.0),
        feature_points,
        fuzzy_center,
        side,
        passing_points: passing,
    }
}

/// The passing points of a margin region given by its offset points: the
/// points on the passing side, with x_left and x_right, reduced to their
/// hull as seen from that side (or to the bounding corners of Eq. 10 for
/// irregular obstacles), in world coordinates, ordered along the line.
fn passing_chain(
    line: &LineFrame,
    offset: &[Vec2],
    (x_left, x_right): (f64, f64),
    side: Side,
    irregular: bool,
) -> Vec<Vec2> {
    let sign = side.sign();
    // Line coordinates with w measured towards the passing side.
    let mut pts: Vec<Vec2> = Vec::with_capacity(offset.len() + 2);
    pts.push(Vec2::new(x_left, 0.0));
    pts.push(Vec2::new(x_right, 0.0));
    pts.extend(offset.iter().map(|p| {
        let q = line.to_line(*p);
        Vec2::new(q.x, q.y * sign)
    }));
    pts.retain(|q| q.y >= 0.0);
    let passing: Vec<Vec2> = if irregular {
        // Eq. 10: the bounding corners (min u, 0), (min u, max w), (max u, max w), (max u, 0).
        let (lo, hi) = pts
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
                (a.min(q.x), b.max(q.x))
            });
        let top = pts.iter().fold(0.0f64, |a, q| a.max(q.y));
        vec![
            Vec2::new(lo, 0.0),
            Vec2::new(lo, top),
            Vec2::new(hi, top),
            Vec2::new(hi, 0.0),
        ]
    } else {
        // At equal u the line point goes first on the left and last on the
        // right, so the chain starts at x_left and ends at x_right when the
        // margin region's sides stand straight above them.
        let middle = (x_left + x_right) / 2.0;
        pts.sort_by(|a, b| {
            let by_w = if a.x < middle {
                a.y.total_cmp(&b.y)
            } else {
                b.y.total_cmp(&a.y)
            };
            a.x.total_cmp(&b.x).then(by_w)
        });
        // Upper hull from left to right: right turns only.
        chain(pts.into_iter(), -1.0)
    };
    passing
        .into_iter()
        .map(|q| line.to_world(Vec2::new(q.x, q.y * sign)))
        .collect()
}

/// Algorithm 3 for one obstacle whose margin region meets the line on `[x_left, x_right]`.
pub fn extract(
    line: &LineFrame,
    shape: &WorldShape,
    margin: f64,
    (x_left, x_right): (f64, f64),
    side: Side,
    circle_rays: usize,
    scratch: &mut Vec<Vec2>,
) -> ObstacleFeatures {
    let center_point = line.point_at((x_left + x_right) / 2.0);
    let sign = side.sign();
    let fuzzy_center = fuzzy_center(shape);
    let (feature_points, passing_points) = match shape {
        WorldShape::Circle { center, radius } => {
            let r = radius + margin;
            let f = center_point - center;
            let rays: Vec<Vec2> = (0..circle_rays)
                .rev()
                .map(|i| {
                    let a = std::f64::consts::PI * i as f64 / (circle_rays - 1) as f64;
                    let d = line.axis * a.cos() + line.normal * (sign * a.sin());
                    let b = f.dot(&d);
                    let t = -b + (b * b - (f.norm_squared() - r * r)).max(0.0).sqrt();
                    center_point + d * t
                })
                .collect();
            (rays.clone(), rays)
        }
        WorldShape::Polygon { vertices, class } => {
            scratch.clear();
            offset_points(shape, margin, scratch);
            let irregular = *class == ShapeClass::Irregular;
            let passing = passing_chain(line, scratch, (x_left, x_right), side, irregular);
            (vertices.clone(), passing)
        }
    };
    ObstacleFeatures {
        x_left,
        x_right,
        center_point,
        feature_points,
        fuzzy_center,
        side,
        passing_points,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Pose2, Shape};

    fn line() -> LineFrame {
        LineFrame::new(Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0)).expect("a line")
    }

    #[test]
    fn judge_side_passes_opposite_the_fuzzy_center_and_keeps_a_side_within_the_band() {
        let policy = SidePolicy::OppositeFuzzyCenter { hysteresis: 0.01 };
        let above = Vec2::new(0.5, 0.05);
        let below = Vec2::new(0.5, -0.05);
        assert_eq!(judge_side(&line(), above, None, policy), Side::Right);
        assert_eq!(judge_side(&line(), below, None, policy), Side::Left);
        // Within 10 mm of the line the previous tick's side holds, either way.
        let near = Vec2::new(0.5, 0.005);
        assert_eq!(
            judge_side(&line(), near, Some(Side::Left), policy),
            Side::Left
        );
        assert_eq!(
            judge_side(&line(), near, Some(Side::Right), policy),
            Side::Right
        );
        let fixed = SidePolicy::Fixed { side: Side::Left };
        assert_eq!(
            judge_side(&line(), above, Some(Side::Right), fixed),
            Side::Left
        );
    }

    #[test]
    fn the_fuzzy_center_is_the_vertex_mean_of_eq_5() {
        let square = Shape::rectangle(0.2, 0.2).placed(&Pose2::new(Vec2::new(1.0, 2.0), 0.3));
        let c = fuzzy_center(&square);
        assert!((c - Vec2::new(1.0, 2.0)).norm() < 1e-12, "{c:?}");
    }

    #[test]
    fn circle_features_are_the_rays_of_figure_2_on_the_margin_circle_of_the_passing_side() {
        let disc = Shape::Circle { radius: 0.1 }.placed(&Pose2::new(Vec2::new(0.5, 0.02), 0.0));
        let (margin, rays) = (0.05, 4);
        let interval =
            crate::planner::center::mid(&line(), &disc, margin, crate::planner::MidMethod::Exact)
                .expect("blocks");
        let mut scratch = Vec::new();
        let f = extract(
            &line(),
            &disc,
            margin,
            interval,
            Side::Right,
            rays,
            &mut scratch,
        );
        assert_eq!(f.feature_points.len(), rays);
        for p in &f.feature_points {
            // On the margin circle, and on the right of the line (or on it, at the ends).
            assert!(
                ((p - Vec2::new(0.5, 0.02)).norm() - 0.15).abs() < 1e-9,
                "{p:?}"
            );
            assert!(p.y <= 1e-9, "{p:?} is on the left");
        }
        // O0 is the midpoint of x_left and x_right (Eq. 4).
        assert!((f.center_point.x - (interval.0 + interval.1) / 2.0).abs() < 1e-12);
    }

    #[test]
    fn polygon_passing_points_keep_the_margin_on_the_passing_side() {
        let square = Shape::rectangle(0.2, 0.2).placed(&Pose2::new(Vec2::new(0.5, 0.0), 0.0));
        let margin = 0.05;
        let interval =
            crate::planner::center::mid(&line(), &square, margin, crate::planner::MidMethod::Exact)
                .expect("blocks");
        let mut scratch = Vec::new();
        let f = extract(
            &line(),
            &square,
            margin,
            interval,
            Side::Left,
            4,
            &mut scratch,
        );
        assert!(!f.passing_points.is_empty());
        for p in &f.passing_points {
            let d = crate::geometry::point_shape_distance(*p, &square);
            assert!(d >= margin - 1e-9, "{p:?} is {d} from the square");
            assert!(p.y >= -1e-9, "{p:?} is not on the left");
        }
    }
}
