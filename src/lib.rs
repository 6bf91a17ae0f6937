//! GTVP workbench: real-time path planning of snake manipulators among moving
//! obstacles, after "Global Time-Varying Path Planning Method Based on Tunable
//! Bezier Curves". See ARCHITECTURE.md for the map of modules.
//!
//! Plan the reference scene at one instant:
//!
//! ```
//! use gtvp::planner::{PathPlanner, PlanStatus, PlannerKind};
//! use gtvp::scene::Setup;
//!
//! // The scene, its robot (URDF) and the planner parameters the robot implies.
//! let setup = Setup::load("five_obstacles", None)?;
//! let mut planner = setup.planner(PlannerKind::Gtvp, &Default::default(), 0)?;
//!
//! let plan = planner.plan(&setup.scene.problem_at(100.0), 0.0);
//! assert_ne!(plan.status, PlanStatus::Infeasible);
//! // A rigorous lower bound of the whole curve's clearance, at least the margin.
//! assert!(plan.certified_clearance >= plan.margin);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod compare;
pub mod export;
pub mod geometry;
pub mod named;
pub mod planner;
pub mod record;
pub mod robot;
pub mod scene;
pub mod sim;
pub mod stats;
pub mod stress;
pub mod sweep;
