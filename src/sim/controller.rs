//! The controller: replans, adopts a path, moves the tip along it, and turns
//! the body's pose into joint targets (follow-the-leader).
//!
//! A new plan is adopted when it is certified (or repaired), the body can
//! follow it (every joint within its URDF limit at every tip position,
//! [`FollowTheLeader::followable`]) and moving the
//! body onto it does not make any key node jump by more than `jump_limit`;
//! a jump means the path switched to the other side of an obstacle through the
//! body (an obstacle crossing the start-end line does that). A larger move
//! with every obstacle on its side is a deformation, blended onto when the
//! blend keeps the distance on the predicted obstacles: as the last way out
//! when the retreat would not keep it (up to `DEFORM_LIMIT`;
//! `DEFORM_LIMIT_IN_BUFFER` while the retreat still keeps the bare safety
//! distance), and, for a body at x_end, up to `DEFORM_LIMIT_AT_END` (120 mm)
//! while the retreat keeps the floor of every command and no side switch
//! is foreseen (60 mm with one foreseen, and on plans round the forecast
//! sweeps; a change in the plan's passing points or route moves the body
//! that much on the same side).
//! Otherwise the
//! body keeps its held path: it holds still while the held body stays at
//! least `safety_distance + hold_buffer` clear of every obstacle, and else
//! retreats along its own path (feeding backwards, follow-the-leader in
//! reverse) until it is clear again; it redeploys as soon as a plan can be
//! adopted. A refused switch sends it back; a refused deformation does only
//! while the tip is more than `NEAR_END` short of x_end (nearer, the body
//! goes on along the held path while that is safe; a body at x_end holds
//! for it while holding is safe). Each hold and retreat is recorded as an
//! interval.
//!
//! Every command keeps a way out open (a backup manoeuvre, checked on the
//! predicted obstacles): deploying on a new plan for one replan period, or
//! holding for one, and then retreating at full speed must keep the safety
//! distance (plus `PREDICT_BUFFER`) over the whole retreat. A command that
//! fails it is not taken: the body holds, or retreats while the retreat is
//! still safe, instead of waiting until the side flips with an obstacle
//! already on its way back. Near the end of the run, plans ahead that reach
//! the end and keep the body clear (none of them a change of route beyond
//! the largest blend taken) are a way out too (nothing needs a
//! retreat after the run), except for a body that is retreating: it
//! deploys again only with a retreat checked. A body brought there by them alone keeps
//! following fresh plans that place it with room while no retreat is
//! foreseen safe. A hold allows for the lag measured in retreats, the
//! motion it ends in, and every forecast for the lag its sharpest turns
//! will add (`WHIP_LAG`): a body at rest lags nothing, but its retreat
//! over sharp bends may. A plan refused only for what is foreseen (it is
//! certified on the obstacles as they are, on the same sides; a move beyond
//! the jump limit only when it passed as a deformation) becomes the
//! path the body holds or retreats along when retreating along the held
//! path would come within the safety distance in the forecast and along the
//! plan would not come closer: a retreat does not follow a path the
//! obstacles have moved onto. A plan adopted during a blend takes over the
//! blend's rest at a steady pace. When a side switch through the body is foreseen
//! and the way out closes, or retracting behind it becomes urgent, the
//! retreat is committed: no plan is adopted until the tip is behind the
//! switch. Before that, the tip deploys only as far as it can get back from
//! in time (`Ahead::deploy_cap`).
//!
//! The tip moves no faster than the joints can follow: where a step would
//! ask a joint (or the feed) more than `SPEED_SHARE` of its URDF velocity
//! limit, it is shortened (to no less than `SLOWEST_SHARE`), in the run and
//! in every forecast alike. In the run (the forecasts do not model it), a
//! deploying tip does not take a step whose targets clamp a joint the
//! present ones do not (where the path bends back within a link length, a
//! chord point can leap to a farther stretch); it holds until a plan comes
//! that it can follow. That is
//! [`Adoption::Checked`], the default; [`Adoption::Always`] takes every
//! feasible plan, as the paper's manipulator does, to show what a planner's
//! paths do to the body.

use std::time::Instant;

use super::forecast::Forecast;
use super::placements::{Placements, Sequence};
use crate::geometry::{
    Vec2, body_clearance, body_clearance_below, point_box_distance, point_segment_distance,
};
use crate::named::Named;
use crate::planner::{Bezier, Obstacle, PathPlanner, Plan, PlanStatus, PlanningProblem, shapes};
use crate::robot::{ArcLengthPath, BodyTargets, FollowTheLeader, SnakeModel};
use crate::scene::Scene;

/// Margin retries per replan when the body placed on a plan is too close.
const MARGIN_RETRIES: usize = 3;
/// Time over which the body moves from one adopted path onto the next (s).
const BLEND: f64 = 0.1;
/// Distance over which the tip decelerates before x_end (m).
const ARRIVAL: f64 = 0.1;
/// The share of a joint's URDF velocity limit its target may move at: the
/// rest is left for tracking (the motors also correct errors).
const SPEED_SHARE: f64 = 0.8;
/// The tip's moves are never slowed below this share by the joints' limits
/// (a bound on how long a retreat can take).
const SLOWEST_SHARE: f64 = 0.25;
/// Largest key-node move (m) onto a new plan taken as a deformation when
/// retreating along the held path no longer keeps the safety distance
/// (blended at the pace of [`JUMP_LIMIT`] per [`BLEND`]).
const DEFORM_LIMIT: f64 = 0.25;
/// Largest deformation (m) taken when the retreat along the held path keeps
/// the bare safety distance but not the buffer over it in the forecast: a
/// small shortfall does not warrant a large, fast reshaping of the body
/// (stress_tilted_31337_7: a 156 mm deformation for a retreat forecast
/// inside the buffer came to 12.6 mm; retreating kept 21.5 mm).
const DEFORM_LIMIT_IN_BUFFER: f64 = 0.09;
/// Largest deformation (m) a body at x_end takes while the retreat along the
/// held path keeps the floor of every command and no side switch is
/// foreseen. A plan whose passing points change (a vertex leaves the hull,
/// a leg is split once more, a group of obstacles parts) moves the body on
/// the same side, by a few centimetres or by a shorter route; refused as a
/// jump, it sent a body at x_end back once holding for it ran out, and
/// back at x_end only after the whole redeployment
/// (vertex_leaving_the_hull_l_shapes: 75 % at x_end with 30 mm;
/// same_side_move_at_x_end_tilted: a 106.8 mm move, 82.2 % with 60 mm,
/// 99.2 % with this). 250 mm (stress_polygons_2_461: a 192 mm move onto a
/// route 363 mm shorter, 64.7 % at x_end with 120 mm, 96.3 % with 250 mm)
/// brought three scenes of 2000 below the safety distance; their scenes
/// are regression tests (large_deformations_at_x_end_keep_the_distance).
/// Deploying bodies do not take them (while their retreat is clear): that
/// brought three scenes of 2500 below the safety distance (10.7 to 13.6
/// mm), two of them in the last two seconds of the run.
pub const DEFORM_LIMIT_AT_END: f64 = 0.12;
/// The same with a side switch foreseen, or for a body on plans round the
/// forecast sweeps (`--anticipate`). With a switch foreseen, a 248 mm move
/// was followed a tick later by the urgent retreat, begun mid-blend: 8.6 mm
/// (deformation_with_a_switch_ahead_l_shapes). Plans round sweeps of
/// different lengths alternate between routes tick by tick, and taking them
/// up to 250 mm, a body at x_end was reshaped by 105-172 mm every 0.1-0.5 s
/// until its links lagged 23 mm and it retreated into a wall
/// (wall_starting_beside_the_body_blocked with anticipation: contact).
/// Waiting for a plan that stayed three replans, or for a second since the
/// last deformation, kept it clear but sent default bodies back
/// (stress_tilted_2_417: 81.9 % at x_end, 99.2 % taking its 107 mm move at
/// once; stress_tilted_2_67: 33.6 %, 60.9 %).
pub const DEFORM_LIMIT_AT_END_ROUND_SWEEPS: f64 = 0.06;
/// How near x_end (m) a body refused a deformation goes on along its held
/// path rather than retreating (`held_path_leads_on`). Of the 15 one-class
/// scenes of seed 2 short of 95 % at x_end, 13 were refused one within
/// 150 mm of it (mostly 60-120 mm). Allowed farther back, going on and
/// retreating alternated tick by tick at 0.3 m from x_start
/// (stress_l_shapes_2_49: the tip never reached x_end).
const NEAR_END: f64 = 0.15;
/// A blend with more than this (m) of its move to come is under way: a new
/// blend takes it over at a steady pace ([`Blend`]).
const UNDER_WAY: f64 = 0.001;
/// The fewest intermediate bodies of a deformation's blend checked against
/// the predicted obstacles; a larger move at x_end, taken with the retreat
/// clear, is checked every jump limit of it ([`Blend::checks`]).
const BLEND_CHECKS: usize = 3;
/// The margin raise (m) per retry when the body cannot follow the plan.
const FOLLOW_RAISE: f64 = 0.02;
/// Per replan, a remembered extra margin shrinks by this much (m).
const MARGIN_RELAX: f64 = 0.0005;
/// Step of the predicted timeline (s). As a retreat draws the nodes over a
/// bend one after another, a link's clearance dips for about 50 ms every
/// link length, and 40 ms steps missed the bottom of one
/// (stress_l_shapes_2_343: 14.9 mm with 40 ms steps, 16.0 mm with 20 ms).
const PREDICT_STEP: f64 = 0.02;
/// Allowance (m) for rounding between an obstacle's predicted bounding
/// circle and its predicted shape.
const CIRCLE_SLACK: f64 = 1e-9;
/// The sweeps `plan_around_sweeps` tries, as shares of the anticipation.
const SWEEP_SHARES: [f64; 3] = [1.0, 0.5, 0.25];
/// The horizon goes on this long past full retraction (s).
const HORIZON_EXTRA: f64 = 0.3;
/// What a command must keep over the safety distance in the forecast (m),
/// besides the measured tracking lag: room for the motion between predicted
/// instants.
const PREDICT_BUFFER: f64 = 0.003;
/// The tracking lag the forecast allows for (m): the largest recent distance
/// of the simulated key nodes from the commanded targets, decaying by `LAG_DECAY` per
/// step (half in about 0.6 s), at most `LAG_CAP`. The forecast places the body
/// on its targets; on tight bends the links lag them by a few millimetres,
/// and a fixed 3 mm buffer was measured short by up to 4 mm. A body turning
/// back every replan period lags by more: 18.2 mm in whipping_reversals_stars,
/// which a 10 mm cap hid from the forecast (14.99 mm; 20.6 mm with 20).
const LAG_DECAY: f64 = 0.98;
const LAG_CAP: f64 = 0.02;
/// The lag allowed for after measuring `measured` with `held` allowed for
/// before: the larger of the measurement (at most [`LAG_CAP`]) and the old
/// allowance decayed by one step.
fn lag_held(held: f64, measured: f64) -> f64 {
    measured.min(LAG_CAP).max(held * LAG_DECAY)
}

/// The lag (m) a key node shows per retreat speed by which its velocity
/// turns within one forecast step beyond the retreat speed. A body at rest
/// shows no lag, and the forecast of its way out counted none; retreating,
/// each node whips round the sharp bends of the body's path, and the
/// links lagged their targets by up to 17.8 mm and came 7.5 mm nearer the
/// obstacle than forecast (retreat_with_anticipation_circles, with
/// `--anticipate 4`: turns of 1.8 m/s at 0.6 m/s, 12.6 mm at t = 43.00 s).
/// Measured peaks of the lag in retreats against the sharpest turn
/// forecast: 14.2 mm for 1.25 m/s (lagging_retreat_after_a_hold_tilted),
/// 8.1 mm for 1.5 (kinked_circles), 5.8 for 0.92 (stress_mixed_2_489), all
/// at a retreat speed of 0.6 m/s; 13 mm per retreat speed covers them.
/// Turns up to the retreat speed add nothing: five_obstacles' sharpest is
/// 0.39 m/s, and the 15 one-class scenes of seed 2 short of 95 % at x_end
/// turn by at most 0.42 m/s, but for one (0.92).
const WHIP_LAG: f64 = 0.013;

/// The forecast looks no further than this (s), however slow the retreat.
const MAX_HORIZON: f64 = 10.0;
/// Events for one obstacle closer together than this (s) are one event.
const EVENT_GAP: f64 = 1.0;
/// When the controller plans on the predicted obstacles: every
/// `NEAR.spacing` seconds of the clock from `NEAR.first` ahead to
/// `NEAR.until`, then every `FAR.spacing` seconds up to `FAR.until`.
const LOOK_AHEAD_NEAR: LookAhead = LookAhead {
    first: 0.5,
    until: 2.0,
    spacing: 0.5,
};
const LOOK_AHEAD_FAR: LookAhead = LookAhead {
    first: 2.0,
    until: 8.0,
    spacing: 1.0,
};

/// Rounding allowance on the clock's multiples of the look-ahead (s).
const CLOCK_SLACK: f64 = 1e-9;

/// One stretch of the look-ahead's instants (s).
struct LookAhead {
    first: f64,
    until: f64,
    spacing: f64,
}

/// How far ahead of `now` (s) the controller plans, up to `horizon`: at
/// whole multiples of each stretch's spacing on the clock, not at fixed
/// offsets from `now`, so that consecutive ticks look at the same instants.
/// With offsets, a switch predicted in a short window 3 s ahead fell between
/// the 1 s-spaced instants at the next tick and was forgotten while the body
/// deployed on (`stress_l_shapes_5_53`: 9.4 mm).
fn look_ahead_instants(now: f64, horizon: f64) -> Vec<f64> {
    let mut taus = Vec::new();
    for stretch in [LOOK_AHEAD_NEAR, LOOK_AHEAD_FAR] {
        // The first multiple after `first` ahead (and after the last instant taken).
        let from = taus
            .last()
            .map_or(stretch.first, |&last| last + CLOCK_SLACK);
        let k0 = ((now + from) / stretch.spacing - CLOCK_SLACK).ceil();
        // Counted, not stepped until past `until`: on a clock too large
        // for the spacing to change it, stepping would never get there.
        let count = ((stretch.until - stretch.first) / stretch.spacing).ceil() as usize + 2;
        for j in 0..count {
            let tau = (k0 + j as f64) * stretch.spacing - now;
            if tau > stretch.until + CLOCK_SLACK || tau > horizon {
                break;
            }
            if tau > from - CLOCK_SLACK {
                taus.push(tau);
            }
        }
    }
    taus
}

/// The look-ahead's instants when the run ends at `horizon` ahead: those of
/// [`look_ahead_instants`] and the end itself. In the last half second
/// there was no instant left, and every plan counted as a way out unchecked
/// (with larger deformations taken, stress_polygons_8080_241 deployed into
/// a polygon closing in at 200 mm/s: 1.8 mm at 59.87 s; 17.6 mm with the
/// end looked at).
fn instants_to_the_end(now: f64, horizon: f64) -> Vec<f64> {
    let mut instants = look_ahead_instants(now, horizon);
    if instants
        .last()
        .is_none_or(|&tau| tau < horizon - CLOCK_SLACK)
        && horizon >= 0.0
    {
        instants.push(horizon);
    }
    instants
}

/// Planning ahead goes this much beyond a full retreat's time (s): the held
/// path must be left before the obstacle closes in on it, not only before
/// the switch.
const LOOK_FURTHER: f64 = 4.0;
/// Time to react (a replan, the blend, tracking) added to a retreat's (s).
const REACTION: f64 = 0.4;
/// Share of the retreat speed that a deploy cap counts on to get back
/// before a foreseen switch (the governor may slow the retreat on bends).
const CAP_RETREAT_SHARE: f64 = 0.5;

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

impl Mode {
    /// The name in summaries, traces and the recording.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Deploying => "deploying",
            Mode::Holding => "holding",
            Mode::Retreating => "retreating",
        }
    }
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

impl Named for Adoption {
    const WHAT: &'static str = "adoption";
    const CHOICES: &'static [Self] = &[Adoption::Checked, Adoption::Always];

    fn name(self) -> &'static str {
        Adoption::name(self)
    }
}

crate::from_str_by_name!(Adoption);

/// A moment when no command could keep the safety distance in the forecast.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Unavoidable {
    pub t: f64,
    pub obstacle: String,
    /// Predicted clearance of the best command (m).
    pub predicted_clearance: f64,
    /// Clearance of the body when it was declared (m).
    pub clearance: f64,
    /// The obstacle's predicted speed, an upper bound of how fast it closes in (m/s).
    pub closing_speed: f64,
    /// How fast the body retracts (m/s).
    pub retract_speed: f64,
    /// (clearance - safety distance) / closing speed: how long the distance lasts (s).
    pub time_to_safety: f64,
    /// Deployed length / retract speed: how long getting out of the way takes (s).
    pub time_to_retract: f64,
    /// At the previous decision the full retreat was still predicted safe:
    /// the approach became observable only now.
    pub first_observable: bool,
    /// The arithmetic: the approach was first observable now, and the
    /// distance lasts less than retracting takes. Otherwise the controller
    /// should have acted earlier.
    pub unavoidable: bool,
}

/// Extra clearance (m) over the safety distance a held body must keep
/// before it retreats, and that a placed body must keep for a plan to be
/// adopted (README and the comparison's report quote it from here).
pub const HOLD_BUFFER: f64 = 0.02;
/// Largest key-node displacement (m) accepted when adopting a plan.
pub const JUMP_LIMIT: f64 = 0.03;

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
    /// Time between replans (s): a command holds at least this long.
    pub replan_period: f64,
    /// When the run ends (s): nothing beyond it is planned ahead for.
    pub end_time: f64,
    /// How far ahead (s) plans go round the obstacles' forecast sweeps
    /// before they are made on the obstacles as they are; 0: never
    /// (`plan_around_sweeps`).
    pub anticipation: f64,
}

impl ControllerConfig {
    /// The workbench's controller for `scene` and `robot`: deploy at the
    /// task's speed, retreat at three times that within the feed's velocity
    /// limit, hold and adopt with [`HOLD_BUFFER`] and [`JUMP_LIMIT`].
    pub fn new(scene: &Scene, robot: &SnakeModel, adoption: Adoption, replan_period: f64) -> Self {
        Self {
            deploy_speed: scene.task.deploy_speed,
            retreat_speed: (3.0 * scene.task.deploy_speed).min(robot.feed.velocity),
            safety_distance: scene.task.safety_distance,
            hold_buffer: HOLD_BUFFER,
            jump_limit: JUMP_LIMIT,
            adoption,
            replan_period,
            end_time: scene.duration,
            anticipation: 0.0,
        }
    }
}

/// What one replan did.
#[derive(Debug, Clone)]
pub struct ReplanReport {
    pub plan: Plan,
    /// The replan as the controller sees it (us): the planner's calls with
    /// the margin retries, and placing and checking the body on each plan.
    pub plan_time_us: f64,
    /// Of that, the time inside the planner (us).
    pub planner_us: f64,
    /// Planning ahead on the predicted obstacles and the way-out check (us).
    pub look_ahead_us: f64,
    /// Judging the placed plan (side switch, jump, the forecast of
    /// deploying on it and of the way out, a deformation) and adopting it (us).
    pub judging_us: f64,
    pub adopted: bool,
    /// Largest key-node displacement the plan asked for (m).
    pub jump: f64,
    /// Clearance of the body placed on the plan (m; -inf when infeasible).
    pub body_clearance: f64,
    /// Margin added to the planner's own for this plan (m).
    pub extra_margin: f64,
    /// Why the plan was not adopted (`None` when it was).
    pub rejection: Option<Rejection>,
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
    /// The move from the targets held when the current path was adopted onto the new path's.
    blend: Option<Blend>,
    /// The last commanded targets (feed first).
    commanded: Vec<f64>,
    /// Why the latest plan was not adopted.
    rejection: Option<Rejection>,
    /// The latest plan refused as a jump keeps every obstacle near the body
    /// on its side (a deformation, not a switch through the body), whatever
    /// the size of the move: holding for it does not depend on the size,
    /// taking it does (`deform_limit`).
    jump_keeps_sides: bool,
    /// The obstacles as the controller predicts them.
    forecast: Forecast,
    /// Set by a replan: the next advance decides the mode from the forecast.
    decide: bool,
    /// The full retreat was predicted safe at the last decision, and when
    /// that last held: a moment without a safe command after another one
    /// with the same obstacle and none safe in between is the same approach.
    retreat_was_safe: bool,
    safe_at: f64,
    /// The body was last moved on the strength of the plans ahead alone
    /// (near the end of the run, no retreat checked), and no retreat has
    /// been foreseen safe since: the plans are its way out.
    on_plans_alone: bool,
    /// The verdict just given admitted the plan by `plans_stay_the_way_out`.
    followed_plans: bool,
    /// At the last advance the deploying tip stayed where it was, its next
    /// step clamping a joint (a placement leap): a hold inside the mode.
    held_for_a_leap: bool,
    unavoidable: Vec<Unavoidable>,
    link_lengths_max: f64,
    body_length: f64,
    /// What planning ahead on the predicted obstacles found at the last replan.
    ahead: Option<Ahead>,
    /// The time of the latest advance (s).
    now: f64,
    /// URDF velocity limits, feed first (m/s, then rad/s).
    speed_limits: Vec<f64>,
    /// A plan was adopted since the last advance.
    path_changed: bool,
    /// A retreat for the side switch ahead is under way: no plan is adopted
    /// until the tip is behind the switch or the switch is no longer foreseen.
    committed: bool,
    /// The latest feasible plan's path, and how many feasible plans passed
    /// an obstacle on the other side than the one before them did.
    last_plan: ArcLengthPath,
    side_switches: usize,
    /// Plans adopted as deformations (a key node moved more than the jump limit).
    deformations: usize,
    /// The tracking lag the forecast allows for (m; see [`LAG_DECAY`]).
    lag: f64,
    /// The same measured while retreating, decaying only then: a hold
    /// ends in a retreat, whose lag a body at rest does not show.
    retreat_lag: f64,
    /// The last path whose followability was swept, and the answer.
    followability: (Vec<Vec2>, bool),
    /// The body's placements along the motions the forecasts tried last.
    placements: std::cell::RefCell<Placements>,
}

/// A move from the joint targets (feed first) commanded when a path was
/// adopted to the new path's, over `total` seconds, `left` of them to go;
/// `jump` is the largest key-node move it covers (m). A smoothstep, or at a
/// constant pace when it takes over a blend still under way (`steady`).
struct Blend {
    from: Vec<f64>,
    left: f64,
    total: f64,
    jump: f64,
    steady: bool,
}

impl Blend {
    /// How long a move of `jump` (m) is blended over: [`BLEND`], longer for
    /// a move beyond `jump_limit`, at the same pace.
    fn duration(jump: f64, jump_limit: f64) -> f64 {
        BLEND * (jump / jump_limit).max(1.0)
    }

    /// The shares of a blend's time (0..1) at which a deformation's
    /// intermediate bodies are checked: at least [`BLEND_CHECKS`], and
    /// close enough that the smoothstep, 1.5 times its mean pace at its
    /// fastest, moves the body no more than `spacing` from one to the
    /// next (three checks of a 120 mm move leave up to 45 mm unchecked
    /// between; an infinite spacing asks for the fewest).
    fn checks(jump: f64, spacing: f64) -> impl Iterator<Item = f64> {
        let pieces = (1.5 * jump / spacing).ceil().clamp(0.0, 1e3) as usize;
        let pieces = pieces.max(BLEND_CHECKS + 1);
        (1..pieces).map(move |k| k as f64 / pieces as f64)
    }

    /// The weight of the target a share `x` (0..1) of the way: a
    /// smoothstep, no velocity jump at either end.
    fn weight(x: f64) -> f64 {
        let x = x.clamp(0.0, 1.0);
        x * x * (3.0 - 2.0 * x)
    }

    /// The targets (feed first) a share `x` (0..1) of the smoothstep from
    /// `from` to `to`.
    fn mix(from: &[f64], to: &[f64], x: f64) -> Vec<f64> {
        Self::mixed(from, to, Self::weight(x))
    }

    fn mixed(from: &[f64], to: &[f64], w: f64) -> Vec<f64> {
        from.iter().zip(to).map(|(a, b)| a + (b - a) * w).collect()
    }

    /// The share of the move done.
    fn done(&self) -> f64 {
        let x = 1.0 - self.left / self.total;
        if self.steady {
            x.clamp(0.0, 1.0)
        } else {
            Self::weight(x)
        }
    }

    /// The targets now, on the way from `from` to `to`.
    fn now(&self, to: &[f64]) -> Vec<f64> {
        Self::mixed(&self.from, to, self.done())
    }

    /// The part of the move still to come (m).
    fn move_left(&self) -> f64 {
        self.jump * (1.0 - self.done())
    }
}

/// The motor targets of `targets`, feed first.
fn commands(targets: &BodyTargets) -> Vec<f64> {
    std::iter::once(targets.feed)
        .chain(targets.joints.iter().copied())
        .collect()
}

/// A plan and the body placed on it.
struct Placed {
    plan: Plan,
    /// The body's targets on the plan's path, the path, the tip's arc length.
    body: Option<(BodyTargets, ArcLengthPath, f64)>,
    /// Clearance of the placed body (m; -inf when infeasible).
    clear: f64,
    /// The body can follow the path within its joint limits.
    followable: bool,
    /// Time inside the planner (us).
    planner_us: f64,
}

/// What planning ahead on the predicted obstacles found.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Outlook {
    /// A side switch through the body.
    switch: Option<Ahead>,
    /// Every plan ahead up to the horizon is certified and passes the
    /// obstacles near the body on the held path's sides, and the body placed
    /// on it keeps the safety distance (plus [`PREDICT_BUFFER`]) from the
    /// predicted obstacles, each moving it no more than [`DEFORM_LIMIT`]
    /// from the one before: replanning as now is a way out, and deploying
    /// need not keep a full retreat open.
    replanning_keeps_clear: bool,
}

/// A side switch through the body (or no path) that planning ahead foresees.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Ahead {
    /// The tip must be back at this arc length by then for the body to move
    /// onto the predicted plan without a jump (0: fully retracted).
    tip_at_most: f64,
    /// When the predicted plan switches (s, the run's clock).
    at: f64,
    /// Retracting to `tip_at_most` takes about as long as is left: retreat now.
    urgent: bool,
}

impl Ahead {
    /// How far the tip may deploy now with this switch ahead: as far as a
    /// retreat at [`CAP_RETREAT_SHARE`] of `retreat_speed` still brings it
    /// back to `tip_at_most` by the switch, after the reaction time and one
    /// replan period. A switch far ahead leaves the body free to deploy
    /// (a prediction that far is often wrong, and gone a tick later); one
    /// close by holds it where it is (never back: urgency does that).
    fn deploy_cap(&self, now: f64, retreat_speed: f64, replan_period: f64) -> f64 {
        let left = self.at - now - REACTION - replan_period;
        self.tip_at_most + CAP_RETREAT_SHARE * retreat_speed * left.max(0.0)
    }

    /// The switch calls a tip at `s_tip` back now: the retreat is urgent
    /// and the tip is beyond where it must be by then.
    fn calls_back(&self, s_tip: f64) -> bool {
        self.urgent && s_tip > self.tip_at_most
    }
}

impl Rejection {
    pub const ALL: [Rejection; 5] = [
        Rejection::Infeasible,
        Rejection::TooClose,
        Rejection::Jump,
        Rejection::Foreseen,
        Rejection::Unfollowable,
    ];

    /// The name in summaries.
    pub fn name(self) -> &'static str {
        match self {
            Rejection::Infeasible => "infeasible",
            Rejection::TooClose => "too_close",
            Rejection::Jump => "jump",
            Rejection::Foreseen => "foreseen",
            Rejection::Unfollowable => "unfollowable",
        }
    }

    /// Why, in words, for the recording's event log.
    pub fn describe(self) -> &'static str {
        match self {
            Rejection::Infeasible => "no certified path",
            Rejection::TooClose => "the body on it would come too close to an obstacle",
            Rejection::Jump => "the body would have to jump: the path switched sides through it",
            Rejection::Foreseen => "deploying on it comes too close in the forecast",
            Rejection::Unfollowable => "a joint would have to bend beyond its limit along it",
        }
    }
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
    /// Deploying on it would bring the body too close in the forecast.
    Foreseen,
    /// Somewhere along it a joint would have to bend beyond its URDF limit.
    Unfollowable,
}

impl Controller {
    pub fn new(
        planner: Box<dyn PathPlanner>,
        robot: &SnakeModel,
        start: Vec2,
        start_direction: f64,
        config: ControllerConfig,
        forecast: Forecast,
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
            jump_keeps_sides: false,
            forecast,
            decide: false,
            retreat_was_safe: true,
            safe_at: f64::NEG_INFINITY,
            on_plans_alone: false,
            followed_plans: false,
            held_for_a_leap: false,
            unavoidable: Vec::new(),
            link_lengths_max: robot.max_link_length(),
            body_length: robot.body_length(),
            ahead: None,
            now: 0.0,
            committed: false,
            path_changed: false,
            last_plan: ArcLengthPath::default(),
            side_switches: 0,
            deformations: 0,
            lag: 0.0,
            retreat_lag: 0.0,
            followability: (Vec::new(), true),
            placements: Default::default(),
            speed_limits: std::iter::once(robot.feed.velocity)
                .chain(robot.joints.iter().map(|j| j.velocity))
                .map(|v| if v > 0.0 { v } else { f64::INFINITY })
                .collect(),
        }
    }

    /// The moments when no command could keep the safety distance.
    pub fn unavoidable(&self) -> &[Unavoidable] {
        &self.unavoidable
    }

    pub fn planner_name(&self) -> &str {
        self.planner.name()
    }

    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// At the last advance the deploying tip held where it was, its next
    /// step clamping a joint (a placement leap); the mode stays deploying.
    pub fn held_for_a_leap(&self) -> bool {
        self.held_for_a_leap
    }

    /// Feasible plans that passed an obstacle near them on the other side
    /// than the plan before did: each forces a body lying on the old path
    /// to retract past that obstacle (follow-the-leader cannot cross it).
    pub fn side_switches(&self) -> usize {
        self.side_switches
    }

    /// Observe the simulated body's key nodes (link ends from the base's,
    /// `ends`): how far they lag the commanded targets (the blended ones the
    /// motors track). The forecast allows for the largest lag of late
    /// (decaying) on top of `PREDICT_BUFFER`.
    pub fn observe_body(&mut self, ends: impl Iterator<Item = Vec2>) {
        let Some((feed, joints)) = self.commanded.split_first() else {
            return;
        };
        let commanded = self.mapping.realize(*feed, joints);
        let lag = ends
            .zip(commanded.iter().skip(1))
            .map(|(p, q)| (p - q).norm())
            .fold(0.0, f64::max);
        self.lag = lag_held(self.lag, lag);
        if self.mode == Mode::Retreating {
            self.retreat_lag = lag_held(self.retreat_lag, lag);
        }
    }

    /// The clearance a plan is adopted with, and a held body keeps from the
    /// obstacles as they are: the safety distance plus the hold buffer.
    fn adoption_floor(&self) -> f64 {
        self.config.safety_distance + self.config.hold_buffer
    }

    /// What a command must keep over the safety distance in the forecast (m).
    fn buffer(&self) -> f64 {
        PREDICT_BUFFER + self.lag
    }

    /// The buffer a hold keeps for the retreat it ends in: the lag measured
    /// in retreats, when larger than the present one. A body at rest lags by
    /// about 1 mm, one retreating over a bend by up to 13, and a hold judged
    /// with the first came to 13.5 mm in the retreat after it
    /// (lagging_retreat_after_a_hold_tilted; 15.55 mm with this buffer).
    fn buffer_of_a_hold(&self) -> f64 {
        PREDICT_BUFFER + self.lag.max(self.retreat_lag)
    }

    /// Plans adopted although a key node moved more than the jump limit
    /// (deformations, blended onto).
    pub fn deformations(&self) -> usize {
        self.deformations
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
        !self.stale && self.mode == Mode::Deploying && self.at_end()
    }

    /// The tip is at the end of the held path (x_end).
    fn at_end(&self) -> bool {
        self.s_tip >= self.path.length() - 1e-9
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
        let placed = self.plan_and_place(problem);
        let plan_time_us = started.elapsed().as_secs_f64() * 1e6;
        let looking = Instant::now();
        let outlook = self.update_outlook(problem);
        let look_ahead_us = looking.elapsed().as_secs_f64() * 1e6;
        let judging = Instant::now();
        let Placed {
            plan,
            body,
            clear,
            followable,
            planner_us,
        } = placed;
        let mut jump = 0.0;
        let mut rejection = Some(Rejection::Infeasible);
        if let Some((candidate, path, s_tip)) = body {
            let near = plan.margin + self.link_lengths_max;
            if switches_sides(&self.last_plan, &path, &problem.obstacles, near) {
                self.side_switches += 1;
            }
            self.last_plan.clone_from(&path);
            jump = max_displacement(&candidate.realized, &self.targets.realized);
            let retreat_checked = self.retreat_is_checked(&outlook, jump);
            rejection = match self.config.adoption {
                Adoption::Checked => {
                    let around = (problem.obstacles.as_slice(), plan.margin);
                    let placed = (jump, clear, followable);
                    self.verdict(&path, s_tip, placed, retreat_checked, around)
                }
                Adoption::Always => None,
            };
            if rejection.is_none() {
                // Adopted on the strength of the plans ahead (near the end of
                // the run, or followed on by `plans_stay_the_way_out`), the
                // retreat was not checked: a danger met later was
                // foreseeable by retreating instead.
                let retreat_checked = retreat_checked && !std::mem::take(&mut self.followed_plans);
                self.adopt(&plan, path, s_tip, jump, retreat_checked);
            } else if rejection == Some(Rejection::Foreseen) {
                // Foreseen comes after the jump check: the plan is within the
                // jump limit, or a deformation that passed its checks.
                self.refresh_held_path(&plan, path, s_tip, jump);
            }
        }
        let adopted = rejection.is_none();
        self.rejection = rejection;
        if !adopted {
            self.stale = true;
        }
        self.decide = true;
        ReplanReport {
            plan,
            plan_time_us,
            planner_us,
            look_ahead_us,
            judging_us: judging.elapsed().as_secs_f64() * 1e6,
            adopted,
            jump,
            body_clearance: clear,
            extra_margin: self.extra_margin,
            rejection: self.rejection,
        }
    }

    /// Plan (round the forecast sweeps first, with anticipation) and place
    /// the body on the plan.
    fn plan_and_place(&mut self, problem: &PlanningProblem) -> Placed {
        if let Some(placed) = self.plan_around_sweeps(problem) {
            return placed;
        }
        self.plan_and_place_on(problem)
    }

    /// Anticipation (with `anticipation` > 0 and checked adoption): plan
    /// round the obstacles as they sweep over the next `anticipation`
    /// seconds in the forecast ([`Forecast::swept`]), then half and a
    /// quarter of that, and take the first plan that places the body with
    /// room, that it can follow and that passes every obstacle on the side
    /// the last plan did. The paper replans on the obstacles as they are,
    /// so its path moves with each obstacle that comes near, which a body
    /// at x_end can only meet by deforming or retreating; a path round the
    /// sweep is where the obstacle will not be. The shorter sweeps let the
    /// path relax onto the obstacles as they are step by step when a longer
    /// one closes the way (five_obstacles after 95 s, as every obstacle
    /// nears the line: with one 4 s sweep the body retreated there).
    /// Ordinary checks follow: the verdict judges the plan on the obstacles
    /// as they are and in the forecast.
    fn plan_around_sweeps(&mut self, problem: &PlanningProblem) -> Option<Placed> {
        if self.config.anticipation <= 0.0 || self.config.adoption != Adoption::Checked {
            return None;
        }
        // What a level that is not taken must leave as it found: the raise
        // and the planner's memory (sides, route). One copy, and another
        // only for a level after one that failed.
        let (margin, planner) = (self.extra_margin, self.planner.fork());
        for (level, share) in SWEEP_SHARES.into_iter().enumerate() {
            if level > 0 {
                (self.extra_margin, self.planner) = (margin, planner.fork());
            }
            let horizon = share * self.config.anticipation;
            let swept = problem.among(self.forecast.swept(&problem.obstacles, horizon));
            let placed = self.plan_and_place_on(&swept);
            let near = placed.plan.margin + self.link_lengths_max;
            // The cheap tests first: the placement sweep is the costly one.
            let takeable = placed.followable
                && placed.clear >= self.adoption_floor()
                && placed.body.as_ref().is_some_and(|(_, path, _)| {
                    let keeps_sides =
                        !switches_sides(&self.last_plan, path, &problem.obstacles, near);
                    keeps_sides && self.mapping.placement_jump(path).is_none()
                });
            if takeable {
                return Some(placed);
            }
        }
        (self.extra_margin, self.planner) = (margin, planner);
        None
    }

    /// Plan on `problem` and place the body on the plan; ask again with a
    /// raised margin while the body on it is too close or cannot follow it.
    fn plan_and_place_on(&mut self, problem: &PlanningProblem) -> Placed {
        let need = self.adoption_floor();
        self.extra_margin = (self.extra_margin - MARGIN_RELAX).max(0.0);
        let mut attempt = 0;
        let mut planner_us = 0.0;
        loop {
            let planning = Instant::now();
            let mut plan = self.planner.plan(problem, self.extra_margin);
            if plan.status == PlanStatus::Infeasible && self.extra_margin > 0.0 {
                // The raise itself may be what cannot be met: fall back to the planner's own margin.
                self.extra_margin = 0.0;
                plan = self.planner.plan(problem, 0.0);
            }
            planner_us += planning.elapsed().as_secs_f64() * 1e6;
            if plan.status == PlanStatus::Infeasible {
                return Placed {
                    plan,
                    body: None,
                    clear: f64::NEG_INFINITY,
                    followable: false,
                    planner_us,
                };
            }
            let path = ArcLengthPath::from_pieces(&plan.pieces);
            let s_tip = self.tip_on(&path);
            let candidate = self.mapping.targets(&path, s_tip);
            let clear = body_clearance(
                &candidate.realized,
                shapes(&problem.obstacles),
                self.link_radius,
            );
            // The last attempt's plan may still be taken closer than `need`
            // (down to the floor, see `closer_plan_is_the_way_out`).
            let enough = if attempt == MARGIN_RETRIES {
                self.config.safety_distance + self.buffer()
            } else {
                need
            };
            let followable = match self.config.adoption {
                Adoption::Checked => clear >= enough && self.followable(&path),
                Adoption::Always => true,
            };
            if (clear >= need && followable)
                || attempt == MARGIN_RETRIES
                || self.config.adoption == Adoption::Always
            {
                return Placed {
                    plan,
                    body: Some((candidate, path, s_tip)),
                    clear,
                    followable,
                    planner_us,
                };
            }
            attempt += 1;
            // Too close: raise by the shortfall. Too sharp for the joints: a
            // larger margin widens the turns around the obstacles.
            self.extra_margin += if clear < need {
                need - clear + 0.002
            } else {
                FOLLOW_RAISE
            };
        }
    }

    /// Whether the joints can follow `path` ([`FollowTheLeader::followable`]),
    /// the sweep remembered for the last path: while nothing blocks, the
    /// planner returns the same path tick after tick.
    fn followable(&mut self, path: &ArcLengthPath) -> bool {
        let (points, answer) = &mut self.followability;
        if points.as_slice() != path.points() || points.is_empty() {
            *answer = self.mapping.followable(path).is_ok();
            points.clear();
            points.extend_from_slice(path.points());
        }
        *answer
    }

    /// Plan ahead (checked adoption only) and carry a committed retreat on.
    fn update_outlook(&mut self, problem: &PlanningProblem) -> Outlook {
        let outlook = match self.config.adoption {
            Adoption::Checked => self.look_ahead(problem),
            Adoption::Always => Outlook::default(),
        };
        self.ahead = outlook.switch;
        if self.ahead.is_none() || self.s_tip <= self.ahead.map_or(0.0, |a| a.tip_at_most) {
            self.committed = false;
        }
        if self.ahead.is_some_and(|a| a.urgent) {
            // Predictions of when the switch comes jitter from tick to tick:
            // once a retreat for it is urgent, it goes on (deploying again
            // in between would only bring the body back into its way).
            self.committed = true;
        }
        if self.committed
            && let Some(a) = &mut self.ahead
        {
            // A retreat begun for this switch goes on until the tip is behind it.
            a.urgent = true;
        }
        self.keep_the_way_out_open();
        outlook
    }

    /// Why the body placed on `path` (tip at `s_tip`) may not take it, in
    /// the order the checks run; `None` when it may. A way out that closes
    /// with a side switch foreseen commits the retreat (`committed`).
    fn verdict(
        &mut self,
        path: &ArcLengthPath,
        s_tip: f64,
        (jump, clear, followable): (f64, f64, bool),
        retreat_checked: bool,
        (obstacles, margin): (&[Obstacle], f64),
    ) -> Option<Rejection> {
        let need = self.adoption_floor();
        if clear < need && !self.closer_plan_is_the_way_out(clear) {
            return Some(Rejection::TooClose);
        }
        if jump > self.config.jump_limit {
            self.jump_keeps_sides = self
                .tip_at_most(&self.path, path, obstacles, margin)
                .is_infinite();
            if !self.deforming_is_the_way_out(path, s_tip, jump, obstacles) {
                return Some(Rejection::Jump);
            }
        }
        if !followable {
            // A joint would have to bend beyond its limit somewhere along it:
            // the body would leave the path there (clamped), so it is refused.
            return Some(Rejection::Unfollowable);
        }
        if self.ahead.is_some_and(|a| a.calls_back(s_tip)) {
            // The plan ahead switches sides through the body: get out of the way first.
            return Some(Rejection::Foreseen);
        }
        if retreat_checked && self.way_out_stays_open(path, s_tip, self.config.deploy_speed) {
            return None;
        }
        // Otherwise the plan is taken on the plans ahead alone: without its
        // own retreat checked, or with that retreat failing, followed on by
        // a body the plans brought here.
        let followed_on = retreat_checked;
        if followed_on && !self.plans_stay_the_way_out(jump, clear) {
            // Neither replanning as now nor retreating after a period of
            // deploying on it keeps the distance in the forecast.
            if let Some(a) = &mut self.ahead {
                a.urgent = true;
                self.committed = true;
            }
            return Some(Rejection::Foreseen);
        }
        // On the plans ahead alone, a plan still needs the period of
        // deploying on it to keep the floor: the plans ahead place the body
        // 0.5-8 s ahead, not over the next period, and a tip link across a
        // bend round a corner swept its chord over the corner as the tip
        // advanced 17 mm (41.7 mm at the replan, 15.4 mm 0.08 s later:
        // deploying_round_a_corner_on_the_plans_alone_mixed).
        if !self.deploying_keeps_the_floor(path, s_tip) {
            return Some(Rejection::Foreseen);
        }
        if followed_on {
            self.followed_plans = true;
        }
        None
    }

    /// Whether a plan is taken only with its own way out open (a retreat
    /// after a period of deploying on it): always, but where the plans
    /// ahead reach the end of the run and keep the body clear
    /// (`replanning_keeps_clear`), and even there for a deformation that a
    /// body at x_end would take with its retreat along the held path
    /// keeping the floor of every command: a way out it has it must not
    /// trade for one nothing checks. Taken unchecked 5.5 s before the end,
    /// a 161 mm deformation at x_end left a retreat forecast 7.5 mm clear,
    /// the next plans could not be followed, and the body retreated to
    /// 12.4 mm (stress_l_shapes_2417_163). A deformation taken as the last
    /// way out (the held path's retreat failing) is not held to it: asked
    /// of every deformation there, the refusal sent a deploying body on
    /// the plans alone back to 15.4 mm, 21.4 mm without
    /// (stress_random_polygons_2_144).
    fn retreat_is_checked(&self, outlook: &Outlook, jump: f64) -> bool {
        if !outlook.replanning_keeps_clear {
            return true;
        }
        let floor = self.config.safety_distance + self.buffer();
        jump > self.config.jump_limit
            && self.at_end()
            && self.foresee(&self.path, self.s_tip, (0.0, 0.0), floor).0 >= floor
    }

    /// A plan that moves the body more than the jump limit, up to
    /// [`DEFORM_LIMIT`], with every obstacle near it staying on its side, is
    /// a deformation rather than a switch: the body can blend onto it. It is
    /// taken only when retreating along the held path no longer keeps the
    /// safety distance in the forecast (moving with the path is then the way
    /// out left), and only when the body keeps the safety distance (plus the
    /// buffer) all through the blend: the bodies part-way ([`Blend::checks`]),
    /// as the blend interpolates the joint targets, against the obstacles
    /// predicted for then. Taken whenever the blend was clear (up to 90 mm),
    /// deformations reshaped bodies onto bends where a later retreat made
    /// the links whip (7.6 and 5.2 mm in stress_tilted_2_127 and _187); with
    /// the retreat clear, only moves up to [`DEFORM_LIMIT_AT_END`] are taken,
    /// by a body at x_end.
    fn deforming_is_the_way_out(
        &self,
        path: &ArcLengthPath,
        s_tip: f64,
        jump: f64,
        obstacles: &[Obstacle],
    ) -> bool {
        if !self.jump_keeps_sides || self.s_tip <= 0.0 || self.commanded.is_empty() {
            return false;
        }
        let (limit, spacing) = self.deform_limit();
        if jump > limit {
            return false;
        }
        let to = commands(&self.mapping.targets(path, s_tip));
        let total = Blend::duration(jump, self.config.jump_limit);
        let floor = self.config.safety_distance + self.buffer();
        Blend::checks(jump, spacing).all(|x| {
            let q = Blend::mix(&self.commanded, &to, x);
            let body = self.mapping.realize(q[0], &q[1..]);
            let tau = x * total;
            obstacles.iter().enumerate().all(|(i, o)| {
                let shape = self.forecast.shape_or(i, tau, &o.shape);
                body_clearance(&body, [&shape], self.link_radius) >= floor
            })
        })
    }

    /// A plan that places the body closer than the hold buffer asks, but
    /// above the floor of every command (the safety distance plus the
    /// buffer), is taken when neither holding nor retreating on the held
    /// path keeps that floor in the forecast: it is then the safer command
    /// (the checks after this one still ask its own way out to stay open).
    /// Refused at 34.7 mm, a plan left the body a retreat through two
    /// obstacles (stress_tilted_31337_447: 12.1 mm at t = 58.60 s).
    fn closer_plan_is_the_way_out(&self, clear: f64) -> bool {
        let floor = self.config.safety_distance + self.buffer();
        clear >= floor
            && self.s_tip > 0.0
            && !self.way_out_stays_open(&self.path, self.s_tip, 0.0)
            && self.foresee(&self.path, self.s_tip, (0.0, 0.0), floor).0 < floor
    }

    /// A body brought here by the plans ahead alone, with no retreat
    /// foreseen safe since, keeps following fresh plans that place it with
    /// the room of adoption and move it no more than the jump limit, though
    /// the plans ahead no longer all keep clear: its retreat was not the
    /// way out when it came and is not now. Refused for one plan ahead that
    /// came close, a body retreated along a path an obstacle had moved onto
    /// (plans_alone_near_the_end_polygons: 2.3 mm at t = 57.3 s once holds
    /// allowed for the retreat's lag; 20.7 mm with this rule).
    fn plans_stay_the_way_out(&self, jump: f64, clear: f64) -> bool {
        self.on_plans_alone && jump <= self.config.jump_limit && clear >= self.adoption_floor()
    }

    /// The largest deformation the retreat along the held path leaves to
    /// take, by its forecast, and how far apart its blend's checked bodies
    /// may be: while it keeps the floor of every other command (the safety
    /// distance plus the buffer), [`DEFORM_LIMIT_AT_END`] for a body at
    /// x_end ([`DEFORM_LIMIT_AT_END_ROUND_SWEEPS`] with a side switch
    /// foreseen or with anticipation) and none for one deploying, checked
    /// every jump limit of the move; [`DEFORM_LIMIT`] once it breaks the
    /// bare safety distance (the floor, for a body on the plans ahead
    /// alone), and [`DEFORM_LIMIT_IN_BUFFER`] in between, checked at the
    /// fewest bodies. With nothing in between, a retreat
    /// forecast between 15 mm and the 20.6 mm floor counted as clear, a
    /// 69 mm deformation was refused, and no command was left that kept the
    /// floor (orbiting_octagon_near_the_end: 14.9 mm at t = 57.65 s). As
    /// the last way out a move is measured against a retreat that fails:
    /// checked every 30 mm, a 238 mm one was refused for a body part-way
    /// below the floor, and the retreat came to 1.3 mm
    /// (plans_alone_before_a_large_move_rotating; 17.6 mm taking it).
    fn deform_limit(&self) -> (f64, f64) {
        let safety = self.config.safety_distance;
        let retreat = self.foresee(&self.path, self.s_tip, (0.0, 0.0), safety).0;
        // The spacing of the blend's checks: every jump limit of a move
        // taken for the task, the fewest bodies for a last way out.
        let (fine, fewest) = (self.config.jump_limit, f64::INFINITY);
        let in_buffer = retreat < safety + self.buffer();
        if retreat < safety || (in_buffer && self.on_plans_alone) {
            (DEFORM_LIMIT, fewest)
        } else if in_buffer {
            (DEFORM_LIMIT_IN_BUFFER, fewest)
        } else if self.at_end() && self.config.anticipation == 0.0 && self.ahead.is_none() {
            (DEFORM_LIMIT_AT_END, fine)
        } else if self.at_end() {
            (DEFORM_LIMIT_AT_END_ROUND_SWEEPS, fine)
        } else {
            (0.0, fine)
        }
    }

    /// Take the plan: the body moves onto it over [`BLEND`] and deploys.
    fn adopt(
        &mut self,
        plan: &Plan,
        path: ArcLengthPath,
        s_tip: f64,
        jump: f64,
        retreat_checked: bool,
    ) {
        self.take_path(plan, path, s_tip, jump);
        self.stale = false;
        self.set_mode(Mode::Deploying, None);
        self.retreat_was_safe = retreat_checked;
        self.on_plans_alone = !retreat_checked;
        if retreat_checked {
            self.safe_at = self.now;
        }
    }

    /// A plan refused only for what is foreseen is still certified on the
    /// obstacles as they are, clear of the body, followable and on the held
    /// path's sides (no jump, or a deformation whose blend keeps the
    /// distance: stress_stars_4242_342 retreated for a switch ahead along a
    /// path a star had moved onto, 6.3 mm; along the deformed plan, 10.4
    /// mm). When retreating along the held path would
    /// come within the safety distance (plus the buffer) in the forecast,
    /// and retreating along the plan would come no closer, the plan becomes
    /// the held path: the body holds or retreats along it instead of along
    /// a path the obstacles have moved onto since it was planned. (Ties go
    /// to the plan: against a wall closing faster than the body retracts
    /// both forecasts bottom out at contact, and only the fresh path moves
    /// away with the wall.) Retreating along the stale path drew the last
    /// links back past an obstacle closing in on them (stress_stars_2_42:
    /// 1.2 mm, stress_polygons_5_21: 5.5 mm; sudden_wall: touched in 44
    /// steps); along the fresh path they keep 21.3, 19.4 and 23.6 mm.
    /// Refreshed whatever the forecasts, the held path also moved where
    /// holding was safe, and six other scenes of `gtvp stress --seed 2`
    /// came within 6.5 to 14.3 mm.
    fn refresh_held_path(&mut self, plan: &Plan, path: ArcLengthPath, s_tip: f64, jump: f64) {
        let floor = self.config.safety_distance + self.buffer();
        let held = self.foresee(&self.path, self.s_tip, (0.0, 0.0), f64::NEG_INFINITY);
        if held.0 >= floor {
            return;
        }
        let fresh = self.foresee(&path, s_tip, (0.0, 0.0), f64::NEG_INFINITY);
        if fresh.0 >= held.0 {
            self.take_path(plan, path, s_tip, jump);
        }
    }

    /// The body moves onto `path` (tip at `s_tip`), blended over [`BLEND`].
    fn take_path(&mut self, plan: &Plan, path: ArcLengthPath, s_tip: f64, jump: f64) {
        self.pieces = plan.pieces.clone();
        self.path = path;
        self.s_tip = s_tip;
        self.path_changed = true;
        // Move onto the new path over BLEND seconds (longer for a larger
        // move, at the same pace) instead of in one step.
        self.deformations += usize::from(jump > self.config.jump_limit);
        if jump > 0.0 && !self.commanded.is_empty() {
            // `jump` counts from the held path's targets, not from the
            // blended body: a blend under way still has its rest to cover,
            // at its pace. Squeezed into the new blend's 0.1 s, the rest of
            // a 240 mm deformation whipped links 62 mm off their targets
            // (stress_blocked_4242_48: 12.1 mm at t = 14.67 s). It goes on
            // at a steady pace: a smoothstep begun anew every replan moves
            // little in its first period, and a body whose plans drifted
            // 10 mm a period fell 260 mm behind them (touching an obstacle
            // in stress_random_polygons_4242_184).
            let rest = self.blend.as_ref().map_or(0.0, Blend::move_left);
            let moved = jump + rest;
            let total = Blend::duration(moved, self.config.jump_limit);
            self.blend = Some(Blend {
                from: self.commanded.clone(),
                left: total,
                total,
                jump: moved,
                steady: rest > UNDER_WAY,
            });
        }
    }

    /// Where the tip goes on a new path: the end when it rests at the end now, else the same arc length.
    fn tip_on(&self, path: &ArcLengthPath) -> f64 {
        if self.path.is_empty() {
            return self.s_tip.min(path.length());
        }
        if self.at_end() {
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
        self.now = t;
        self.forecast.observe(t, obstacles);
        if self.stale {
            let decide = std::mem::take(&mut self.decide);
            let mode = match self.config.adoption {
                Adoption::Always => self.reactive_mode(obstacles, true),
                Adoption::Checked if decide => self.foreseen_mode(t, obstacles),
                Adoption::Checked => self.mode,
            };
            self.set_mode(mode, Some(t));
        } else {
            self.decide = false;
            // A fresh adoption closes any open interval at this time.
            if let Some(last) = self.intervals.last_mut()
                && last.end.is_none()
            {
                last.end = Some(t);
            }
        }
        let s_before = self.s_tip;
        match self.mode {
            Mode::Deploying => {
                // Slow down over the last ARRIVAL metres so the tip arrives without overshoot or lag.
                // Not beyond where the tip can still get back from before a switch ahead.
                let (retreat, period) = (self.config.retreat_speed, self.config.replan_period);
                let cap = self
                    .ahead
                    .map_or(self.path.length(), |a| {
                        a.deploy_cap(t, retreat, period).max(self.s_tip)
                    })
                    .min(self.path.length());
                let remaining = (cap - self.s_tip).max(0.0);
                let speed = self
                    .config
                    .deploy_speed
                    .min(self.config.deploy_speed * (remaining / ARRIVAL).sqrt())
                    .max(0.01);
                self.s_tip = (self.s_tip + speed * dt).min(cap);
            }
            Mode::Holding => {}
            Mode::Retreating => self.s_tip = (self.s_tip - self.config.retreat_speed * dt).max(0.0),
        }
        // On a path just adopted the speeds count from where the tip was on
        // it (the blend covers the move from the old path).
        let on_new_path;
        let from = if std::mem::take(&mut self.path_changed) {
            on_new_path = self.mapping.targets(&self.path, s_before);
            &on_new_path
        } else {
            &self.targets
        };
        let (mut s_tip, mut targets) = self.governed(&self.path, from, s_before, self.s_tip, dt);
        // Where the path bends back within a link length, a chord point can
        // leap to a farther stretch as the tip moves on: the targets one step
        // on clamp a joint the present ones do not (seen: a 278 mm leap of the
        // feed, 138 degrees asked of a joint, links swung into an obstacle).
        // The tip does not deploy into that; it holds until a plan comes
        // that it can follow. A retreat is never held, and the paper's
        // protocol (adopt always) shows what its paths do, clamps and all.
        let leaps = targets.clamped > 0 && from.clamped == 0;
        self.held_for_a_leap =
            leaps && self.mode == Mode::Deploying && self.config.adoption == Adoption::Checked;
        if self.held_for_a_leap {
            s_tip = s_before;
            targets = from.clone();
        }
        self.s_tip = s_tip;
        let mut q = commands(&targets);
        if let Some(blend) = &mut self.blend {
            blend.left -= dt;
            q = blend.now(&q);
            if blend.left <= 0.0 {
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

    /// The mode of the paper's protocol (adopt always): hold while the body
    /// is clear with room, retreat when it is not, or when the path switched
    /// sides; reacting to the present only.
    fn reactive_mode(&self, obstacles: &[Obstacle], jump_retreats: bool) -> Mode {
        let clear = body_clearance(&self.targets.realized, shapes(obstacles), self.link_radius);
        let hold = self.adoption_floor();
        match (self.rejection, self.mode) {
            _ if self.s_tip <= 0.0 => Mode::Holding,
            (Some(Rejection::Jump), _) if jump_retreats => Mode::Retreating,
            _ if clear < hold => Mode::Retreating,
            (_, Mode::Retreating) if clear < hold + self.config.hold_buffer => Mode::Retreating,
            _ => Mode::Holding,
        }
    }

    /// The mode from the forecast, for a body without an adoptable plan.
    /// A command is safe when doing it for one replan period and then
    /// retreating at full speed keeps the safety distance (plus
    /// [`PREDICT_BUFFER`]) over the horizon (the way out stays open):
    /// holding is preferred, retreating next; a path on the other side (a
    /// jump) needs the body retracted, so there retreating comes first (not
    /// for a refused deformation at x_end: every obstacle stays on its
    /// side, and the body holds while that is safe). When
    /// neither is safe, the retreat is taken while it keeps the safety
    /// distance itself (holding only postpones it), else the one with the
    /// larger predicted clearance, and the moment is recorded.
    fn foreseen_mode(&mut self, t: f64, obstacles: &[Obstacle]) -> Mode {
        if self.s_tip <= 0.0 {
            return Mode::Holding;
        }
        // A refused deformation keeps every obstacle on its side: a body at
        // x_end need not retract for it, only keep its distance, and one
        // near x_end may go on to it.
        let deformation_refused = self.rejection == Some(Rejection::Jump) && self.jump_keeps_sides;
        let deformation_held = deformation_refused && self.at_end();
        let urgent = self.ahead.is_some_and(|a| a.calls_back(self.s_tip));
        if deformation_refused && !urgent && self.held_path_leads_on(obstacles) {
            self.note_the_retreat(t, true);
            return Mode::Deploying;
        }
        let wanted = if urgent {
            Mode::Retreating
        } else {
            self.reactive_mode(obstacles, !deformation_held)
        };
        let room = if deformation_held {
            self.room_for_a_refused_deformation()
        } else {
            self.buffer_of_a_hold()
        };
        if wanted == Mode::Holding && self.way_out_keeps(&self.path, self.s_tip, 0.0, room) {
            self.note_the_retreat(t, true);
            return Mode::Holding;
        }
        // Never retreat a link through where an obstacle will be: when the
        // retreat comes below the safety distance in the forecast and
        // holding stays farther, hold.
        let safety = self.config.safety_distance;
        let path = &self.path;
        let retreat = self.foresee(path, self.s_tip, (0.0, 0.0), safety + self.buffer());
        let mode = if retreat.0 >= safety + self.buffer() {
            Mode::Retreating
        } else {
            let retreat = self.foresee(path, self.s_tip, (0.0, 0.0), f64::NEG_INFINITY);
            // Holding only postpones the retreat: it wins only when the
            // retreat now would break the safety distance and waiting keeps more.
            let hold = if retreat.0 >= safety {
                (f64::NEG_INFINITY, None)
            } else {
                self.foresee(
                    path,
                    self.s_tip,
                    (0.0, self.config.replan_period),
                    f64::NEG_INFINITY,
                )
            };
            let (best, mode) = if retreat.0 >= hold.0 {
                (retreat, Mode::Retreating)
            } else {
                (hold, Mode::Holding)
            };
            self.record_unavoidable(t, best, obstacles);
            mode
        };
        self.note_the_retreat(t, retreat.0 >= safety + self.buffer());
        mode
    }

    /// Record at time `t` whether the full retreat was foreseen `safe` at
    /// this decision; a safe one ends a stretch on the plans alone.
    fn note_the_retreat(&mut self, t: f64, safe: bool) {
        self.retreat_was_safe = safe;
        if safe {
            self.on_plans_alone = false;
            self.safe_at = t;
        }
    }

    /// The room (m) over the safety distance a body keeps in the forecast
    /// while it holds or goes on for a refused deformation: the hold buffer
    /// at least, not only the retreats' lag. A retreat begun from rest with
    /// the way out at the floor whipped the links 15 mm nearer than
    /// forecast (stress_polygons_2_461: 6.0 mm).
    fn room_for_a_refused_deformation(&self) -> f64 {
        self.config.hold_buffer.max(self.buffer_of_a_hold())
    }

    /// A body short of x_end refused a deformation (every obstacle keeps
    /// its side, so the held path still leads to x_end around them): it
    /// goes on along the held path while the body there keeps the adoption
    /// floor from the obstacles as they are and deploying keeps the way out
    /// open with the room a hold keeps; at x_end it holds for the
    /// deformation as a body there does. Retreating instead sent bodies back
    /// by up to 1.5 m for moves of 40-125 mm near x_end, and getting back
    /// took three times as long (stress_circles_2_80: the tip at x_end 45 %
    /// of the time, 66 % going on;
    /// deformation_refused_near_x_end_random_polygons: 24.7 %, 54.1 %).
    fn held_path_leads_on(&self, obstacles: &[Obstacle]) -> bool {
        let left = self.path.length() - self.s_tip;
        if self.at_end() || left > NEAR_END {
            return false;
        }
        let there = self.mapping.targets(&self.path, self.path.length());
        let clear = body_clearance(&there.realized, shapes(obstacles), self.link_radius);
        let room = self.room_for_a_refused_deformation();
        clear >= self.adoption_floor()
            && self.way_out_keeps(&self.path, self.s_tip, self.config.deploy_speed, room)
    }

    /// Moving the tip along `path` from `s0` at `speed` (m/s; 0 holds) for one
    /// replan period and then retreating at full speed keeps the safety
    /// distance (plus [`PREDICT_BUFFER`]) in the forecast: the command
    /// leaves the way out open.
    fn way_out_stays_open(&self, path: &ArcLengthPath, s0: f64, speed: f64) -> bool {
        self.way_out_keeps(path, s0, speed, self.buffer())
    }

    /// Deploying along `path` from `s0` for one replan period keeps the
    /// floor of every command in the forecast (the period alone, for a plan
    /// taken on the plans ahead without its retreat checked).
    fn deploying_keeps_the_floor(&self, path: &ArcLengthPath, s0: f64) -> bool {
        let floor = self.config.safety_distance + self.buffer();
        let motion = (self.config.deploy_speed, self.config.replan_period);
        self.foresee_until(path, s0, motion, floor, self.config.replan_period)
            .0
            >= floor
    }

    /// The same with `room` (m) over the safety distance instead of the buffer.
    fn way_out_keeps(&self, path: &ArcLengthPath, s0: f64, speed: f64, room: f64) -> bool {
        let floor = self.config.safety_distance + room;
        self.foresee(path, s0, (speed, self.config.replan_period), floor)
            .0
            >= floor
    }

    /// With a side switch ahead the body will have to retreat along the path
    /// it holds: once holding one more replan period and then retreating at
    /// full speed would come within the safety distance (plus
    /// [`PREDICT_BUFFER`]) in the forecast, the retreat is urgent.
    fn keep_the_way_out_open(&mut self) {
        let Some(ahead) = self.ahead else { return };
        if ahead.urgent || self.s_tip <= ahead.tip_at_most {
            return;
        }
        if !self.way_out_keeps(&self.path, self.s_tip, 0.0, self.buffer_of_a_hold()) {
            self.ahead = Some(Ahead {
                urgent: true,
                ..ahead
            });
        }
    }

    /// Plan ahead on the predicted obstacles (with a copy of the planner, so
    /// its memory is left as it is), at the instants of [`look_ahead_instants`] up to
    /// about the time a full retreat takes. The first predicted plan that
    /// passes an obstacle near the body on the other side than the held path
    /// does says how far back the tip must be by then: behind that obstacle,
    /// by its size, the margin and a link. When retracting that far takes as
    /// long as is left, it is urgent. Without a switch, the body is placed on
    /// each plan ahead (the tip where deploying takes it) to see whether
    /// replanning as now keeps it clear.
    fn look_ahead(&mut self, problem: &PlanningProblem) -> Outlook {
        let mut outlook = Outlook {
            switch: None,
            replanning_keeps_clear: true,
        };
        if self.s_tip <= 0.0 || self.path.is_empty() || self.forecast.is_empty() {
            return outlook;
        }
        let retreat = self.config.retreat_speed;
        // No further than a full retreat takes, nor past the end of the run.
        let left = self.config.end_time - self.now;
        let needed = self.s_tip.min(self.body_length) / retreat + REACTION + LOOK_FURTHER;
        let horizon = needed.min(left);
        // Replanning is a way out only when the plans ahead reach the end of
        // the run, and not for a body already sent back: a retreating body
        // that deployed again on plans ahead alone met a switch they had not
        // shown yet, with no retreat left that kept the distance
        // (retreat_turned_back_near_the_end_stars: 8.8 mm at t = 56.75 s).
        // A body short of x_end goes deeper at every tick it deploys on
        // them, and the way back grows: it takes them only once a full
        // retreat would not end before the run does, not [`LOOK_FURTHER`]
        // earlier. From 6.2 and 3.9 s before the end, deploying bodies went
        // on until their retreats were forecast into stars, then met a side
        // switch and a plan too close that the plans ahead had not shown
        // (switch_on_the_plans_alone_stars: 3.2 mm at t = 59.92 s;
        // closing_in_on_the_plans_alone_stars: 8.8 mm at t = 58.02 s).
        let window = if self.at_end() {
            needed
        } else {
            needed - LOOK_FURTHER
        };
        outlook.replanning_keeps_clear = left <= window && self.mode != Mode::Retreating;
        let instants = if outlook.replanning_keeps_clear {
            instants_to_the_end(self.now, horizon)
        } else {
            look_ahead_instants(self.now, horizon)
        };
        if instants.is_empty() {
            return outlook;
        }
        let floor = self.config.safety_distance + self.buffer();
        let mut fork = self.planner.fork();
        let held = &self.path;
        // The body on the last plan ahead (the body as it is, first) and its tip.
        let mut previous = (self.targets.realized.clone(), self.s_tip);
        for tau in instants {
            let obstacles: Vec<Obstacle> = problem
                .obstacles
                .iter()
                .enumerate()
                .map(|(i, o)| Obstacle {
                    name: o.name.clone(),
                    shape: self.forecast.shape_or(i, tau, &o.shape),
                })
                .collect();
            let predicted = problem.among(obstacles);
            // Infeasible ahead says little (the quick plan has no fallback):
            // look further, but replanning is then no proven way out.
            let Some(plan) = fork.plan_ahead(&predicted).filter(|p| p.is_feasible()) else {
                outlook.replanning_keeps_clear = false;
                continue;
            };
            let future = ArcLengthPath::from_pieces(&plan.pieces);
            let tip_at_most = self.tip_at_most(held, &future, &predicted.obstacles, plan.margin);
            if tip_at_most < self.s_tip {
                let needed = (self.s_tip - tip_at_most) / retreat + REACTION;
                outlook.switch = Some(Ahead {
                    tip_at_most,
                    at: self.now + tau,
                    urgent: needed >= tau,
                });
                outlook.replanning_keeps_clear = false;
                return outlook;
            }
            if outlook.replanning_keeps_clear {
                let at_end = self.at_end();
                let s = if at_end {
                    future.length()
                } else {
                    (self.s_tip + self.config.deploy_speed * tau).min(future.length())
                };
                let body = self.mapping.targets(&future, s);
                let clear = body_clearance(
                    &body.realized,
                    shapes(&predicted.obstacles),
                    self.link_radius,
                );
                let moved = self.move_onto(&previous, &future, (s, &body.realized));
                outlook.replanning_keeps_clear =
                    clear >= floor && body.clamped == 0 && moved <= DEFORM_LIMIT;
                previous = (body.realized, s);
            }
        }
        outlook
    }

    /// How far the key nodes move from the body on the last plan ahead
    /// (`nodes`, the tip at `s_last`) onto `future`, the tip where it was
    /// (at x_end, at the end of each): a change of route that no blend the
    /// controller takes follows ([`DEFORM_LIMIT`] at most) leaves the plans
    /// ahead no way out. Counted on, the plans ahead kept a body at x_end
    /// near the end of the run while those for 58.6 s on took a route 296
    /// mm from its own; the plan that came then was refused as a jump, and
    /// the retreat begun 1.4 s before the end came to 0.0 mm at t = 59.97 s
    /// (route_change_ahead_near_the_end_tilted: 20.4 mm, the retreat begun
    /// at 57.6 s).
    fn move_onto(
        &self,
        (nodes, s_last): &(Vec<Vec2>, f64),
        future: &ArcLengthPath,
        (s, body): (f64, &[Vec2]),
    ) -> f64 {
        if self.at_end() || s == *s_last {
            return max_displacement(body, nodes);
        }
        let there = self.mapping.targets(future, s_last.min(future.length()));
        max_displacement(&there.realized, nodes)
    }

    /// How far back the tip must be for the body to move from the `held`
    /// path onto `future` without a jump: behind every obstacle near the
    /// deployed body that `future` passes on the other side than `held`
    /// (sides of the whole paths, [`beside`]; infinite when there is none).
    fn tip_at_most(
        &self,
        held: &ArcLengthPath,
        future: &ArcLengthPath,
        obstacles: &[Obstacle],
        margin: f64,
    ) -> f64 {
        let mut tip_at_most = f64::INFINITY;
        for o in obstacles {
            let (c, r) = o.shape.bounding_circle();
            let Some(deployed) = side_of(held, c, self.s_tip) else {
                continue;
            };
            // Only obstacles the deployed body passes near.
            if deployed.distance - r > self.link_lengths_max + 2.0 * margin {
                continue;
            }
            // The sides are those of the whole paths: an obstacle ahead of
            // the tip is nearest the tip, off the deployed part's end, where
            // the sign of the last segment says nothing.
            let (Some(now), Some(then)) = (beside(held, c), beside(future, c)) else {
                continue;
            };
            let switched = then.sign != now.sign;
            if switched {
                let back = (now.arc - r - margin - self.link_lengths_max).max(0.0);
                tip_at_most = tip_at_most.min(back);
            }
        }
        tip_at_most
    }

    fn record_unavoidable(
        &mut self,
        t: f64,
        (predicted, who): (f64, Option<usize>),
        obstacles: &[Obstacle],
    ) {
        let Some(i) = who else { return };
        let Some(o) = obstacles.get(i) else { return };
        if predicted >= self.config.safety_distance {
            return;
        }
        // One entry per approach: not again within EVENT_GAP, nor while no
        // command has been safe since the entry (its verdict, taken when the
        // approach was first observable, stands for the whole approach).
        if self
            .unavoidable
            .iter()
            .rev()
            .any(|e| e.obstacle == o.name && (t - e.t < EVENT_GAP || e.t >= self.safe_at))
        {
            return;
        }
        let clearance = body_clearance(&self.targets.realized, [&o.shape], self.link_radius);
        let retract_speed = self.config.retreat_speed;
        let time_to_retract = self.s_tip / retract_speed;
        // The speed observed now: a bound that extrapolates the acceleration
        // over the whole retreat reads a step in a motion law (a wall that
        // starts moving) as metres per second.
        let closing_speed = self.forecast.speed_bound(i, 0.0);
        let time_to_safety = if closing_speed > 0.0 {
            ((clearance - self.config.safety_distance) / closing_speed).max(0.0)
        } else {
            f64::INFINITY
        };
        self.unavoidable.push(Unavoidable {
            t,
            obstacle: o.name.clone(),
            predicted_clearance: predicted,
            clearance,
            closing_speed,
            retract_speed,
            time_to_safety,
            time_to_retract,
            first_observable: self.retreat_was_safe,
            // Excused only when the danger was not foreseeable before and
            // retracting could not beat the closing obstacle.
            unavoidable: self.retreat_was_safe && time_to_safety < time_to_retract,
        });
    }

    /// The smallest predicted clearance of the body, and of which obstacle,
    /// when the tip moves along `path` at `speed` (m/s, negative backwards)
    /// for `first` seconds from arc length `s0`, then retreats at full speed
    /// until retracted and a little beyond. Stops as soon as it is below
    /// `floor` (the value is then the first below it, not the minimum).
    /// Obstacles that cannot come near the part of the path the
    /// body can occupy within the horizon are left out.
    fn foresee(
        &self,
        path: &ArcLengthPath,
        s0: f64,
        motion: (f64, f64),
        floor: f64,
    ) -> (f64, Option<usize>) {
        self.foresee_until(path, s0, motion, floor, f64::INFINITY)
    }

    /// [`Self::foresee`] over the first `until` seconds only.
    fn foresee_until(
        &self,
        path: &ArcLengthPath,
        s0: f64,
        (speed, first): (f64, f64),
        floor: f64,
        until: f64,
    ) -> (f64, Option<usize>) {
        let retreat = self.config.retreat_speed;
        let s_first = (s0 + speed * first).clamp(0.0, path.length());
        // The body retracts at most its own length (work stays bounded on any
        // path); where the joints' speed limits slow it, up to twice as long.
        let nominal = first + s_first.min(self.body_length) / retreat + HORIZON_EXTRA;
        let horizon = (2.0 * nominal).min(MAX_HORIZON).min(until);
        let reach = s0.max(s_first);
        let relevant = self.relevant_obstacles(path, reach, horizon, floor);
        if relevant.is_empty() {
            return (f64::INFINITY, None);
        }
        let steps = (horizon / PREDICT_STEP).ceil() as usize;
        let mut worst = (f64::INFINITY, None);
        let mut placements = self.placements.borrow_mut();
        let placed = placements.of(path, s0, (speed, first));
        let mut retracted_at = None;
        // The lag the sharpest turn so far adds to the measured one (m).
        let mut whip_lag: f64 = 0.0;
        for k in 0..=steps {
            let tau = k as f64 * PREDICT_STEP;
            if k == placed.len() {
                self.place_next(placed, (path, s0), tau, (speed, first));
            }
            whip_lag = whip_lag.max(self.whip_lag(placed.whip(k, PREDICT_STEP)));
            let (s, body) = placed.step(k);
            let (body_box, body) = (body.bounds, &body.targets);
            for &i in &relevant {
                // An obstacle whose circle cannot come nearer than the worst
                // so far is not placed (the slack covers rounding in placing it).
                let far = self.forecast.circle_at(i, tau).is_some_and(|(c, r)| {
                    let slack = self.link_radius + CIRCLE_SLACK + whip_lag;
                    point_box_distance(c, body_box) - r - slack >= worst.0
                });
                if far {
                    continue;
                }
                let Some(shape) = self.forecast.shape_at(i, tau) else {
                    continue;
                };
                // Bounded by the worst so far: the same minimum, fewer exact distances.
                let bound = worst.0 + whip_lag;
                let d = body_clearance_below(&body.realized, [&shape], self.link_radius, bound)
                    - whip_lag;
                if d < worst.0 {
                    worst = (d, Some(i));
                }
            }
            if worst.0 < floor {
                break;
            }
            if tau > first && s <= 0.0 {
                // Retracted: a little longer, then the way out is done.
                let at = *retracted_at.get_or_insert(tau);
                if tau >= at + HORIZON_EXTRA {
                    break;
                }
            }
        }
        worst
    }

    /// The lag (m) beyond the one measured that a key node turning by `whip`
    /// (m/s) within a forecast step will show: [`WHIP_LAG`] per retreat
    /// speed of turn beyond the retreat speed, at most [`LAG_CAP`] in all.
    fn whip_lag(&self, whip: f64) -> f64 {
        let retreat = self.config.retreat_speed;
        let beyond = (whip - retreat).max(0.0) / retreat;
        (WHIP_LAG * beyond).min(LAG_CAP - self.lag).max(0.0)
    }

    /// The next step of a forecast's motion (the tip from `s0` along `path`
    /// at `speed` for `first` seconds, then retreating at full speed), at
    /// `tau` seconds from its start.
    fn place_next(
        &self,
        placed: &mut Sequence,
        (path, s0): (&ArcLengthPath, f64),
        tau: f64,
        (speed, first): (f64, f64),
    ) {
        let Some((s, body)) = placed.last() else {
            let s = s0.clamp(0.0, path.length());
            return placed.push(s, Some(self.mapping.targets(path, s)));
        };
        let v = if tau <= first {
            speed
        } else {
            -self.config.retreat_speed
        };
        let wanted = (s + v * PREDICT_STEP).clamp(0.0, path.length());
        // A body at rest is placed once.
        if wanted == s {
            return placed.push(s, None);
        }
        let (s, moved) = self.governed(path, &body.targets, s, wanted, PREDICT_STEP);
        placed.push(s, Some(moved));
    }

    /// The tip's move from `s_from` towards `s_to` along `path` in `dt`,
    /// shortened where a joint (or the feed) would have to go faster than
    /// [`SPEED_SHARE`] of its URDF velocity limit, but to no less than
    /// [`SLOWEST_SHARE`] of the move: the arc length reached and the body's
    /// targets there. Where the path bends tightly, a tip at the retreat
    /// speed asks some joints twice their limit (measured up to 20 rad/s
    /// against 10, the feed 2.5 m/s against 1): tracking would lag and swing
    /// the links.
    fn governed(
        &self,
        path: &ArcLengthPath,
        from: &BodyTargets,
        s_from: f64,
        s_to: f64,
        dt: f64,
    ) -> (f64, BodyTargets) {
        let targets = self.mapping.targets(path, s_to);
        if from.joints.len() != targets.joints.len() || dt <= 0.0 {
            return (s_to, targets);
        }
        let rate = std::iter::once((targets.feed, from.feed))
            .chain(
                targets
                    .joints
                    .iter()
                    .copied()
                    .zip(from.joints.iter().copied()),
            )
            .zip(&self.speed_limits)
            .map(|((a, b), limit)| (a - b).abs() / (dt * limit * SPEED_SHARE))
            .fold(0.0, f64::max);
        if rate <= 1.0 {
            return (s_to, targets);
        }
        let s = s_from + (s_to - s_from) * (1.0 / rate).max(SLOWEST_SHARE);
        (s, self.mapping.targets(path, s))
    }

    /// Obstacles that may come within `floor` of the body over `horizon`:
    /// the body lies along the path up to arc length `reach` (links are
    /// chords, at most a link length from it) or on the feed ray behind
    /// x_start, and the obstacle moves at most its speed bound.
    fn relevant_obstacles(
        &self,
        path: &ArcLengthPath,
        reach: f64,
        horizon: f64,
        floor: f64,
    ) -> Vec<usize> {
        let pts = path.points();
        // A true minimum (floor -inf) still needs the obstacles near the safety distance.
        let slack =
            self.link_radius + self.link_lengths_max + floor.max(self.config.safety_distance);
        let feed = self.mapping.feed_ray(self.body_length);
        (0..self.forecast.len())
            .filter(|&i| {
                let Some(shape) = self.forecast.shape_at(i, 0.0) else {
                    return false;
                };
                let (c, r) = shape.bounding_circle();
                let travel = self.forecast.speed_bound(i, horizon) * horizon;
                let mut near = f64::INFINITY;
                let mut s = 0.0;
                for w in pts.windows(2) {
                    near = near.min(point_segment_distance(c, w[0], w[1]));
                    s += (w[1] - w[0]).norm();
                    if s > reach {
                        break;
                    }
                }
                // The links fed in so far lie on the feed ray behind x_start.
                let (behind, start) = feed;
                near = near.min(point_segment_distance(c, behind, start));
                near - r - travel < slack
            })
            .collect()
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

/// Whether `path` passes an obstacle on the other side than `previous`
/// does, among the obstacles both pass within `near` (m) of, beside them
/// (not off either end).
fn switches_sides(
    previous: &ArcLengthPath,
    path: &ArcLengthPath,
    obstacles: &[Obstacle],
    near: f64,
) -> bool {
    let near_beside =
        |p: &ArcLengthPath, c: Vec2, r: f64| beside(p, c).filter(|s| s.distance - r <= near);
    obstacles.iter().any(|o| {
        let (c, r) = o.shape.bounding_circle();
        match (near_beside(previous, c, r), near_beside(path, c, r)) {
            (Some(a), Some(b)) => a.sign != b.sign,
            _ => false,
        }
    })
}

/// Where a point lies relative to a path (a polyline), up to arc length `reach`.
#[derive(Debug, Clone, Copy)]
struct SideOf {
    /// +1 left of the path's direction, -1 right.
    sign: f64,
    /// Arc length of the nearest path point.
    arc: f64,
    distance: f64,
}

/// The side of `path` that `c` lies on, where it lies beside the path (its
/// nearest point is not either end: off an end, the side of the end segment
/// turns with the slightest change of heading).
fn beside(path: &ArcLengthPath, c: Vec2) -> Option<SideOf> {
    side_of(path, c, f64::INFINITY).filter(|s| s.arc > 0.0 && s.arc < path.length())
}

fn side_of(path: &ArcLengthPath, c: Vec2, reach: f64) -> Option<SideOf> {
    let nearest = path.nearest(c, reach)?;
    let (a, b) = nearest.segment;
    let cross = crate::geometry::cross(b - a, c - a);
    Some(SideOf {
        sign: if cross >= 0.0 { 1.0 } else { -1.0 },
        arc: nearest.arc,
        distance: nearest.distance,
    })
}

#[cfg(test)]
mod tests {
    //! The mode machine on the circle scene: a body deployed for a few
    //! seconds, then obstacles placed against it.
    use super::*;
    use crate::geometry::{Pose2, Shape};
    use crate::planner::PlannerKind;
    use crate::scene::Setup;
    use crate::sim::forecast::Prediction;

    /// A controller that has deployed on the circle scene for `seconds`.
    fn deployed_for(seconds: f64) -> (Setup, Controller) {
        let setup = Setup::load("circle", None).expect("the circle scene");
        let scene = &setup.scene;
        let planner = setup
            .planner(PlannerKind::Gtvp, &Default::default(), 1)
            .expect("parameters");
        let config =
            ControllerConfig::new(scene, &setup.robot, Adoption::Checked, scene.replan_period);
        let mut c = Controller::new(
            planner,
            &setup.robot,
            scene.task.start,
            scene.task.start_direction,
            config,
            Forecast::new(Prediction::Observed, scene),
        );
        let steps = (seconds / scene.dt).round() as usize;
        let every = (scene.replan_period / scene.dt).round() as usize;
        for i in 0..steps {
            let t = i as f64 * scene.dt;
            if i % every == 0 {
                c.replan(&scene.problem_at(t));
            }
            c.advance(t, scene.dt, &scene.obstacles_at(t));
        }
        (setup, c)
    }

    /// A disc of `radius` whose surface is `gap` from the body's node `i`, beside the path.
    fn disc_near(c: &Controller, i: usize, gap: f64, radius: f64) -> Obstacle {
        disc_beside(c, c.targets.realized[i], gap, radius)
    }

    /// A disc of `radius` whose surface is `gap` from a link around `node`.
    fn disc_beside(c: &Controller, node: Vec2, gap: f64, radius: f64) -> Obstacle {
        let at = node + Vec2::new(0.0, c.link_radius + gap + radius);
        Obstacle {
            name: "probe".into(),
            shape: Shape::Circle { radius }.placed(&Pose2::new(at, 0.0)),
        }
    }

    #[test]
    fn the_look_ahead_instants_are_fixed_on_the_clock() {
        let at = |now: f64, horizon: f64| -> Vec<f64> {
            look_ahead_instants(now, horizon)
                .iter()
                .map(|tau| ((now + tau) * 1e6).round() / 1e6)
                .collect()
        };
        assert_eq!(
            at(56.1, 10.0),
            [57.0, 57.5, 58.0, 59.0, 60.0, 61.0, 62.0, 63.0, 64.0]
        );
        // A tick later the same instants, none nearer than half a second.
        assert_eq!(
            at(56.2, 10.0),
            [57.0, 57.5, 58.0, 59.0, 60.0, 61.0, 62.0, 63.0, 64.0]
        );
        assert_eq!(at(56.6, 10.0)[..3], [57.5, 58.0, 58.5]);
        // Cut at the horizon; none when it is shorter than the first.
        assert_eq!(at(56.1, 3.0), [57.0, 57.5, 58.0, 59.0]);
        assert!(look_ahead_instants(56.1, 0.5).is_empty());
        // A clock beyond the spacing's precision (a fuzzed scene) still ends.
        assert!(look_ahead_instants(1e300, 8.0).len() <= 20);
        assert!(look_ahead_instants(f64::NAN, 8.0).is_empty());
        for k in 0..600 {
            let now = k as f64 / 60.0;
            let taus = look_ahead_instants(now, 8.0);
            assert!(taus.windows(2).all(|w| w[1] > w[0] + 0.4));
            assert!(
                taus.iter()
                    .all(|&tau| (0.5 - 1e-9..=8.0 + 1e-9).contains(&tau))
            );
            assert!(
                (8..=10).contains(&taus.len()),
                "{} instants at {now}",
                taus.len()
            );
        }
    }

    #[test]
    fn the_end_of_the_run_is_the_last_instant_looked_at() {
        // In the last half second no clock instant is left: the end is.
        assert_eq!(instants_to_the_end(59.6, 0.4), [0.4]);
        assert_eq!(instants_to_the_end(60.0, 0.0), [0.0]);
        // Further off, the clock's instants and the end after them, once.
        let taus = instants_to_the_end(56.1, 3.7);
        assert_eq!(taus.last(), Some(&3.7));
        assert_eq!(taus.len(), look_ahead_instants(56.1, 3.7).len() + 1);
        // An end on the clock's instants is looked at once.
        assert_eq!(
            instants_to_the_end(56.1, 3.9),
            look_ahead_instants(56.1, 3.9)
        );
        assert!(instants_to_the_end(f64::NAN, f64::NAN).is_empty());
    }

    /// A blend a quarter of the way through has the smoothstep's rest of its
    /// move to come (a steady one three quarters), the whole move at its
    /// start and nothing at its end: a blend that replaces it covers that
    /// rest too.
    #[test]
    fn a_blend_part_way_has_the_rest_of_its_move_left() {
        let blend = |left: f64, steady: bool| Blend {
            from: vec![0.0],
            left,
            total: 0.8,
            jump: 0.24,
            steady,
        };
        assert!((blend(0.6, false).move_left() - 0.24 * (1.0 - 0.15625)).abs() < 1e-12);
        assert!((blend(0.6, false).now(&[1.0])[0] - 0.15625).abs() < 1e-12);
        // Taking over a blend under way, at a steady pace.
        assert!((blend(0.6, true).move_left() - 0.24 * 0.75).abs() < 1e-12);
        assert!((blend(0.6, true).now(&[1.0])[0] - 0.25).abs() < 1e-12);
        for steady in [false, true] {
            assert!((blend(0.8, steady).move_left() - 0.24).abs() < 1e-12);
            assert!(blend(0.0, steady).move_left().abs() < 1e-12);
            assert!(blend(-0.01, steady).move_left().abs() < 1e-12);
        }
    }

    #[test]
    fn a_retracted_body_holds_and_a_deploying_body_deploys() {
        let (setup, fresh) = deployed_for(0.0);
        assert_eq!(
            fresh.reactive_mode(&setup.scene.obstacles_at(0.0), true),
            Mode::Holding
        );
        let (_, c) = deployed_for(3.0);
        assert_eq!(c.mode(), Mode::Deploying);
        assert!(
            c.tip_progress().0 > 0.4,
            "the tip deployed {} m",
            c.tip_progress().0
        );
    }

    /// The body's key nodes `off` (m) to the side of the commanded ones.
    fn nodes_off(c: &Controller, off: f64) -> Vec<Vec2> {
        let (feed, joints) = c.commanded.split_first().expect("commanded");
        let nodes = c.mapping.realize(*feed, joints);
        nodes
            .iter()
            .skip(1)
            .map(|p| p + Vec2::new(0.0, off))
            .collect()
    }

    #[test]
    fn a_hold_keeps_the_lag_of_retreats_after_the_lag_at_rest_has_decayed() {
        let (_, mut c) = deployed_for(3.0);
        c.set_mode(Mode::Retreating, Some(3.0));
        c.observe_body(nodes_off(&c, 0.012).into_iter());
        c.set_mode(Mode::Holding, Some(3.1));
        for _ in 0..300 {
            c.observe_body(nodes_off(&c, 0.0).into_iter());
        }
        // At rest the lag decays (0.98 per step); the retreats' stays.
        assert!(c.buffer() < PREDICT_BUFFER + 0.0001, "{}", c.buffer());
        let hold = c.buffer_of_a_hold();
        assert!((hold - PREDICT_BUFFER - 0.012).abs() < 1e-9, "{hold}");
        // A lag over the cap is allowed for up to the cap.
        c.set_mode(Mode::Retreating, Some(3.2));
        c.observe_body(nodes_off(&c, 0.05).into_iter());
        assert!((c.buffer() - PREDICT_BUFFER - LAG_CAP).abs() < 1e-9);
        assert!((c.buffer_of_a_hold() - PREDICT_BUFFER - LAG_CAP).abs() < 1e-9);
    }

    #[test]
    fn without_a_plan_the_body_holds_while_clear_and_retreats_when_close() {
        let (setup, mut c) = deployed_for(3.0);
        let need = setup.scene.task.safety_distance + HOLD_BUFFER;
        let tip = c.targets.realized.len() - 1;
        c.rejection = Some(Rejection::Infeasible);
        let clear = disc_near(&c, tip, need + 0.01, 0.05);
        assert_eq!(c.reactive_mode(&[clear], true), Mode::Holding);
        let close = disc_near(&c, tip, need - 0.005, 0.05);
        assert_eq!(c.reactive_mode(&[close], true), Mode::Retreating);
        // Once retreating it goes on until a second buffer of room opens (hysteresis).
        c.mode = Mode::Retreating;
        let between = disc_near(&c, tip, need + HOLD_BUFFER / 2.0, 0.05);
        assert_eq!(c.reactive_mode(&[between], true), Mode::Retreating);
        let far = disc_near(&c, tip, need + 2.0 * HOLD_BUFFER, 0.05);
        assert_eq!(c.reactive_mode(&[far], true), Mode::Holding);
    }

    #[test]
    fn a_body_near_x_end_refused_a_deformation_goes_on_along_its_held_path() {
        let (setup, mut c) = deployed_for(3.0);
        let t = 3.0;
        let obstacles = setup.scene.obstacles_at(t);
        c.rejection = Some(Rejection::Jump);
        c.jump_keeps_sides = true;
        // Far from x_end it retreats, as before.
        assert!(c.path.length() - c.s_tip > NEAR_END);
        assert_eq!(c.foreseen_mode(t, &obstacles), Mode::Retreating);
        // Near it, it goes on along the held path.
        c.s_tip = c.path.length() - NEAR_END / 2.0;
        c.targets = c.mapping.targets(&c.path, c.s_tip);
        assert_eq!(c.foreseen_mode(t, &obstacles), Mode::Deploying);
        // Not when the body at x_end would be within the adoption floor.
        let end = c.mapping.targets(&c.path, c.path.length());
        let x_end = end.realized[end.realized.len() - 1];
        let blocking = disc_beside(&c, x_end, c.adoption_floor() - 0.005, 0.05);
        let mut near_the_end = obstacles.clone();
        near_the_end.push(blocking);
        assert_ne!(c.foreseen_mode(t, &near_the_end), Mode::Deploying);
        // Nor for a switch through the body.
        c.jump_keeps_sides = false;
        assert_eq!(c.foreseen_mode(t, &obstacles), Mode::Retreating);
        // At x_end it holds for the deformation.
        c.jump_keeps_sides = true;
        c.s_tip = c.path.length();
        c.targets = end;
        assert_eq!(c.foreseen_mode(t, &obstacles), Mode::Holding);
    }

    #[test]
    fn a_plan_on_the_other_side_makes_the_body_retreat_however_clear_it_is() {
        let (_, mut c) = deployed_for(3.0);
        c.rejection = Some(Rejection::Jump);
        assert_eq!(c.reactive_mode(&[], true), Mode::Retreating);
    }

    #[test]
    fn a_retreat_moves_to_the_fresh_plan_only_when_the_held_path_is_blocked_and_the_feed_counts() {
        let (setup, mut c) = deployed_for(3.0);
        let t = 3.0;
        let fresh_plan = |c: &mut Controller, obstacles: Vec<Obstacle>| {
            let problem = PlanningProblem {
                obstacles,
                ..setup.scene.problem_at(t)
            };
            let plan = c.planner.plan(&problem, 0.0);
            assert!(plan.is_feasible(), "{:?}", plan.status);
            let path = ArcLengthPath::from_pieces(&plan.pieces);
            (plan, path)
        };
        // Nothing near the body: the held path stays, whatever is offered.
        let held = c.path.points().to_vec();
        c.forecast.observe(t, &[]);
        let (plan, path) = fresh_plan(&mut c, vec![]);
        let s_tip = c.tip_on(&path);
        c.refresh_held_path(&plan, path, s_tip, 0.0);
        assert_eq!(c.path.points(), held.as_slice());
        // Beside the links fed in so far (behind x_start) a disc counts too.
        let behind = disc_near(&c, 1, 0.005, 0.05);
        c.forecast.observe(t, &[behind]);
        let retreat = c.foresee(&c.path, c.s_tip, (0.0, 0.0), f64::NEG_INFINITY);
        assert!(retreat.0 < 0.006, "{retreat:?}");
        // A disc sits on the held path 5 mm from the body's last link: its
        // retreat is within the safety distance, the plan round the disc is not.
        let tip = c.targets.realized.len() - 1;
        let node = c.targets.realized[tip - 1];
        let disc = disc_near(&c, tip - 1, 0.005, 0.05);
        c.forecast.observe(t, std::slice::from_ref(&disc));
        let (plan, path) = fresh_plan(&mut c, vec![disc.clone()]);
        let fresh = path.points().to_vec();
        let s_tip = c.tip_on(&path);
        c.refresh_held_path(&plan, path, s_tip, 0.0);
        assert_eq!(c.path.points(), fresh.as_slice());
        assert!(c.foresee(&c.path, c.s_tip, (0.0, 0.0), f64::NEG_INFINITY).0 >= 0.015);
        assert!(body_clearance(&[node, node], [&disc.shape], 0.0) < 0.1);
    }

    #[test]
    fn inside_the_buffer_only_a_body_on_the_plans_alone_takes_large_deformations() {
        let (_, mut c) = deployed_for(3.0);
        let t = 3.0;
        let safety = c.config.safety_distance;
        let node = c.targets.realized.len() - 3;
        // A still disc beside the body, as near as puts the retreat's
        // forecast inside the buffer over the safety distance.
        let in_buffer = (0..40).map(|k| safety + 0.0005 * k as f64).find(|&gap| {
            let disc = disc_near(&c, node, gap, 0.05);
            c.forecast.observe(t, &[]);
            c.forecast.observe(t, std::slice::from_ref(&disc));
            let retreat = c.foresee(&c.path, c.s_tip, (0.0, 0.0), f64::NEG_INFINITY).0;
            retreat >= safety && retreat < safety + c.buffer()
        });
        assert!(
            in_buffer.is_some(),
            "no gap puts the retreat inside the buffer"
        );
        c.on_plans_alone = false;
        assert_eq!(c.deform_limit().0, DEFORM_LIMIT_IN_BUFFER);
        // Its retreat was never the way out: the moves it may take are those
        // of a body whose retreat breaks the safety distance.
        c.on_plans_alone = true;
        assert_eq!(c.deform_limit().0, DEFORM_LIMIT);
    }

    #[test]
    fn a_remembered_motion_forecasts_as_a_fresh_one() {
        let (_, mut c) = deployed_for(3.0);
        // A disc closing in on the body at 40 mm/s, observed three times: when
        // the body holds, retreats or deploys changes what the forecast meets.
        c.forecast.observe(2.7, &[]);
        for (t, gap) in [(2.8, 0.108), (2.9, 0.104), (3.0, 0.1)] {
            let disc = disc_near(&c, c.targets.realized.len() - 3, gap, 0.05);
            c.forecast.observe(t, std::slice::from_ref(&disc));
        }
        let period = c.config.replan_period;
        let motions = [(0.0, 0.0), (0.0, period), (c.config.deploy_speed, period)];
        // Early stops (a high floor) leave a motion part-placed; the calls
        // after them go on from there, and other motions come in between.
        let floors = [0.1, f64::NEG_INFINITY, 0.03, f64::NEG_INFINITY];
        let mut minima = Vec::new();
        for &floor in &floors {
            for s0 in [c.s_tip, 0.5 * c.s_tip] {
                for &motion in &motions {
                    let remembered = c.foresee(&c.path, s0, motion, floor);
                    let kept = std::mem::take(&mut *c.placements.borrow_mut());
                    let fresh = c.foresee(&c.path, s0, motion, floor);
                    *c.placements.borrow_mut() = kept;
                    assert_eq!(
                        remembered, fresh,
                        "motion {motion:?}, s0 {s0}, floor {floor}"
                    );
                    minima.push(fresh.0);
                }
            }
        }
        // The disc is foreseen, and the motions meet it differently: full
        // forecasts (floor -inf) of the six motions give six minima.
        let full = &mut minima[6..12];
        full.sort_by(f64::total_cmp);
        assert!(full.windows(2).all(|w| w[0] < w[1]), "{full:?}");
        assert!(full[0] < 0.08, "{full:?}");
    }

    #[test]
    fn a_switch_far_ahead_leaves_room_to_deploy_and_one_close_by_none() {
        let ahead = Ahead {
            tip_at_most: 0.3,
            at: 10.0,
            urgent: false,
        };
        // 6 s ahead: back at half the 0.6 m/s retreat in 6 - 0.4 - 0.1 s.
        let far = ahead.deploy_cap(4.0, 0.6, 0.1);
        assert!((far - (0.3 + 0.5 * 0.6 * 5.5)).abs() < 1e-12, "{far}");
        // Within the reaction time and a period: no further than tip_at_most.
        assert_eq!(ahead.deploy_cap(9.6, 0.6, 0.1), 0.3);
    }

    #[test]
    fn the_config_quotes_the_workbench_constants_and_the_feed_limit() {
        let setup = Setup::load("circle", None).expect("the circle scene");
        let config = ControllerConfig::new(&setup.scene, &setup.robot, Adoption::Checked, 0.1);
        assert_eq!(
            (config.hold_buffer, config.jump_limit),
            (HOLD_BUFFER, JUMP_LIMIT)
        );
        let deploy = setup.scene.task.deploy_speed;
        assert_eq!(
            config.retreat_speed,
            (3.0 * deploy).min(setup.robot.feed.velocity)
        );
    }
}
