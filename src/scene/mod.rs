//! Scene files: the task, the robot and the obstacles with their motion laws.
//!
//! A scene is a TOML file in `scenes/` (see `scenes/five_obstacles.toml`).
//! Lengths in the file are in its declared `units` ("mm" or "m") and are
//! converted to metres once, here; angles are in degrees in the file and
//! radians inside; motion laws are expressions in t (seconds). A scene name
//! resolves to `scenes/NAME.toml`; a path works too.

pub mod error;
pub mod family;
pub mod file;
pub mod motion;
pub mod setup;

use std::path::{Path, PathBuf};

pub use error::SceneError;
use file::{ObstacleDef, PlannerDef, RobotDef, SceneFile, ShapeDef, TaskDef};
pub use motion::{Expression, MotionLaw};
pub use setup::{Setup, SetupError};
use toml::Spanned;

pub use crate::geometry::Units;
use crate::geometry::{Pose2, Shape, ShapeClass, Vec2};
use crate::planner::{
    Bounds, MidMethod, Obstacle, PlannerParams, PlanningProblem, Range, Side, SidePolicy,
};

/// Largest coordinate or length a scene may give (m): beyond it the
/// workspace is not a manipulator's, and it keeps the work of a plan bounded.
pub const MAX_LENGTH: f64 = 1000.0;

/// Smallest length of an obstacle's shape (m), and the square root of the
/// smallest polygon area: a collider of a thinner shape is degenerate (an L
/// 1e-300 mm thick, from the fuzz test, reached the triangulation with no
/// area).
pub const MIN_SHAPE_LENGTH: f64 = 1e-6;

/// Most obstacles a scene may have.
pub const MAX_OBSTACLES: usize = 1000;
/// Most polygon vertices over all of a scene's obstacles (a circle counts
/// one): the planner's work per plan grows with them.
pub const MAX_VERTICES: usize = 4096;

/// The task, in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    pub start: Vec2,
    /// Radians.
    pub start_direction: f64,
    pub end: Vec2,
    pub end_direction: f64,
    pub safety_distance: f64,
    /// m/s.
    pub deploy_speed: f64,
    /// The workspace every planner's path must stay in.
    pub bounds: Bounds,
}

/// An obstacle: its cross-section and how it moves.
#[derive(Debug, Clone)]
pub struct SceneObstacle {
    pub name: String,
    pub shape: Shape,
    pub motion: MotionLaw,
    /// Prism height along z (m).
    pub height: f64,
}

/// A loaded scene, in SI.
#[derive(Debug, Clone)]
pub struct Scene {
    pub name: String,
    pub path: PathBuf,
    pub description: String,
    pub units: Units,
    pub duration: f64,
    pub replan_period: f64,
    pub dt: f64,
    pub task: Task,
    /// Resolved path of the robot's URDF.
    pub robot_urdf: PathBuf,
    /// The scene's `[planner]` settings over the defaults; the margin and
    /// the minimum radius come from the robot ([`Setup`]).
    pub planner: PlannerParams,
    /// A margin the scene fixes, instead of the one derived from the robot.
    pub margin: Option<f64>,
    pub obstacles: Vec<SceneObstacle>,
    /// Factor on the pace of every motion law: obstacles are where their
    /// laws put them at `speed_scale * t` (1 as written; a sweep's variant).
    pub speed_scale: f64,
}

/// Where scene names are looked up: `./scenes`, then the project's own.
pub fn scene_dirs() -> Vec<PathBuf> {
    let mut dirs = vec![PathBuf::from("scenes")];
    let own = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    if !dirs.contains(&own) {
        dirs.push(own);
    }
    dirs
}

/// `NAME` to `scenes/NAME.toml`; anything with a separator or `.toml` is a path.
pub fn resolve(name_or_path: &str) -> Result<PathBuf, SceneError> {
    let as_path = Path::new(name_or_path);
    if name_or_path.ends_with(".toml")
        || name_or_path.contains(std::path::MAIN_SEPARATOR)
        || as_path.exists()
    {
        return Ok(as_path.to_path_buf());
    }
    let tried: Vec<PathBuf> = scene_dirs()
        .into_iter()
        .map(|d| d.join(format!("{name_or_path}.toml")))
        .collect();
    tried.iter().find(|p| p.is_file()).cloned().ok_or_else(|| {
        let list = tried
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ");
        SceneError::new(
            as_path,
            format!("no scene of that name (looked for {list}); `gtvp scenes` lists them"),
        )
    })
}

/// The scenes that `gtvp scenes` lists: (name, path), sorted, first directory wins.
pub fn list() -> Vec<(String, PathBuf)> {
    let mut found: Vec<(String, PathBuf)> = Vec::new();
    for dir in scene_dirs() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.extension().is_some_and(|x| x == "toml")
                && let Some(stem) = p.file_stem().and_then(|s| s.to_str())
                && !found.iter().any(|(n, _)| n == stem)
            {
                found.push((stem.to_string(), p));
            }
        }
    }
    found.sort();
    found
}

impl Scene {
    /// Load a scene by name or path.
    pub fn load(name_or_path: &str) -> Result<Scene, SceneError> {
        let path = resolve(name_or_path)?;
        let text = std::fs::read_to_string(&path)
            .map_err(|e| SceneError::new(&path, format!("cannot read the scene file: {e}")))?;
        Self::from_str(&text, &path)
    }

    /// Parse scene text; `path` names the file in errors and anchors relative paths.
    pub fn from_str(text: &str, path: &Path) -> Result<Scene, SceneError> {
        let raw: SceneFile =
            toml::from_str(text).map_err(|e| SceneError::from_toml(&e, text, path))?;
        Loader { text, path }.convert(raw)
    }

    /// The obstacles at time `t`, placed in the world (SI).
    pub fn obstacles_at(&self, t: f64) -> Vec<Obstacle> {
        self.obstacles
            .iter()
            .map(|o| Obstacle {
                name: o.name.clone(),
                shape: o.shape.placed(&self.pose_at(o, t)),
            })
            .collect()
    }

    /// The first obstacle whose motion law is not a finite number at `t`,
    /// said with the obstacle, the field and the expression (a law may be
    /// undefined at an instant the load-time check did not sample).
    pub fn motion_fault(&self, t: f64) -> Option<String> {
        self.obstacles.iter().find_map(|o| {
            let fields = [
                ("x", Some(&o.motion.x)),
                ("y", Some(&o.motion.y)),
                ("theta", o.motion.theta.as_ref()),
            ];
            fields.into_iter().find_map(|(field, e)| {
                let e = e?;
                let v = e.eval(self.speed_scale * t);
                (!v.is_finite()).then(|| {
                    format!(
                        "{}: obstacle `{}`: {field}: `{}` is {v} at t = {t} s, not a finite number",
                        self.path.display(),
                        o.name,
                        e.text()
                    )
                })
            })
        })
    }

    /// The pose of one obstacle at `t` (SI).
    pub fn pose_at(&self, o: &SceneObstacle, t: f64) -> Pose2 {
        let (x, y, theta) = o.motion.eval(self.speed_scale * t);
        let to_si = self.units.to_si();
        Pose2::new(Vec2::new(x * to_si, y * to_si), theta)
    }

    /// A variant of the scene: every obstacle's cross-section scaled by
    /// `size` about its reference point (the prism heights stay) and every
    /// motion law run `speed` times as fast (same paths, same poses at
    /// t = 0). The name says the variant unless both are 1.
    pub fn varied(&self, size: f64, speed: f64) -> Scene {
        let mut scene = self.clone();
        for o in &mut scene.obstacles {
            o.shape = o.shape.scaled(size);
        }
        scene.speed_scale *= speed;
        if size != 1.0 || speed != 1.0 {
            scene.name = format!("{}@size{size}_speed{speed}", self.name);
        }
        scene
    }

    /// The planning problem at time `t`.
    pub fn problem_at(&self, t: f64) -> PlanningProblem {
        PlanningProblem::new(
            self.task.start,
            self.task.start_direction,
            self.task.end,
            self.task.end_direction,
            self.obstacles_at(t),
        )
        .with_bounds(self.task.bounds)
        .with_units(self.units)
    }
}

struct Loader<'a> {
    text: &'a str,
    path: &'a Path,
}

impl Loader<'_> {
    fn err(&self, span: std::ops::Range<usize>, msg: impl Into<String>) -> SceneError {
        let offset = (span.end > 0).then_some(span.start);
        SceneError::new(self.path, msg).at(self.text, offset)
    }

    fn finite(&self, v: &Spanned<f64>, item: &str, field: &str) -> Result<f64, SceneError> {
        let x = *v.get_ref();
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self
                .err(v.span(), "must be a finite number")
                .item(item)
                .field(field))
        }
    }

    fn positive(&self, v: &Spanned<f64>, item: &str, field: &str) -> Result<f64, SceneError> {
        let x = self.finite(v, item, field)?;
        if x > 0.0 {
            Ok(x)
        } else {
            Err(self
                .err(v.span(), "must be positive")
                .item(item)
                .field(field))
        }
    }

    /// [`MAX_LENGTH`] in the scene's units, for messages.
    fn max_length(&self, to_si: f64) -> String {
        Self::in_units(MAX_LENGTH, to_si)
    }

    /// A length of `metres` in the scene's units, for messages.
    fn in_units(metres: f64, to_si: f64) -> String {
        let unit = if to_si == 1.0 { "m" } else { "mm" };
        format!("{} {unit}", metres / to_si)
    }

    /// A positive length in scene units, at most [`MAX_LENGTH`], in metres.
    fn length(
        &self,
        v: &Spanned<f64>,
        item: &str,
        field: &str,
        to_si: f64,
    ) -> Result<f64, SceneError> {
        let x = self.positive(v, item, field)?;
        if x * to_si > MAX_LENGTH {
            return Err(self
                .err(
                    v.span(),
                    format!("must be at most {}", self.max_length(to_si)),
                )
                .item(item)
                .field(field));
        }
        Ok(x * to_si)
    }

    fn point(
        &self,
        v: &Spanned<[f64; 2]>,
        item: &str,
        field: &str,
        to_si: f64,
    ) -> Result<Vec2, SceneError> {
        let [x, y] = *v.get_ref();
        if !(x.is_finite() && y.is_finite()) {
            return Err(self
                .err(v.span(), "must be two finite numbers")
                .item(item)
                .field(field));
        }
        if x.abs() * to_si > MAX_LENGTH || y.abs() * to_si > MAX_LENGTH {
            return Err(self
                .err(
                    v.span(),
                    format!("must be within ±{}", self.max_length(to_si)),
                )
                .item(item)
                .field(field));
        }
        Ok(Vec2::new(x * to_si, y * to_si))
    }

    /// The file's tables in SI, each checked: units and timing, the task,
    /// the robot's URDF, the planner settings, the obstacles.
    fn convert(&self, raw: SceneFile) -> Result<Scene, SceneError> {
        let units = match Units::parse(raw.units.get_ref()) {
            Some(units) => units,
            None => {
                let other = raw.units.get_ref();
                return Err(self
                    .err(
                        raw.units.span(),
                        format!("unknown unit `{other}`: use \"mm\" or \"m\""),
                    )
                    .field("units"));
            }
        };
        let to_si = units.to_si();
        let duration = self.positive(&raw.duration, "scene", "duration")?;
        let replan_period = self.positive(&raw.replan_period, "scene", "replan_period")?;
        let dt = self.positive(&raw.dt, "scene", "dt")?;
        let task = self.task(raw.task.get_ref(), to_si)?;
        let robot_urdf = self.robot_urdf(raw.robot.get_ref())?;
        let (planner, margin) = match &raw.planner {
            Some(p) => self.planner(p.get_ref(), to_si)?,
            None => (PlannerParams::default(), None),
        };
        let obstacles = self.obstacles(&raw.obstacles, to_si, duration)?;
        let name = raw.name.clone().unwrap_or_else(|| {
            self.path
                .file_stem()
                .and_then(|x| x.to_str())
                .unwrap_or("scene")
                .to_string()
        });
        Ok(Scene {
            name,
            path: self.path.to_path_buf(),
            description: raw.description,
            units,
            duration,
            replan_period,
            dt,
            task,
            robot_urdf,
            planner,
            margin,
            obstacles,
            speed_scale: 1.0,
        })
    }

    /// `[task]`: x_start, x_end with their directions, the safety distance,
    /// the deploy speed and the workspace bounds.
    fn task(&self, t: &TaskDef, to_si: f64) -> Result<Task, SceneError> {
        let item = "[task]";
        let mut task = Task {
            start: self.point(&t.start, item, "start", to_si)?,
            start_direction: self
                .finite(&t.start_direction, item, "start_direction")?
                .to_radians(),
            end: self.point(&t.end, item, "end", to_si)?,
            end_direction: self
                .finite(&t.end_direction, item, "end_direction")?
                .to_radians(),
            safety_distance: {
                let v = self.finite(&t.safety_distance, item, "safety_distance")?;
                if v < 0.0 {
                    return Err(self
                        .err(t.safety_distance.span(), "must not be negative")
                        .item(item)
                        .field("safety_distance"));
                }
                v * to_si
            },
            deploy_speed: match &t.deploy_speed {
                Some(v) => self.length(v, item, "deploy_speed", to_si)?,
                None => 0.2,
            },
            bounds: Bounds::around(Vec2::zeros(), Vec2::zeros()),
        };
        if task.start == task.end {
            return Err(self
                .err(t.end.span(), "must differ from `start`")
                .item(item)
                .field("end"));
        }
        task.bounds = match &t.bounds {
            None => Bounds::around(task.start, task.end),
            Some(b) => {
                let [lo, hi] = *b.get_ref();
                let bounds = Bounds {
                    min: Vec2::new(lo[0], lo[1]) * to_si,
                    max: Vec2::new(hi[0], hi[1]) * to_si,
                };
                let finite = lo
                    .iter()
                    .chain(&hi)
                    .all(|v| v.is_finite() && v.abs() * to_si <= MAX_LENGTH);
                let ordered = bounds.min.x < bounds.max.x && bounds.min.y < bounds.max.y;
                if !(finite && ordered) {
                    return Err(self
                        .err(
                            b.span(),
                            format!(
                                "must be [[x_min, y_min], [x_max, y_max]] with min < max, within ±{}",
                                self.max_length(to_si)
                            ),
                        )
                        .item(item)
                        .field("bounds"));
                }
                if !(bounds.contains(task.start) && bounds.contains(task.end)) {
                    return Err(self
                        .err(b.span(), "must contain `start` and `end`")
                        .item(item)
                        .field("bounds"));
                }
                bounds
            }
        };

        Ok(task)
    }

    /// `[robot]`: the URDF, relative to the scene file.
    fn robot_urdf(&self, robot: &RobotDef) -> Result<PathBuf, SceneError> {
        let urdf = robot.urdf.get_ref();
        let base = self.path.parent().unwrap_or(Path::new("."));
        let robot_urdf = base.join(urdf);
        if !robot_urdf.is_file() {
            return Err(self
                .err(
                    robot.urdf.span(),
                    format!("no URDF at {}", robot_urdf.display()),
                )
                .item("[robot]")
                .field("urdf"));
        }

        Ok(robot_urdf)
    }

    /// `[[obstacles]]`: each converted, names unique, the counts bounded.
    fn obstacles(
        &self,
        defs: &[Spanned<ObstacleDef>],
        to_si: f64,
        duration: f64,
    ) -> Result<Vec<SceneObstacle>, SceneError> {
        if defs.len() > MAX_OBSTACLES {
            return Err(SceneError::new(
                self.path,
                format!(
                    "{} obstacles: a scene may have at most {MAX_OBSTACLES}",
                    defs.len()
                ),
            )
            .field("obstacles"));
        }
        let mut obstacles: Vec<SceneObstacle> = Vec::with_capacity(defs.len());
        for o in defs {
            let ob = self.obstacle(o, to_si, duration)?;
            if obstacles.iter().any(|x| x.name == ob.name) {
                return Err(self
                    .err(o.get_ref().name.span(), "another obstacle has this name")
                    .item(format!("obstacle `{}`", ob.name))
                    .field("name"));
            }
            obstacles.push(ob);
        }

        let vertices: usize = obstacles
            .iter()
            .map(|o| match &o.shape {
                Shape::Circle { .. } => 1,
                Shape::Polygon { vertices, .. } => vertices.len(),
            })
            .sum();
        if vertices > MAX_VERTICES {
            return Err(SceneError::new(
                self.path,
                format!("the obstacles have {vertices} vertices in all: a scene may have at most {MAX_VERTICES}"),
            )
            .field("obstacles"));
        }
        Ok(obstacles)
    }

    /// The `[planner]` table over the defaults, each value checked against
    /// its range in [`PlannerParams`], and the margin if the scene fixes it.
    fn planner(
        &self,
        p: &PlannerDef,
        to_si: f64,
    ) -> Result<(PlannerParams, Option<f64>), SceneError> {
        let item = "[planner]";
        let mut params = PlannerParams::default();
        // `length`: scene units to metres for a length, `None` for a plain number.
        let checked =
            |v: &Spanned<f64>, range: Range, length: Option<f64>| -> Result<f64, SceneError> {
                let x = *v.get_ref() * length.unwrap_or(1.0);
                if !range.contains(x) {
                    return Err(self
                        .err(v.span(), range.requirement())
                        .item(item)
                        .field(range.field));
                }
                if length.is_some() && x > MAX_LENGTH {
                    return Err(self
                        .err(
                            v.span(),
                            format!("must be at most {}", self.max_length(to_si)),
                        )
                        .item(item)
                        .field(range.field));
                }
                Ok(x)
            };
        let count = |v: &Spanned<i64>, range: Range| -> Result<usize, SceneError> {
            let f = Spanned::new(v.span(), *v.get_ref() as f64);
            checked(&f, range, None).map(|x| x as usize)
        };
        if let Some(k) = &p.scale {
            params.scale = checked(k, PlannerParams::SCALE, None)?;
            params.max_scale = params.max_scale.max(params.scale);
        }
        if let Some(k) = &p.max_scale {
            params.max_scale = checked(k, PlannerParams::MAX_SCALE, None)?;
            if params.max_scale < params.scale {
                return Err(self
                    .err(k.span(), "must be at least `scale`")
                    .item(item)
                    .field("max_scale"));
            }
        }
        if let Some(n) = &p.order {
            params.order = count(n, PlannerParams::ORDER)?;
        }
        if let Some(n) = &p.circle_rays {
            params.circle_rays = count(n, PlannerParams::CIRCLE_RAYS)?;
        }
        if let Some(n) = &p.max_repairs {
            params.max_repairs = count(n, PlannerParams::MAX_REPAIRS)?;
        }
        if let Some(l) = &p.leg {
            params.leg = checked(l, PlannerParams::LEG, Some(to_si))?;
        }
        if let Some(d) = &p.mid_step {
            let delta = checked(d, PlannerParams::MID_STEP, Some(to_si))?;
            params.mid = MidMethod::Stepping { delta };
        }
        let hysteresis = match &p.side_hysteresis {
            Some(h) => checked(h, PlannerParams::SIDE_HYSTERESIS, Some(to_si))?,
            None => match params.side_policy {
                SidePolicy::OppositeFuzzyCenter { hysteresis } => hysteresis,
                SidePolicy::Fixed { .. } => 0.0,
            },
        };
        params.side_policy = match p.side.as_ref().map(|v| (v, v.get_ref().as_str())) {
            None | Some((_, "opposite_fuzzy_center")) => {
                SidePolicy::OppositeFuzzyCenter { hysteresis }
            }
            Some((_, "left")) => SidePolicy::Fixed { side: Side::Left },
            Some((_, "right")) => SidePolicy::Fixed { side: Side::Right },
            Some((v, other)) => {
                return Err(self
                    .err(v.span(), format!("unknown side policy `{other}`: use \"opposite_fuzzy_center\", \"left\" or \"right\""))
                    .item(item)
                    .field("side"));
            }
        };
        let margin = p
            .margin
            .as_ref()
            .map(|m| checked(m, PlannerParams::MARGIN, Some(to_si)))
            .transpose()?;
        Ok((params, margin))
    }

    fn obstacle(
        &self,
        o: &Spanned<ObstacleDef>,
        to_si: f64,
        duration: f64,
    ) -> Result<SceneObstacle, SceneError> {
        let def = o.get_ref();
        let name = def.name.get_ref().clone();
        let item = format!("obstacle `{name}`");
        if name.trim().is_empty() {
            return Err(self
                .err(def.name.span(), "must not be empty")
                .item("obstacle")
                .field("name"));
        }
        let shape = self.shape(&def.shape, &item, to_si)?;
        let expr = |v: &Spanned<String>, field: &str| {
            Expression::parse(v.get_ref())
                .map_err(|m| self.err(v.span(), m).item(item.clone()).field(field))
        };
        let motion = MotionLaw {
            x: expr(&def.x, "x")?,
            y: expr(&def.y, "y")?,
            theta: def.theta.as_ref().map(|v| expr(v, "theta")).transpose()?,
        };
        // A law undefined somewhere in the span (division by zero, sqrt of a negative) is an error now, not mid-run.
        let fields: [(&str, &Expression, std::ops::Range<usize>); 3] = [
            ("x", &motion.x, def.x.span()),
            ("y", &motion.y, def.y.span()),
            (
                "theta",
                motion.theta.as_ref().unwrap_or(&motion.x),
                def.theta.as_ref().map_or(def.x.span(), |v| v.span()),
            ),
        ];
        for (field, e, span) in fields {
            for i in 0..=1000 {
                let t = duration * i as f64 / 1000.0;
                let v = e.eval(t);
                if !v.is_finite() {
                    return Err(self
                        .err(
                            span,
                            format!("`{}` is not a finite number at t = {t} s", e.text()),
                        )
                        .item(item.clone())
                        .field(field));
                }
            }
        }
        let height = match &def.height {
            Some(h) => self.length(h, &item, "height", to_si)?,
            None => 0.1,
        };
        Ok(SceneObstacle {
            name,
            shape,
            motion,
            height,
        })
    }

    fn shape(&self, v: &Spanned<ShapeDef>, item: &str, to_si: f64) -> Result<Shape, SceneError> {
        let bad = |msg: String| {
            self.err(v.span(), msg)
                .item(item.to_string())
                .field("shape")
        };
        let pos = |x: f64, what: &str| -> Result<f64, SceneError> {
            if !(x.is_finite() && x > 0.0) {
                Err(bad(format!("`{what}` must be a positive number")))
            } else if x * to_si > MAX_LENGTH {
                Err(bad(format!(
                    "`{what}` must be at most {}",
                    self.max_length(to_si)
                )))
            } else if x * to_si < MIN_SHAPE_LENGTH {
                Err(bad(format!(
                    "`{what}` must be at least {}",
                    Self::in_units(MIN_SHAPE_LENGTH, to_si)
                )))
            } else {
                Ok(x * to_si)
            }
        };
        Ok(match v.get_ref() {
            ShapeDef::Circle { radius } => Shape::Circle {
                radius: pos(*radius, "radius")?,
            },
            ShapeDef::Rectangle { width, height } => {
                Shape::rectangle(pos(*width, "width")?, pos(*height, "height")?)
            }
            ShapeDef::Triangle { side } => Shape::triangle(pos(*side, "side")?),
            ShapeDef::RegularPolygon { sides, radius } => {
                if !(3..=256).contains(sides) {
                    return Err(bad(
                        "`sides` must be between 3 and 256 (a circle is a shape too)".into(),
                    ));
                }
                Shape::regular_polygon(*sides as usize, pos(*radius, "radius")?)
            }
            ShapeDef::Star {
                points,
                outer_radius,
                inner_radius,
            } => {
                if !(3..=100).contains(points) {
                    return Err(bad("`points` must be between 3 and 100".into()));
                }
                let (o, i) = (
                    pos(*outer_radius, "outer_radius")?,
                    pos(*inner_radius, "inner_radius")?,
                );
                if i >= o {
                    return Err(bad(
                        "`inner_radius` must be smaller than `outer_radius`".into()
                    ));
                }
                Shape::star(*points as usize, o, i)
            }
            ShapeDef::LShape { size, thickness } => {
                let (a, b) = (pos(*size, "size")?, pos(*thickness, "thickness")?);
                if b >= a {
                    return Err(bad("`thickness` must be smaller than `size`".into()));
                }
                Shape::l_shape(a, b)
            }
            ShapeDef::Polygon {
                vertices,
                irregular,
            } => {
                if vertices.len() < 3 {
                    return Err(bad("a polygon needs at least 3 vertices".into()));
                }
                if vertices.iter().flatten().any(|x| !x.is_finite()) {
                    return Err(bad("vertices must be finite numbers".into()));
                }
                if vertices
                    .iter()
                    .flatten()
                    .any(|x| x.abs() * to_si > MAX_LENGTH)
                {
                    return Err(bad(format!(
                        "vertices must be within ±{}",
                        self.max_length(to_si)
                    )));
                }
                if vertices.len() > 1024 {
                    return Err(bad("a polygon may have at most 1024 vertices".into()));
                }
                let pts: Vec<Vec2> = vertices
                    .iter()
                    .map(|[x, y]| Vec2::new(x * to_si, y * to_si))
                    .collect();
                if crate::geometry::shape::signed_area(&pts).abs() < MIN_SHAPE_LENGTH.powi(2) {
                    return Err(bad(format!(
                        "the polygon has no area (less than {} squared)",
                        Self::in_units(MIN_SHAPE_LENGTH, to_si)
                    )));
                }
                if crate::geometry::self_intersects(&pts) {
                    return Err(bad("the polygon's edges cross each other".into()));
                }
                let class = if *irregular {
                    ShapeClass::Irregular
                } else {
                    ShapeClass::Polygon
                };
                Shape::polygon(pts, class)
            }
        })
    }
}
