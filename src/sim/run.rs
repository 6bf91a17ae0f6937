//! One run of a scene: the loop of one physics step, and the summary.
//!
//! Per step: move the obstacles to their motion law at t; on replan ticks,
//! plan from their poses and maybe adopt the plan; advance the tip and set
//! every motor's target; step rapier; measure the simulated bodies.
//! Observers (the trace writer, the progress bar, the recorder) read each
//! step and change nothing.

use std::path::{Path, PathBuf};
use std::time::Instant;

use super::controller::{
    Adoption, Controller, ControllerConfig, Interval, Mode, ReplanReport, Unavoidable,
};
use super::forecast::{Forecast, Prediction};
use super::measure::{Measurement, measure};
use super::world::{SimError, SimWorld};
use crate::planner::{BaselineParams, PathPlanner, PlanStatus, PlannerKind};
use crate::robot::{RobotError, SnakeModel};
use crate::scene::Scene;
use crate::stats::Stats;

/// A simulated joint this far past its limit (rad) means the physics diverged:
/// the springs are capped at the joint effort and cannot push it there.
const DIVERGED_JOINT_EXCESS: f64 = 0.5;

/// Most physics steps in one run (the summary keeps a plan time per replan).
pub const MAX_STEPS: usize = 10_000_000;

/// Overrides of the scene's timing and robot.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    pub duration: Option<f64>,
    pub dt: Option<f64>,
    pub replan_period: Option<f64>,
    pub robot: Option<PathBuf>,
    /// Which planner the controller replans with (GTVP by default).
    pub planner: PlannerKind,
    /// Seed of a sampling planner's generator.
    pub seed: u64,
    pub baseline: BaselineParams,
    /// When the controller takes a new plan.
    pub adoption: Adoption,
    /// How the controller predicts the obstacles.
    pub prediction: Prediction,
}

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Robot(#[from] RobotError),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error("{0}")]
    Options(String),
    /// A motion law that is not a finite number at some instant of the run.
    #[error("{0}")]
    Motion(String),
}

/// Everything an observer may read about one physics step.
pub struct StepView<'a> {
    pub scene: &'a Scene,
    pub step: usize,
    pub t: f64,
    pub world: &'a SimWorld,
    pub controller: &'a Controller,
    pub measurement: &'a Measurement,
    /// Present on replan steps.
    pub replan: Option<&'a ReplanReport>,
    /// Status of the latest plan.
    pub status: PlanStatus,
    /// Joint targets (feed first) and the joints' actual positions.
    pub targets: &'a [f64],
    pub actual: &'a [f64],
}

pub trait Observer {
    fn on_step(&mut self, view: &StepView<'_>);
}

/// The smallest value of a measure, and when.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Minimum {
    pub value: f64,
    pub t: f64,
}

impl Minimum {
    fn new() -> Self {
        Self {
            value: f64::INFINITY,
            t: 0.0,
        }
    }

    fn take(&mut self, value: f64, t: f64) {
        if value < self.value {
            *self = Self { value, t };
        }
    }
}

/// The outcome of a run (SI units).
#[derive(Debug, Clone, serde::Serialize)]
pub struct RunSummary {
    pub scene: String,
    pub robot: String,
    pub planner: String,
    pub adoption: Adoption,
    pub prediction: Prediction,
    pub duration: f64,
    pub dt: f64,
    pub replan_period: f64,
    pub steps: usize,
    pub replans: usize,
    pub safety_distance: f64,
    pub margin: f64,
    /// Smallest link/obstacle distance over the run, when, which link and obstacle.
    pub min_clearance: Minimum,
    pub min_clearance_link: Option<String>,
    pub min_clearance_obstacle: Option<String>,
    /// Per key node (d1..dN+1).
    pub node_min_clearance: Vec<Minimum>,
    /// Steps with at least one link/obstacle contact, and the most pairs at once.
    pub contact_steps: usize,
    pub max_contacts: usize,
    pub deepest_penetration: f64,
    pub intervals: Vec<Interval>,
    pub holds: usize,
    pub retreats: usize,
    pub infeasible_ticks: usize,
    /// Feasible plans that were not adopted (they would have made the body jump or touch).
    pub rejected_ticks: usize,
    pub plan_time_us: Stats,
    /// Largest |target - actual| over revolute joints (rad), and its RMS over the run.
    pub joint_error_max: f64,
    pub joint_error_rms: f64,
    /// Largest distance between the simulated tip and its target on the path (m).
    pub tip_error_max: f64,
    /// Largest violation of a joint limit by the simulated joints (rad; 0 when within).
    pub joint_limit_excess: f64,
    /// Time the tip first rested at x_end, and the farthest it strayed from x_end after (m).
    pub deployed_at: Option<f64>,
    pub tip_to_end_max: Option<f64>,
    /// Largest joint deflection the paths asked for (rad), and steps with clamped targets.
    pub largest_deflection: f64,
    pub clamped_steps: usize,
    /// When the physics diverged (a link flung away or a joint far past its
    /// limit, which happens when a kinematic obstacle crushes the body): the
    /// run stops there.
    pub diverged_at: Option<f64>,
    /// Moments when no command could keep the safety distance in the forecast.
    pub unavoidable: Vec<Unavoidable>,
    pub wall_seconds: f64,
    pub sim_seconds_per_wall_second: f64,
}

impl RunSummary {
    /// Why `--check` fails, if it does.
    pub fn check_failures(&self) -> Vec<String> {
        let mut out = Vec::new();
        if let Some(t) = self.diverged_at {
            out.push(format!(
                "the physics diverged at t = {t:.2} s (the body was crushed or flung away); the run stopped there"
            ));
        }
        if self.min_clearance.value < self.safety_distance {
            out.push(format!(
                "clearance {:.1} mm at t = {:.2} s is below the safety distance {:.1} mm",
                self.min_clearance.value * 1e3,
                self.min_clearance.t,
                self.safety_distance * 1e3
            ));
        }
        if self.contact_steps > 0 {
            out.push(format!("contacts in {} steps", self.contact_steps));
        }
        for e in &self.unavoidable {
            out.push(format!(
                "no safe command at t = {:.2} s ({}): `{}` closes in at {:.0} mm/s with {:.1} mm left over the safety distance ({:.2} s), retracting takes {:.2} s at {:.0} mm/s",
                e.t,
                if e.unavoidable { "unavoidable" } else { "avoidable: the approach was observable before" },
                e.obstacle,
                e.closing_speed * 1e3,
                (e.clearance - self.safety_distance) * 1e3,
                e.time_to_safety,
                e.time_to_retract,
                e.retract_speed * 1e3
            ));
        }
        if self.infeasible_ticks > 0 {
            out.push(format!(
                "{} replans were infeasible: the task could not be carried out throughout",
                self.infeasible_ticks
            ));
        }
        if self.joint_limit_excess > 1e-3 {
            out.push(format!(
                "joint limits exceeded by {:.4} rad",
                self.joint_limit_excess
            ));
        }
        out
    }
}

/// Run `scene` to the end (or its overridden duration).
pub fn run(
    scene: &Scene,
    options: &RunOptions,
    observers: &mut [&mut dyn Observer],
) -> Result<RunSummary, RunError> {
    let mut scene = scene.clone();
    if let Some(dt) = options.dt {
        scene.dt = dt;
    }
    if let Some(p) = options.replan_period {
        scene.replan_period = p;
    }
    scene.duration = options.duration.unwrap_or(scene.duration);
    let duration = scene.duration;
    for (name, v) in [
        ("--duration", duration),
        ("--dt", scene.dt),
        ("--replan-period", scene.replan_period),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(RunError::Options(format!(
                "{name} {v}: must be a positive number of seconds"
            )));
        }
    }
    let steps = duration / scene.dt;
    if steps > MAX_STEPS as f64 {
        return Err(RunError::Options(format!(
            "{duration} s in steps of {} s is {steps:.0} physics steps; a run may have at most {MAX_STEPS}",
            scene.dt
        )));
    }
    let urdf = options
        .robot
        .clone()
        .unwrap_or_else(|| scene.robot_urdf.clone());
    let robot = SnakeModel::load(&urdf)?;
    let params = scene.planner_params_for(&robot);
    let margin = params.margin;
    let planner = options
        .planner
        .build(&params, &options.baseline, options.seed)
        .map_err(RunError::Options)?;
    run_with(
        &scene,
        &robot,
        &urdf,
        planner,
        margin,
        (options.adoption, options.prediction),
        observers,
    )
}

/// Run `scene` over its duration with a given planner.
pub fn run_with(
    scene: &Scene,
    robot: &SnakeModel,
    urdf: &Path,
    planner: Box<dyn PathPlanner>,
    margin: f64,
    (adoption, prediction): (Adoption, Prediction),
    observers: &mut [&mut dyn Observer],
) -> Result<RunSummary, RunError> {
    let started = Instant::now();
    let duration = scene.duration;
    let mut world = SimWorld::new(scene, robot, urdf)?;
    let every = (scene.replan_period / scene.dt).round().max(1.0) as usize;
    let config = ControllerConfig {
        deploy_speed: scene.task.deploy_speed,
        // Three times the deploy speed, within the feed's velocity limit.
        retreat_speed: (3.0 * scene.task.deploy_speed).min(robot.feed.velocity),
        safety_distance: scene.task.safety_distance,
        hold_buffer: 0.02,
        jump_limit: 0.03,
        adoption,
        replan_period: every as f64 * scene.dt,
        end_time: duration,
    };
    let mut controller = Controller::new(
        planner,
        robot,
        scene.task.start,
        scene.task.start_direction,
        config,
        Forecast::new(prediction, scene),
    );
    let planner_name = controller.planner_name().to_string();

    let shapes: Vec<_> = scene.obstacles.iter().map(|o| o.shape.clone()).collect();
    let steps = (duration / scene.dt).round() as usize;
    let nodes = robot.key_node_count();
    let mut s = RunSummary {
        scene: scene.name.clone(),
        robot: robot.name.clone(),
        planner: planner_name,
        adoption,
        prediction,
        duration,
        dt: scene.dt,
        replan_period: every as f64 * scene.dt,
        steps,
        replans: 0,
        safety_distance: scene.task.safety_distance,
        margin,
        min_clearance: Minimum::new(),
        min_clearance_link: None,
        min_clearance_obstacle: None,
        node_min_clearance: vec![Minimum::new(); nodes],
        contact_steps: 0,
        max_contacts: 0,
        deepest_penetration: 0.0,
        intervals: vec![],
        holds: 0,
        retreats: 0,
        infeasible_ticks: 0,
        rejected_ticks: 0,
        plan_time_us: Stats::default(),
        joint_error_max: 0.0,
        joint_error_rms: 0.0,
        tip_error_max: 0.0,
        joint_limit_excess: 0.0,
        deployed_at: None,
        tip_to_end_max: None,
        largest_deflection: 0.0,
        clamped_steps: 0,
        diverged_at: None,
        unavoidable: vec![],
        wall_seconds: 0.0,
        sim_seconds_per_wall_second: 0.0,
    };
    let mut plan_times = Vec::with_capacity(steps / every + 1);
    let mut status = PlanStatus::Certified;
    let mut error_sq = 0.0;
    let mut error_n = 0usize;
    let mut actual = vec![0.0; robot.joints.len() + 1];
    // No link of an intact body gets farther from x_start than this.
    let reach = 2.0 * (robot.body_length() + (scene.task.end - scene.task.start).norm());
    for step in 1..=steps {
        let t = step as f64 * scene.dt;
        if let Some(fault) = scene.motion_fault(t) {
            return Err(RunError::Motion(fault));
        }
        world.move_obstacles(scene, t);
        let obstacles = scene.obstacles_at(t);
        let report = ((step - 1) % every == 0).then(|| controller.replan(&scene.problem_at(t)));
        if let Some(r) = &report {
            s.replans += 1;
            plan_times.push(r.plan_time_us);
            status = r.plan.status;
            if r.plan.status == PlanStatus::Infeasible {
                s.infeasible_ticks += 1;
            } else if !r.adopted {
                s.rejected_ticks += 1;
            }
        }
        let (q, v) = controller.advance(t, scene.dt, &obstacles);
        for (i, (target, vel)) in q.iter().zip(&v).enumerate() {
            world.drive(i, *target, *vel);
        }
        world.step(t)?;
        let m = measure(&world, &shapes);

        // Bookkeeping on the simulated state.
        actual[0] = world.joint_position(&world.feed);
        for (i, j) in world.joints.iter().enumerate() {
            actual[i + 1] = world.joint_position(j);
        }
        // Past this the measurements mean nothing: stop before recording the step, and say when.
        let far = m
            .link_axes
            .iter()
            .flat_map(|(a, b)| [a, b])
            .map(|p| (p - scene.task.start).norm())
            .fold(0.0, f64::max);
        let excess = actual[1..]
            .iter()
            .zip(&robot.joints)
            .map(|(a, j)| (a - j.upper).max(j.lower - a))
            .fold(0.0, f64::max);
        if far > reach || excess > DIVERGED_JOINT_EXCESS || !far.is_finite() {
            s.diverged_at = Some(t);
            break;
        }
        s.joint_limit_excess = s.joint_limit_excess.max(excess);
        for (a, target) in actual[1..].iter().zip(&q[1..]) {
            let e = (a - target).abs();
            s.joint_error_max = s.joint_error_max.max(e);
            error_sq += e * e;
            error_n += 1;
        }
        let targets = controller.targets();
        s.largest_deflection = s.largest_deflection.max(targets.largest_deflection);
        s.clamped_steps += usize::from(targets.clamped > 0);
        let tip = m.link_axes.last().map(|a| a.1).unwrap_or_default();
        if let Some(target_tip) = targets.realized.last() {
            s.tip_error_max = s.tip_error_max.max((tip - target_tip).norm());
        }
        if s.deployed_at.is_none() && controller.deployed() {
            s.deployed_at = Some(t);
        }
        if s.deployed_at.is_some() {
            let d = (tip - scene.task.end).norm();
            s.tip_to_end_max = Some(s.tip_to_end_max.map_or(d, |x: f64| x.max(d)));
        }
        if m.min_clearance < s.min_clearance.value {
            s.min_clearance = Minimum {
                value: m.min_clearance,
                t,
            };
            if let Some((link, obstacle)) = m.closest {
                s.min_clearance_link = Some(robot.links[link].name.clone());
                s.min_clearance_obstacle = Some(scene.obstacles[obstacle].name.clone());
            }
        }
        for (n, d) in s.node_min_clearance.iter_mut().zip(&m.node_clearance) {
            n.take(*d, t);
        }
        if m.contacts > 0 {
            s.contact_steps += 1;
            s.max_contacts = s.max_contacts.max(m.contacts);
            s.deepest_penetration = s.deepest_penetration.max(m.deepest_penetration);
        }
        let view = StepView {
            scene,
            step,
            t,
            world: &world,
            controller: &controller,
            measurement: &m,
            replan: report.as_ref(),
            status,
            targets: &q,
            actual: &actual,
        };
        for o in observers.iter_mut() {
            o.on_step(&view);
        }
    }
    controller.finish(duration);
    s.intervals = controller.intervals().to_vec();
    s.unavoidable = controller.unavoidable().to_vec();
    s.holds = s
        .intervals
        .iter()
        .filter(|i| i.mode == Mode::Holding)
        .count();
    s.retreats = s
        .intervals
        .iter()
        .filter(|i| i.mode == Mode::Retreating)
        .count();
    s.plan_time_us = Stats::of(&plan_times);
    s.joint_error_rms = if error_n > 0 {
        (error_sq / error_n as f64).sqrt()
    } else {
        0.0
    };
    s.wall_seconds = started.elapsed().as_secs_f64();
    s.sim_seconds_per_wall_second = duration / s.wall_seconds.max(1e-9);
    Ok(s)
}
