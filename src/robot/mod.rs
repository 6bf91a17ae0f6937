//! The snake manipulator, read from URDF: link lengths and radii, joint limits
//! and motor limits, and what the planner derives from them (the paper's
//! Step 1: "the model of the snake manipulator").
//!
//! Expected structure (as `robots/make_snake.py` writes it): a root link, a
//! prismatic feed joint along the base's +x (d_start), then a chain of links
//! joined by revolute joints about z, each link's collision shape a capsule
//! (or cylinder) along its +x from one joint to the next.

pub mod follow;
pub mod model;

pub use follow::{ArcLengthPath, BodyTargets, FollowTheLeader, Nearest, Unfollowable};
pub use model::{JointModel, LinkModel, RobotError, SnakeModel};
