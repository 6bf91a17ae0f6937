//! Streams a run to Rerun: the world (obstacles, robot, path, feature points),
//! clearance and contacts, on the `sim_time` (seconds) and `step` (physics step) timelines.
//!
//! The recorder is an [`Observer`] of the run: it reads each step and changes
//! nothing, so a run gives the same summary with and without recording.
//! 3-D entities are in metres (the planar scene at z = 0); plots are in the
//! scene's units. Geometry is logged at the replan rate, into `rows` that
//! go out as one chunk per entity every `FILE_ROWS` rows; per-step scalars
//! (clearance per key node, tracking error) are buffered and sent as columns
//! at the end. When a viewer watches, both go out every `STREAM_BATCH` of
//! simulated time, so its plots grow with the run. The layout the viewer
//! opens on is in `blueprint`.
//!
//! Limitations: the URDF itself is not logged (the `sdk` feature of the rerun
//! crate has no URDF loader); the links are logged as capsules.

mod blueprint;
mod rows;
mod top;

use std::path::PathBuf;

use rerun::{RecordingStream, RecordingStreamBuilder};

use crate::geometry::Vec2;
use crate::planner::{Obstacle, ObstacleReport, Plan, PlanMethod, PlanStatus, PlannerKind, Side};
use crate::scene::Scene;
use crate::sim::controller::{Mode, ReplanReport};
use crate::sim::run::{Observer, StepView};
use rows::Rows;

/// Where the recording goes.
#[derive(Debug, Clone, PartialEq)]
pub enum Sink {
    /// An .rrd file.
    Save(PathBuf),
    /// A viewer started for this run.
    Spawn,
    /// A running viewer at this gRPC URL (e.g. `rerun+http://127.0.0.1:9876/proxy`).
    Connect(String),
}

#[derive(Debug, thiserror::Error)]
#[error("{what}: {message}")]
pub struct RecordError {
    pub what: String,
    pub message: String,
}

fn err(what: impl Into<String>, e: impl std::fmt::Display) -> RecordError {
    RecordError {
        what: what.into(),
        message: e.to_string(),
    }
}

/// A distinct colour per obstacle.
fn colour(i: usize) -> rerun::Color {
    const PALETTE: [[u8; 3]; 8] = [
        [31, 119, 180],
        [255, 127, 14],
        [44, 160, 44],
        [214, 39, 40],
        [148, 103, 189],
        [140, 86, 75],
        [227, 119, 194],
        [127, 127, 127],
    ];
    let [r, g, b] = PALETTE[i % PALETTE.len()];
    rerun::Color::from_rgb(r, g, b)
}

/// Each obstacle's trail: its reference point over the whole span, from its
/// motion law (drawn in the 3-D and the top view).
fn trails(scene: &Scene) -> Vec<Vec<Vec2>> {
    let n = 400;
    scene
        .obstacles
        .iter()
        .map(|o| {
            (0..=n)
                .map(|k| {
                    scene
                        .pose_at(o, scene.duration * k as f64 / n as f64)
                        .translation
                })
                .collect()
        })
        .collect()
}

fn p3(p: Vec2, z: f64) -> [f32; 3] {
    [p.x as f32, p.y as f32, z as f32]
}

#[derive(Default)]
struct Columns {
    times: Vec<f64>,
    steps: Vec<i64>,
    values: Vec<f64>,
}

impl Columns {
    fn push(&mut self, t: f64, step: i64, v: f64) {
        self.times.push(t);
        self.steps.push(step);
        self.values.push(v);
    }
}

pub struct Recorder {
    rec: RecordingStream,
    /// What the replans logged, not sent yet.
    rows: Rows,
    top: top::TopView,
    per_metre: f64,
    heights: Vec<f64>,
    clearance_min: Columns,
    clearance_nodes: Vec<Columns>,
    tracking: Columns,
    /// The safety distance (scene units), drawn as a line on Figure 9.
    safety: f64,
    safety_line: Columns,
    had_contacts: bool,
    /// The controller's mode at the last step, and the unavoidable events logged so far.
    mode: Option<Mode>,
    /// The deploying tip held before a leap at the last step.
    held_for_a_leap: bool,
    unavoidable_logged: usize,
    /// When the interval without a plan that is still going began (s).
    infeasible_since: Option<f64>,
    /// The side each obstacle was last passed on.
    sides: std::collections::BTreeMap<String, Side>,
    /// A viewer watches (spawned or connected): series go out in batches.
    streaming: bool,
    sent_until: f64,
    /// Steps after this time (s) are not recorded; the run goes on.
    until: Option<f64>,
    error: Option<RecordError>,
}

/// Simulated time between batches of the per-step series sent to a
/// watching viewer (s): the plots grow while the run goes.
const STREAM_BATCH: f64 = 0.5;

/// Rows a file recording gathers before it sends them (about 100 replans):
/// the chunks are encoded on the SDK's threads while the run goes on, not
/// all after it.
const FILE_ROWS: usize = 4096;

impl Recorder {
    pub fn new(scene: &Scene, sink: &Sink) -> Result<Self, RecordError> {
        let builder = RecordingStreamBuilder::new("gtvp");
        let rec = match sink {
            Sink::Save(path) => {
                if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                    std::fs::create_dir_all(dir)
                        .map_err(|e| err(format!("cannot create {}", dir.display()), e))?;
                }
                builder
                    .save(path)
                    .map_err(|e| err(format!("cannot write the recording {}", path.display()), e))?
            }
            Sink::Spawn => builder
                .spawn()
                .map_err(|e| err("cannot start the Rerun viewer (is `rerun` on the PATH?)", e))?,
            Sink::Connect(url) => builder
                .connect_grpc_opts(url.clone())
                .map_err(|e| err(format!("cannot connect to {url}"), e))?,
        };
        let mut r = Self {
            rows: Rows::new(rec.clone()),
            rec,
            top: top::TopView::new(scene),
            per_metre: scene.units.from_si(),
            heights: scene.obstacles.iter().map(|o| o.height).collect(),
            clearance_min: Columns::default(),
            clearance_nodes: Vec::new(),
            tracking: Columns::default(),
            safety: scene.task.safety_distance * scene.units.from_si(),
            safety_line: Columns::default(),
            had_contacts: false,
            held_for_a_leap: false,
            mode: None,
            unavoidable_logged: 0,
            infeasible_since: None,
            sides: Default::default(),
            streaming: !matches!(sink, Sink::Save(_)),
            sent_until: 0.0,
            until: None,
            error: None,
        };
        r.log_static(scene)
            .map_err(|e| err("cannot log the scene", e))?;
        Ok(r)
    }

    fn log_static(&mut self, scene: &Scene) -> rerun::RecordingStreamResult<()> {
        let trails = trails(scene);
        let axes = blueprint::Axes {
            safety: self.safety,
            metre: self.per_metre,
            top_frame: self.top.frame(scene, &trails),
        };
        blueprint::send(&self.rec, &axes)?;
        self.rec.log_static(
            "plots/clearance/safety",
            &rerun::SeriesLines::new()
                .with_names(["safety distance"])
                .with_colors([rerun::Color::from_rgb(230, 40, 40)])
                .with_widths([2.0]),
        )?;
        self.rec.log_static(
            "plots/plan_time/decades",
            &rerun::SeriesLines::new()
                .with_names(["10 µs", "100 µs", "1 ms"])
                .with_colors([
                    rerun::Color::from_rgb(70, 140, 70),
                    rerun::Color::from_rgb(170, 150, 60),
                    rerun::Color::from_rgb(180, 70, 60),
                ])
                .with_widths([1.0; 3]),
        )?;
        self.top.log_static(&self.rec, scene, &trails)?;
        // The obstacles' frames at t = 0, before the first replan moves them.
        self.rows.at(0.0, 0);
        for o in &scene.obstacles {
            self.top
                .log_pose(&mut self.rows, &o.name, &scene.pose_at(o, 0.0));
        }
        for (i, (o, trail)) in scene.obstacles.iter().zip(&trails).enumerate() {
            let trail: Vec<[f32; 3]> = trail.iter().map(|p| p3(*p, 0.0)).collect();
            self.rec.log_static(
                format!("world/obstacles/{}/trail", o.name),
                &rerun::LineStrips3D::new([trail])
                    .with_colors([colour(i)])
                    .with_radii([0.002]),
            )?;
        }
        let task = &scene.task;
        self.rec.log_static(
            "world/task",
            &rerun::Points3D::new([p3(task.start, 0.0), p3(task.end, 0.0)])
                .with_labels(["x_start", "x_end"])
                .with_radii([0.012]),
        )?;
        Ok(())
    }

    /// Record only up to `t` seconds (a picture of a moment of a full run).
    pub fn until(mut self, t: Option<f64>) -> Self {
        self.until = t;
        self
    }

    /// Send the buffered time series and flush; the first logging error met is returned.
    pub fn finish(mut self) -> Result<(), RecordError> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.send_series()
            .and_then(|()| self.rows.finish())
            .map_err(|e| err("cannot finish the recording", e))?;
        self.rec
            .flush_blocking()
            .map_err(|e| err("cannot flush the recording", e))
    }

    /// The buffered per-step series as columns, and the buffers emptied:
    /// once at the end for a file, every [`STREAM_BATCH`] of simulated time
    /// when a viewer watches.
    fn send_series(&mut self) -> rerun::RecordingStreamResult<()> {
        let rec = &self.rec;
        let send = |path: String, c: &mut Columns| -> rerun::RecordingStreamResult<()> {
            if c.values.is_empty() {
                return Ok(());
            }
            rec.send_columns(
                path,
                [
                    rerun::TimeColumn::new_duration_secs("sim_time", c.times.iter().copied()),
                    rerun::TimeColumn::new_sequence("step", c.steps.iter().copied()),
                ],
                rerun::Scalars::new(c.values.iter().copied()).columns_of_unit_batches()?,
            )?;
            *c = Columns::default();
            Ok(())
        };
        send("plots/clearance/min".into(), &mut self.clearance_min)?;
        for (i, c) in self.clearance_nodes.iter_mut().enumerate() {
            send(format!("plots/clearance/d{}", i + 1), c)?;
        }
        send("plots/tracking_error".into(), &mut self.tracking)?;
        send("plots/clearance/safety".into(), &mut self.safety_line)
    }

    /// One step: the per-step series, contacts, and at replan ticks the
    /// plan's scalars and log, the obstacles, the path and the robot.
    fn step(&mut self, v: &StepView<'_>) -> rerun::RecordingStreamResult<()> {
        self.buffer_series(v);
        if self.streaming && v.t >= self.sent_until + STREAM_BATCH {
            self.send_series()?;
            self.rows.send()?;
            self.sent_until = v.t;
        }
        if !self.streaming && self.rows.len() >= FILE_ROWS {
            self.rows.send()?;
        }
        self.log_contacts(v)?;
        self.log_events(v)?;
        let Some(replan) = v.replan else {
            return Ok(());
        };
        self.at(v);
        let obstacles = v.scene.obstacles_at(v.t);
        self.log_plan(v.t, replan)?;
        self.log_obstacles(&obstacles, &replan.plan);
        self.log_path(v, &replan.plan);
        self.log_robot(v);
        self.log_top(v, &obstacles, &replan.plan);
        Ok(())
    }

    /// Clearance per key node and tracking error, sent as columns at the end.
    fn buffer_series(&mut self, v: &StepView<'_>) {
        let per_metre = self.per_metre;
        let (t, step) = (v.t, v.step as i64);
        let m = v.measurement;
        self.clearance_min
            .push(t, step, m.min_clearance * per_metre);
        if self.clearance_nodes.len() < m.node_clearance.len() {
            self.clearance_nodes
                .resize_with(m.node_clearance.len(), Columns::default);
        }
        for (c, d) in self.clearance_nodes.iter_mut().zip(&m.node_clearance) {
            c.push(t, step, d * per_metre);
        }
        let tracking = v
            .targets
            .iter()
            .zip(v.actual)
            .skip(1)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        self.tracking.push(t, step, tracking);
        self.safety_line.push(t, step, self.safety);
    }

    /// The timeline's events: the controller's mode as a state lane, and a
    /// log entry at each mode change, hold before a leap (inside the
    /// deploying mode), rejected plan (with why), interval without a plan,
    /// contact and moment without a safe command.
    fn log_events(&mut self, v: &StepView<'_>) -> rerun::RecordingStreamResult<()> {
        let mut entries: Vec<(&str, String)> = Vec::new();
        let mode = v.controller.mode();
        if self.mode != Some(mode) {
            self.at(v);
            self.rec
                .log("events/mode", &rerun::StateChange::single(mode.name()))?;
            if self.mode.is_some() {
                entries.push((rerun::TextLogLevel::INFO, mode.name().to_string()));
            }
            self.mode = Some(mode);
        }
        let held_for_a_leap = v.controller.held_for_a_leap();
        if held_for_a_leap && !self.held_for_a_leap {
            entries.push((
                rerun::TextLogLevel::INFO,
                "deploying tip holds: its next step would clamp a joint (the path bends back within a link length)".to_string(),
            ));
        }
        self.held_for_a_leap = held_for_a_leap;
        if let Some(r) = v.replan
            && let Some(why) = r.rejection
            && r.plan.is_feasible()
        {
            entries.push((
                rerun::TextLogLevel::DEBUG,
                format!("plan not adopted: {}", why.describe()),
            ));
        }
        if let Some(r) = v.replan {
            entries.extend(self.infeasible_interval(v.t, &r.plan));
        }
        let m = v.measurement;
        if m.contacts > 0 && !self.had_contacts {
            entries.push((
                rerun::TextLogLevel::ERROR,
                format!("contact: {} link/obstacle pairs", m.contacts),
            ));
        }
        let unavoidable = v.controller.unavoidable();
        for e in &unavoidable[self.unavoidable_logged.min(unavoidable.len())..] {
            entries.push((
                rerun::TextLogLevel::WARN,
                format!(
                    "no safe command: `{}` closes in at {:.0} mm/s ({})",
                    e.obstacle,
                    e.closing_speed * 1e3,
                    if e.unavoidable {
                        "unavoidable"
                    } else {
                        "avoidable"
                    }
                ),
            ));
        }
        self.unavoidable_logged = unavoidable.len();
        if !entries.is_empty() {
            self.at(v);
        }
        for (level, text) in entries {
            let text = format!("t = {:.2} s: {text}", v.t);
            self.rec
                .log("events", &rerun::TextLog::new(text).with_level(level))?;
        }
        Ok(())
    }

    /// The top view at a replan step: obstacles, the path, the links.
    fn log_top(&mut self, v: &StepView<'_>, obstacles: &[Obstacle], plan: &Plan) {
        let poses: Vec<_> = v
            .scene
            .obstacles
            .iter()
            .map(|o| v.scene.pose_at(o, v.t))
            .collect();
        self.top
            .log_obstacles(&mut self.rows, (obstacles, &poses), plan);
        self.top
            .log_path(&mut self.rows, plan, v.controller.pieces(), obstacles);
        let radius = v.world.links.first().map_or(0.0, |l| l.radius);
        self.top
            .log_robot(&mut self.rows, &v.measurement.link_axes, radius);
    }

    /// Log what follows at this step's time.
    fn at(&mut self, v: &StepView<'_>) {
        self.rec.set_duration_secs("sim_time", v.t);
        self.rec.set_time_sequence("step", v.step as i64);
        self.rows.at(v.t, v.step as i64);
    }

    /// Contact points and normals while there are contacts (and once more
    /// after, to clear them).
    fn log_contacts(&mut self, v: &StepView<'_>) -> rerun::RecordingStreamResult<()> {
        let m = v.measurement;
        let contacts = !m.contact_points.is_empty();
        if contacts || self.had_contacts {
            self.at(v);
            let points: Vec<[f32; 3]> = m.contact_points.iter().map(|(p, _)| p3(*p, 0.0)).collect();
            let normals: Vec<[f32; 3]> = m
                .contact_points
                .iter()
                .map(|(_, n)| p3(*n * 0.05, 0.0))
                .collect();
            self.rec.log(
                "world/contacts",
                &rerun::Points3D::new(points.clone()).with_radii([0.01]),
            )?;
            self.rec.log(
                "world/contacts/normals",
                &rerun::Arrows3D::from_vectors(normals).with_origins(points),
            )?;
        }
        self.had_contacts = contacts;
        Ok(())
    }

    /// An entry where an interval without a plan begins (with the planner's
    /// reason) and where it ends (with its length).
    fn infeasible_interval(&mut self, t: f64, plan: &Plan) -> Option<(&'static str, String)> {
        match (&plan.infeasible, self.infeasible_since) {
            (Some(why), None) => {
                self.infeasible_since = Some(t);
                Some((
                    rerun::TextLogLevel::WARN,
                    format!("no plan from here: {}", why.reason),
                ))
            }
            (None, Some(since)) => {
                self.infeasible_since = None;
                Some((
                    rerun::TextLogLevel::INFO,
                    format!("a plan again, after {:.2} s without", t - since),
                ))
            }
            _ => None,
        }
    }

    /// Plan time (log10 µs), the path's smallest radius, and a log entry for a plan
    /// that was repaired, refused, searched or passes an obstacle on the
    /// other side than the plan before.
    fn log_plan(&mut self, t: f64, replan: &ReplanReport) -> rerun::RecordingStreamResult<()> {
        let plan = &replan.plan;
        self.log_side_changes(t, plan)?;
        // The plotted plan time is on a log scale, with its decades drawn
        // as lines: spikes of milliseconds do not flatten the microseconds.
        self.rows.log(
            "plots/plan_time/log10_us",
            &rerun::Scalars::new([replan.plan_time_us.max(1.0).log10()]),
        );
        self.rows.log(
            "plots/plan_time/decades",
            &rerun::Scalars::new([1.0, 2.0, 3.0]),
        );
        let min_radius = plan.metrics().min_radius;
        if plan.status != PlanStatus::Infeasible && min_radius.is_finite() {
            self.rows.log(
                "plots/min_radius",
                &rerun::Scalars::new([min_radius * self.per_metre]),
            );
        }
        let searched = plan.method != PlanMethod::Gtvp || !plan.groups.is_empty();
        if plan.status != PlanStatus::Certified || searched {
            let mut text = match &plan.infeasible {
                Some(why) => format!("t = {t:.2} s: infeasible: {}", why.reason),
                None if plan.repairs.is_empty() => format!("t = {t:.2} s: {}", plan.method.name()),
                None => format!(
                    "t = {t:.2} s: {} repaired: {:?}",
                    plan.method.name(),
                    plan.repairs
                ),
            };
            if !plan.groups.is_empty() {
                text.push_str(&format!("; passed as groups: {:?}", plan.groups));
            }
            let level = if plan.infeasible.is_some() {
                rerun::TextLogLevel::WARN
            } else {
                rerun::TextLogLevel::INFO
            };
            self.rec
                .log("planner", &rerun::TextLog::new(text).with_level(level))?;
        }
        Ok(())
    }

    /// A log entry naming the obstacles a plan passes on the other side
    /// than the last plan that passed them (a search over the sides, or the
    /// paper's side rule following the fuzzy centre across the line).
    fn log_side_changes(&mut self, t: f64, plan: &Plan) -> rerun::RecordingStreamResult<()> {
        let mut changed = Vec::new();
        for o in &plan.obstacles {
            let Some(side) = o.side else {
                continue;
            };
            if let Some(before) = self.sides.insert(o.name.clone(), side)
                && before != side
            {
                changed.push(format!("{} {:?} -> {:?}", o.name, before, side));
            }
        }
        if changed.is_empty() {
            return Ok(());
        }
        let text = format!("t = {t:.2} s: sides changed: {}", changed.join(", "));
        self.rec.log(
            "planner",
            &rerun::TextLog::new(text).with_level(rerun::TextLogLevel::INFO),
        )
    }

    /// Obstacles as wireframe prisms at their current poses, with the GTVP
    /// points when the plan has them (a sampling planner's plan does not).
    fn log_obstacles(&mut self, obstacles: &[Obstacle], plan: &Plan) {
        for (i, o) in obstacles.iter().enumerate() {
            let h = self.heights.get(i).copied().unwrap_or(0.1) / 2.0;
            let ring = o.shape.outline(48);
            let bottom: Vec<[f32; 3]> = ring.iter().map(|p| p3(*p, -h)).collect();
            let top: Vec<[f32; 3]> = ring.iter().map(|p| p3(*p, h)).collect();
            let mut strips = vec![bottom, top];
            if matches!(o.shape, crate::geometry::WorldShape::Polygon { .. }) {
                strips.extend(ring.iter().map(|p| vec![p3(*p, -h), p3(*p, h)]));
            }
            let path = format!("world/obstacles/{}", o.name);
            let c = colour(i);
            self.rows
                .log_with(path.as_str(), &rerun::LineStrips3D::new(strips), || {
                    rerun::LineStrips3D::update_fields()
                        .with_colors([c])
                        .with_radii([0.002])
                });
            if let Some(report) = plan.obstacles.iter().find(|r| r.name == o.name) {
                self.log_gtvp_points(&path, c, report);
            }
        }
    }

    /// GTVP's E_i, K_i, C and O0 of one obstacle.
    fn log_gtvp_points(&mut self, path: &str, c: rerun::Color, report: &ObstacleReport) {
        let points = [
            ("feature_points", report.feature_points.clone(), 0.006),
            ("amplified_points", report.amplified_points.clone(), 0.008),
            ("fuzzy_center", vec![report.fuzzy_center], 0.01),
            (
                "center_point",
                report.center_point.into_iter().collect(),
                0.01,
            ),
        ];
        for (name, v, radius) in points {
            let v: Vec<[f32; 3]> = v.iter().map(|p| p3(*p, 0.0)).collect();
            self.rows
                .log_with(format!("{path}/{name}"), &rerun::Points3D::new(v), || {
                    rerun::Points3D::update_fields()
                        .with_colors([c])
                        .with_radii([radius])
                });
        }
    }

    /// The path the body follows, and the latest plan's control polygon.
    fn log_path(&mut self, v: &StepView<'_>, plan: &Plan) {
        let curve: Vec<[f32; 3]> = v
            .controller
            .pieces()
            .iter()
            .flat_map(|b| (0..8).map(move |j| b.eval(j as f64 / 8.0)))
            .chain(v.controller.pieces().last().map(|b| b.eval(1.0)))
            .map(|p| p3(p, 0.0))
            .collect();
        self.rows
            .log_with("world/path", &rerun::LineStrips3D::new([curve]), || {
                rerun::LineStrips3D::update_fields()
                    .with_colors([rerun::Color::from_rgb(230, 30, 30)])
                    .with_radii([0.003])
            });
        let polygon: Vec<[f32; 3]> = plan.control_polygon.iter().map(|p| p3(*p, 0.0)).collect();
        self.rows.log_with(
            "world/path/control_points",
            &rerun::Points3D::new(polygon.clone()),
            || rerun::Points3D::update_fields().with_radii([0.004]),
        );
        self.rows.log_with(
            "world/path/control_polygon",
            &rerun::LineStrips3D::new([polygon]),
            || rerun::LineStrips3D::update_fields().with_radii([0.001]),
        );
    }

    /// The robot: each link a capsule between its simulated joint centres,
    /// and the key nodes d1..dN+1.
    fn log_robot(&mut self, v: &StepView<'_>) {
        let m = v.measurement;
        for (link, (a, b)) in v.world.links.iter().zip(&m.link_axes) {
            let mut capsule = rerun::Capsules3D::from_endpoints_and_radii(
                [p3(*a, 0.0)],
                [p3(*b, 0.0)],
                [link.radius as f32],
            );
            let radii = capsule.radii.take();
            self.rows
                .log_with(format!("world/robot/{}", link.name), &capsule, || {
                    rerun::Capsules3D {
                        radii,
                        ..rerun::Capsules3D::update_fields()
                    }
                    .with_colors([rerun::Color::from_rgb(200, 200, 210)])
                });
        }
        let mut nodes: Vec<[f32; 3]> = m.link_axes.iter().map(|(a, _)| p3(*a, 0.0)).collect();
        if let Some((_, b)) = m.link_axes.last() {
            nodes.push(p3(*b, 0.0));
        }
        let count = nodes.len();
        self.rows.log_with(
            "world/robot/key_nodes",
            &rerun::Points3D::new(nodes),
            || {
                rerun::Points3D::update_fields()
                    .with_labels((1..=count).map(|i| format!("d{i}")))
                    .with_radii([0.008])
            },
        );
    }
}

impl Observer for Recorder {
    fn on_step(&mut self, v: &StepView<'_>) {
        if self.error.is_some() || self.until.is_some_and(|until| v.t > until) {
            return;
        }
        if let Err(e) = self.step(v) {
            self.error = Some(err("cannot log to the recording", e));
        }
    }
}

/// The default recording file of a scene.
pub fn default_path(scene: &Scene, planner: PlannerKind) -> PathBuf {
    let name = match planner {
        PlannerKind::Gtvp => scene.name.clone(),
        other => format!("{}_{}", scene.name, other.name()),
    };
    PathBuf::from("recordings").join(format!("{name}.rrd"))
}
