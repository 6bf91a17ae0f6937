//! URDF to [`SnakeModel`].

use std::path::{Path, PathBuf};

/// An error in a URDF: the file, the link or joint, the field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}: {}{}", path.display(), item.as_ref().map(|i| format!("{i}: ")).unwrap_or_default(), message)]
pub struct RobotError {
    pub path: PathBuf,
    pub item: Option<String>,
    pub message: String,
}

impl RobotError {
    fn new(path: &Path, item: Option<String>, message: impl Into<String>) -> Self {
        Self {
            path: path.to_path_buf(),
            item,
            message: message.into(),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct LinkModel {
    pub name: String,
    /// Joint-to-joint length (m).
    pub length: f64,
    /// Capsule radius (m).
    pub radius: f64,
    pub mass: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct JointModel {
    pub name: String,
    /// Limits: radians for revolute joints, metres for the feed.
    pub lower: f64,
    pub upper: f64,
    /// Force (N) or torque (N m) limit of the joint's motor.
    pub effort: f64,
    pub velocity: f64,
}

/// A planar snake: feed joint, then links and revolute joints (joint i drives link i).
#[derive(Debug, Clone, PartialEq)]
pub struct SnakeModel {
    pub name: String,
    pub path: PathBuf,
    pub feed: JointModel,
    pub links: Vec<LinkModel>,
    pub joints: Vec<JointModel>,
}

impl SnakeModel {
    pub fn load(path: &Path) -> Result<Self, RobotError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| RobotError::new(path, None, format!("cannot read: {e}")))?;
        let robot = urdf_rs::read_from_string(&text)
            .map_err(|e| RobotError::new(path, None, format!("not a valid URDF: {e}")))?;
        Self::from_urdf(&robot, path)
    }

    fn from_urdf(robot: &urdf_rs::Robot, path: &Path) -> Result<Self, RobotError> {
        let err = |item: &str, msg: String| RobotError::new(path, Some(item.to_string()), msg);
        let is_child = |l: &str| robot.joints.iter().any(|j| j.child.link == l);
        let roots: Vec<&str> = robot
            .links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|l| !is_child(l))
            .collect();
        let [root] = roots.as_slice() else {
            return Err(RobotError::new(
                path,
                None,
                format!("expected one root link, found {}", roots.len()),
            ));
        };
        // Walk the chain from the root.
        let mut chain: Vec<&urdf_rs::Joint> = Vec::new();
        let mut at = root.to_string();
        loop {
            let next: Vec<&urdf_rs::Joint> = robot
                .joints
                .iter()
                .filter(|j| j.parent.link == at)
                .collect();
            match next.as_slice() {
                [] => break,
                [j] => {
                    chain.push(j);
                    at = j.child.link.clone();
                }
                _ => {
                    return Err(err(
                        &format!("link `{at}`"),
                        "has more than one child joint: a snake is a chain".into(),
                    ));
                }
            }
            if chain.len() > robot.joints.len() {
                return Err(RobotError::new(path, None, "the joints form a loop"));
            }
        }
        let Some((feed, revolute)) = chain.split_first() else {
            return Err(RobotError::new(
                path,
                None,
                "no joints: expected a prismatic feed joint and revolute joints",
            ));
        };
        if feed.joint_type != urdf_rs::JointType::Prismatic {
            return Err(err(
                &format!("joint `{}`", feed.name),
                "the first joint must be the prismatic feed joint".into(),
            ));
        }
        let axis = feed.axis.xyz.0;
        if (axis[0] - 1.0).abs() > 1e-9 || axis[1].abs() > 1e-9 || axis[2].abs() > 1e-9 {
            return Err(err(
                &format!("joint `{}`", feed.name),
                "field `axis`: the feed joint must move along +x".into(),
            ));
        }
        if revolute.is_empty() {
            return Err(RobotError::new(
                path,
                None,
                "no revolute joints after the feed joint",
            ));
        }
        let joint = |j: &urdf_rs::Joint| -> Result<JointModel, RobotError> {
            let item = format!("joint `{}`", j.name);
            let l = &j.limit;
            for (field, v) in [
                ("limit.lower", l.lower),
                ("limit.upper", l.upper),
                ("limit.effort", l.effort),
                ("limit.velocity", l.velocity),
            ] {
                if !v.is_finite() {
                    return Err(err(
                        &item,
                        format!("field `{field}` must be a finite number"),
                    ));
                }
            }
            if l.lower >= l.upper {
                return Err(err(
                    &item,
                    "field `limit`: `lower` must be below `upper`".into(),
                ));
            }
            if l.effort <= 0.0 {
                return Err(err(
                    &item,
                    "field `limit.effort` must be positive: it bounds the motor force".into(),
                ));
            }
            Ok(JointModel {
                name: j.name.clone(),
                lower: l.lower,
                upper: l.upper,
                effort: l.effort,
                velocity: l.velocity,
            })
        };
        let feed_model = joint(feed)?;
        let mut joints = Vec::with_capacity(revolute.len());
        let mut links = Vec::with_capacity(revolute.len());
        for (i, j) in revolute.iter().enumerate() {
            let item = format!("joint `{}`", j.name);
            if j.joint_type != urdf_rs::JointType::Revolute {
                return Err(err(
                    &item,
                    "field `type`: every joint after the feed must be revolute".into(),
                ));
            }
            let a = j.axis.xyz.0;
            if a[0].abs() > 1e-9 || a[1].abs() > 1e-9 || (a[2].abs() - 1.0).abs() > 1e-9 {
                return Err(err(
                    &item,
                    "field `axis`: revolute joints must turn about z (planar snake)".into(),
                ));
            }
            let jm = joint(j)?;
            if !(jm.lower < 0.0 && jm.upper > 0.0) {
                return Err(err(
                    &item,
                    "field `limit`: the straight pose (0) must lie within the limits".into(),
                ));
            }
            joints.push(jm);
            let link = robot
                .links
                .iter()
                .find(|l| l.name == j.child.link)
                .ok_or_else(|| err(&item, "child link missing".into()))?;
            let litem = format!("link `{}`", link.name);
            let (radius, capsule_length) = match link.collision.first().map(|c| &c.geometry) {
                Some(urdf_rs::Geometry::Capsule { radius, length })
                | Some(urdf_rs::Geometry::Cylinder { radius, length }) => (*radius, *length),
                _ => {
                    return Err(err(
                        &litem,
                        "field `collision`: expected a capsule (or cylinder) along the link".into(),
                    ));
                }
            };
            let length = match revolute.get(i + 1) {
                Some(next) => {
                    let o = next.origin.xyz.0;
                    if o[1].abs() > 1e-9 || o[2].abs() > 1e-9 || !o[0].is_finite() || o[0] <= 0.0 {
                        return Err(err(
                            &format!("joint `{}`", next.name),
                            "field `origin`: the next joint must lie on the link's +x axis".into(),
                        ));
                    }
                    o[0]
                }
                None => capsule_length,
            };
            if !(radius > 0.0 && radius.is_finite() && length > 0.0 && length.is_finite()) {
                return Err(err(
                    &litem,
                    "field `collision`: radius and length must be positive".into(),
                ));
            }
            let mass = link.inertial.mass.value;
            links.push(LinkModel {
                name: link.name.clone(),
                length,
                radius,
                mass,
            });
        }
        Ok(SnakeModel {
            name: robot.name.clone(),
            path: path.to_path_buf(),
            feed: feed_model,
            links,
            joints,
        })
    }

    /// Sum of link lengths (m).
    pub fn body_length(&self) -> f64 {
        self.links.iter().map(|l| l.length).sum()
    }

    /// Largest link radius (m).
    pub fn link_radius(&self) -> f64 {
        self.links.iter().map(|l| l.radius).fold(0.0, f64::max)
    }

    /// Longest link (m).
    pub fn max_link_length(&self) -> f64 {
        self.links.iter().map(|l| l.length).fold(0.0, f64::max)
    }

    /// The deflection every joint allows both ways (rad).
    pub fn max_deflection(&self) -> f64 {
        self.joints
            .iter()
            .map(|j| (-j.lower).min(j.upper))
            .fold(f64::INFINITY, f64::min)
    }

    /// Tightest arc the body can lie on with every joint centre on it: a chord
    /// of length L turns by 2 asin(L / 2R), so R >= L / (2 sin(theta_max / 2)).
    pub fn min_radius(&self) -> f64 {
        self.max_link_length() / (2.0 * (self.max_deflection() / 2.0).sin())
    }

    /// Largest distance between a link (a chord of length L) and an arc of radius
    /// R >= [`Self::min_radius`] through its ends: the sagitta R - sqrt(R^2 - L^2 / 4).
    pub fn chord_allowance(&self) -> f64 {
        let (r, l) = (self.min_radius(), self.max_link_length());
        r - (r * r - l * l / 4.0).max(0.0).sqrt()
    }

    /// Key nodes: the joint centres and the tip (the paper's d1..dN+1).
    pub fn key_node_count(&self) -> usize {
        self.links.len() + 1
    }
}
