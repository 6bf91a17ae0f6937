//! Algorithm 1 (the main function), with certification, bounded repair and
//! state carried between ticks.

use std::collections::HashMap;

use super::amplify::{Group, amplify_groups, control_polygon};
use super::bezier::{BernsteinBasis, Bezier, radius_of_curvature};
use super::bspline::ClampedBSpline;
use super::center::mid;
use super::certify::{ObstacleBound, certify_all};
use super::features::{extract, fuzzy_center, judge_side};
use super::outcome::{
    Continuity, Infeasibility, Metrics, ObstacleReport, Plan, PlanStatus, Repair,
};
use super::problem::{PlannerParams, PlanningProblem, Side};
use crate::geometry::distance::point_segment_distance_squared;
use crate::geometry::{LineFrame, Vec2, WorldShape, point_shape_distance};

/// Samples per piece for length and curvature.
const METRIC_SAMPLES: usize = 9;
/// Of those, every CHANGE_STRIDE-th is kept to compare consecutive plans.
const CHANGE_STRIDE: usize = 2;
/// Per tick, a remembered k relaxes towards the nominal k by this factor.
const SCALE_RELAX: f64 = 1.02;

#[derive(Debug, Clone, Copy)]
struct Memory {
    side: Side,
    scale: f64,
}

/// The GTVP planner. Keeps, between calls to [`GtvpPlanner::plan`], each
/// obstacle's side and scale coefficient (so consecutive plans do not jump)
/// and the previous curve (to report the change).
#[derive(Debug, Clone)]
pub struct GtvpPlanner {
    params: PlannerParams,
    memory: HashMap<String, Memory>,
    previous: Option<Vec<Vec2>>,
    basis: BernsteinBasis,
    scratch: Vec<Vec2>,
}

impl GtvpPlanner {
    pub fn new(params: PlannerParams) -> Result<Self, String> {
        params.validate()?;
        let basis = BernsteinBasis::new(params.order, METRIC_SAMPLES);
        Ok(Self {
            params,
            memory: HashMap::new(),
            previous: None,
            basis,
            scratch: Vec::new(),
        })
    }

    pub fn params(&self) -> &PlannerParams {
        &self.params
    }

    /// Forget the state carried between ticks.
    pub fn reset(&mut self) {
        self.memory.clear();
        self.previous = None;
    }

    /// Plan at one instant: a certified path, or an explicit refusal.
    pub fn plan(&mut self, problem: &PlanningProblem) -> Plan {
        self.plan_with_extra_margin(problem, 0.0)
    }

    /// Plan with the margin raised by `extra` (m) for this call: for a caller
    /// that finds the body it places on a path too close to an obstacle.
    pub fn plan_with_extra_margin(&mut self, problem: &PlanningProblem, extra: f64) -> Plan {
        let mut p = self.params.clone();
        p.margin += extra.max(0.0);
        let Some(line) = LineFrame::new(problem.start, problem.end) else {
            return self.refuse(problem, vec![], "x_start and x_end coincide".into(), 0.0);
        };
        for (point, what) in [(problem.start, "x_start"), (problem.end, "x_end")] {
            let near: Vec<String> = problem
                .obstacles
                .iter()
                .filter(|o| point_shape_distance(point, &o.shape) < p.margin)
                .map(|o| o.name.clone())
                .collect();
            if !near.is_empty() {
                let reason = format!("{what} is within the margin of {}", near.join(", "));
                return self.refuse(problem, near, reason, 0.0);
            }
        }

        // Step 3 (Mid) for every obstacle, and the sides and scales to start from.
        let n = problem.obstacles.len();
        let intervals: Vec<Option<(f64, f64)>> = problem
            .obstacles
            .iter()
            .map(|o| mid(&line, &o.shape, p.margin, p.mid))
            .collect();
        let mut sides: Vec<Side> = Vec::with_capacity(n);
        let mut scales: Vec<f64> = Vec::with_capacity(n);
        for o in &problem.obstacles {
            let memory = self.memory.get(&o.name).copied();
            sides.push(judge_side(
                &line,
                fuzzy_center(&o.shape),
                memory.map(|m| m.side),
                p.side_policy,
            ));
            scales.push(memory.map_or(p.scale, |m| (m.scale / SCALE_RELAX).max(p.scale)));
        }
        let mut flipped = vec![false; n];
        let mut repairs = Vec::new();
        let mut pushes: Vec<(usize, Vec2)> = Vec::new();
        let mut pushed_len = 0;

        for iteration in 0..=p.max_repairs {
            // Steps 4 and 5: features and amplification of the blocking obstacles.
            let mut groups: Vec<Group> = Vec::new();
            for (i, o) in problem.obstacles.iter().enumerate() {
                if let Some(iv) = intervals[i] {
                    let features = extract(
                        &line,
                        &o.shape,
                        p.margin,
                        iv,
                        sides[i],
                        p.circle_rays,
                        &mut self.scratch,
                    );
                    groups.push(Group {
                        obstacle: i,
                        features,
                        requested_scale: scales[i],
                        scale: 0.0,
                        along_scale: 0.0,
                        amplified: vec![],
                    });
                }
            }
            groups.sort_by(|a, b| {
                let ua = line.to_line(a.features.center_point).x;
                let ub = line.to_line(b.features.center_point).x;
                ua.total_cmp(&ub)
            });
            amplify_groups(&line, &mut groups, 0.25 * p.leg);
            let mut polygon = control_polygon(
                problem.start,
                problem.start_direction,
                problem.end,
                problem.end_direction,
                &groups,
                p.leg,
                p.order + 1,
            );
            if polygon.len() == pushed_len {
                for (i, d) in &pushes {
                    polygon[*i] += d;
                }
            } else {
                pushes.clear();
            }

            // Step 6: the curve, as Bezier pieces of degree n.
            let spline = ClampedBSpline::new(p.order, polygon);
            let pieces = spline.to_bezier_pieces();
            let bounds: Vec<ObstacleBound> = certify_all(
                &pieces,
                problem.obstacles.iter().map(|o| &o.shape),
                p.tolerance,
                p.margin,
            );
            let violators: Vec<usize> = (0..n).filter(|&i| bounds[i].lower < p.margin).collect();
            let clearance = bounds.iter().map(|b| b.lower).fold(f64::INFINITY, f64::min);

            if violators.is_empty() {
                for g in &groups {
                    let name = &problem.obstacles[g.obstacle].name;
                    self.memory.insert(
                        name.clone(),
                        Memory {
                            side: sides[g.obstacle],
                            scale: scales[g.obstacle],
                        },
                    );
                }
                let status = if iteration == 0 {
                    PlanStatus::Certified
                } else {
                    PlanStatus::Repaired
                };
                let reports = reports(problem, &line, &intervals, &groups, &bounds, &sides);
                let mut plan =
                    self.finish(status, pieces, spline.control, reports, repairs, clearance);
                plan.margin = p.margin;
                return plan;
            }
            if iteration == p.max_repairs {
                let blocking: Vec<String> = violators
                    .iter()
                    .map(|&i| problem.obstacles[i].name.clone())
                    .collect();
                let reason = format!(
                    "clearance {:.1} mm is below the margin {:.1} mm after {} repairs",
                    clearance * 1e3,
                    p.margin * 1e3,
                    p.max_repairs
                );
                return self.refuse(problem, blocking, reason, clearance);
            }

            // Repair: raise k, then flip the side, then push control points.
            for &i in &violators {
                let name = problem.obstacles[i].name.clone();
                if intervals[i].is_some() && scales[i] < p.max_scale {
                    scales[i] = (scales[i] * p.scale_step).min(p.max_scale);
                    repairs.push(Repair::RaiseScale {
                        obstacle: name,
                        scale: scales[i],
                    });
                } else if intervals[i].is_some() && !flipped[i] {
                    flipped[i] = true;
                    sides[i] = sides[i].opposite();
                    scales[i] = p.scale;
                    repairs.push(Repair::FlipSide {
                        obstacle: name,
                        side: sides[i],
                    });
                } else {
                    let moved = push_away(
                        &spline,
                        &bounds[i],
                        &problem.obstacles[i].shape,
                        p.margin,
                        &mut pushes,
                    );
                    pushed_len = spline.control.len();
                    repairs.push(Repair::PushControlPoints {
                        obstacle: name,
                        points: moved,
                        distance: p.margin - bounds[i].lower,
                    });
                }
            }
        }
        unreachable!("the repair loop returns on its last iteration")
    }

    fn finish(
        &mut self,
        status: PlanStatus,
        pieces: Vec<Bezier>,
        control_polygon: Vec<Vec2>,
        obstacles: Vec<ObstacleReport>,
        repairs: Vec<Repair>,
        certified_clearance: f64,
    ) -> Plan {
        let (mut pts, mut d1, mut d2) = (Vec::new(), Vec::new(), Vec::new());
        let mut samples: Vec<Vec2> = Vec::with_capacity(pieces.len() * METRIC_SAMPLES);
        let mut length = 0.0;
        let mut min_radius = f64::INFINITY;
        let mut continuity = Continuity::G2;
        let mut last: Option<(Vec2, Vec2, Vec2)> = None;
        for piece in &pieces {
            self.basis.sample(piece, &mut pts, &mut d1, &mut d2);
            length += pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum::<f64>();
            for (a, b) in d1.iter().zip(&d2) {
                min_radius = min_radius.min(radius_of_curvature(*a, *b));
            }
            if let Some((p_end, t_end, a_end)) = last {
                continuity = continuity.min(joint_continuity(
                    (p_end, t_end, a_end),
                    (pts[0], d1[0], d2[0]),
                    length,
                ));
            }
            let k = pts.len() - 1;
            last = Some((pts[k], d1[k], d2[k]));
            let skip = usize::from(!samples.is_empty()) * CHANGE_STRIDE;
            samples.extend(pts.iter().skip(skip).step_by(CHANGE_STRIDE));
        }
        let change_from_previous = self
            .previous
            .as_ref()
            .map(|prev| curve_distance(&samples, prev));
        self.previous = Some(samples);
        Plan {
            status,
            margin: self.params.margin,
            pieces,
            control_polygon,
            obstacles,
            repairs,
            metrics: Metrics {
                length,
                certified_clearance,
                min_radius,
                continuity,
                change_from_previous,
            },
            infeasible: None,
        }
    }

    fn refuse(
        &mut self,
        problem: &PlanningProblem,
        blocking: Vec<String>,
        reason: String,
        clearance: f64,
    ) -> Plan {
        let obstacles = problem
            .obstacles
            .iter()
            .map(|o| bare_report(&o.name, &o.shape, f64::NAN))
            .collect();
        Plan {
            status: PlanStatus::Infeasible,
            margin: self.params.margin,
            pieces: vec![],
            control_polygon: vec![],
            obstacles,
            repairs: vec![],
            metrics: Metrics {
                length: 0.0,
                certified_clearance: clearance,
                min_radius: 0.0,
                continuity: Continuity::G0,
                change_from_previous: None,
            },
            infeasible: Some(Infeasibility { blocking, reason }),
        }
    }
}

impl PartialOrd for Continuity {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Continuity {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        (*self as u8).cmp(&(*other as u8))
    }
}

/// G0/G1/G2 at a joint from position, tangent and second derivative on each side.
fn joint_continuity(a: (Vec2, Vec2, Vec2), b: (Vec2, Vec2, Vec2), scale: f64) -> Continuity {
    let tol = 1e-9 * scale.max(1.0);
    if (a.0 - b.0).norm() > tol {
        return Continuity::G0;
    }
    let (ta, tb) = (a.1.normalize(), b.1.normalize());
    if crate::geometry::cross(ta, tb).abs() > 1e-7 || ta.dot(&tb) < 0.0 {
        return Continuity::G0;
    }
    let curvature = |d1: Vec2, d2: Vec2| crate::geometry::cross(d1, d2) / d1.norm().powi(3);
    let (ka, kb) = (curvature(a.1, a.2), curvature(b.1, b.2));
    if (ka - kb).abs() > 1e-6 * (1.0 + ka.abs().max(kb.abs())) {
        return Continuity::G1;
    }
    Continuity::G2
}

/// Largest distance from either sampled curve to the other, as polylines.
pub fn curve_distance(a: &[Vec2], b: &[Vec2]) -> f64 {
    one_sided(a, b).max(one_sided(b, a))
}

fn one_sided(a: &[Vec2], b: &[Vec2]) -> f64 {
    if b.len() < 2 {
        return a.iter().map(|p| (p - b[0]).norm()).fold(0.0, f64::max);
    }
    let segments = b.len() - 1;
    let seg = |p: Vec2, k: usize| point_segment_distance_squared(p, b[k], b[k + 1]);
    // Pass 1: consecutive points of `a` have nearby closest segments on `b`;
    // walking from the previous one while the distance falls gives each
    // point an upper bound (a distance to a real segment) and a start.
    let mut j = 0usize;
    let mut bounds: Vec<(f64, usize)> = Vec::with_capacity(a.len());
    for p in a {
        let mut best = seg(*p, j);
        loop {
            let forward = (j + 1 < segments).then(|| seg(*p, j + 1));
            let backward = (j > 0).then(|| seg(*p, j - 1));
            match (forward, backward) {
                (Some(f), _) if f < best => {
                    best = f;
                    j += 1;
                }
                (_, Some(bk)) if bk < best => {
                    best = bk;
                    j -= 1;
                }
                _ => break,
            }
        }
        bounds.push((best, j));
    }
    // Pass 2, exact: points by falling bound; a point whose bound is below
    // the largest exact distance so far cannot raise it (nor can any later
    // one), and a point's scan of all segments, outwards from its start,
    // stops as soon as one is nearer than that largest distance.
    let mut order: Vec<usize> = (0..a.len()).collect();
    order.sort_unstable_by(|&x, &y| bounds[y].0.total_cmp(&bounds[x].0));
    let mut worst = 0.0f64;
    for i in order {
        let (mut best, start) = bounds[i];
        if best <= worst {
            break;
        }
        let reach = start.max(segments - 1 - start);
        'scan: for offset in 1..=reach {
            for k in [start.checked_add(offset), start.checked_sub(offset)] {
                let Some(k) = k.filter(|&k| k < segments) else {
                    continue;
                };
                best = best.min(seg(a[i], k));
                if best <= worst {
                    break 'scan;
                }
            }
        }
        worst = worst.max(best);
    }
    worst.sqrt()
}

/// Move the control points that shape the closest approach away from the
/// obstacle, by the deficit plus 5 % (first order: the curve point moves by
/// sum N_i d_i = deficit). The first two and last two points stay, keeping
/// x_start, x_end and the tangent directions.
fn push_away(
    spline: &ClampedBSpline,
    bound: &ObstacleBound,
    shape: &WorldShape,
    margin: f64,
    pushes: &mut Vec<(usize, Vec2)>,
) -> usize {
    let w = bound.witness;
    let q = closest_point(w.point, shape);
    let mut dir = w.point - q;
    if dir.norm() < 1e-12 {
        dir = w.point - shape.bounding_circle().0;
    }
    let dir = if dir.norm() > 0.0 {
        dir.normalize()
    } else {
        Vec2::new(0.0, 1.0)
    };
    let deficit = (margin - bound.lower) * 1.05 + 1e-4;
    let mut basis = Vec::new();
    let first = spline.basis_on_piece(w.piece, w.s, &mut basis);
    let last = spline.control.len() - 1;
    let movable = |i: usize| i >= 2 && i + 2 <= last;
    let sum: f64 = basis
        .iter()
        .enumerate()
        .filter(|(j, _)| movable(first + j))
        .map(|(_, b)| b * b)
        .sum();
    if sum <= 0.0 {
        return 0;
    }
    let mut moved = 0;
    for (j, b) in basis.iter().enumerate() {
        if movable(first + j) && *b > 1e-9 {
            pushes.push((first + j, dir * (deficit * b / sum)));
            moved += 1;
        }
    }
    moved
}

/// The point of `shape` closest to `p` (p itself when inside).
pub fn closest_point(p: Vec2, shape: &WorldShape) -> Vec2 {
    match shape {
        WorldShape::Circle { center, radius } => {
            let d = p - center;
            let n = d.norm();
            if n <= *radius {
                p
            } else {
                center + d * (radius / n)
            }
        }
        WorldShape::Polygon { vertices, .. } => {
            if shape.contains(p) {
                return p;
            }
            let m = vertices.len();
            let mut best = (f64::INFINITY, p);
            for i in 0..m {
                let (a, b) = (vertices[i], vertices[(i + 1) % m]);
                let ab = b - a;
                let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
                let c = a + ab * t;
                let d = (c - p).norm();
                if d < best.0 {
                    best = (d, c);
                }
            }
            best.1
        }
    }
}

fn bare_report(name: &str, shape: &WorldShape, clearance: f64) -> ObstacleReport {
    ObstacleReport {
        name: name.to_string(),
        class: shape.class(),
        blocking: false,
        x_left: None,
        x_right: None,
        center_point: None,
        feature_points: vec![],
        fuzzy_center: fuzzy_center(shape),
        side: None,
        scale: None,
        amplified_points: vec![],
        clearance,
    }
}

fn reports(
    problem: &PlanningProblem,
    line: &LineFrame,
    intervals: &[Option<(f64, f64)>],
    groups: &[Group],
    bounds: &[ObstacleBound],
    sides: &[Side],
) -> Vec<ObstacleReport> {
    problem
        .obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let mut r = bare_report(&o.name, &o.shape, bounds[i].lower);
            if let (Some((a, b)), Some(g)) = (intervals[i], groups.iter().find(|g| g.obstacle == i))
            {
                r.blocking = true;
                r.x_left = Some(line.point_at(a));
                r.x_right = Some(line.point_at(b));
                r.center_point = Some(g.features.center_point);
                r.feature_points = g.features.feature_points.clone();
                r.fuzzy_center = g.features.fuzzy_center;
                r.side = Some(sides[i]);
                r.scale = Some(g.scale);
                r.amplified_points = g.amplified.clone();
            }
            r
        })
        .collect()
}
