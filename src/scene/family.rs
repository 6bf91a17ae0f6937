//! Random scene families for `gtvp stress` and `gtvp sweep`: scenes of the kinds users write,
//! generated as scene-file text (so a failing scene is a file `gtvp scene`
//! reruns as it is) from a seed and an index alone (so a scene does not
//! depend on how many are generated, nor on the order they run in).
//!
//! Every family draws a task (start at the origin, end 1.3 to 2 m away,
//! possibly offset; directions within ±45°), 1 to 8 obstacles and their
//! motion laws. Sizes run from a third of the paper's (Section 6's figures)
//! to twice; obstacles translate, circle, oscillate and rotate, at up to
//! 50 mm/s. Obstacles are drawn again (a bounded number of times) until
//! they keep [`ENDPOINT_CLEARANCE`] from x_start, x_end and the feed ray
//! behind x_start over the whole span: an obstacle that sits on the base or
//! the goal makes a scene where nothing could do better, which tests nothing.
//! The `blocked` family closes the way on purpose for an interval.

use crate::named::Named;
use std::fmt::Write as _;

use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

use super::MotionLaw;
use super::motion::Expression;
use crate::geometry::{Pose2, Shape, ShapeClass, Vec2, point_segment_distance};

/// Obstacles keep at least this from x_start, x_end and the feed ray (m).
pub const ENDPOINT_CLEARANCE: f64 = 0.13;
/// Fastest obstacle motion a family draws (m/s).
pub const MAX_SPEED: f64 = 0.05;
/// Draws of one obstacle before it is left out.
const DRAWS: usize = 60;

/// A family of random scenes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// Circles only.
    Circles,
    /// Rectangles, triangles and regular polygons.
    Polygons,
    /// Stars (non-convex).
    Stars,
    /// L shapes (non-convex).
    LShapes,
    /// Random simple polygons, some with the irregular (Eq. 10) construction.
    RandomPolygons,
    /// Any shape, every obstacle rotating (a theta law).
    Rotating,
    /// Any shape; every obstacle crosses the start-end line at 20 to 50 mm/s.
    Crossing,
    /// Any shape; task directions at ±(20..45)° and the end offset across the line.
    Tilted,
    /// Two walls close the way for an interval (no path exists then), plus others.
    Blocked,
    /// Any shape, any motion.
    Mixed,
}

impl Family {
    pub const ALL: [Family; 10] = [
        Family::Circles,
        Family::Polygons,
        Family::Stars,
        Family::LShapes,
        Family::RandomPolygons,
        Family::Rotating,
        Family::Crossing,
        Family::Tilted,
        Family::Blocked,
        Family::Mixed,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Family::Circles => "circles",
            Family::Polygons => "polygons",
            Family::Stars => "stars",
            Family::LShapes => "l_shapes",
            Family::RandomPolygons => "random_polygons",
            Family::Rotating => "rotating",
            Family::Crossing => "crossing",
            Family::Tilted => "tilted",
            Family::Blocked => "blocked",
            Family::Mixed => "mixed",
        }
    }

    pub fn describe(self) -> &'static str {
        match self {
            Family::Circles => "circles only",
            Family::Polygons => "rectangles, triangles, regular polygons",
            Family::Stars => "stars (non-convex)",
            Family::LShapes => "L shapes (non-convex)",
            Family::RandomPolygons => "random simple polygons, some irregular (Eq. 10)",
            Family::Rotating => "any shape, all rotating",
            Family::Crossing => "any shape, all crossing the line at 20-50 mm/s",
            Family::Tilted => "any shape, directions ±(20-45)°, offset end",
            Family::Blocked => "two walls close the way for an interval, and others",
            Family::Mixed => "any shape, any motion",
        }
    }
}

impl Named for Family {
    const WHAT: &'static str = "family";
    const CHOICES: &'static [Self] = &Family::ALL;

    fn name(self) -> &'static str {
        Family::name(self)
    }
}

crate::from_str_by_name!(Family);

/// One generated scene: its name, family and scene-file text (millimetres).
#[derive(Debug, Clone)]
pub struct GeneratedScene {
    pub name: String,
    pub family: Family,
    pub index: usize,
    pub text: String,
}

/// The task of a generated scene, in millimetres and degrees.
#[derive(Debug, Clone, Copy)]
struct TaskDraw {
    end: Vec2,
    start_direction: f64,
    end_direction: f64,
}

/// One obstacle: the scene-file shape table and its motion-law texts.
struct ObstacleDraw {
    shape_toml: String,
    shape: Shape,
    x: String,
    y: String,
    theta: Option<String>,
}

/// The robot the families use unless told otherwise: the project's snake.
pub fn default_robot() -> std::path::PathBuf {
    let local = std::path::PathBuf::from("robots/snake.urdf");
    if local.is_file() {
        return local;
    }
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/snake.urdf")
}

/// The name of scene `index` of `family` for `seed`.
pub fn scene_name(family: Family, seed: u64, index: usize) -> String {
    format!("stress_{}_{seed}_{index}", family.name())
}

/// The scene `index` of `family` for `seed`, over `duration` seconds, with
/// the robot at `urdf` (written as given: an absolute path keeps the file
/// runnable from anywhere).
pub fn generate(
    family: Family,
    seed: u64,
    index: usize,
    duration: f64,
    urdf: &str,
) -> GeneratedScene {
    // One generator per scene, from the seed and the index alone.
    let mut rng = StdRng::seed_from_u64(seed ^ (index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let task = draw_task(family, &mut rng);
    let count = match family {
        Family::Blocked => rng.gen_range(0..=3),
        _ => rng.gen_range(1..=8),
    };
    let mut obstacles: Vec<ObstacleDraw> = Vec::new();
    if family == Family::Blocked {
        obstacles.extend(walls(&task, duration, &mut rng));
    }
    for _ in 0..count {
        if let Some(o) = (0..DRAWS)
            .map(|_| draw_obstacle(family, &task, duration, &mut rng))
            .find(|o| keeps_clear(o, &task, duration))
        {
            obstacles.push(o);
        }
    }
    let name = scene_name(family, seed, index);
    let text = scene_text(&name, family, &task, &obstacles, duration, urdf);
    GeneratedScene {
        name,
        family,
        index,
        text,
    }
}

fn draw_task(family: Family, rng: &mut StdRng) -> TaskDraw {
    let length: f64 = rng.gen_range(1300.0..2000.0);
    let (offset, start_direction, end_direction) = match family {
        Family::Tilted => {
            let tilt = |rng: &mut StdRng| {
                let a: f64 = rng.gen_range(20.0..45.0);
                if rng.gen_bool(0.5) { a } else { -a }
            };
            (rng.gen_range(-400.0f64..400.0), tilt(rng), tilt(rng))
        }
        _ if rng.gen_bool(0.5) => (
            rng.gen_range(-250.0..250.0),
            rng.gen_range(-45.0..45.0),
            rng.gen_range(-45.0..45.0),
        ),
        _ => (0.0, 0.0, 0.0),
    };
    let end = Vec2::new((length * length - offset * offset).sqrt(), offset);
    TaskDraw {
        end,
        start_direction,
        end_direction,
    }
}

/// A number for a scene file (3 decimals, no "-0.000").
fn num(v: f64) -> String {
    let s = format!("{v:.3}");
    if s == "-0.000" { "0.000".into() } else { s }
}

/// `a + b * (arg)` with the sign folded in, for motion-law text.
fn plus(a: f64, b: f64, arg: &str) -> String {
    if b < 0.0 {
        format!("{} - {} * ({arg})", num(a), num(-b))
    } else {
        format!("{} + {} * ({arg})", num(a), num(b))
    }
}

fn draw_shape(family: Family, rng: &mut StdRng) -> (String, Shape) {
    let scale: f64 = rng.gen_range(0.33..2.0);
    let kinds: &[u8] = match family {
        Family::Circles => &[0],
        Family::Polygons => &[1, 2, 3],
        Family::Stars => &[4],
        Family::LShapes => &[5],
        Family::RandomPolygons => &[6],
        _ => &[0, 1, 2, 3, 4, 5, 6],
    };
    match kinds[rng.gen_range(0..kinds.len())] {
        0 => {
            let r = 150.0 * scale;
            (
                format!("{{ type = \"circle\", radius = {} }}", num(r)),
                Shape::Circle { radius: r },
            )
        }
        1 => {
            let (w, h) = (300.0 * scale, 200.0 * scale * rng.gen_range(0.5..1.5));
            (
                format!(
                    "{{ type = \"rectangle\", width = {}, height = {} }}",
                    num(w),
                    num(h)
                ),
                Shape::rectangle(w, h),
            )
        }
        2 => {
            let side = 300.0 * scale;
            (
                format!("{{ type = \"triangle\", side = {} }}", num(side)),
                Shape::triangle(side),
            )
        }
        3 => {
            let (n, r) = (rng.gen_range(4..=9), 150.0 * scale);
            (
                format!(
                    "{{ type = \"regular_polygon\", sides = {n}, radius = {} }}",
                    num(r)
                ),
                Shape::regular_polygon(n, r),
            )
        }
        4 => {
            let points = rng.gen_range(4..=7);
            let outer = 150.0 * scale;
            let inner = outer * rng.gen_range(0.35..0.6);
            (
                format!(
                    "{{ type = \"star\", points = {points}, outer_radius = {}, inner_radius = {} }}",
                    num(outer),
                    num(inner)
                ),
                Shape::star(points, outer, inner),
            )
        }
        5 => {
            let size = 200.0 * scale;
            let thickness = size * rng.gen_range(0.25..0.5);
            (
                format!(
                    "{{ type = \"l_shape\", size = {}, thickness = {} }}",
                    num(size),
                    num(thickness)
                ),
                Shape::l_shape(size, thickness),
            )
        }
        _ => {
            // Random radii at jittered, evenly spread angles (every gap under
            // π and over a tenth of the spacing): a simple, star-shaped polygon.
            let n = rng.gen_range(5..=10);
            let spacing = std::f64::consts::TAU / n as f64;
            let angles: Vec<f64> = (0..n)
                .map(|i| spacing * (i as f64 + rng.gen_range(0.0..0.8)))
                .collect();
            let radius = 150.0 * scale;
            let vertices: Vec<Vec2> = angles
                .iter()
                .map(|a| {
                    let r = radius * rng.gen_range(0.45..1.0);
                    Vec2::new(
                        (r * a.cos() * 1e3).round() / 1e3,
                        (r * a.sin() * 1e3).round() / 1e3,
                    )
                })
                .collect();
            let irregular = rng.gen_bool(0.5);
            let list = vertices
                .iter()
                .map(|v| format!("[{}, {}]", num(v.x), num(v.y)))
                .collect::<Vec<_>>()
                .join(", ");
            let class = if irregular {
                ShapeClass::Irregular
            } else {
                ShapeClass::Polygon
            };
            (
                format!("{{ type = \"polygon\", vertices = [{list}], irregular = {irregular} }}"),
                Shape::polygon(vertices, class),
            )
        }
    }
}

/// A point of the task region: along the line between 15 % and 85 %, within 600 mm across it.
fn near_line(task: &TaskDraw, rng: &mut StdRng) -> Vec2 {
    let axis = task.end.normalize();
    let normal = Vec2::new(-axis.y, axis.x);
    let u = rng.gen_range(0.15..0.85) * task.end.norm();
    let w = rng.gen_range(-600.0..600.0);
    axis * u + normal * w
}

fn draw_obstacle(family: Family, task: &TaskDraw, duration: f64, rng: &mut StdRng) -> ObstacleDraw {
    let (shape_toml, shape) = draw_shape(family, rng);
    let speed_mm = MAX_SPEED * 1e3;
    let (x, y) = match family {
        Family::Crossing => {
            // Across the line, through a point of it at a random time.
            let axis = task.end.normalize();
            let normal = Vec2::new(-axis.y, axis.x);
            let at = axis * (rng.gen_range(0.2..0.8) * task.end.norm());
            let v = rng.gen_range(20.0..speed_mm) * if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
            let tc = rng.gen_range(0.2..0.9) * duration;
            let tc_text = format!("t - {}", num(tc));
            (
                plus(at.x, v * normal.x, &tc_text),
                plus(at.y, v * normal.y, &tc_text),
            )
        }
        _ => match rng.gen_range(0..3) {
            0 => {
                // Translating through a point of the task region at time tc.
                let p = near_line(task, rng);
                let a: f64 = rng.gen_range(0.0..std::f64::consts::TAU);
                let v = rng.gen_range(5.0..speed_mm);
                let tc = rng.gen_range(0.0..duration);
                let tc_text = format!("t - {}", num(tc));
                (
                    plus(p.x, v * a.cos(), &tc_text),
                    plus(p.y, v * a.sin(), &tc_text),
                )
            }
            1 => {
                // Circling a point of the task region.
                let c = near_line(task, rng);
                let r: f64 = rng.gen_range(100.0..500.0);
                let w =
                    rng.gen_range(5.0..speed_mm) / r * if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
                let phase = rng.gen_range(0.0..std::f64::consts::TAU);
                let arg = format!("{} * t + {}", num(w), num(phase));
                (
                    format!("{} + {} * cos({arg})", num(c.x), num(r)),
                    format!("{} + {} * sin({arg})", num(c.y), num(r)),
                )
            }
            _ => {
                // Oscillating along a random direction.
                let c = near_line(task, rng);
                let amplitude: f64 = rng.gen_range(100.0..500.0);
                let w = rng.gen_range(5.0..speed_mm) / amplitude;
                let a: f64 = rng.gen_range(0.0..std::f64::consts::TAU);
                let phase = rng.gen_range(0.0..std::f64::consts::TAU);
                let arg = format!("sin({} * t + {})", num(w), num(phase));
                (
                    plus(c.x, amplitude * a.cos(), &arg),
                    plus(c.y, amplitude * a.sin(), &arg),
                )
            }
        },
    };
    let rotating = family == Family::Rotating || (family == Family::Mixed && rng.gen_bool(0.3));
    let theta = rotating.then(|| {
        let w: f64 = rng.gen_range(0.05..0.4) * if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
        plus(rng.gen_range(0.0..std::f64::consts::TAU), w, "t")
    });
    ObstacleDraw {
        shape_toml,
        shape,
        x,
        y,
        theta,
    }
}

/// Two tall walls that close the way at one place along the line for an
/// interval (their gap falls below any margin), then open again.
fn walls(task: &TaskDraw, duration: f64, rng: &mut StdRng) -> Vec<ObstacleDraw> {
    let axis = task.end.normalize();
    let normal = Vec2::new(-axis.y, axis.x);
    let at = axis * (rng.gen_range(0.3..0.7) * task.end.norm());
    let width = rng.gen_range(150.0..300.0);
    let height = 1400.0;
    let speed = rng.gen_range(20.0..MAX_SPEED * 1e3);
    // Each wall's inner edge starts `open` from the line and ends 30 mm past it.
    let open = rng.gen_range(250.0..450.0);
    let travel = open + 30.0;
    let ramp_time = travel / speed;
    let t_close = rng.gen_range(0.15..0.45) * duration;
    let t_open = t_close + ramp_time + rng.gen_range(3.0..10.0);
    // clamp(t - t0, 0, T) = (|t - t0| - |t - t0 - T| + T) / 2.
    let ramp = |t0: f64| {
        format!(
            "(abs(t - {a}) - abs(t - {b}) + {c}) / 2",
            a = num(t0),
            b = num(t0 + ramp_time),
            c = num(ramp_time)
        )
    };
    let inward = format!("{} - {}", ramp(t_close), ramp(t_open));
    let heading = axis.y.atan2(axis.x);
    [1.0, -1.0]
        .into_iter()
        .map(|sign: f64| {
            let c = at + normal * (sign * (open + height / 2.0));
            let v = normal * (-sign * speed);
            ObstacleDraw {
                shape_toml: format!(
                    "{{ type = \"rectangle\", width = {}, height = {} }}",
                    num(width),
                    num(height)
                ),
                shape: Shape::rectangle(width, height),
                x: plus(c.x, v.x, &inward),
                y: plus(c.y, v.y, &inward),
                theta: Some(num(heading)),
            }
        })
        .collect()
}

/// The obstacle keeps [`ENDPOINT_CLEARANCE`] from x_start, x_end and the
/// feed ray over the span (checked every 0.1 s, with 20 mm to spare for
/// the motion between checks: at most 50 mm/s, and rotation is slow).
fn keeps_clear(o: &ObstacleDraw, task: &TaskDraw, duration: f64) -> bool {
    let parse = |text: &str| Expression::parse(text).ok();
    let (Some(x), Some(y)) = (parse(&o.x), parse(&o.y)) else {
        return false;
    };
    let theta = match &o.theta {
        Some(t) => match parse(t) {
            Some(e) => Some(e),
            None => return false,
        },
        None => None,
    };
    let law = MotionLaw { x, y, theta };
    let dir = |deg: f64| Vec2::new(deg.to_radians().cos(), deg.to_radians().sin());
    let feed_end = -dir(task.start_direction) * 2800.0;
    let need = (ENDPOINT_CLEARANCE * 1e3) + 20.0;
    let steps = (duration / 0.1).ceil() as usize;
    (0..=steps).all(|i| {
        let t = (i as f64 * 0.1).min(duration);
        let (px, py, th) = law.eval(t);
        let placed = o.shape.placed(&Pose2::new(Vec2::new(px, py), th));
        let (c, r) = placed.bounding_circle();
        if !(c.x.is_finite() && c.y.is_finite()) {
            return false;
        }
        // The bounding circle first; the exact distance only when it is near.
        let clear =
            |d_circle: f64, exact: &dyn Fn() -> f64| d_circle - r >= need || exact() >= need;
        clear(c.norm(), &|| {
            crate::geometry::point_shape_distance(Vec2::zeros(), &placed)
        }) && clear((c - task.end).norm(), &|| {
            crate::geometry::point_shape_distance(task.end, &placed)
        }) && clear(point_segment_distance(c, feed_end, Vec2::zeros()), &|| {
            crate::geometry::segment_shape_distance(feed_end, Vec2::zeros(), &placed)
        })
    })
}

fn scene_text(
    name: &str,
    family: Family,
    task: &TaskDraw,
    obstacles: &[ObstacleDraw],
    duration: f64,
    urdf: &str,
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Generated by `gtvp stress` (family `{}`: {}).",
        family.name(),
        family.describe()
    );
    let _ = writeln!(s, "name = \"{name}\"");
    let _ = writeln!(
        s,
        "description = \"stress family {}, {} obstacles\"",
        family.name(),
        obstacles.len()
    );
    let _ = writeln!(s, "units = \"mm\"");
    let _ = writeln!(s, "duration = {}", num(duration));
    let _ = writeln!(s, "replan_period = 0.1");
    let _ = writeln!(s, "dt = 0.016666666666666666\n");
    let _ = writeln!(s, "[task]");
    let _ = writeln!(s, "start = [0.0, 0.0]");
    let _ = writeln!(s, "start_direction = {}", num(task.start_direction));
    let _ = writeln!(s, "end = [{}, {}]", num(task.end.x), num(task.end.y));
    let _ = writeln!(s, "end_direction = {}", num(task.end_direction));
    let _ = writeln!(s, "safety_distance = 15.0");
    let _ = writeln!(s, "deploy_speed = 200.0\n");
    let _ = writeln!(s, "[robot]");
    let _ = writeln!(s, "urdf = {}\n", toml_string(urdf));
    for (i, o) in obstacles.iter().enumerate() {
        let _ = writeln!(s, "[[obstacles]]");
        let _ = writeln!(s, "name = \"o{}\"", i + 1);
        let _ = writeln!(s, "shape = {}", o.shape_toml);
        let _ = writeln!(s, "x = \"{}\"", o.x);
        let _ = writeln!(s, "y = \"{}\"", o.y);
        if let Some(theta) = &o.theta {
            let _ = writeln!(s, "theta = \"{theta}\"");
        }
        let _ = writeln!(s);
    }
    s
}

/// A TOML basic string (quotes and backslashes escaped).
fn toml_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
