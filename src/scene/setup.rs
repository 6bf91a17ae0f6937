//! What every command, sweep and test starts from: a scene, the robot that
//! runs it, and the planner parameters for that robot (the paper's Step 1:
//! the task and "the model of the snake manipulator"). One place builds it,
//! so `plan`, `scene`, `compare`, `stress` and the tests cannot derive the
//! margin differently.

use std::path::{Path, PathBuf};

use super::{Scene, SceneError};
use crate::planner::{
    BaselineParams, GtvpPlanner, ParamError, PathPlanner, PlannerKind, PlannerParams,
};
use crate::robot::{RobotError, SnakeModel};

/// A scene with its robot loaded and the planner's parameters derived.
#[derive(Debug, Clone)]
pub struct Setup {
    pub scene: Scene,
    pub robot: SnakeModel,
    /// The URDF the robot came from (the simulation builds its multibody from it).
    pub urdf: PathBuf,
    /// The scene's planner settings over the defaults, with the margin for this robot.
    pub params: PlannerParams,
}

#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Robot(#[from] RobotError),
}

impl Setup {
    /// Load the scene by name or path and its robot (`robot` replaces the scene's URDF).
    pub fn load(name_or_path: &str, robot: Option<&Path>) -> Result<Self, SetupError> {
        let scene = Scene::load(name_or_path)?;
        Ok(Self::new(scene, robot)?)
    }

    /// The scene's robot, or the URDF at `robot` instead.
    pub fn new(scene: Scene, robot: Option<&Path>) -> Result<Self, RobotError> {
        let urdf = robot.map_or_else(|| scene.robot_urdf.clone(), Path::to_path_buf);
        let model = SnakeModel::load(&urdf)?;
        Ok(Self::with_robot(scene, model, urdf))
    }

    /// A scene with a robot already loaded from `urdf`.
    pub fn with_robot(scene: Scene, robot: SnakeModel, urdf: PathBuf) -> Self {
        let params = params_for(&scene, &robot);
        Self {
            scene,
            robot,
            urdf,
            params,
        }
    }

    /// A planner of `kind` with this setup's parameters.
    pub fn planner(
        &self,
        kind: PlannerKind,
        baseline: &BaselineParams,
        seed: u64,
    ) -> Result<Box<dyn PathPlanner>, ParamError> {
        kind.build(&self.params, baseline, seed)
    }

    /// GTVP with this setup's parameters, as its own type (for its state and parameters).
    pub fn gtvp(&self) -> Result<GtvpPlanner, ParamError> {
        GtvpPlanner::new(self.params.clone())
    }
}

/// Planner parameters for `robot`: the scene's settings, with the
/// centre-line margin `safety_distance + link_radius + chord_allowance`
/// unless the scene fixes it, and the robot's minimum radius.
fn params_for(scene: &Scene, robot: &SnakeModel) -> PlannerParams {
    let derived = scene.task.safety_distance + robot.link_radius() + robot.chord_allowance();
    PlannerParams {
        margin: scene.margin.unwrap_or(derived),
        min_radius: robot.min_radius(),
        ..scene.planner.clone()
    }
}
