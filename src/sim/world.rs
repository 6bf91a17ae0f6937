//! The rapier world: the snake as a multibody (reduced coordinates) built from
//! its URDF by rapier3d-urdf, a force-limited motor on every joint, and the
//! obstacles as kinematic position-based prisms moved to their motion law
//! every physics step.
//!
//! This is the simulation boundary: rapier 0.36 works in f32 glam types, the
//! rest of the project in f64 nalgebra; values are converted here, once, by
//! [`to_glam`] and [`from_glam`].

use std::path::Path;

use rapier3d::math::{Pose, Real, Rotation, Vector};
use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot};

use super::prism::prism;
use crate::geometry::{Pose2, Vec2};
use crate::robot::SnakeModel;
use crate::scene::Scene;

/// Why the world could not be built or stepped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("{path}: rapier3d-urdf cannot load it: {message}")]
    Urdf { path: String, message: String },
    #[error("{path}: URDF {what} `{name}` was not created by rapier3d-urdf")]
    Missing {
        path: String,
        what: &'static str,
        name: String,
    },
    #[error("obstacle `{0}`: its shape cannot be made into a collider")]
    Obstacle(String),
    #[error(
        "rapier quarantined {bodies} bodies at t = {t:.3} s (non-finite state); the run was stopped"
    )]
    Quarantine { t: f64, bodies: usize },
    #[error("rapier panicked at t = {t:.3} s: {message}")]
    Panic { t: f64, message: String },
}

#[inline]
pub fn to_glam(p: Vec2) -> Vector {
    Vector::new(p.x as Real, p.y as Real, 0.0)
}

#[inline]
pub fn from_glam(v: Vector) -> Vec2 {
    Vec2::new(v.x as f64, v.y as f64)
}

/// The planar pose `p` as a rapier pose at z = 0.
pub fn pose_to_glam(p: &Pose2) -> Pose {
    Pose::from_parts(
        to_glam(p.translation),
        Rotation::from_rotation_z(p.angle as Real),
    )
}

/// One link of the snake in the world.
#[derive(Debug, Clone)]
pub struct LinkBody {
    pub name: String,
    pub body: RigidBodyHandle,
    pub collider: ColliderHandle,
    pub length: f64,
    pub radius: f64,
}

/// One joint of the snake: its multibody handle and motor limit.
#[derive(Debug, Clone)]
pub struct JointBody {
    pub name: String,
    pub handle: MultibodyJointHandle,
    pub axis: JointAxis,
    pub max_force: f64,
}

#[derive(Debug, Clone)]
pub struct ObstacleBody {
    pub name: String,
    pub body: RigidBodyHandle,
    pub collider: ColliderHandle,
}

/// Joint drive gains: the implicit spring's stiffness (N m/rad or N/m) and
/// the motor's damping (acceleration-based, per unit of generalized velocity).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorGains {
    pub stiffness: f64,
    pub damping: f64,
}

pub struct SimWorld {
    pub physics: PhysicsWorld,
    pub links: Vec<LinkBody>,
    pub feed: JointBody,
    pub joints: Vec<JointBody>,
    pub obstacles: Vec<ObstacleBody>,
    pub gains: MotorGains,
    pub feed_gains: MotorGains,
}

impl SimWorld {
    /// The scene's world at t = 0 with the snake retracted: tip at x_start,
    /// the body straight behind it along -d_start.
    pub fn new(scene: &Scene, robot: &SnakeModel, urdf: &Path) -> Result<Self, SimError> {
        let mut physics = physics_world(scene.dt);
        let (links, feed, joints) = insert_snake(&mut physics, scene, robot, urdf)?;
        let obstacles = insert_obstacles(&mut physics, scene)?;
        let mut world = Self {
            physics,
            links,
            feed,
            joints,
            obstacles,
            // Springs of 1e4 N m/rad and 1e6 N/m reach the default URDF efforts
            // (50 N m, 500 N) at 5 mrad and 0.5 mm of error; measured tracking on
            // the shipped scenes stays below that.
            gains: MotorGains {
                stiffness: 1.0e4,
                damping: 1.0e2,
            },
            feed_gains: MotorGains {
                stiffness: 1.0e6,
                damping: 1.0e3,
            },
        };
        world.set_feed_coordinate(-robot.body_length());
        Ok(world)
    }

    /// Move the feed joint's coordinate to `q` directly (no dynamics), for the initial pose.
    fn set_feed_coordinate(&mut self, q: f64) {
        let current = self.joint_position(&self.feed.clone());
        if let Some((mb, link)) = self.physics.multibody_joints.get_mut(self.feed.handle) {
            let mut disp: Vec<Real> = vec![0.0; mb.ndofs()];
            if let Some(l) = mb.link(link) {
                disp[l.assembly_id()] = (q - current) as Real;
            }
            mb.apply_displacements(&disp);
            // Take the root pose from its body: it carries the URDF loader's shift to x_start and d_start.
            mb.forward_kinematics(&self.physics.bodies, true);
            mb.update_rigid_bodies(&mut self.physics.bodies, false);
        }
        // Colliders follow their bodies at the next step; place them now for the first measurement.
        for l in &self.links {
            if let (Some(b), Some(c)) = (
                self.physics.bodies.get(l.body),
                self.physics.colliders.get(l.collider),
            ) {
                let pose = *b.position() * *c.position_wrt_parent().unwrap_or(&Pose::IDENTITY);
                if let Some(c) = self.physics.colliders.get_mut(l.collider) {
                    c.set_position(pose);
                }
            }
        }
    }

    /// The current generalized coordinate of `joint` (m or rad).
    pub fn joint_position(&self, joint: &JointBody) -> f64 {
        let Some((mb, link)) = self.physics.multibody_joints.get(joint.handle) else {
            return f64::NAN;
        };
        let Some(l) = mb.link(link) else {
            return f64::NAN;
        };
        let c = l.joint().coords();
        let i = match joint.axis {
            JointAxis::LinX => 0,
            _ => 3,
        };
        c[i] as f64
    }

    /// Drive a joint (0: the feed, i: revolute joint i) to `target` at `velocity`.
    ///
    /// Position tracking is rapier's implicit joint spring (stable at any
    /// stiffness, coupled exactly through the multibody's mass matrix), with its
    /// rest at the target and its stiffness lowered when needed so that it pulls
    /// with at most the URDF's effort; the joint's motor adds the velocity
    /// feed-forward and damping, its force limited to the same effort.
    pub fn drive(&mut self, which: usize, target: f64, velocity: f64) {
        let (joint, gains) = if which == 0 {
            (self.feed.clone(), self.feed_gains)
        } else {
            (self.joints[which - 1].clone(), self.gains)
        };
        let spring_axis = match joint.axis {
            JointAxis::LinX => 0,
            _ => 3,
        };
        // rapier does not cap a spring's force: soften it so that at the current
        // error it pulls with at most the joint's effort.
        let error = (self.joint_position(&joint) - target).abs();
        let stiffness = if error > 0.0 {
            gains.stiffness.min(joint.max_force / error)
        } else {
            gains.stiffness
        };
        if let Some((mb, link)) = self.physics.multibody_joints.get_mut(joint.handle)
            && let Some(l) = mb.link_mut(link)
        {
            l.joint
                .set_spring(spring_axis, stiffness as Real, target as Real);
            l.joint
                .data
                .set_motor(
                    joint.axis,
                    target as Real,
                    velocity as Real,
                    0.0,
                    gains.damping as Real,
                )
                .set_motor_max_force(joint.axis, joint.max_force as Real);
        }
    }

    /// Move every obstacle to its pose at `t` (reached at the end of the next step).
    pub fn move_obstacles(&mut self, scene: &Scene, t: f64) {
        for (o, body) in scene.obstacles.iter().zip(&self.obstacles) {
            if let Some(rb) = self.physics.bodies.get_mut(body.body) {
                rb.set_next_kinematic_position(pose_to_glam(&scene.pose_at(o, t)));
            }
        }
    }

    /// One physics step; a panic inside rapier or a quarantine becomes an error.
    pub fn step(&mut self, t: f64) -> Result<(), SimError> {
        let physics = &mut self.physics;
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| physics.step())).map_err(|p| {
            let message = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            SimError::Panic { t, message }
        })?;
        let q = self.physics.quarantine();
        if !q.is_empty() {
            return Err(SimError::Quarantine {
                t,
                bodies: q.bodies().len(),
            });
        }
        Ok(())
    }

    /// World pose of a collider.
    pub fn collider_pose(&self, h: ColliderHandle) -> Option<(&Pose, &dyn parry3d::shape::Shape)> {
        self.physics
            .colliders
            .get(h)
            .map(|c| (c.position(), c.shape() as &dyn parry3d::shape::Shape))
    }

    /// A body's pose in the plane (translation and rotation about z).
    pub fn body_pose(&self, h: RigidBodyHandle) -> Option<Pose2> {
        let rb = self.physics.bodies.get(h)?;
        let p = rb.position();
        let (axis, angle) = p.rotation.to_axis_angle();
        Some(Pose2::new(
            from_glam(p.translation),
            (axis.z.signum() * angle) as f64,
        ))
    }

    /// The axis end points (a, b) of a link's capsule in the plane.
    pub fn link_axis(&self, link: &LinkBody) -> Option<(Vec2, Vec2)> {
        let rb = self.physics.bodies.get(link.body)?;
        let pose = rb.position();
        let a = pose.transform_point(Vector::ZERO);
        let b = pose.transform_point(Vector::new(link.length as Real, 0.0, 0.0));
        Some((from_glam(a), from_glam(b)))
    }
}

/// An empty physics world stepping `dt`.
fn physics_world(dt: f64) -> PhysicsWorld {
    let mut physics = PhysicsWorld::new();
    // The snake moves in the horizontal plane; gravity acts along -z, which the revolute joints carry.
    physics.gravity = Vector::new(0.0, 0.0, -9.81);
    physics.integration_parameters.dt = dt as Real;
    // rapier rebuilds a multibody's dense mass matrix on every solver
    // iteration (cubic in the joint count); one iteration with stiff
    // implicit motors tracks as well as four and costs a quarter.
    physics.integration_parameters.num_solver_iterations = 1;

    physics
}

/// The snake from its URDF as a multibody, fixed at x_start along d_start:
/// its links, feed joint and revolute joints, matched by name to `robot`.
fn insert_snake(
    physics: &mut PhysicsWorld,
    scene: &Scene,
    robot: &SnakeModel,
    urdf: &Path,
) -> Result<(Vec<LinkBody>, JointBody, Vec<JointBody>), SimError> {
    let path = urdf.display().to_string();
    let base = Pose2::new(scene.task.start, scene.task.start_direction);
    let options = UrdfLoaderOptions {
        create_colliders_from_collision_shapes: true,
        make_roots_fixed: true,
        shift: pose_to_glam(&base),
        ..Default::default()
    };
    let (urdf_robot, raw) =
        UrdfRobot::from_file(urdf, options, None).map_err(|e| SimError::Urdf {
            path: path.clone(),
            message: format!("{e:#}"),
        })?;
    let link_names: Vec<String> = urdf_robot
        .links
        .iter()
        .map(|l| raw.links[l.urdf_link_index].name.clone())
        .collect();
    let joint_names: Vec<String> = urdf_robot
        .joints
        .iter()
        .map(|j| raw.joints[j.source_urdf_joint_index()].name.clone())
        .collect();
    let handles = urdf_robot.insert_using_multibody_joints(
        &mut physics.bodies,
        &mut physics.colliders,
        &mut physics.multibody_joints,
        UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
    );

    let missing = |what, name: &str| SimError::Missing {
        path: path.clone(),
        what,
        name: name.to_string(),
    };
    // A resting multibody falls asleep, and new motor targets do not wake it:
    // the snake must stay awake to follow a path that changes under it.
    for h in &handles.links {
        if let Some(rb) = physics.bodies.get_mut(h.body) {
            *rb.activation_mut() = RigidBodyActivation::cannot_sleep();
        }
    }
    let mut links = Vec::with_capacity(robot.links.len());
    for l in &robot.links {
        let i = link_names
            .iter()
            .position(|n| n == &l.name)
            .ok_or_else(|| missing("link", &l.name))?;
        let h = &handles.links[i];
        let collider = h
            .colliders
            .first()
            .map(|c| c.handle)
            .ok_or_else(|| missing("collision of link", &l.name))?;
        links.push(LinkBody {
            name: l.name.clone(),
            body: h.body,
            collider,
            length: l.length,
            radius: l.radius,
        });
    }
    let joint = |name: &str, axis: JointAxis, max_force: f64| -> Result<JointBody, SimError> {
        let i = joint_names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| missing("joint", name))?;
        let handle = handles.joints[i]
            .joint
            .ok_or_else(|| missing("multibody joint", name))?;
        Ok(JointBody {
            name: name.to_string(),
            handle,
            axis,
            max_force,
        })
    };
    let feed = joint(&robot.feed.name, JointAxis::LinX, robot.feed.effort)?;
    let joints = robot
        .joints
        .iter()
        .map(|j| joint(&j.name, JointAxis::AngX, j.effort))
        .collect::<Result<Vec<_>, _>>()?;

    Ok((links, feed, joints))
}

/// Every obstacle as a kinematic prism at its pose at t = 0.
fn insert_obstacles(
    physics: &mut PhysicsWorld,
    scene: &Scene,
) -> Result<Vec<ObstacleBody>, SimError> {
    let mut obstacles = Vec::with_capacity(scene.obstacles.len());
    for o in &scene.obstacles {
        let pose = pose_to_glam(&scene.pose_at(o, 0.0));
        let body = physics
            .bodies
            .insert(RigidBodyBuilder::kinematic_position_based().pose(pose));
        let builder =
            prism(&o.shape, o.height).ok_or_else(|| SimError::Obstacle(o.name.clone()))?;
        let collider = physics
            .colliders
            .insert_with_parent(builder, body, &mut physics.bodies);
        obstacles.push(ObstacleBody {
            name: o.name.clone(),
            body,
            collider,
        });
    }

    Ok(obstacles)
}
