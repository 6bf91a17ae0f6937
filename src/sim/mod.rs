//! The simulation: a rapier3d world with the snake and the obstacles, the
//! controller that replans and drives the motors, and the measurements.
//! The simulation knows the planner through one interface,
//! [`crate::planner::PathPlanner`].

pub mod controller;
pub mod forecast;
pub mod measure;
mod placements;
pub mod prism;
pub mod run;
pub mod world;

pub use world::{SimError, SimWorld};
