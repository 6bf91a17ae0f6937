//! GTVP workbench: real-time path planning of snake manipulators among moving
//! obstacles, after "Global Time-Varying Path Planning Method Based on Tunable
//! Bezier Curves". See ARCHITECTURE.md for the map of modules.

pub mod export;
pub mod geometry;
pub mod planner;
pub mod robot;
pub mod scene;
