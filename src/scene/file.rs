//! The TOML layout of a scene file (what users write), before conversion to SI.

use serde::Deserialize;
use toml::Spanned;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    pub name: Option<String>,
    #[serde(default)]
    pub description: String,
    /// Length unit of the file: "mm" or "m". Angles are in degrees.
    pub units: Spanned<String>,
    /// Simulated span (s).
    pub duration: Spanned<f64>,
    /// Replan period (s); the paper replans every 0.1 s.
    #[serde(default = "default_replan_period")]
    pub replan_period: Spanned<f64>,
    /// Physics step (s).
    #[serde(default = "default_dt")]
    pub dt: Spanned<f64>,
    pub task: Spanned<TaskDef>,
    pub robot: Spanned<RobotDef>,
    #[serde(default)]
    pub planner: Option<Spanned<PlannerDef>>,
    #[serde(default)]
    pub obstacles: Vec<Spanned<ObstacleDef>>,
}

fn default_replan_period() -> Spanned<f64> {
    Spanned::new(0..0, 0.1)
}

fn default_dt() -> Spanned<f64> {
    Spanned::new(0..0, 1.0 / 60.0)
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskDef {
    pub start: Spanned<[f64; 2]>,
    /// Degrees, counter-clockwise from +x.
    pub start_direction: Spanned<f64>,
    pub end: Spanned<[f64; 2]>,
    pub end_direction: Spanned<f64>,
    /// Smallest allowed distance between the robot's surface and an obstacle's.
    pub safety_distance: Spanned<f64>,
    /// Speed at which the tip deploys along the path (scene units per second).
    pub deploy_speed: Option<Spanned<f64>>,
    /// Workspace box `[[x_min, y_min], [x_max, y_max]]`; around start and end when absent.
    pub bounds: Option<Spanned<[[f64; 2]; 2]>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotDef {
    /// Path of the URDF, relative to the scene file.
    pub urdf: Spanned<String>,
}

/// Optional planner settings; lengths in scene units.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerDef {
    pub scale: Option<Spanned<f64>>,
    pub order: Option<Spanned<i64>>,
    /// Overrides the derived centre-line margin.
    pub margin: Option<Spanned<f64>>,
    pub leg: Option<Spanned<f64>>,
    pub circle_rays: Option<Spanned<i64>>,
    pub max_repairs: Option<Spanned<i64>>,
    pub max_scale: Option<Spanned<f64>>,
    /// "opposite_fuzzy_center" (default), "left" or "right".
    pub side: Option<Spanned<String>>,
    pub side_hysteresis: Option<Spanned<f64>>,
    /// Step of the paper's stepping Mid (Eqs. 2-3); exact when absent.
    pub mid_step: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleDef {
    pub name: Spanned<String>,
    pub shape: Spanned<ShapeDef>,
    /// Reference point x(t), y(t) (scene units) and heading theta(t) (radians).
    pub x: Spanned<String>,
    pub y: Spanned<String>,
    pub theta: Option<Spanned<String>>,
    /// Prism height along z (scene units); 100 mm when absent.
    pub height: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeDef {
    Circle {
        radius: f64,
    },
    Rectangle {
        width: f64,
        height: f64,
    },
    /// Equilateral, centroid on the reference point, a vertex towards +y.
    Triangle {
        side: f64,
    },
    RegularPolygon {
        sides: i64,
        radius: f64,
    },
    Star {
        points: i64,
        outer_radius: f64,
        inner_radius: f64,
    },
    LShape {
        size: f64,
        thickness: f64,
    },
    /// Any simple polygon around the reference point; `irregular = true` selects
    /// the bounding construction of Eq. 10 for its feature points.
    Polygon {
        vertices: Vec<[f64; 2]>,
        #[serde(default)]
        irregular: bool,
    },
}
