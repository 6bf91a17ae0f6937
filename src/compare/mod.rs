//! `gtvp compare`: the paper's comparisons (Section 6.2-6.3: Tables 1-2,
//! Figures 9, 13, 14) rerun in the workbench on one scene, with every
//! planner behind the same interface, on the same geometry.
//!
//! Experiments, for each planner of [`PlannerKind::ALL`]:
//! * **Figure 14**: `runs` plans of the problem at the window's end, each by a
//!   fresh planner (seed + run), timed.
//! * **Window**: plans at every replan tick of the window (GTVP warmed by the
//!   ticks before it, as in a run), timed, each judged by the shared validity
//!   rule and with the snake placed on it fully deployed (follow-the-leader
//!   with clamped joints, exact capsule clearance): the joint deflections the
//!   path asks for and the clearance of the body that results. Six instants
//!   across the window are kept for Figure 13 (Figures 10-12 per baseline).
//! * **Simulation**, twice: the whole scene in the rapier world with the
//!   planner in the controller's loop (the same controller for all), once
//!   adopting a plan only when the body can move onto it (the workbench's
//!   controller) and once following every feasible plan (the paper's
//!   protocol); clearance and contacts measured on the simulated bodies.
//!   GTVP's checked run gives Figure 9.
//!
//! And **Table 2**: GTVP with Bezier orders 3, 5, 7, 9 over the whole scene,
//! every replan period.
//!
//! Everything but the times is deterministic: the sampling planners draw
//! from seeded generators and the simulation does not read the clock.
//! Lengths in the results are in millimetres, times in microseconds unless
//! a field's name says otherwise.
//!
//! Limitations: times are wall-clock times of single-threaded plans on this
//! machine, taken while nothing else of the comparison runs; the machine's
//! load shows in the p99 and max.

mod plot;
pub mod report;

pub use crate::stats::Stats;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::geometry::{Vec2, body_clearance, curve_distance};
use crate::planner::bezier::sample_path;

use crate::planner::validity::check_path;
use crate::planner::{
    BaselineParams, Bezier, GtvpPlanner, ParamError, PathPlanner, Plan, PlanStatus, PlannerKind,
    PlannerParams, shapes,
};
use crate::robot::{ArcLengthPath, FollowTheLeader, SnakeModel};
use crate::scene::{Scene, Setup};
use crate::sim::controller::Adoption;
use crate::sim::run::{Observer, RunError, RunOptions, RunSummary, StepView};

/// Sample spacing for the change between consecutive plans (m).
const CHANGE_SPACING: f64 = 0.005;
/// Instants of Figure 13 across the window (the paper's six).
const SNAPSHOTS: usize = 6;
/// The Bezier orders of Table 2.
pub const ORDERS: [usize; 4] = [3, 5, 7, 9];

#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    #[error(transparent)]
    Run(#[from] RunError),
    #[error("planner parameters: {0}")]
    Params(#[from] ParamError),
    /// The window is not a span within the scene's duration.
    #[error("window {start}..{end}: must be a span within the scene's 0..{duration} s")]
    Window { start: f64, end: f64, duration: f64 },
    #[error("runs: must be at least 1")]
    Runs,
    #[error("cannot write {path}: {message}")]
    Write { path: PathBuf, message: String },
}

#[derive(Debug, Clone)]
pub struct CompareOptions {
    /// The window (s), the paper's 90..100 on five_obstacles.
    pub window: (f64, f64),
    /// Plans per method for Figure 14.
    pub runs: usize,
    pub seed: u64,
    pub out: PathBuf,
    pub baseline: BaselineParams,
}

/// One plan of the window.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Tick {
    pub t: f64,
    pub plan_time_us: f64,
    pub status: PlanStatus,
    pub length_mm: f64,
    /// Certified centre-line clearance (shared rule), mm.
    pub clearance_mm: f64,
    pub min_radius_mm: f64,
    /// Largest turn between consecutive pieces (deg; a polyline's corners).
    pub largest_turn_deg: f64,
    /// Largest distance to the previous tick's path (mm).
    pub change_mm: Option<f64>,
    /// Largest joint deflection the path asks of the fully deployed snake (deg).
    pub deflection_deg: f64,
    /// Joints whose target had to be clamped.
    pub clamped_joints: usize,
    /// Surface clearance of the body where the clamped joints put it (mm).
    pub body_clearance_mm: f64,
}

/// A path at one of Figure 13's instants.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Snapshot {
    pub t: f64,
    pub path_mm: Vec<[f64; 2]>,
    /// GTVP's feature points E_i of the blocking obstacles (the paper's black dots).
    pub feature_points_mm: Vec<[f64; 2]>,
}

/// The window's plans, summarised.
#[derive(Debug, Clone, serde::Serialize)]
pub struct WindowSummary {
    pub ticks: usize,
    pub feasible: usize,
    pub plan_time_us: Stats,
    pub length_mm: Stats,
    pub min_clearance_mm: f64,
    pub min_radius_mm: f64,
    pub largest_turn_deg: f64,
    pub largest_deflection_deg: f64,
    /// Ticks at which some joint target had to be clamped.
    pub clamped_ticks: usize,
    pub body_min_clearance_mm: f64,
    /// Ticks at which the placed body is closer than the safety distance, and penetrating.
    pub body_below_safety_ticks: usize,
    pub body_penetrating_ticks: usize,
    pub change_mm: Stats,
}

/// The planner in the simulation's loop.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SimRun {
    #[serde(skip)]
    pub summary: RunSummary,
    /// The run's summary as `gtvp scene --summary` writes it (the scene's units).
    #[serde(rename = "summary")]
    pub summary_json: serde_json::Value,
    pub window_min_clearance_mm: f64,
    pub window_contact_steps: usize,
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct MethodResults {
    pub method: PlannerKind,
    pub label: String,
    /// Figure 14: plan times at the window's end, one per run.
    pub end_plan_times_us: Vec<f64>,
    pub end_plan_time_us: Stats,
    /// Runs at the window's end that returned a valid path.
    pub end_feasible: usize,
    pub end_length_mm: Stats,
    pub window: WindowSummary,
    pub ticks: Vec<Tick>,
    pub snapshots: Vec<Snapshot>,
    /// The workbench's controller: adopts a plan only when the body stays clear without a jump.
    pub sim: SimRun,
    /// The paper's protocol: the snake follows every feasible plan.
    pub sim_always: SimRun,
}

/// One row of Table 2.
#[derive(Debug, Clone, serde::Serialize)]
pub struct OrderResults {
    pub order: usize,
    pub ticks: usize,
    pub total_plan_time_s: f64,
    pub plan_time_us: Stats,
    pub certified: usize,
    pub repaired: usize,
    pub infeasible: usize,
    /// Instants of the infeasible plans.
    pub infeasible_t: Vec<f64>,
    /// Largest and median change between consecutive plans (the paper's
    /// "trajectory mutation"), mm.
    pub largest_change_mm: f64,
    pub largest_change_t: f64,
    pub median_change_mm: f64,
    pub min_clearance_mm: f64,
    pub median_length_mm: f64,
}

/// Figure 9: clearance of each key node over the window in GTVP's simulation.
#[derive(Debug, Clone, serde::Serialize)]
pub struct NodeClearances {
    pub t: Vec<f64>,
    /// `nodes[k][i]`: node d_{k+1} at `t[i]` (mm).
    pub nodes: Vec<Vec<f64>>,
}

/// The GTVP / RRT-Connect plan-time ratio.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Ratio {
    /// Median over the window's ticks of the per-tick ratio.
    pub window_median: f64,
    /// Ratio of the medians at the window's end (Figure 14's runs).
    pub at_end: f64,
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct CompareResults {
    pub scene: String,
    pub robot: String,
    pub window: [f64; 2],
    pub replan_period: f64,
    pub runs: usize,
    pub seed: u64,
    pub margin_mm: f64,
    /// GTVP's Bezier order in the comparison (Table 2 varies it).
    pub order: usize,
    pub safety_distance_mm: f64,
    /// The robot's joint limit and the smallest radius it bends to.
    pub joint_limit_deg: f64,
    pub robot_min_radius_mm: f64,
    pub baseline: BaselineParams,
    pub machine: String,
    pub methods: Vec<MethodResults>,
    pub orders: Vec<OrderResults>,
    pub fig9: NodeClearances,
    pub plan_time_ratio_gtvp_over_rrt_connect: Ratio,
    pub wall_seconds: f64,
}

/// The files `compare` writes, each named once.
pub mod file {
    pub const REPORT: &str = "report.md";
    pub const TABLE1: &str = "table1.md";
    pub const TABLE2: &str = "table2.md";
    pub const RESULTS: &str = "results.json";
    pub const FIG9_CLEARANCE: &str = "fig9_clearance.svg";
    pub const FIG10_RRT: &str = "fig10_rrt.svg";
    pub const FIG11_RRT_STAR: &str = "fig11_rrt_star.svg";
    pub const FIG12_RRT_CONNECT: &str = "fig12_rrt_connect.svg";
    pub const FIG13_PATHS: &str = "fig13_paths.svg";
    pub const FIG14_PLAN_TIME: &str = "fig14_plan_time.svg";
    pub const FIG14_PLAN_TIME_WINDOW: &str = "fig14_plan_time_window.svg";
}

/// The figures with their captions, in the report's order.
pub const FIGURES: [(&str, &str); 7] = [
    (
        file::FIG14_PLAN_TIME,
        "Figure 14: plan time at the window's end",
    ),
    (
        file::FIG14_PLAN_TIME_WINDOW,
        "Plan time over every tick of the window",
    ),
    (
        file::FIG13_PATHS,
        "Figure 13: every method's path at six instants",
    ),
    (file::FIG10_RRT, "Figure 10: RRT"),
    (file::FIG11_RRT_STAR, "Figure 11: RRT* (the paper: Q-RRT*)"),
    (
        file::FIG12_RRT_CONNECT,
        "Figure 12: RRT-Connect (the paper: MDA+RRT)",
    ),
    (
        file::FIG9_CLEARANCE,
        "Figure 9: clearance of each key node of the simulated snake (GTVP)",
    ),
];

/// Every file `compare` writes: the tables and results, then the figures.
pub const FILES: [&str; 11] = {
    const TABLES: [&str; 4] = [file::REPORT, file::TABLE1, file::TABLE2, file::RESULTS];
    let mut out = [""; 11];
    let mut i = 0;
    while i < TABLES.len() {
        out[i] = TABLES[i];
        i += 1;
    }
    while i < out.len() {
        out[i] = FIGURES[i - TABLES.len()].0;
        i += 1;
    }
    out
};

/// Run every experiment and write the report into `options.out`.
pub fn compare(
    setup: &Setup,
    options: &CompareOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<CompareResults, CompareError> {
    let started = Instant::now();
    let (scene, robot, params) = (&setup.scene, &setup.robot, &setup.params);
    let (w0, w1) = options.window;
    if !(w0.is_finite() && w1.is_finite() && 0.0 <= w0 && w0 < w1 && w1 <= scene.duration) {
        return Err(CompareError::Window {
            start: w0,
            end: w1,
            duration: scene.duration,
        });
    }
    if options.runs == 0 {
        return Err(CompareError::Runs);
    }
    options.baseline.validate()?;
    let period = scene.replan_period;

    let mut methods = Vec::new();
    let mut fig9 = NodeClearances {
        t: vec![],
        nodes: vec![],
    };
    for kind in PlannerKind::ALL {
        progress(&format!("{}: plans at t = {w1} s", kind.label()));
        let end = end_runs(setup, options, kind)?;
        progress(&format!("{}: window {w0}..{w1} s", kind.label()));
        let (ticks, snapshots) = window_plans(setup, options, kind)?;
        progress(&format!("{}: simulation, checked adoption", kind.label()));
        let (sim, nodes) = simulate(setup, options, kind, Adoption::Checked)?;
        progress(&format!(
            "{}: simulation, following every plan",
            kind.label()
        ));
        let (sim_always, _) = simulate(setup, options, kind, Adoption::Always)?;
        if kind == PlannerKind::Gtvp {
            fig9 = nodes;
        }
        let times: Vec<f64> = end.iter().map(|r| r.0).collect();
        let lengths: Vec<f64> = end.iter().filter_map(|r| r.1).collect();
        methods.push(MethodResults {
            method: kind,
            label: kind.label().to_string(),
            end_plan_time_us: Stats::of(&times),
            end_plan_times_us: times,
            end_feasible: lengths.len(),
            end_length_mm: Stats::of(&lengths),
            window: summarise(&ticks, scene.task.safety_distance),
            ticks,
            snapshots,
            sim,
            sim_always,
        });
    }
    progress("Table 2: GTVP orders 3, 5, 7, 9");
    let orders = ORDERS
        .iter()
        .map(|&n| order_run(scene, params, n))
        .collect::<Result<Vec<_>, _>>()?;

    let ratio = {
        let by = |k: PlannerKind| methods.iter().find(|m| m.method == k);
        match (by(PlannerKind::Gtvp), by(PlannerKind::RrtConnect)) {
            (Some(g), Some(c)) => {
                let per_tick: Vec<f64> = g
                    .ticks
                    .iter()
                    .zip(&c.ticks)
                    .map(|(a, b)| a.plan_time_us / b.plan_time_us)
                    .collect();
                Ratio {
                    window_median: Stats::of(&per_tick).median,
                    at_end: g.end_plan_time_us.median / c.end_plan_time_us.median,
                }
            }
            _ => Ratio {
                window_median: f64::NAN,
                at_end: f64::NAN,
            },
        }
    };
    let results = CompareResults {
        scene: scene.name.clone(),
        robot: robot.name.clone(),
        window: [w0, w1],
        replan_period: period,
        runs: options.runs,
        seed: options.seed,
        margin_mm: params.margin * 1e3,
        order: params.order,
        safety_distance_mm: scene.task.safety_distance * 1e3,
        joint_limit_deg: robot.max_deflection().to_degrees(),
        robot_min_radius_mm: robot.min_radius() * 1e3,
        baseline: options.baseline.clone(),
        machine: machine(),
        methods,
        orders,
        fig9,
        plan_time_ratio_gtvp_over_rrt_connect: ratio,
        wall_seconds: started.elapsed().as_secs_f64(),
    };
    progress("writing the report");
    write_all(scene, &results, &options.out)?;
    Ok(results)
}

/// Figure 14: `runs` fresh planners at the window's end: (time in us, length in mm when valid).
fn end_runs(
    setup: &Setup,
    options: &CompareOptions,
    kind: PlannerKind,
) -> Result<Vec<(f64, Option<f64>)>, CompareError> {
    let problem = setup.scene.problem_at(options.window.1);
    let mut out = Vec::with_capacity(options.runs);
    for run in 0..options.runs {
        let seed = options.seed.wrapping_add(run as u64);
        let mut planner = setup.planner(kind, &options.baseline, seed)?;
        let started = Instant::now();
        let plan = planner.plan(&problem, 0.0);
        let us = started.elapsed().as_secs_f64() * 1e6;
        let valid = is_valid(&plan, &problem);
        out.push((us, valid.then_some(plan.metrics().length * 1e3)));
    }
    Ok(out)
}

/// A returned path that the shared validity rule accepts.
fn is_valid(plan: &Plan, problem: &crate::planner::PlanningProblem) -> bool {
    plan.is_feasible() && check_path(&plan.pieces, problem, plan.margin).is_valid()
}

/// The replan ticks of `0..=end` every `period`.
fn ticks_until(end: f64, period: f64) -> impl Iterator<Item = f64> {
    let n = (end / period).round() as usize;
    (0..=n).map(move |i| i as f64 * period)
}

/// Plans at every tick of the window, and the six snapshots.
fn window_plans(
    setup: &Setup,
    options: &CompareOptions,
    kind: PlannerKind,
) -> Result<(Vec<Tick>, Vec<Snapshot>), CompareError> {
    let (scene, robot) = (&setup.scene, &setup.robot);
    let (w0, w1) = options.window;
    let period = scene.replan_period;
    let mut planner = setup.planner(kind, &options.baseline, options.seed)?;
    let mapping = FollowTheLeader::new(
        robot,
        scene.task.start,
        Vec2::new(
            scene.task.start_direction.cos(),
            scene.task.start_direction.sin(),
        ),
    );
    let snapshot_at: Vec<f64> = (0..SNAPSHOTS)
        .map(|i| w0 + (w1 - w0) * i as f64 / (SNAPSHOTS - 1) as f64)
        .collect();
    let mut ticks = Vec::new();
    let mut snapshots = Vec::new();
    let mut previous: Option<Vec<Vec2>> = None;
    for t in ticks_until(w1, period) {
        let problem = scene.problem_at(t);
        if t < w0 - 1e-9 {
            // GTVP carries sides and scales from tick to tick: warm it as a run would.
            if kind == PlannerKind::Gtvp {
                planner.plan(&problem, 0.0);
            }
            continue;
        }
        let started = Instant::now();
        let plan = planner.plan(&problem, 0.0);
        let plan_time_us = started.elapsed().as_secs_f64() * 1e6;
        let tick = judge(
            t,
            plan_time_us,
            &plan,
            &problem,
            &mapping,
            robot,
            &mut previous,
        );
        // Ticks are a period apart: at most one is this close to an instant.
        if snapshot_at.iter().any(|at| (at - t).abs() < period / 2.0) {
            snapshots.push(snapshot(t, &plan));
        }
        ticks.push(tick);
    }
    Ok((ticks, snapshots))
}

fn mm(p: Vec2) -> [f64; 2] {
    [p.x * 1e3, p.y * 1e3]
}

fn snapshot(t: f64, plan: &Plan) -> Snapshot {
    let path = if plan.pieces.iter().all(|p| p.degree() == 1) {
        let mut v: Vec<Vec2> = plan.pieces.iter().map(|p| p.points[0]).collect();
        v.extend(plan.pieces.last().map(|p| p.points[1]));
        v
    } else {
        sample_path(&plan.pieces, 0.01)
    };
    Snapshot {
        t,
        path_mm: path.into_iter().map(mm).collect(),
        feature_points_mm: plan
            .obstacles
            .iter()
            .flat_map(|o| o.feature_points.iter().copied().map(mm))
            .collect(),
    }
}

/// Largest turn between consecutive pieces (rad).
fn largest_turn(pieces: &[Bezier]) -> f64 {
    let tangent = |p: &Bezier, end: bool| {
        let n = p.degree();
        // The first control point that differs from the end point gives the tangent.
        let d = if end {
            (0..n)
                .rev()
                .map(|i| p.points[n] - p.points[i])
                .find(|d| d.norm() > 0.0)
        } else {
            (1..=n)
                .map(|i| p.points[i] - p.points[0])
                .find(|d| d.norm() > 0.0)
        };
        d.unwrap_or_default()
    };
    pieces
        .windows(2)
        .map(|w| {
            let (a, b) = (tangent(&w[0], true), tangent(&w[1], false));
            if a.norm() == 0.0 || b.norm() == 0.0 {
                0.0
            } else {
                crate::geometry::cross(a, b).atan2(a.dot(&b)).abs()
            }
        })
        .fold(0.0, f64::max)
}

fn judge(
    t: f64,
    plan_time_us: f64,
    plan: &Plan,
    problem: &crate::planner::PlanningProblem,
    mapping: &FollowTheLeader,
    robot: &SnakeModel,
    previous: &mut Option<Vec<Vec2>>,
) -> Tick {
    let check = check_path(&plan.pieces, problem, plan.margin);
    let valid = plan.is_feasible() && check.is_valid();
    if !valid {
        return Tick {
            t,
            plan_time_us,
            status: PlanStatus::Infeasible,
            length_mm: f64::NAN,
            clearance_mm: f64::NAN,
            min_radius_mm: f64::NAN,
            largest_turn_deg: f64::NAN,
            change_mm: None,
            deflection_deg: f64::NAN,
            clamped_joints: 0,
            body_clearance_mm: f64::NAN,
        };
    }
    let samples = sample_path(&plan.pieces, CHANGE_SPACING);
    let change_mm = previous
        .as_ref()
        .map(|prev| curve_distance(&samples, prev) * 1e3);
    *previous = Some(samples);
    let path = ArcLengthPath::from_pieces(&plan.pieces);
    let body = mapping.targets(&path, path.length());
    let metrics = plan.metrics();
    Tick {
        t,
        plan_time_us,
        status: plan.status,
        length_mm: metrics.length * 1e3,
        clearance_mm: check.clearance * 1e3,
        min_radius_mm: metrics.min_radius * 1e3,
        largest_turn_deg: largest_turn(&plan.pieces).to_degrees(),
        change_mm,
        deflection_deg: body.largest_deflection.to_degrees(),
        clamped_joints: body.clamped,
        body_clearance_mm: body_clearance(
            &body.realized,
            shapes(&problem.obstacles),
            robot.link_radius(),
        ) * 1e3,
    }
}

fn summarise(ticks: &[Tick], safety: f64) -> WindowSummary {
    let ok: Vec<&Tick> = ticks
        .iter()
        .filter(|t| t.status != PlanStatus::Infeasible)
        .collect();
    let min = |f: &dyn Fn(&Tick) -> f64| ok.iter().map(|t| f(t)).fold(f64::INFINITY, f64::min);
    let max = |f: &dyn Fn(&Tick) -> f64| ok.iter().map(|t| f(t)).fold(0.0, f64::max);
    let times: Vec<f64> = ticks.iter().map(|t| t.plan_time_us).collect();
    let lengths: Vec<f64> = ok.iter().map(|t| t.length_mm).collect();
    let changes: Vec<f64> = ok.iter().filter_map(|t| t.change_mm).collect();
    WindowSummary {
        ticks: ticks.len(),
        feasible: ok.len(),
        plan_time_us: Stats::of(&times),
        length_mm: Stats::of(&lengths),
        min_clearance_mm: min(&|t| t.clearance_mm),
        min_radius_mm: min(&|t| t.min_radius_mm),
        largest_turn_deg: max(&|t| t.largest_turn_deg),
        largest_deflection_deg: max(&|t| t.deflection_deg),
        clamped_ticks: ok.iter().filter(|t| t.clamped_joints > 0).count(),
        body_min_clearance_mm: min(&|t| t.body_clearance_mm),
        body_below_safety_ticks: ok
            .iter()
            .filter(|t| t.body_clearance_mm < safety * 1e3)
            .count(),
        body_penetrating_ticks: ok.iter().filter(|t| t.body_clearance_mm < 0.0).count(),
        change_mm: Stats::of(&changes),
    }
}

/// Collects Figure 9 and the window's measurements from a simulation.
struct WindowObserver {
    window: (f64, f64),
    nodes: NodeClearances,
    min_clearance: f64,
    contact_steps: usize,
}

impl Observer for WindowObserver {
    fn on_step(&mut self, v: &StepView<'_>) {
        if v.t < self.window.0 - 1e-9 || v.t > self.window.1 + 1e-9 {
            return;
        }
        let m = v.measurement;
        self.min_clearance = self.min_clearance.min(m.min_clearance);
        self.contact_steps += usize::from(m.contacts > 0);
        if self.nodes.nodes.len() < m.node_clearance.len() {
            self.nodes.nodes.resize(m.node_clearance.len(), Vec::new());
        }
        self.nodes.t.push(v.t);
        for (k, d) in m.node_clearance.iter().enumerate() {
            self.nodes.nodes[k].push(d * 1e3);
        }
    }
}

fn simulate(
    setup: &Setup,
    options: &CompareOptions,
    kind: PlannerKind,
    adoption: Adoption,
) -> Result<(SimRun, NodeClearances), CompareError> {
    let mut observer = WindowObserver {
        window: options.window,
        nodes: NodeClearances {
            t: vec![],
            nodes: vec![],
        },
        min_clearance: f64::INFINITY,
        contact_steps: 0,
    };
    let run_options = RunOptions {
        planner: kind,
        seed: options.seed,
        baseline: options.baseline.clone(),
        adoption,
        ..RunOptions::default()
    };
    let s = crate::sim::run::run(setup, &run_options, &mut [&mut observer])?;
    Ok((
        SimRun {
            summary_json: crate::export::summary::summary_json(&s, &setup.scene),
            summary: s,
            window_min_clearance_mm: observer.min_clearance * 1e3,
            window_contact_steps: observer.contact_steps,
        },
        observer.nodes,
    ))
}

/// Table 2: GTVP of order `order` over the whole scene, every replan period.
fn order_run(
    scene: &Scene,
    params: &PlannerParams,
    order: usize,
) -> Result<OrderResults, CompareError> {
    let mut p = params.clone();
    p.order = order;
    let mut planner = GtvpPlanner::new(p)?;
    let (mut certified, mut repaired, mut infeasible) = (0, 0, Vec::new());
    let mut times = Vec::new();
    let mut changes = Vec::new();
    let mut largest = (0.0f64, 0.0);
    let mut min_clearance = f64::INFINITY;
    let mut lengths = Vec::new();
    let mut previous: Option<Vec<Vec2>> = None;
    for t in ticks_until(scene.duration, scene.replan_period) {
        let problem = scene.problem_at(t);
        let started = Instant::now();
        let plan = planner.plan(&problem, 0.0);
        times.push(started.elapsed().as_secs_f64() * 1e6);
        let valid = is_valid(&plan, &problem);
        match plan.status {
            _ if !valid => infeasible.push(t),
            PlanStatus::Certified => certified += 1,
            PlanStatus::Repaired => repaired += 1,
            PlanStatus::Infeasible => infeasible.push(t),
        }
        if !valid {
            previous = None;
            continue;
        }
        min_clearance = min_clearance.min(plan.certified_clearance);
        lengths.push(plan.metrics().length * 1e3);
        let samples = sample_path(&plan.pieces, CHANGE_SPACING);
        if let Some(prev) = &previous {
            let c = curve_distance(&samples, prev) * 1e3;
            changes.push(c);
            if c > largest.0 {
                largest = (c, t);
            }
        }
        previous = Some(samples);
    }
    Ok(OrderResults {
        order,
        ticks: times.len(),
        total_plan_time_s: times.iter().sum::<f64>() * 1e-6,
        plan_time_us: Stats::of(&times),
        certified,
        repaired,
        infeasible: infeasible.len(),
        infeasible_t: infeasible,
        largest_change_mm: largest.0,
        largest_change_t: largest.1,
        median_change_mm: Stats::of(&changes).median,
        min_clearance_mm: min_clearance * 1e3,
        median_length_mm: Stats::of(&lengths).median,
    })
}

/// Cores and CPU model, for the report.
fn machine() -> String {
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    format!("{cores} cores, {model}, {}", std::env::consts::OS)
}

fn write_all(scene: &Scene, results: &CompareResults, out: &Path) -> Result<(), CompareError> {
    let fail = |path: &Path, e: &dyn std::fmt::Display| CompareError::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    std::fs::create_dir_all(out).map_err(|e| fail(out, &e))?;
    let write = |name: &str, text: String| {
        let path = out.join(name);
        std::fs::write(&path, text).map_err(|e| fail(&path, &e))
    };
    write(
        file::RESULTS,
        serde_json::to_string_pretty(results).map_err(|e| fail(&out.join(file::RESULTS), &e))?,
    )?;
    write(file::TABLE1, report::table1(results))?;
    write(file::TABLE2, report::table2(results))?;
    write(file::REPORT, report::report(results))?;
    let plot = |name: &str, draw: &dyn Fn(&Path) -> Result<(), String>| {
        let path = out.join(name);
        draw(&path).map_err(|e| fail(&path, &e))
    };
    plot(file::FIG14_PLAN_TIME, &|p| {
        plot::plan_times(results, p, false)
    })?;
    plot(file::FIG14_PLAN_TIME_WINDOW, &|p| {
        plot::plan_times(results, p, true)
    })?;
    plot(file::FIG13_PATHS, &|p| plot::paths(scene, results, None, p))?;
    for (kind, name) in [
        (PlannerKind::Rrt, file::FIG10_RRT),
        (PlannerKind::RrtStar, file::FIG11_RRT_STAR),
        (PlannerKind::RrtConnect, file::FIG12_RRT_CONNECT),
    ] {
        plot(name, &|p| plot::paths(scene, results, Some(kind), p))?;
    }
    plot(file::FIG9_CLEARANCE, &|p| plot::node_clearance(results, p))?;
    Ok(())
}
