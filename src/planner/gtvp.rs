//! Algorithm 1 (the main function) as its stages, with certification,
//! bounded repair, the search over sides, the guided fallback and the state
//! carried between ticks.
//!
//! `GtvpPlanner::plan_stages` reads as the list of stages:
//! 1. the problem's own faults (`validity::problem_fault`): refuse at once;
//! 2. Step 3 (Mid) for every obstacle;
//! 3. Steps 4-7 on every blocking obstacle alone, with the remembered sides
//!    (Judge_Side with memory), repaired by raising k, flipping a side and
//!    pushing control points: the paper's construction, and the fast path.
//!    An obstacle that has just begun to block the line is also tried left
//!    out (taken when the curve without it certifies as it is and is at most
//!    10 % longer), and the candidate closer to the previous plan is taken:
//!    with tilted start and end directions the curve need not follow the
//!    line, and Mid's verdict on the line alone made it jump onto the line
//!    the tick the obstacle's margin region touched it;
//! 4. if that does not certify: the **side search**. Obstacles that cannot
//!    be passed between (margin regions that overlap or leave a gap narrower
//!    than twice the margin) become one group with one side; then every side
//!    assignment of the groups is tried (at most 2^[`MAX_SEARCH_UNITS`];
//!    with more groups, those nearest the offending obstacles), skipping a
//!    side whose passing points leave the bounds. Among the certified
//!    candidates the one closest to the previous plan wins (temporal
//!    consistency, in steps of 10 mm), then the shortest;
//! 5. if none certifies: the **guided fallback**. A sampling search (RRT,
//!    every edge exact) finds a corridor with a little more than the margin,
//!    shortcut (the last guided corridor is kept while it stays free, so
//!    consecutive guided plans go round the obstacles the same way); its
//!    waypoints become the control polygon of the same clamped
//!    B-spline, with the same start and end rays and the same certification,
//!    dense near the corners so the curve stays within the slack of the
//!    corridor. `Infeasible` only when that search fails within its budget.
//!
//! Every returned path is certified against the margin over the whole curve
//! and stays inside the bounds (its control points do), the rule every
//! planner is judged by.

use std::collections::HashMap;

use rand::SeedableRng;
use rand::rngs::StdRng;

use super::amplify::{
    Group, MAX_LEG_POINTS, amplify_groups, bridge_same_side, control_polygon, pad_to,
};
use super::baseline::{BaselineParams, corridor};
use super::bezier::{BernsteinBasis, Bezier};
use super::bspline::ClampedBSpline;
use super::center::mid;
use super::certify::{ObstacleBound, certify_all};
use super::features::{ObstacleFeatures, extract, extract_group, fuzzy_center, judge_side};
use super::interface::PathPlanner;
use super::kind::PlannerKind;
use super::outcome::{Infeasibility, ObstacleReport, Plan, PlanMethod, PlanStatus, Repair};
use super::params::{ParamError, PlannerParams};
use super::problem::{PlanningProblem, Side};
use super::validity::{Checker, problem_fault};
use crate::geometry::{LineFrame, Vec2, WorldShape, closest_point, curve_distance, shape_distance};

/// Samples per piece for a candidate's length and its change from the previous plan.
const METRIC_SAMPLES: usize = super::measure::SAMPLES;
/// Of those, every CHANGE_STRIDE-th is kept to compare consecutive plans.
const CHANGE_STRIDE: usize = 2;
/// Per tick, a remembered k relaxes towards the nominal k by this factor.
const SCALE_RELAX: f64 = 1.02;
/// Groups whose sides the search varies at most (the others keep theirs).
pub const MAX_SEARCH_UNITS: usize = 5;
/// Candidates of the side search whose change from the previous plan differs
/// by less than this (m) count as equally consistent; the shorter wins.
const CHANGE_QUANTUM: f64 = 0.01;
/// A curve that leaves out an obstacle that has just begun to block the line
/// is taken only while it is at most this many times as long as the one that
/// passes it: the consistency it buys is for a curve that keeps clear of the
/// newcomer where it was, not for a detour. Written against curves pushed off
/// the newcomer, which wound round it (stress_l_shapes_2_413: 20-50 % longer,
/// then a 265 mm jump with the body deployed against the obstacle); it also
/// decides stress_blocked_2417_288 with the curve unrepaired (19.2 mm with
/// it, 0.1 mm at the end of the run without).
const LEFT_OUT_STRETCH: f64 = 1.1;
/// Repairs (raising k, pushing points) per side assignment in the search.
const SEARCH_REPAIRS: usize = 4;
/// The guided corridor searches: extra clearance (m) over the margin, which
/// the smoothed curve may stray from the corridor by, and the search's sample
/// budget. Roomy first (a comfortable path), then tight (a narrow passage).
const GUIDED_SEARCHES: [(f64, usize); 3] = [(0.02, 1000), (0.002, 2000), (0.0002, 4000)];
/// Refinements of the corner spacing per corridor.
const GUIDED_REFINEMENTS: usize = 3;
/// Lengths tried for the start and end rays of the guided curve (m).
const GUIDED_RAYS: [f64; 6] = [0.15, 0.08, 0.04, 0.02, 0.008, 0.002];
/// Seed of the guided search's generator (reset with the planner).
const GUIDED_SEED: u64 = 0x6755_4944;

#[derive(Debug, Clone, Copy)]
struct Memory {
    side: Side,
    scale: f64,
}

/// What gets one side: a blocking obstacle alone, or a group of obstacles
/// that cannot be passed between. `interval` is x_left..x_right of the
/// group's margin region on the line (the union of its members').
#[derive(Debug, Clone, PartialEq)]
struct Unit {
    members: Vec<usize>,
    interval: (f64, f64),
}

/// One certified construction, before it is adopted.
#[derive(Debug, Clone)]
struct Candidate {
    status: PlanStatus,
    pieces: Vec<Bezier>,
    control: Vec<Vec2>,
    reports: Vec<ObstacleReport>,
    repairs: Vec<Repair>,
    clearance: f64,
    /// (obstacle, side, scale) to remember.
    remember: Vec<(usize, Side, f64)>,
    /// Names of the obstacles passed as one group (groups of two or more).
    groups: Vec<Vec<String>>,
}

/// Why a construction did not certify.
#[derive(Debug, Clone)]
struct Shortfall {
    /// Obstacles below the margin.
    violators: Vec<usize>,
    clearance: f64,
}

/// What the repairs of one construction have changed so far: each unit's
/// side and k, which units were flipped, the control points pushed (valid
/// while the polygon keeps `pushed_len` points), and the repairs in order.
struct RepairState {
    sides: Vec<Side>,
    scales: Vec<f64>,
    flipped: Vec<bool>,
    pushes: Vec<(usize, Vec2)>,
    pushed_len: usize,
    repairs: Vec<Repair>,
}

impl RepairState {
    fn new(sides: Vec<Side>, scales: Vec<f64>) -> Self {
        Self {
            flipped: vec![false; sides.len()],
            sides,
            scales,
            pushes: Vec::new(),
            pushed_len: 0,
            repairs: Vec::new(),
        }
    }

    /// One repair per offending unit (raise k, else flip with `flip`), and
    /// a push of the control points for an offender in no unit.
    fn repair(
        &mut self,
        stage: &Stage<'_>,
        unit_of: &[Option<usize>],
        violators: &[usize],
        (spline, bounds): (&ClampedBSpline, &[ObstacleBound]),
        flip: bool,
    ) {
        let (problem, p) = (stage.problem, stage.params);
        if spline.control.len() != self.pushed_len {
            self.pushes.clear();
        }
        let mut repaired = vec![false; self.sides.len()];
        for &i in violators {
            let name = problem.obstacles[i].name.clone();
            match unit_of[i] {
                Some(u) if repaired[u] => {}
                Some(u) if self.scales[u] < p.max_scale => {
                    repaired[u] = true;
                    self.scales[u] = (self.scales[u] * p.scale_step).min(p.max_scale);
                    self.repairs.push(Repair::RaiseScale {
                        obstacle: name,
                        scale: self.scales[u],
                    });
                }
                Some(u) if flip && !self.flipped[u] => {
                    repaired[u] = true;
                    self.flipped[u] = true;
                    self.sides[u] = self.sides[u].opposite();
                    self.scales[u] = p.scale;
                    self.repairs.push(Repair::FlipSide {
                        obstacle: name,
                        side: self.sides[u],
                    });
                }
                _ => {
                    let moved = push_away(
                        spline,
                        &bounds[i],
                        &problem.obstacles[i].shape,
                        p.margin,
                        &mut self.pushes,
                    );
                    self.pushed_len = spline.control.len();
                    self.repairs.push(Repair::PushControlPoints {
                        obstacle: name,
                        points: moved,
                        distance: p.margin - bounds[i].lower,
                    });
                }
            }
        }
    }
}

/// What every stage of one plan reads.
struct Stage<'a> {
    problem: &'a PlanningProblem,
    line: LineFrame,
    params: &'a PlannerParams,
    /// Step 3 for every obstacle: x_left..x_right, or `None` when it does not block.
    intervals: Vec<Option<(f64, f64)>>,
}

/// The GTVP planner. Keeps, between calls to [`GtvpPlanner::plan`], each
/// obstacle's side and scale coefficient (so consecutive plans do not jump)
/// and the previous curve (to rank the side search's candidates by their change from it).
#[derive(Debug, Clone)]
pub struct GtvpPlanner {
    params: PlannerParams,
    memory: HashMap<String, Memory>,
    previous: Option<Vec<Vec2>>,
    /// The obstacles the previous plan passed with their feature points.
    passed: Vec<String>,
    basis: BernsteinBasis,
    scratch: Vec<Vec2>,
    /// The guided fallback's corridor search and its seeded generator.
    corridor: BaselineParams,
    rng: StdRng,
    /// The waypoints of the last guided plan's corridor, between its ray
    /// points: reused while they stay free, so that consecutive guided
    /// plans keep to one way round (a fresh random search each tick went
    /// round the obstacles on either side at random).
    route: Option<Vec<Vec2>>,
}

/// GTVP through the one planner interface: [`PathPlanner::plan`] runs every
/// stage (Algorithm 1, the side search, the guided fallback), with the margin
/// raised by `extra_margin` (m) for a caller that finds the body it places
/// on a path too close; [`PathPlanner::plan_ahead`] runs the construction
/// and the side search only, quick enough to plan several instants ahead.
impl PathPlanner for GtvpPlanner {
    fn name(&self) -> &'static str {
        PlannerKind::Gtvp.name()
    }

    fn plan(&mut self, problem: &PlanningProblem, extra_margin: f64) -> Plan {
        self.plan_stages(problem, extra_margin, true)
    }

    fn fork(&self) -> Box<dyn PathPlanner> {
        Box::new(self.clone())
    }

    fn plan_ahead(&mut self, problem: &PlanningProblem) -> Option<Plan> {
        Some(self.plan_stages(problem, 0.0, false))
    }
}

impl GtvpPlanner {
    pub fn new(params: PlannerParams) -> Result<Self, ParamError> {
        params.validate()?;
        let basis = BernsteinBasis::new(params.order, METRIC_SAMPLES);
        Ok(Self {
            params,
            memory: HashMap::new(),
            previous: None,
            passed: Vec::new(),
            basis,
            scratch: Vec::new(),
            corridor: BaselineParams::default(),
            rng: StdRng::seed_from_u64(GUIDED_SEED),
            route: None,
        })
    }

    pub fn params(&self) -> &PlannerParams {
        &self.params
    }

    /// Forget the state carried between ticks.
    pub fn reset(&mut self) {
        self.memory.clear();
        self.previous = None;
        self.passed.clear();
        self.rng = StdRng::seed_from_u64(GUIDED_SEED);
        self.route = None;
    }

    fn plan_stages(&mut self, problem: &PlanningProblem, extra: f64, guided: bool) -> Plan {
        let mut params = self.params.clone();
        params.margin += extra.max(0.0);
        if let Some(why) = problem_fault(problem, params.margin) {
            return self.refuse(problem, &params, why, f64::NAN);
        }
        let Some(line) = LineFrame::new(problem.start, problem.end) else {
            let why = Infeasibility {
                blocking: vec![],
                reason: "x_start and x_end coincide".into(),
            };
            return self.refuse(problem, &params, why, f64::NAN);
        };
        let stage = Stage {
            intervals: mid_all(&line, problem, &params),
            problem,
            line,
            params: &params,
        };
        let alone = units_alone(&stage.intervals);
        let shortfall = match self.construct_remembered(&stage, &alone) {
            Ok(c) => return self.adopt(c, PlanMethod::Gtvp, &params),
            Err(s) => s,
        };
        if extra > 0.0 {
            // A raised margin asks for more room on the same sides (the
            // controller's retry when the body would cut a detour), not for
            // another way round: that is asked at the planner's own margin.
            return self.refuse_shortfall(
                problem,
                &params,
                &shortfall,
                "the raised margin is not met on the remembered sides".into(),
            );
        }
        if let Some(c) = self.search_sides(&stage, &shortfall) {
            return self.adopt(c, PlanMethod::Gtvp, &params);
        }
        if !guided {
            let rest = "the guided fallback was not asked for".to_string();
            return self.refuse_shortfall(problem, &params, &shortfall, rest);
        }
        match self.guided(&stage) {
            Ok(c) => self.adopt(c, PlanMethod::Guided, &params),
            Err(search) => self.refuse_shortfall(problem, &params, &shortfall, search),
        }
    }

    /// The refusal after every stage: what the construction reached, and why the rest failed.
    fn refuse_shortfall(
        &mut self,
        problem: &PlanningProblem,
        params: &PlannerParams,
        shortfall: &Shortfall,
        rest: String,
    ) -> Plan {
        let blocking: Vec<String> = shortfall
            .violators
            .iter()
            .map(|&i| problem.obstacles[i].name.clone())
            .collect();
        let reason = format!(
            "no side assignment certifies (best clearance {}, margin {}, below it: {}) and {rest}",
            problem.units.length(shortfall.clearance),
            problem.units.length(params.margin),
            if blocking.is_empty() {
                "none".to_string()
            } else {
                blocking.join(", ")
            }
        );
        let why = Infeasibility { blocking, reason };
        self.refuse(problem, params, why, shortfall.clearance)
    }

    /// Steps 4-7 on every blocking obstacle alone, from the remembered sides
    /// and scales, with every repair (flips included). An obstacle that has
    /// just begun to block the line (the previous plan did not pass it) is
    /// also tried left out: the curve composed without it, as it is, is
    /// taken when it certifies, is the closer to the previous plan (then the
    /// shorter) and is at most [`LEFT_OUT_STRETCH`] times as long. With
    /// tilted start and end directions the curve need not follow the line,
    /// and framing the newcomer by x_left and x_right on the line pulled the
    /// whole curve onto the line in one tick
    /// (stress_circles_2417_310: a 152 mm jump of a curve 200 mm clear of the
    /// disc, which the body met by holding, then retreating). The curve left
    /// without is not repaired: pushing its control points off the newcomer
    /// kept it on for seconds as the obstacle came across it, 20-50 % longer
    /// than the curve that passes it (stress_l_shapes_2_413) and at the bare
    /// margin, and over 4 x 500 stress scenes three came below the safety
    /// distance where none did without the rule.
    fn construct_remembered(
        &mut self,
        stage: &Stage<'_>,
        units: &[Unit],
    ) -> Result<Candidate, Shortfall> {
        let full = self.construct_on_remembered(stage, units, stage.params.max_repairs);
        let kept: Vec<Unit> = units
            .iter()
            .filter(|u| u.members.iter().any(|&i| self.was_passed(stage, i)))
            .cloned()
            .collect();
        if self.previous.is_none() || kept.len() == units.len() {
            return full;
        }
        let Ok(without) = self.construct_on_remembered(stage, &kept, 0) else {
            return full;
        };
        let previous = self.previous_samples();
        let key = |c: &Candidate| self.consistency_key(c, previous.as_deref());
        match full {
            Ok(with)
                if key(&with) <= key(&without)
                    || length(&without.pieces) > LEFT_OUT_STRETCH * length(&with.pieces) =>
            {
                Ok(with)
            }
            _ => Ok(without),
        }
    }

    fn construct_on_remembered(
        &mut self,
        stage: &Stage<'_>,
        units: &[Unit],
        max_repairs: usize,
    ) -> Result<Candidate, Shortfall> {
        let sides = self.remembered_sides(stage, units);
        let scales = self.remembered_scales(stage, units);
        self.construct(stage, units, sides, scales, true, max_repairs)
    }

    fn was_passed(&self, stage: &Stage<'_>, i: usize) -> bool {
        let name = &stage.problem.obstacles[i].name;
        self.passed.iter().any(|n| n == name)
    }

    /// How a candidate ranks against the others: its change from the
    /// previous plan (in steps of [`CHANGE_QUANTUM`]) first, then its length.
    fn consistency_key(&self, c: &Candidate, previous: Option<&[Vec2]>) -> (f64, f64) {
        let change = match previous {
            Some(p) => curve_distance(&change_samples(&self.basis, &c.pieces), p),
            None => 0.0,
        };
        ((change / CHANGE_QUANTUM).ceil(), length(&c.pieces))
    }

    /// Judge_Side (Algorithm 3, line 4) per unit, keeping a remembered side
    /// within the hysteresis band; a group takes its first remembered member's.
    fn remembered_sides(&self, stage: &Stage<'_>, units: &[Unit]) -> Vec<Side> {
        let obstacles = &stage.problem.obstacles;
        units
            .iter()
            .map(|u| {
                let shapes: Vec<&WorldShape> =
                    u.members.iter().map(|&i| &obstacles[i].shape).collect();
                let c = shapes.iter().map(|s| fuzzy_center(s)).sum::<Vec2>() / shapes.len() as f64;
                let memory = u
                    .members
                    .iter()
                    .find_map(|&i| self.memory.get(&obstacles[i].name))
                    .map(|m| m.side);
                judge_side(&stage.line, c, memory, stage.params.side_policy)
            })
            .collect()
    }

    /// Each unit's k: the largest remembered among its members, relaxed.
    fn remembered_scales(&self, stage: &Stage<'_>, units: &[Unit]) -> Vec<f64> {
        let p = stage.params;
        units
            .iter()
            .map(|u| {
                u.members
                    .iter()
                    .filter_map(|&i| self.memory.get(&stage.problem.obstacles[i].name))
                    .map(|m| (m.scale / SCALE_RELAX).max(p.scale))
                    .fold(p.scale, f64::max)
            })
            .collect()
    }

    /// Steps 4-7 for one side assignment, with up to `max_repairs` repairs:
    /// raise k of an offending unit, then (with `flip`) pass it on the other
    /// side, and push control points away from an offending obstacle that
    /// belongs to no unit.
    fn construct(
        &mut self,
        stage: &Stage<'_>,
        units: &[Unit],
        sides: Vec<Side>,
        scales: Vec<f64>,
        flip: bool,
        max_repairs: usize,
    ) -> Result<Candidate, Shortfall> {
        let (problem, p) = (stage.problem, stage.params);
        let n = problem.obstacles.len();
        let unit_of = unit_index(units, n);
        let mut state = RepairState::new(sides, scales);
        for iteration in 0..=max_repairs {
            let Some((groups, spline)) = self.compose(stage, units, &state, flip, iteration == 0)
            else {
                return Err(Shortfall {
                    violators: vec![],
                    clearance: f64::NEG_INFINITY,
                });
            };
            // Step 6 (Bezier_Function): the curve, as Bezier pieces of degree n.
            let pieces = spline.to_bezier_pieces();
            // Step 7: certify every obstacle.
            let bounds = certify(&pieces, problem, p);
            let violators: Vec<usize> = (0..n).filter(|&i| bounds[i].lower < p.margin).collect();
            let clearance = bounds.iter().map(|b| b.lower).fold(f64::INFINITY, f64::min);
            let inside = spline.control.iter().all(|q| problem.bounds.contains(*q));
            if violators.is_empty() && inside {
                let status = if iteration == 0 {
                    PlanStatus::Certified
                } else {
                    PlanStatus::Repaired
                };
                return Ok(Candidate {
                    status,
                    reports: reports(stage, units, &groups, &bounds, &state.sides),
                    remember: remember(units, &state.sides, &state.scales),
                    groups: group_names(units, problem),
                    pieces,
                    control: spline.control,
                    repairs: state.repairs,
                    clearance,
                });
            }
            if iteration == max_repairs || !inside {
                return Err(Shortfall {
                    violators,
                    clearance,
                });
            }
            state.repair(stage, &unit_of, &violators, (&spline, &bounds), flip);
        }
        Err(Shortfall {
            violators: vec![],
            clearance: f64::NEG_INFINITY,
        })
    }

    /// Steps 4-5 and the composition: every unit's passing points on its
    /// side (Extract, Amplify), chained along the line into the control
    /// polygon with the start and end rays, and the pushes of earlier
    /// repairs applied. `None` when, on the first try, a unit's passing
    /// points leave the bounds.
    fn compose(
        &mut self,
        stage: &Stage<'_>,
        units: &[Unit],
        state: &RepairState,
        flip: bool,
        first: bool,
    ) -> Option<(Vec<Group>, ClampedBSpline)> {
        let (problem, p) = (stage.problem, stage.params);
        let mut groups = self.extract_units(stage, units, &state.sides, &state.scales);
        if first && !passing_inside(&groups, problem) {
            return None;
        }
        groups.sort_by(|a, b| {
            let ua = stage.line.to_line(a.features.center_point).x;
            let ub = stage.line.to_line(b.features.center_point).x;
            ua.total_cmp(&ub)
        });
        amplify_groups(&stage.line, &mut groups, 0.25 * p.leg);
        if !flip {
            // The search stage: neighbours on one side are passed in one sweep.
            bridge_same_side(&stage.line, &mut groups, |u| state.sides[u]);
        }
        let mut polygon = control_polygon(
            problem.start,
            problem.start_direction,
            problem.end,
            problem.end_direction,
            &groups,
            p.leg,
            p.order + 1,
        );
        if polygon.len() == state.pushed_len {
            for (i, d) in &state.pushes {
                polygon[*i] += d;
            }
        }
        Some((groups, ClampedBSpline::new(p.order, polygon)))
    }

    /// Step 4 (Extract, Algorithm 3) for every unit on its side.
    fn extract_units(
        &mut self,
        stage: &Stage<'_>,
        units: &[Unit],
        sides: &[Side],
        scales: &[f64],
    ) -> Vec<Group> {
        let (obstacles, p) = (&stage.problem.obstacles, stage.params);
        units
            .iter()
            .enumerate()
            .map(|(u, unit)| {
                let features: ObstacleFeatures = match unit.members.as_slice() {
                    [i] => extract(
                        &stage.line,
                        &obstacles[*i].shape,
                        p.margin,
                        unit.interval,
                        sides[u],
                        p.circle_rays,
                        &mut self.scratch,
                    ),
                    members => {
                        let shapes: Vec<&WorldShape> =
                            members.iter().map(|&i| &obstacles[i].shape).collect();
                        extract_group(
                            &stage.line,
                            &shapes,
                            p.margin,
                            unit.interval,
                            sides[u],
                            &mut self.scratch,
                        )
                    }
                };
                Group {
                    unit: u,
                    features,
                    requested_scale: scales[u],
                    scale: 0.0,
                    along_scale: 0.0,
                    amplified: vec![],
                }
            })
            .collect()
    }

    /// The side search: groups of obstacles that cannot be passed between,
    /// then their side assignments by how many sides change.
    fn search_sides(&mut self, stage: &Stage<'_>, shortfall: &Shortfall) -> Option<Candidate> {
        let units = units_grouped(stage);
        if units.is_empty() {
            return None;
        }
        let base_sides = self.remembered_sides(stage, &units);
        let scales = self.remembered_scales(stage, &units);
        let searched = searched_units(stage, &units, shortfall);
        let previous = self.previous_samples();
        let m = searched.len();
        let mut best: Option<((f64, f64), Candidate)> = None;
        for mask in 0..1u32 << m {
            let mut sides = base_sides.clone();
            for (bit, &u) in searched.iter().enumerate() {
                if mask & (1 << bit) != 0 {
                    sides[u] = sides[u].opposite();
                }
            }
            let Ok(c) = self.construct(stage, &units, sides, scales.clone(), false, SEARCH_REPAIRS)
            else {
                continue;
            };
            let key = self.consistency_key(&c, previous.as_deref());
            if best.as_ref().is_none_or(|(k, _)| key < *k) {
                best = Some((key, c));
            }
        }
        best.map(|(_, c)| c)
    }

    /// The previous plan's curve, at the samples candidates are compared by.
    fn previous_samples(&self) -> Option<Vec<Vec2>> {
        let control = self.previous.as_ref()?;
        let spline = ClampedBSpline::new(self.params.order, control.clone());
        Some(change_samples(&self.basis, &spline.to_bezier_pieces()))
    }

    /// The guided fallback: a corridor from a sampling search, smoothed into
    /// GTVP's curve and certified. Tries decreasing slack, and for each
    /// corridor finer corner spacing.
    fn guided(&mut self, stage: &Stage<'_>) -> Result<Candidate, String> {
        let (problem, p) = (stage.problem, stage.params);
        let mut last = String::from("the corridor search was not tried");
        for (slack, samples) in GUIDED_SEARCHES {
            self.corridor.max_samples = samples;
            let wide = p.margin + slack;
            let checker = Checker::new(problem, wide);
            let Some((a, b)) = ray_points(problem, &checker) else {
                last = format!(
                    "no corridor leaves x_start along d_start and reaches x_end along d_end with {}",
                    problem.units.length(wide)
                );
                continue;
            };
            let inner = PlanningProblem {
                start: a,
                end: b,
                ..problem.clone()
            };
            let inner_checker = Checker::new(&inner, wide);
            let remembered = self.route.as_ref().map(|inside| {
                let mut w = Vec::with_capacity(inside.len() + 2);
                w.push(a);
                w.extend_from_slice(inside);
                w.push(b);
                w
            });
            let remembered =
                remembered.filter(|w| w.windows(2).all(|l| inner_checker.segment_free(l[0], l[1])));
            let waypoints = match remembered {
                Some(w) => w,
                None => match corridor(&inner, &inner_checker, &self.corridor, &mut self.rng) {
                    Ok(w) => w,
                    Err(why) => {
                        last = format!("the corridor search failed: {}", why.reason);
                        continue;
                    }
                },
            };
            let mut route = Vec::with_capacity(waypoints.len() + 2);
            route.push(problem.start);
            let interior = waypoints
                .get(1..waypoints.len().saturating_sub(1))
                .unwrap_or_default()
                .to_vec();
            route.extend(waypoints);
            route.push(problem.end);
            for refinement in 0..GUIDED_REFINEMENTS {
                let corner = slack / p.order as f64 / f64::from(1u32 << refinement);
                let polygon = corridor_polygon(&route, corner, p.leg, p.order + 1);
                let spline = ClampedBSpline::new(p.order, polygon);
                let pieces = spline.to_bezier_pieces();
                let bounds = certify(&pieces, problem, p);
                let clearance = bounds.iter().map(|b| b.lower).fold(f64::INFINITY, f64::min);
                let inside = spline.control.iter().all(|q| problem.bounds.contains(*q));
                if clearance >= p.margin && inside {
                    let reports = problem
                        .obstacles
                        .iter()
                        .zip(&bounds)
                        .map(|(o, b)| bare_report(&o.name, &o.shape, b.lower))
                        .collect();
                    self.route = Some(interior);
                    return Ok(Candidate {
                        status: PlanStatus::Certified,
                        pieces,
                        control: spline.control,
                        reports,
                        repairs: vec![],
                        clearance,
                        remember: vec![],
                        groups: vec![],
                    });
                }
                last = format!(
                    "the smoothed corridor keeps {}, below the margin",
                    problem.units.length(clearance)
                );
            }
        }
        Err(last)
    }

    /// Adopt a candidate: remember its sides and scales, measure it, and
    /// return it as the plan.
    fn adopt(&mut self, c: Candidate, method: PlanMethod, params: &PlannerParams) -> Plan {
        if method == PlanMethod::Gtvp {
            // A guided corridor is kept only from one guided plan to the next.
            self.route = None;
        }
        self.passed.clear();
        for (i, side, scale) in &c.remember {
            let name = &c.reports[*i].name;
            self.passed.push(name.clone());
            self.memory.insert(
                name.clone(),
                Memory {
                    side: *side,
                    scale: *scale,
                },
            );
        }
        let mut plan = self.finish(
            c.status,
            c.pieces,
            c.control,
            c.reports,
            c.repairs,
            c.clearance,
        );
        plan.method = method;
        plan.groups = c.groups;
        plan.margin = params.margin;
        plan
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
        // Kept to rank the side search's candidates at the next plan, and
        // sampled only then. The plan does not measure itself, as for every
        // planner: that would count as plan time (`planner::measure`).
        self.previous = Some(control_polygon.clone());
        Plan {
            status,
            method: PlanMethod::Gtvp,
            margin: self.params.margin,
            pieces,
            control_polygon,
            obstacles,
            repairs,
            groups: vec![],
            certified_clearance,
            infeasible: None,
        }
    }

    fn refuse(
        &mut self,
        problem: &PlanningProblem,
        params: &PlannerParams,
        why: Infeasibility,
        clearance: f64,
    ) -> Plan {
        let obstacles = problem
            .obstacles
            .iter()
            .map(|o| bare_report(&o.name, &o.shape, f64::NAN))
            .collect();
        Plan::refused(PlanMethod::Gtvp, params.margin, obstacles, why, clearance)
    }
}

/// Step 3 (Mid, Algorithm 2) for every obstacle.
fn mid_all(
    line: &LineFrame,
    problem: &PlanningProblem,
    p: &PlannerParams,
) -> Vec<Option<(f64, f64)>> {
    problem
        .obstacles
        .iter()
        .map(|o| mid(line, &o.shape, p.margin, p.mid))
        .collect()
}

/// Every blocking obstacle a unit of its own.
fn units_alone(intervals: &[Option<(f64, f64)>]) -> Vec<Unit> {
    intervals
        .iter()
        .enumerate()
        .filter_map(|(i, iv)| {
            iv.map(|interval| Unit {
                members: vec![i],
                interval,
            })
        })
        .collect()
}

/// Blocking obstacles grouped with every obstacle (blocking or not) closer
/// to them than twice the margin: the centre line cannot pass between such
/// a pair, so they are passed on one side. Groups joined through a common
/// member merge. A non-blocking member extends the group's interval only
/// by its own projection on the line when it has one.
fn units_grouped(stage: &Stage<'_>) -> Vec<Unit> {
    let obstacles = &stage.problem.obstacles;
    let n = obstacles.len();
    let reach = 2.0 * stage.params.margin;
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let circles: Vec<(Vec2, f64)> = obstacles
        .iter()
        .map(|o| o.shape.bounding_circle())
        .collect();
    for i in 0..n {
        for j in i + 1..n {
            if stage.intervals[i].is_none() && stage.intervals[j].is_none() {
                continue;
            }
            let (ci, ri) = circles[i];
            let (cj, rj) = circles[j];
            if (ci - cj).norm() - ri - rj >= reach {
                continue;
            }
            if shape_distance(&obstacles[i].shape, &obstacles[j].shape) < reach {
                let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                parent[a.max(b)] = a.min(b);
            }
        }
    }
    let mut units: Vec<Unit> = Vec::new();
    let mut unit_of_root: HashMap<usize, usize> = HashMap::new();
    for i in 0..n {
        let r = root(&mut parent, i);
        let u = *unit_of_root.entry(r).or_insert_with(|| {
            units.push(Unit {
                members: vec![],
                interval: (f64::INFINITY, f64::NEG_INFINITY),
            });
            units.len() - 1
        });
        units[u].members.push(i);
        if let Some((a, b)) = stage.intervals[i] {
            let iv = &mut units[u].interval;
            *iv = (iv.0.min(a), iv.1.max(b));
        }
    }
    // Only units with a blocking member have a side.
    units.retain(|u| u.interval.0 <= u.interval.1);
    units
}

/// The units the search varies: all when few; else those holding an
/// offending obstacle, then the nearest others along the line.
fn searched_units(stage: &Stage<'_>, units: &[Unit], shortfall: &Shortfall) -> Vec<usize> {
    if units.len() <= MAX_SEARCH_UNITS {
        return (0..units.len()).collect();
    }
    let mid = |u: &Unit| 0.5 * (u.interval.0 + u.interval.1);
    let focus: Vec<f64> = shortfall
        .violators
        .iter()
        .map(|&i| {
            let (c, _) = stage.problem.obstacles[i].shape.bounding_circle();
            stage.line.to_line(c).x
        })
        .collect();
    let mut order: Vec<(f64, usize)> = units
        .iter()
        .enumerate()
        .map(|(k, u)| {
            let d = focus
                .iter()
                .map(|f| (mid(u) - f).abs())
                .fold(f64::INFINITY, f64::min);
            (if d.is_finite() { d } else { mid(u) }, k)
        })
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    order
        .into_iter()
        .take(MAX_SEARCH_UNITS)
        .map(|(_, k)| k)
        .collect()
}

/// For each obstacle, the unit it belongs to.
fn unit_index(units: &[Unit], n: usize) -> Vec<Option<usize>> {
    let mut out = vec![None; n];
    for (u, unit) in units.iter().enumerate() {
        for &i in &unit.members {
            out[i] = Some(u);
        }
    }
    out
}

/// Every unit's passing points lie inside the bounds: otherwise the side is
/// impossible (the obstacle reaches past the workspace there).
fn passing_inside(groups: &[Group], problem: &PlanningProblem) -> bool {
    groups
        .iter()
        .flat_map(|g| &g.features.passing_points)
        .all(|q| problem.bounds.contains(*q))
}

fn certify(pieces: &[Bezier], problem: &PlanningProblem, p: &PlannerParams) -> Vec<ObstacleBound> {
    certify_all(
        pieces,
        problem.obstacles.iter().map(|o| &o.shape),
        p.tolerance,
        p.margin,
    )
}

fn remember(units: &[Unit], sides: &[Side], scales: &[f64]) -> Vec<(usize, Side, f64)> {
    units
        .iter()
        .enumerate()
        .flat_map(|(u, unit)| unit.members.iter().map(move |&i| (i, sides[u], scales[u])))
        .collect()
}

fn group_names(units: &[Unit], problem: &PlanningProblem) -> Vec<Vec<String>> {
    units
        .iter()
        .filter(|u| u.members.len() > 1)
        .map(|u| {
            u.members
                .iter()
                .map(|&i| problem.obstacles[i].name.clone())
                .collect()
        })
        .collect()
}

/// Arc length of the pieces, from their samples' chords.
fn length(pieces: &[Bezier]) -> f64 {
    pieces
        .iter()
        .map(|b| {
            (0..METRIC_SAMPLES)
                .map(|i| {
                    let s0 = i as f64 / METRIC_SAMPLES as f64;
                    let s1 = (i + 1) as f64 / METRIC_SAMPLES as f64;
                    (b.eval(s1) - b.eval(s0)).norm()
                })
                .sum::<f64>()
        })
        .sum()
}

/// The samples a plan is compared to the previous one by.
fn change_samples(basis: &BernsteinBasis, pieces: &[Bezier]) -> Vec<Vec2> {
    let (mut pts, mut d1, mut d2) = (Vec::new(), Vec::new(), Vec::new());
    let mut samples: Vec<Vec2> = Vec::with_capacity(pieces.len() * METRIC_SAMPLES);
    for piece in pieces {
        basis.sample(piece, &mut pts, &mut d1, &mut d2);
        let skip = usize::from(!samples.is_empty()) * CHANGE_STRIDE;
        samples.extend(pts.iter().skip(skip).step_by(CHANGE_STRIDE));
    }
    samples
}

/// Where the guided curve leaves its rays: the farthest points along d_start
/// from x_start and against d_end from x_end whose rays are free.
fn ray_points(problem: &PlanningProblem, checker: &Checker<'_>) -> Option<(Vec2, Vec2)> {
    let along = |from: Vec2, dir: Vec2| {
        GUIDED_RAYS
            .iter()
            .map(|r| from + dir * *r)
            .find(|q| checker.segment_free(from, *q))
    };
    let a = along(problem.start, problem.start_direction)?;
    let b = along(problem.end, -problem.end_direction)?;
    Some((a, b))
}

/// The control polygon of a guided curve along `route`: on every leg, points
/// `corner` apart over `degree` spacings next to each end, and at most `leg`
/// apart between. A piece lies in the hull of `degree` + 1 consecutive
/// points, so it stays within about `degree * corner` of the route: exactly
/// on a leg's straight middle, cutting a corner only that much.
fn corridor_polygon(route: &[Vec2], corner: f64, leg: f64, min_points: usize) -> Vec<Vec2> {
    let degree = min_points.saturating_sub(1).max(1);
    let mut out = Vec::with_capacity(route.len() * (2 * degree + 4));
    out.extend(route.first());
    for w in route.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b - a).norm();
        if len <= 0.0 {
            continue;
        }
        let near = (degree as f64 * corner).min(len / 2.0);
        let fine = ((near / corner).ceil() as usize).max(1);
        let middle = len - 2.0 * near;
        let coarse = ((middle / leg).ceil() as usize).clamp(1, MAX_LEG_POINTS);
        let at = |d: f64| a + (b - a) * (d / len);
        out.extend((1..=fine).map(|i| at(near * i as f64 / fine as f64)));
        if middle > 0.0 {
            out.extend((1..=coarse).map(|i| at(near + middle * i as f64 / coarse as f64)));
        }
        out.extend((1..=fine).map(|i| at(len - near + near * i as f64 / fine as f64)));
    }
    pad_to(&mut out, min_points);
    out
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

/// Per-obstacle reports: every obstacle's certified clearance, and for the
/// members of a unit its features (a group's members share the group's).
fn reports(
    stage: &Stage<'_>,
    units: &[Unit],
    groups: &[Group],
    bounds: &[ObstacleBound],
    sides: &[Side],
) -> Vec<ObstacleReport> {
    let unit_of = unit_index(units, stage.problem.obstacles.len());
    stage
        .problem
        .obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let mut r = bare_report(&o.name, &o.shape, bounds[i].lower);
            let group = unit_of[i].and_then(|u| groups.iter().find(|g| g.unit == u));
            if let (Some(u), Some(g)) = (unit_of[i], group) {
                let (a, b) = units[u].interval;
                r.blocking = stage.intervals[i].is_some();
                r.x_left = Some(stage.line.point_at(a));
                r.x_right = Some(stage.line.point_at(b));
                r.center_point = Some(g.features.center_point);
                r.feature_points = g.features.feature_points.clone();
                r.fuzzy_center = g.features.fuzzy_center;
                r.side = Some(sides[u]);
                r.scale = Some(g.scale);
                r.amplified_points = g.amplified.clone();
            }
            r
        })
        .collect()
}

#[cfg(test)]
mod tests {
    //! Algorithm 1's stages on small problems: grouping, the fast path, the
    //! side search and the guided fallback, each judged by the shared rule.
    use super::*;
    use crate::geometry::{Pose2, Shape};
    use crate::planner::Obstacle;
    use crate::planner::validity::check_path;

    const MARGIN: f64 = 0.05;

    fn disc(name: &str, x: f64, y: f64, r: f64) -> Obstacle {
        Obstacle {
            name: name.into(),
            shape: Shape::Circle { radius: r }.placed(&Pose2::new(Vec2::new(x, y), 0.0)),
        }
    }

    fn problem(obstacles: Vec<Obstacle>) -> PlanningProblem {
        PlanningProblem::new(
            Vec2::new(0.0, 0.0),
            0.0,
            Vec2::new(2.0, 0.0),
            0.0,
            obstacles,
        )
    }

    fn planner() -> GtvpPlanner {
        GtvpPlanner::new(PlannerParams {
            margin: MARGIN,
            ..PlannerParams::default()
        })
        .expect("parameters")
    }

    fn stage_units(problem: &PlanningProblem) -> Vec<Vec<usize>> {
        let params = PlannerParams {
            margin: MARGIN,
            ..PlannerParams::default()
        };
        let line = LineFrame::new(problem.start, problem.end).expect("a line");
        let stage = Stage {
            intervals: mid_all(&line, problem, &params),
            problem,
            line,
            params: &params,
        };
        units_grouped(&stage)
            .into_iter()
            .map(|u| u.members)
            .collect()
    }

    #[test]
    fn obstacles_closer_than_twice_the_margin_are_passed_as_one_group() {
        // 0.06 apart (< 0.1): one group; the third, 0.5 away, alone.
        let near = problem(vec![
            disc("a", 0.8, 0.0, 0.1),
            disc("b", 1.06, 0.0, 0.1),
            disc("c", 1.6, 0.0, 0.1),
        ]);
        assert_eq!(stage_units(&near), [vec![0, 1], vec![2]]);
        // 0.2 apart: the path can pass between them.
        let apart = problem(vec![disc("a", 0.7, 0.0, 0.1), disc("b", 1.2, 0.0, 0.1)]);
        assert_eq!(stage_units(&apart), [vec![0], vec![1]]);
    }

    #[test]
    fn the_fast_path_certifies_one_blocking_disc_as_the_paper_builds_it() {
        let p = problem(vec![disc("a", 1.0, 0.02, 0.15)]);
        let plan = planner().plan(&p, 0.0);
        assert_eq!(plan.method, PlanMethod::Gtvp);
        assert!(plan.is_feasible(), "{:?}", plan.infeasible);
        assert!(plan.certified_clearance >= MARGIN);
        assert!(check_path(&plan.pieces, &p, MARGIN).is_valid());
        // Judge_Side: C above the line, so the path passes below it.
        assert_eq!(plan.obstacles[0].side, Some(Side::Right));
    }

    #[test]
    fn a_raised_margin_refines_on_the_remembered_sides_and_never_searches() {
        let p = problem(vec![disc("a", 1.0, 0.02, 0.15)]);
        let mut gtvp = planner();
        let side = gtvp.plan(&p, 0.0).obstacles[0].side;
        let raised = gtvp.plan(&p, 0.02);
        assert!(raised.margin > MARGIN + 0.019);
        assert!(raised.is_feasible(), "{:?}", raised.infeasible);
        assert_eq!(raised.obstacles[0].side, side);
        assert!(raised.certified_clearance >= raised.margin);
    }

    #[test]
    fn a_disc_that_begins_to_block_the_line_does_not_make_the_curve_jump() {
        // stress_circles_2417_310's task and disc from t = 38.5 s to 51 s: the
        // start direction points 19.8 degrees below the line, so the curve runs
        // up to 160 mm below it, and the disc comes down onto the line from
        // above. At 39.4 s its margin region meets the line; framing it by
        // x_left and x_right on the line pulled the curve, then 200 mm clear
        // of the disc, 152 mm up onto the line in one plan.
        let params = PlannerParams {
            margin: 0.0671,
            ..PlannerParams::default()
        };
        let mut gtvp = GtvpPlanner::new(params).expect("parameters");
        let basis = BernsteinBasis::new(gtvp.params().order, METRIC_SAMPLES);
        let mut previous: Option<Vec<Vec2>> = None;
        let (start, end) = (Vec2::new(0.0, 0.0), Vec2::new(1.929812, -0.154343));
        let line = LineFrame::new(start, end).expect("a line");
        let mut blocking = 0;
        for tick in 0..=125 {
            let t = 38.5 + 0.1 * tick as f64;
            let centre = (
                0.707724 + 0.006408 * (t - 45.2),
                0.224885 - 0.012954 * (t - 45.2),
            );
            let p = PlanningProblem::new(
                start,
                (-19.795f64).to_radians(),
                end,
                0.386f64.to_radians(),
                vec![disc("o1", centre.0, centre.1, 0.285717)],
            );
            let plan = gtvp.plan(&p, 0.0);
            assert!(plan.is_feasible(), "t = {t}: {:?}", plan.infeasible);
            assert!(check_path(&plan.pieces, &p, 0.0671).is_valid(), "t = {t}");
            blocking += usize::from(
                mid_all(&line, &p, gtvp.params())
                    .iter()
                    .any(Option::is_some),
            );
            let samples = change_samples(&basis, &plan.pieces);
            if let Some(before) = &previous {
                let change = curve_distance(&samples, before);
                assert!(
                    change < 0.01,
                    "t = {t}: the curve moved {change} m in one plan"
                );
            }
            previous = Some(samples);
        }
        // From 39.4 s to 51 s the disc blocks the line and the curve keeps
        // clear of it without passing points. At 51.2 s it no longer does,
        // and the curve that passes the disc is 77 mm away.
        assert_eq!(blocking, 117);
    }

    #[test]
    fn a_wall_across_the_line_is_refused_with_the_blocking_obstacles_named() {
        // Discs from y = -1.5 to 1.5, closer than the margin to each other and past the bounds.
        let wall: Vec<Obstacle> = (0..16)
            .map(|i| disc(&format!("w{i}"), 1.0, -1.5 + 0.2 * i as f64, 0.11))
            .collect();
        let p = problem(wall);
        let plan = planner().plan(&p, 0.0);
        assert!(!plan.is_feasible());
        let why = plan.infeasible.expect("a reason");
        assert!(!why.blocking.is_empty(), "{}", why.reason);
        assert!(
            why.reason.contains("no side assignment certifies"),
            "{}",
            why.reason
        );
    }

    #[test]
    fn the_construction_threads_the_gap_between_two_walls() {
        // Two walls with a gap of 0.16 (the margin needs 0.10) off the line.
        let mut obstacles: Vec<Obstacle> = (0..8)
            .map(|i| disc(&format!("lo{i}"), 1.0, -1.45 + 0.2 * i as f64, 0.11))
            .collect();
        obstacles.extend((0..8).map(|i| disc(&format!("hi{i}"), 1.0, 0.3 + 0.2 * i as f64, 0.11)));
        let p = problem(obstacles);
        let plan = planner().plan(&p, 0.0);
        assert!(plan.is_feasible(), "{:?}", plan.infeasible);
        assert!(check_path(&plan.pieces, &p, MARGIN).is_valid());
        assert_eq!(plan.method, PlanMethod::Gtvp);
        // Where it crosses the walls the path is inside the gap, a margin from either side.
        let crossing = plan
            .pieces
            .iter()
            .flat_map(|b| (0..=64).map(move |i| b.eval(i as f64 / 64.0)))
            .min_by(|a, b| (a.x - 1.0).abs().total_cmp(&(b.x - 1.0).abs()))
            .expect("a path");
        assert!(
            (0.06 + MARGIN..=0.19 - MARGIN).contains(&crossing.y),
            "{crossing:?}"
        );
    }
}
