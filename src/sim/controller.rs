//! The controller: replans, adopts a path, moves the tip along it, and turns
//! the body's pose into joint targets (follow-the-leader).
//!
//! A new plan is adopted when it is certified (or repaired) and moving the
//! body onto it does not make any key node jump by more than `jump_limit`;
//! a jump means the path switched to the other side of an obstacle through the
//! body (an obstacle crossing the start-end line does that). Otherwise the
//! body keeps its held path: it holds still while the held body stays at
//! least `safety_distance + hold_buffer` clear of every obstacle, and else
//! retreats along its own path (feeding backwards, follow-the-leader in
//! reverse) until it is clear again; it redeploys as soon as a plan can be
//! adopted. Each hold and retreat is recorded as an interval. That is
//! [`Adoption::Checked`], the default; [`Adoption::Always`] takes every
//! feasible plan, as the paper's manipulator does, to show what a planner's
//! paths do to the body.

use std::time::Instant;

use crate::geometry::{Vec2, point_segment_distance, segment_shape_distance};
use crate::planner::{Bezier, Obstacle, PathPlanner, Plan, PlanStatus, PlanningProblem};
use crate::robot::{ArcLengthPath, BodyTargets, FollowTheLeader, SnakeModel};

/// Margin retries per replan when the body placed on a plan is too close.
const MARGIN_RETRIES: usize = 3;
/// Time over which the body moves from one adopted path onto the next (s).
const BLEND: f64 = 0.1;
/// Distance over which the tip decelerates before x_end (m).
const ARRIVAL: f64 = 0.1;
/// Per replan, a remembered extra margin shrinks by this much (m).
const MARGIN_RELAX: f64 = 0.0005;

/// What the body is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// Following the current path, tip moving towards x_end (or resting there).
    Deploying,
    /// Keeping a stale path while it stays clear.
    Holding,
    /// Feeding backwards along the held path.
    Retreating,
}

/// A hold or retreat, from `start` to `end` (s); `end` is `None` while it lasts.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Interval {
    pub mode: Mode,
    pub start: f64,
    pub end: Option<f64>,
}

/// When the controller takes a new plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Adoption {
    /// Only when the body placed on it stays clear and no key node jumps
    /// (the workbench's controller, described above).
    #[default]
    Checked,
    /// Every feasible plan, at once (blended over 0.1 s): the paper's
    /// protocol, where the manipulator follows whatever was planned. Shows
    /// what a planner's paths do to the body; not a safe controller.
    Always,
}

impl Adoption {
    /// The name on the command line and in summaries.
    pub fn name(self) -> &'static str {
        match self {
            Adoption::Checked => "checked",
            Adoption::Always => "always",
        }
    }
}

impl std::str::FromStr for Adoption {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        [Adoption::Checked, Adoption::Always]
            .into_iter()
            .find(|a| a.name() == s)
            .ok_or_else(|| format!("unknown adoption `{s}`: use checked or always"))
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerConfig {
    /// Tip speed along the path when deploying (m/s).
    pub deploy_speed: f64,
    /// Tip speed when retreating (m/s).
    pub retreat_speed: f64,
    pub safety_distance: f64,
    /// Extra clearance a held body must keep before it retreats (m).
    pub hold_buffer: f64,
    /// Largest key-node displacement accepted when adopting a plan (m).
    pub jump_limit: f64,
    pub adoption: Adoption,
}

/// What one replan did.
#[derive(Debug, Clone)]
pub struct ReplanReport {
    pub plan: Plan,
    pub plan_time_us: f64,
    pub adopted: bool,
    /// Largest key-node displacement the plan asked for (m).
    pub jump: f64,
    /// Clearance of the body placed on the plan (m; -inf when infeasible).
    pub body_clearance: f64,
    /// Margin added to the planner's own for this plan (m).
    pub extra_margin: f64,
}

pub struct Controller {
    planner: Box<dyn PathPlanner>,
    mapping: FollowTheLeader,
    config: ControllerConfig,
    link_radius: f64,
    pieces: Vec<Bezier>,
    path: ArcLengthPath,
    s_tip: f64,
    mode: Mode,
    stale: bool,
    intervals: Vec<Interval>,
    targets: BodyTargets,
    extra_margin: f64,
    /// Joint targets (feed first) when the current path was adopted, and the
    /// time left to blend from them to the new path's.
    blend: Option<(Vec<f64>, f64)>,
    /// The last commanded targets (feed first).
    commanded: Vec<f64>,
    /// Why the latest plan was not adopted.
    rejection: Option<Rejection>,
}

/// Why a plan was not adopted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Rejection {
    /// No certified path.
    Infeasible,
    /// The body on the plan would be too close to an obstacle.
    TooClose,
    /// The body would have to jump: the path switched sides through the body.
    Jump,
}

impl Controller {
    pub fn new(
        planner: Box<dyn PathPlanner>,
        robot: &SnakeModel,
        start: Vec2,
        start_direction: f64,
        config: ControllerConfig,
    ) -> Self {
        let direction = Vec2::new(start_direction.cos(), start_direction.sin());
        let mapping = FollowTheLeader::new(robot, start, direction);
        let path = ArcLengthPath::default();
        let targets = mapping.targets(&path, 0.0);
        Self {
            planner,
            mapping,
            config,
            link_radius: robot.link_radius(),
            pieces: Vec::new(),
            path,
            s_tip: 0.0,
            mode: Mode::Deploying,
            stale: true,
            intervals: Vec::new(),
            targets,
            extra_margin: 0.0,
            blend: None,
            commanded: Vec::new(),
            rejection: None,
        }
    }

    pub fn planner_name(&self) -> &str {
        self.planner.name()
    }

    pub fn mode(&self) -> Mode {
        self.mode
    }

    pub fn intervals(&self) -> &[Interval] {
        &self.intervals
    }

    /// The held path's Bezier pieces.
    pub fn pieces(&self) -> &[Bezier] {
        &self.pieces
    }

    /// Tip arc length on the held path, and the held path's length.
    pub fn tip_progress(&self) -> (f64, f64) {
        (self.s_tip, self.path.length())
    }

    /// True once the tip rests at the end of an adopted path.
    pub fn deployed(&self) -> bool {
        !self.stale && self.mode == Mode::Deploying && self.s_tip >= self.path.length() - 1e-9
    }

    pub fn targets(&self) -> &BodyTargets {
        &self.targets
    }

    /// Replan for `problem` (the obstacles now) and adopt the plan if it can be.
    ///
    /// The body that the plan would put in place is checked exactly (links as
    /// capsules on the nodes that the clamped joint targets reach). When it is
    /// closer than `safety_distance + hold_buffer` although the path keeps its
    /// margin (the links, chords of the path, cut across a narrow detour), the
    /// planner is asked again with the margin raised by the shortfall, up to
    /// `MARGIN_RETRIES` times; the raise is remembered and relaxes over ticks.
    pub fn replan(&mut self, problem: &PlanningProblem) -> ReplanReport {
        let started = Instant::now();
        let need = self.config.safety_distance + self.config.hold_buffer;
        self.extra_margin = (self.extra_margin - MARGIN_RELAX).max(0.0);
        let mut attempt = 0;
        let (plan, candidate, path, s_tip, clear) = loop {
            let mut plan = self.planner.plan(problem, self.extra_margin);
            if plan.status == PlanStatus::Infeasible && self.extra_margin > 0.0 {
                // The raise itself may be what cannot be met: fall back to the planner's own margin.
                self.extra_margin = 0.0;
                plan = self.planner.plan(problem, 0.0);
            }
            if plan.status == PlanStatus::Infeasible {
                break (plan, None, None, 0.0, f64::NEG_INFINITY);
            }
            let path = ArcLengthPath::from_pieces(&plan.pieces);
            let s_tip = self.tip_on(&path);
            let candidate = self.mapping.targets(&path, s_tip);
            let clear = body_clearance(&candidate.realized, &problem.obstacles, self.link_radius);
            if clear >= need
                || attempt == MARGIN_RETRIES
                || self.config.adoption == Adoption::Always
            {
                break (plan, Some(candidate), Some(path), s_tip, clear);
            }
            attempt += 1;
            self.extra_margin += need - clear + 0.002;
        };
        let plan_time_us = started.elapsed().as_secs_f64() * 1e6;
        let mut jump = 0.0;
        let mut adopted = false;
        if let (Some(candidate), Some(path)) = (candidate, path) {
            jump = max_displacement(&candidate.realized, &self.targets.realized);
            let acceptable = jump <= self.config.jump_limit && clear >= need;
            if acceptable || self.config.adoption == Adoption::Always {
                self.pieces = plan.pieces.clone();
                self.path = path;
                self.s_tip = s_tip;
                self.stale = false;
                self.set_mode(Mode::Deploying, None);
                // Move onto the new path over BLEND seconds instead of in one step.
                if jump > 0.0 && !self.commanded.is_empty() {
                    self.blend = Some((self.commanded.clone(), BLEND));
                }
                adopted = true;
            }
        }
        self.rejection = match (adopted, plan.status) {
            (true, _) => None,
            (false, PlanStatus::Infeasible) => Some(Rejection::Infeasible),
            (false, _) if clear < need => Some(Rejection::TooClose),
            (false, _) => Some(Rejection::Jump),
        };
        if !adopted {
            self.stale = true;
        }
        ReplanReport {
            plan,
            plan_time_us,
            adopted,
            jump,
            body_clearance: clear,
            extra_margin: self.extra_margin,
        }
    }

    /// Where the tip goes on a new path: the end when it rests at the end now, else the same arc length.
    fn tip_on(&self, path: &ArcLengthPath) -> f64 {
        if self.path.is_empty() {
            return self.s_tip.min(path.length());
        }
        if self.s_tip >= self.path.length() - 1e-9 {
            path.length()
        } else {
            self.s_tip.min(path.length())
        }
    }

    fn set_mode(&mut self, mode: Mode, t: Option<f64>) {
        if mode == self.mode {
            return;
        }
        if let (Some(t), Some(last)) = (t, self.intervals.last_mut())
            && last.end.is_none()
        {
            last.end = Some(t);
        }
        if mode != Mode::Deploying {
            self.intervals.push(Interval {
                mode,
                start: t.unwrap_or(0.0),
                end: None,
            });
        }
        self.mode = mode;
    }

    /// Advance the body by `dt` at time `t` with the obstacles `obstacles`; returns
    /// the joint targets and their velocities (feed first).
    pub fn advance(&mut self, t: f64, dt: f64, obstacles: &[Obstacle]) -> (Vec<f64>, Vec<f64>) {
        if self.stale {
            let clear = body_clearance(&self.targets.realized, obstacles, self.link_radius);
            let hold = self.config.safety_distance + self.config.hold_buffer;
            let retracted = self.s_tip <= 0.0;
            let mode = match (self.rejection, self.mode) {
                _ if retracted => Mode::Holding,
                // A path exists on the other side: back off until the body can move onto it.
                (Some(Rejection::Jump), _) => Mode::Retreating,
                _ if clear < hold => Mode::Retreating,
                // Retreat until clear with room to spare, then hold.
                (_, Mode::Retreating) if clear < hold + self.config.hold_buffer => Mode::Retreating,
                _ => Mode::Holding,
            };
            self.set_mode(mode, Some(t));
        } else {
            // A fresh adoption closes any open interval at this time.
            if let Some(last) = self.intervals.last_mut()
                && last.end.is_none()
            {
                last.end = Some(t);
            }
        }
        match self.mode {
            Mode::Deploying => {
                // Slow down over the last ARRIVAL metres so the tip arrives without overshoot or lag.
                let remaining = (self.path.length() - self.s_tip).max(0.0);
                let speed = self
                    .config
                    .deploy_speed
                    .min(self.config.deploy_speed * (remaining / ARRIVAL).sqrt())
                    .max(0.01);
                self.s_tip = (self.s_tip + speed * dt).min(self.path.length());
            }
            Mode::Holding => {}
            Mode::Retreating => self.s_tip = (self.s_tip - self.config.retreat_speed * dt).max(0.0),
        }
        let targets = self.mapping.targets(&self.path, self.s_tip);
        let mut q = Vec::with_capacity(targets.joints.len() + 1);
        q.push(targets.feed);
        q.extend_from_slice(&targets.joints);
        if let Some((from, left)) = &mut self.blend {
            *left -= dt;
            // Smoothstep from the old targets to the new: no velocity jump at either end.
            let x = (1.0 - *left / BLEND).clamp(0.0, 1.0);
            let w = x * x * (3.0 - 2.0 * x);
            for (a, b) in q.iter_mut().zip(from.iter()) {
                *a = b + (*a - b) * w;
            }
            if *left <= 0.0 {
                self.blend = None;
            }
        }
        let v = if self.commanded.len() == q.len() {
            q.iter()
                .zip(&self.commanded)
                .map(|(a, b)| (a - b) / dt)
                .collect()
        } else {
            vec![0.0; q.len()]
        };
        self.commanded.clone_from(&q);
        self.targets = targets;
        (q, v)
    }

    /// Close open intervals at the end of the run.
    pub fn finish(&mut self, t: f64) {
        if let Some(last) = self.intervals.last_mut()
            && last.end.is_none()
        {
            last.end = Some(t);
        }
    }
}

/// Largest distance between corresponding key nodes.
fn max_displacement(a: &[Vec2], b: &[Vec2]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max)
}

/// Surface clearance of the body (links as capsules of `radius` on the node chain) to the obstacles.
pub fn body_clearance(nodes: &[Vec2], obstacles: &[Obstacle], radius: f64) -> f64 {
    let mut best = f64::INFINITY;
    for o in obstacles {
        let (center, reach) = o.shape.bounding_circle();
        for w in nodes.windows(2) {
            // The bounding circle bounds the distance from below; only a nearer chance needs the exact distance.
            if point_segment_distance(center, w[0], w[1]) - reach - radius >= best {
                continue;
            }
            best = best.min(segment_shape_distance(w[0], w[1], &o.shape) - radius);
        }
    }
    best
}
