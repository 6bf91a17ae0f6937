//! One run of a scene: the loop of one physics step, and the summary.
//!
//! Per step: move the obstacles to their motion law at t; on replan ticks,
//! plan from their poses and maybe adopt the plan; advance the tip and set
//! every motor's target; step rapier; measure the simulated bodies.
//! Observers (the trace writer, the progress bar, the recorder) read each
//! step and change nothing.

use std::time::Instant;

use super::controller::{
    Adoption, Controller, ControllerConfig, Interval, Mode, Rejection, ReplanReport, Unavoidable,
};
use super::forecast::{Forecast, Prediction};
use super::measure::{Measurement, measure};
use super::world::{SimError, SimWorld};
use crate::geometry::{Shape, Units, Vec2};
use crate::planner::{BaselineParams, ParamError, PathPlanner, PlanStatus, PlannerKind};
use crate::robot::SnakeModel;
use crate::scene::{Scene, Setup};
use crate::stats::Stats;

/// A simulated joint this far past its limit (rad) means the physics diverged:
/// the springs are capped at the joint effort and cannot push it there.
const DIVERGED_JOINT_EXCESS: f64 = 0.5;

/// Most physics steps in one run (the summary keeps a plan time per replan).
pub const MAX_STEPS: usize = 10_000_000;

/// Overrides of the scene's timing, and the controller's choices.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    pub duration: Option<f64>,
    pub dt: Option<f64>,
    pub replan_period: Option<f64>,
    /// Which planner the controller replans with (GTVP by default).
    pub planner: PlannerKind,
    /// Seed of a sampling planner's generator.
    pub seed: u64,
    pub baseline: BaselineParams,
    /// When the controller takes a new plan.
    pub adoption: Adoption,
    /// How the controller predicts the obstacles.
    pub prediction: Prediction,
    /// How far ahead (s) the controller's plans go round the obstacles'
    /// forecast sweeps; 0: not at all ([`ControllerConfig::anticipation`]).
    pub anticipation: f64,
}

/// The controller's choices a run is made with.
#[derive(Debug, Clone, Copy, Default)]
pub struct Choices {
    pub adoption: Adoption,
    pub prediction: Prediction,
    pub anticipation: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error("planner parameters: {0}")]
    Params(#[from] ParamError),
    /// A timing (`duration`, `dt` or `replan_period`) that is not a positive
    /// number of seconds.
    #[error("{field} {value}: must be a positive number of seconds")]
    Timing { field: &'static str, value: f64 },
    #[error(
        "{duration} s in steps of {dt} s is {steps:.0} physics steps; a run may have at most {MAX_STEPS}"
    )]
    TooManySteps { duration: f64, dt: f64, steps: f64 },
    /// A motion law that is not a finite number at some instant of the run.
    #[error("{0}")]
    Motion(String),
}

/// The tip is "at x_end" within this (m).
pub const AT_END: f64 = 0.005;
/// How long after retracting would have been done (s) an approach listed
/// as unavoidable still excuses steps below the safety distance.
pub const APPROACH_SLACK: f64 = 1.0;

/// The parts of a physics step the time budget splits it into, in order.
/// `planning`, `placing`, `look_ahead` and `judging` happen on replan steps only.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Part {
    /// Obstacles to their motion law at t (kinematic bodies, the problem).
    Obstacles,
    /// Inside the planner, margin retries included.
    Planning,
    /// Placing the body on each plan and checking it; adopting.
    Placing,
    /// Planning ahead on the predicted obstacles, the way-out check.
    LookAhead,
    /// Judging the placed plan against the forecast, and adopting it.
    Judging,
    /// The controller's advance: forecast, mode, joint targets, motor commands.
    Controller,
    /// The rapier step.
    Physics,
    /// Measuring the simulated bodies (parry3d), the joints, divergence.
    Measurement,
    /// The summary's bookkeeping.
    Bookkeeping,
    /// Trace writer, recorder, progress bar.
    Observers,
}

impl Part {
    pub const ALL: [Part; 10] = [
        Part::Obstacles,
        Part::Planning,
        Part::Placing,
        Part::LookAhead,
        Part::Judging,
        Part::Controller,
        Part::Physics,
        Part::Measurement,
        Part::Bookkeeping,
        Part::Observers,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Part::Obstacles => "obstacles",
            Part::Planning => "planning",
            Part::Placing => "placing",
            Part::LookAhead => "look_ahead",
            Part::Judging => "judging",
            Part::Controller => "controller",
            Part::Physics => "physics",
            Part::Measurement => "measurement",
            Part::Bookkeeping => "bookkeeping",
            Part::Observers => "observers",
        }
    }

    /// Timed on replan steps only.
    pub fn per_replan(self) -> bool {
        matches!(
            self,
            Part::Planning | Part::Placing | Part::LookAhead | Part::Judging
        )
    }
}

/// Where the wall time of a run went, for one part of the step.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PartTime {
    pub part: Part,
    /// Per physics step, or per replan for the replan's parts (us).
    pub us: Stats,
    /// Over the whole run (s).
    pub total_s: f64,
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

impl Default for Minimum {
    fn default() -> Self {
        Self {
            value: f64::INFINITY,
            t: 0.0,
        }
    }
}

impl Minimum {
    /// Keep `value` if it is smaller; true when it was.
    fn take(&mut self, value: f64, t: f64) -> bool {
        let smaller = value < self.value;
        if smaller {
            *self = Self { value, t };
        }
        smaller
    }
}

/// The outcome of a run (SI units).
#[derive(Debug, Clone, serde::Serialize)]
pub struct RunSummary {
    pub scene: String,
    /// The units [`Self::check_failures`] speaks (the scene's).
    #[serde(skip)]
    pub units: Units,
    pub robot: String,
    pub planner: String,
    pub adoption: Adoption,
    pub prediction: Prediction,
    /// Seconds of forecast sweep the plans went round (0: none).
    pub anticipation: f64,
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
    /// The rejected ticks by why, in [`Rejection::ALL`]'s order (all but
    /// `Infeasible`, counted in `infeasible_ticks`).
    pub rejected_by: Vec<(Rejection, usize)>,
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
    /// Steps whose measured clearance was below the safety distance.
    pub below_safety_steps: usize,
    /// Of those, the steps during an approach listed as unavoidable (the
    /// closest obstacle's, from its entry until retracting would have been
    /// done, plus [`APPROACH_SLACK`]).
    pub unavoidable_below_safety_steps: usize,
    /// The task's share: of the steps with a feasible plan after the tip
    /// first reached x_end with one, the fraction with the tip within
    /// [`AT_END`] of x_end (none until it got there).
    pub tip_at_end_fraction: Option<f64>,
    /// Feasible plans that passed an obstacle near them on the other side
    /// than the plan before: each forces a deployed body to retract past
    /// it. With none and no infeasible tick, one plan class exists
    /// throughout and the tip can stay at x_end.
    pub side_switches: usize,
    /// Plans adopted although a key node moved more than the jump limit:
    /// deformations, blended onto (every obstacle on its side, the blend clear).
    pub deformations: usize,
    /// Largest joint deflection the paths asked for (rad), and steps with clamped targets.
    pub largest_deflection: f64,
    pub clamped_steps: usize,
    /// Steps a deploying tip held where it was because its next step would
    /// clamp a joint the present targets do not (the mode stays deploying:
    /// it goes on as soon as a plan it can follow comes).
    pub leap_hold_steps: usize,
    /// When the physics diverged (a link flung away or a joint far past its
    /// limit, which happens when a kinematic obstacle crushes the body): the
    /// run stops there.
    pub diverged_at: Option<f64>,
    /// Moments when no command could keep the safety distance in the forecast.
    pub unavoidable: Vec<Unavoidable>,
    /// The time budget: where the wall time went, part by part.
    pub timing: Vec<PartTime>,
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
                "clearance {} at t = {:.2} s is below the safety distance {}",
                self.units.length(self.min_clearance.value),
                self.min_clearance.t,
                self.units.length(self.safety_distance)
            ));
        }
        if self.contact_steps > 0 {
            out.push(format!("contacts in {} steps", self.contact_steps));
        }
        for e in &self.unavoidable {
            out.push(format!(
                "no safe command at t = {:.2} s ({}): `{}` closes in at {} with {} left over the safety distance ({:.2} s), retracting takes {:.2} s at {}",
                e.t,
                if e.unavoidable { "unavoidable" } else { "avoidable: the approach was observable before" },
                e.obstacle,
                self.units.speed(e.closing_speed),
                self.units.length(e.clearance - self.safety_distance),
                e.time_to_safety,
                e.time_to_retract,
                self.units.speed(e.retract_speed)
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

/// Run the setup's scene to its end (or the overridden duration).
pub fn run(
    setup: &Setup,
    options: &RunOptions,
    observers: &mut [&mut dyn Observer],
) -> Result<RunSummary, RunError> {
    let scene = options.timed(&setup.scene)?;
    let planner = setup.planner(options.planner, &options.baseline, options.seed)?;
    let setup = Setup {
        scene,
        ..setup.clone()
    };
    run_with(
        &setup,
        planner,
        Choices {
            adoption: options.adoption,
            prediction: options.prediction,
            anticipation: options.anticipation,
        },
        observers,
    )
}

impl RunOptions {
    /// The scene with this run's timing, each value checked.
    fn timed(&self, scene: &Scene) -> Result<Scene, RunError> {
        let mut scene = scene.clone();
        scene.dt = self.dt.unwrap_or(scene.dt);
        scene.replan_period = self.replan_period.unwrap_or(scene.replan_period);
        scene.duration = self.duration.unwrap_or(scene.duration);
        for (field, value) in [
            ("duration", scene.duration),
            ("dt", scene.dt),
            ("replan_period", scene.replan_period),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(RunError::Timing { field, value });
            }
        }
        let steps = scene.duration / scene.dt;
        if steps > MAX_STEPS as f64 {
            return Err(RunError::TooManySteps {
                duration: scene.duration,
                dt: scene.dt,
                steps,
            });
        }
        Ok(scene)
    }
}

/// Run the setup's scene over its duration with a given planner.
pub fn run_with(
    setup: &Setup,
    planner: Box<dyn PathPlanner>,
    choices: Choices,
    observers: &mut [&mut dyn Observer],
) -> Result<RunSummary, RunError> {
    let started = Instant::now();
    let mut run = Run::new(setup, planner, choices)?;
    for step in 1..=run.steps {
        if run.step(step, observers)? == Flow::Diverged {
            break;
        }
    }
    Ok(run.finish(started))
}

/// Whether the run goes on after a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Flow {
    Continue,
    /// The physics diverged: the measurements past this mean nothing.
    Diverged,
}

/// One run in progress: the world, the controller and the summary so far.
struct Run<'a> {
    scene: &'a Scene,
    robot: &'a SnakeModel,
    world: SimWorld,
    controller: Controller,
    shapes: Vec<Shape>,
    steps: usize,
    /// Physics steps per replan.
    every: usize,
    /// No link of an intact body gets farther from x_start than this (m).
    reach: f64,
    /// The joints' simulated positions, feed first.
    actual: Vec<f64>,
    status: PlanStatus,
    summary: SummaryBuilder<'a>,
}

impl<'a> Run<'a> {
    fn new(
        setup: &'a Setup,
        planner: Box<dyn PathPlanner>,
        choices: Choices,
    ) -> Result<Self, RunError> {
        let (scene, robot) = (&setup.scene, &setup.robot);
        let world = SimWorld::new(scene, robot, &setup.urdf)?;
        let every = (scene.replan_period / scene.dt).round().max(1.0) as usize;
        let mut config =
            ControllerConfig::new(scene, robot, choices.adoption, every as f64 * scene.dt);
        config.anticipation = choices.anticipation;
        let controller = Controller::new(
            planner,
            robot,
            scene.task.start,
            scene.task.start_direction,
            config,
            Forecast::new(choices.prediction, scene),
        );
        let steps = (scene.duration / scene.dt).round() as usize;
        let summary = SummaryBuilder::new(setup, &controller, choices, steps, every);
        Ok(Self {
            scene,
            robot,
            world,
            controller,
            shapes: scene.obstacles.iter().map(|o| o.shape.clone()).collect(),
            steps,
            every,
            reach: 2.0 * (robot.body_length() + (scene.task.end - scene.task.start).norm()),
            actual: vec![0.0; robot.joints.len() + 1],
            status: PlanStatus::Certified,
            summary,
        })
    }

    /// One physics step, as a list of stages, each timed.
    fn step(&mut self, step: usize, observers: &mut [&mut dyn Observer]) -> Result<Flow, RunError> {
        let t = step as f64 * self.scene.dt;
        let mut clock = Clock::start();
        if let Some(fault) = self.scene.motion_fault(t) {
            return Err(RunError::Motion(fault));
        }
        self.world.move_obstacles(self.scene, t);
        clock.lap(&mut self.summary, Part::Obstacles);
        let report = self.replan_if_due(step, t);
        if let Some(r) = &report {
            self.summary.time(Part::Planning, r.planner_us);
            self.summary
                .time(Part::Placing, r.plan_time_us - r.planner_us);
            self.summary.time(Part::LookAhead, r.look_ahead_us);
            self.summary.time(Part::Judging, r.judging_us);
            clock.skip();
        }
        let targets = self.drive_motors(t);
        clock.lap(&mut self.summary, Part::Controller);
        self.world.step(t)?;
        clock.lap(&mut self.summary, Part::Physics);
        let m = measure(&self.world, &self.shapes);
        self.read_joints();
        let excess = joint_limit_excess(&self.actual, self.robot);
        if self.diverged(&m, excess) {
            self.summary.diverged_at(t);
            return Ok(Flow::Diverged);
        }
        self.controller
            .observe_body(m.link_axes.iter().map(|(_, end)| *end));
        clock.lap(&mut self.summary, Part::Measurement);
        self.summary.step(
            t,
            &m,
            (&self.actual, &targets, excess),
            (&self.controller, self.status),
        );
        clock.lap(&mut self.summary, Part::Bookkeeping);
        let view = StepView {
            scene: self.scene,
            step,
            t,
            world: &self.world,
            controller: &self.controller,
            measurement: &m,
            replan: report.as_ref(),
            status: self.status,
            targets: &targets,
            actual: &self.actual,
        };
        for o in observers.iter_mut() {
            o.on_step(&view);
        }
        clock.lap(&mut self.summary, Part::Observers);
        Ok(Flow::Continue)
    }

    /// On a replan tick: plan from the obstacles' poses at `t`, maybe adopt.
    fn replan_if_due(&mut self, step: usize, t: f64) -> Option<ReplanReport> {
        if !(step - 1).is_multiple_of(self.every) {
            return None;
        }
        let report = self.controller.replan(&self.scene.problem_at(t));
        self.status = report.plan.status;
        self.summary.replan(&report);
        Some(report)
    }

    /// Advance the controller and set every motor's target; the targets, feed first.
    fn drive_motors(&mut self, t: f64) -> Vec<f64> {
        let obstacles = self.scene.obstacles_at(t);
        let (q, v) = self.controller.advance(t, self.scene.dt, &obstacles);
        for (i, (target, velocity)) in q.iter().zip(&v).enumerate() {
            self.world.drive(i, *target, *velocity);
        }
        q
    }

    fn read_joints(&mut self) {
        self.actual[0] = self.world.joint_position(&self.world.feed);
        for (i, j) in self.world.joints.iter().enumerate() {
            self.actual[i + 1] = self.world.joint_position(j);
        }
    }

    /// A link flung beyond reach or a joint far past its limit (`excess`,
    /// rad; a kinematic obstacle crushed the body): the physics diverged.
    fn diverged(&self, m: &Measurement, excess: f64) -> bool {
        let far = m
            .link_axes
            .iter()
            .flat_map(|(a, b)| [a, b])
            .map(|p| (p - self.scene.task.start).norm())
            .fold(0.0, f64::max);
        far > self.reach || !far.is_finite() || excess > DIVERGED_JOINT_EXCESS
    }

    fn finish(mut self, started: Instant) -> RunSummary {
        self.controller.finish(self.scene.duration);
        self.summary
            .finish(&self.controller, started.elapsed().as_secs_f64())
    }
}

/// Laps of one step's stages.
struct Clock(Instant);

impl Clock {
    fn start() -> Self {
        Self(Instant::now())
    }

    /// The time since the last lap goes to `part`.
    fn lap(&mut self, summary: &mut SummaryBuilder<'_>, part: Part) {
        let now = Instant::now();
        summary.time(part, (now - self.0).as_secs_f64() * 1e6);
        self.0 = now;
    }

    /// A stage timed on its own (the replan reports its parts).
    fn skip(&mut self) {
        self.0 = Instant::now();
    }
}

/// Largest violation of a joint limit (rad; 0 or less when all are within).
fn joint_limit_excess(actual: &[f64], robot: &SnakeModel) -> f64 {
    actual[1..]
        .iter()
        .zip(&robot.joints)
        .map(|(a, j)| (a - j.upper).max(j.lower - a))
        .fold(0.0, f64::max)
}

/// The one builder of [`RunSummary`]: fixed fields at the start, then what
/// each replan and each step adds, then the totals at the end.
struct SummaryBuilder<'a> {
    scene: &'a Scene,
    robot: &'a SnakeModel,
    summary: RunSummary,
    plan_times: Vec<f64>,
    /// Per part of [`Part::ALL`], the times of each step or replan (us; f32
    /// keeps a run of MAX_STEPS within a few hundred MB).
    times: Vec<Vec<f32>>,
    error_sq: f64,
    error_n: usize,
    /// Steps with a feasible plan since the tip first reached x_end with
    /// one, and of those, the steps with the tip at x_end.
    task_steps: Option<(usize, usize)>,
}

impl<'a> SummaryBuilder<'a> {
    fn new(
        setup: &'a Setup,
        controller: &Controller,
        choices: Choices,
        steps: usize,
        every: usize,
    ) -> Self {
        let scene = &setup.scene;
        let summary = RunSummary {
            scene: scene.name.clone(),
            units: scene.units,
            robot: setup.robot.name.clone(),
            planner: controller.planner_name().to_string(),
            adoption: choices.adoption,
            prediction: choices.prediction,
            anticipation: choices.anticipation,
            duration: scene.duration,
            dt: scene.dt,
            replan_period: every as f64 * scene.dt,
            steps,
            replans: 0,
            safety_distance: scene.task.safety_distance,
            margin: setup.params.margin,
            min_clearance: Minimum::default(),
            min_clearance_link: None,
            min_clearance_obstacle: None,
            node_min_clearance: vec![Minimum::default(); setup.robot.key_node_count()],
            contact_steps: 0,
            max_contacts: 0,
            deepest_penetration: 0.0,
            intervals: vec![],
            holds: 0,
            retreats: 0,
            infeasible_ticks: 0,
            rejected_ticks: 0,
            // Infeasible ticks are counted on their own (`infeasible_ticks`).
            rejected_by: Rejection::ALL
                .iter()
                .filter(|&&r| r != Rejection::Infeasible)
                .map(|&r| (r, 0))
                .collect(),
            plan_time_us: Stats::default(),
            joint_error_max: 0.0,
            joint_error_rms: 0.0,
            tip_error_max: 0.0,
            joint_limit_excess: 0.0,
            deployed_at: None,
            tip_to_end_max: None,
            below_safety_steps: 0,
            unavoidable_below_safety_steps: 0,
            tip_at_end_fraction: None,
            largest_deflection: 0.0,
            clamped_steps: 0,
            leap_hold_steps: 0,
            diverged_at: None,
            unavoidable: vec![],
            side_switches: 0,
            deformations: 0,
            timing: vec![],
            wall_seconds: 0.0,
            sim_seconds_per_wall_second: 0.0,
        };
        Self {
            scene,
            robot: &setup.robot,
            summary,
            plan_times: Vec::with_capacity(steps / every + 1),
            times: Part::ALL
                .iter()
                .map(|p| {
                    Vec::with_capacity(if p.per_replan() {
                        steps / every + 1
                    } else {
                        steps
                    })
                })
                .collect(),
            error_sq: 0.0,
            error_n: 0,
            task_steps: None,
        }
    }

    fn replan(&mut self, r: &ReplanReport) {
        let s = &mut self.summary;
        s.replans += 1;
        self.plan_times.push(r.plan_time_us);
        if r.plan.status == PlanStatus::Infeasible {
            s.infeasible_ticks += 1;
        } else if !r.adopted {
            s.rejected_ticks += 1;
            if let Some(why) = r.rejection
                && let Some(count) = s.rejected_by.iter_mut().find(|(w, _)| *w == why)
            {
                count.1 += 1;
            }
        }
    }

    /// `us` microseconds spent in `part` (`Part::ALL` lists the parts in
    /// declaration order, so a part's discriminant is its index).
    fn time(&mut self, part: Part, us: f64) {
        self.times[part as usize].push(us as f32);
    }

    fn diverged_at(&mut self, t: f64) {
        self.summary.diverged_at = Some(t);
    }

    /// What one physics step adds: tracking (the joints' simulated
    /// positions against their targets, and how far past their limits they
    /// are), the tip, clearances, contacts.
    fn step(
        &mut self,
        t: f64,
        m: &Measurement,
        (actual, q, excess): (&[f64], &[f64], f64),
        (controller, status): (&Controller, PlanStatus),
    ) {
        let (scene, robot) = (self.scene, self.robot);
        let s = &mut self.summary;
        s.joint_limit_excess = s.joint_limit_excess.max(excess);
        for (a, target) in actual[1..].iter().zip(&q[1..]) {
            let e = (a - target).abs();
            s.joint_error_max = s.joint_error_max.max(e);
            self.error_sq += e * e;
            self.error_n += 1;
        }
        let targets = controller.targets();
        s.largest_deflection = s.largest_deflection.max(targets.largest_deflection);
        s.clamped_steps += usize::from(targets.clamped > 0);
        s.leap_hold_steps += usize::from(controller.held_for_a_leap());
        let tip: Vec2 = m.link_axes.last().map(|a| a.1).unwrap_or_default();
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
        if m.min_clearance < scene.task.safety_distance {
            s.below_safety_steps += 1;
            let closest = m.closest.map(|(_, o)| scene.obstacles[o].name.as_str());
            let excused = controller.unavoidable().iter().any(|e| {
                e.unavoidable
                    && Some(e.obstacle.as_str()) == closest
                    && (e.t..=e.t + e.time_to_retract + APPROACH_SLACK).contains(&t)
            });
            s.unavoidable_below_safety_steps += usize::from(excused);
        }
        let at_end = (tip - scene.task.end).norm() <= AT_END;
        if status != PlanStatus::Infeasible {
            if at_end && self.task_steps.is_none() {
                self.task_steps = Some((0, 0));
            }
            if let Some((feasible, there)) = &mut self.task_steps {
                *feasible += 1;
                *there += usize::from(at_end);
            }
        }
        if s.min_clearance.take(m.min_clearance, t)
            && let Some((link, obstacle)) = m.closest
        {
            s.min_clearance_link = Some(robot.links[link].name.clone());
            s.min_clearance_obstacle = Some(scene.obstacles[obstacle].name.clone());
        }
        for (n, d) in s.node_min_clearance.iter_mut().zip(&m.node_clearance) {
            n.take(*d, t);
        }
        if m.contacts > 0 {
            s.contact_steps += 1;
            s.max_contacts = s.max_contacts.max(m.contacts);
            s.deepest_penetration = s.deepest_penetration.max(m.deepest_penetration);
        }
    }

    fn finish(self, controller: &Controller, wall_seconds: f64) -> RunSummary {
        let mut s = self.summary;
        s.intervals = controller.intervals().to_vec();
        s.unavoidable = controller.unavoidable().to_vec();
        s.side_switches = controller.side_switches();
        s.deformations = controller.deformations();
        let count = |mode| s.intervals.iter().filter(|i| i.mode == mode).count();
        s.holds = count(Mode::Holding);
        s.retreats = count(Mode::Retreating);
        s.plan_time_us = Stats::of(&self.plan_times);
        s.tip_at_end_fraction = self
            .task_steps
            .map(|(feasible, there)| there as f64 / feasible as f64);
        s.joint_error_rms = if self.error_n > 0 {
            (self.error_sq / self.error_n as f64).sqrt()
        } else {
            0.0
        };
        s.timing = Part::ALL
            .iter()
            .zip(&self.times)
            .map(|(&part, v)| {
                let us: Vec<f64> = v.iter().map(|&x| f64::from(x)).collect();
                PartTime {
                    part,
                    us: Stats::of(&us),
                    total_s: us.iter().sum::<f64>() * 1e-6,
                }
            })
            .collect();
        s.wall_seconds = wall_seconds;
        s.sim_seconds_per_wall_second = s.duration / wall_seconds.max(1e-9);
        s
    }
}

#[cfg(test)]
mod tests {
    use super::Part;

    #[test]
    fn every_part_is_listed_at_its_discriminant() {
        // SummaryBuilder::time indexes its buffers by `part as usize`.
        for (i, part) in Part::ALL.iter().enumerate() {
            assert_eq!(*part as usize, i, "{}", part.name());
        }
    }
}
