//! GTVP workbench: real-time path planning of snake manipulators among moving
//! obstacles, after "Global Time-Varying Path Planning Method Based on Tunable
//! Bezier Curves". See ARCHITECTURE.md for the map of modules.
//!
//! Plan the reference scene at one instant:
//!
//! ```
//! use gtvp::planner::{GtvpPlanner, PlanStatus};
//! use gtvp::robot::SnakeModel;
//! use gtvp::scene::Scene;
//!
//! let scene = Scene::load("five_obstacles")?;
//! let robot = SnakeModel::load(&scene.robot_urdf)?;
//! let params = scene.planner_params_for(&robot);
//! let mut planner = GtvpPlanner::new(params)?;
//!
//! let plan = planner.plan(&scene.problem_at(100.0));
//! assert_ne!(plan.status, PlanStatus::Infeasible);
//! // A rigorous lower bound of the whole curve's clearance, at least the margin.
//! assert!(plan.metrics.certified_clearance >= plan.margin);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod compare;
pub mod export;
pub mod geometry;
pub mod planner;
pub mod record;
pub mod robot;
pub mod scene;
pub mod sim;
pub mod stats;
pub mod stress;
