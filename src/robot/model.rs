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

    /// The snake from a parsed URDF, in stages: the chain from the root, the
    /// feed joint, then each revolute joint with the link it carries.
    fn from_urdf(robot: &urdf_rs::Robot, path: &Path) -> Result<Self, RobotError> {
        let chain = joint_chain(robot, path)?;
        let Some((feed, revolute)) = chain.split_first() else {
            return Err(RobotError::new(
                path,
                None,
                "no joints: expected a prismatic feed joint and revolute joints",
            ));
        };
        let feed = feed_joint(feed, path)?;
        if revolute.is_empty() {
            return Err(RobotError::new(
                path,
                None,
                "no revolute joints after the feed joint",
            ));
        }
        let mut joints = Vec::with_capacity(revolute.len());
        let mut links = Vec::with_capacity(revolute.len());
        for (i, j) in revolute.iter().enumerate() {
            joints.push(revolute_joint(j, path)?);
            links.push(carried_link(robot, j, revolute.get(i + 1).copied(), path)?);
        }
        Ok(SnakeModel {
            name: robot.name.clone(),
            path: path.to_path_buf(),
            feed,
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

/// The error for `item` (a joint or link) of the URDF at `path`.
fn item_error(path: &Path, item: String, message: impl Into<String>) -> RobotError {
    RobotError::new(path, Some(item), message)
}

/// The joints from the one root link to the tip: a snake is a chain.
fn joint_chain<'a>(
    robot: &'a urdf_rs::Robot,
    path: &Path,
) -> Result<Vec<&'a urdf_rs::Joint>, RobotError> {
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
    let mut chain: Vec<&urdf_rs::Joint> = Vec::new();
    let mut at = root.to_string();
    loop {
        let next: Vec<&urdf_rs::Joint> = robot
            .joints
            .iter()
            .filter(|j| j.parent.link == at)
            .collect();
        match next.as_slice() {
            [] => return Ok(chain),
            [j] => {
                chain.push(j);
                at = j.child.link.clone();
            }
            _ => {
                return Err(item_error(
                    path,
                    format!("link `{at}`"),
                    "has more than one child joint: a snake is a chain",
                ));
            }
        }
        if chain.len() > robot.joints.len() {
            return Err(RobotError::new(path, None, "the joints form a loop"));
        }
    }
}

/// The first joint: prismatic, along the base's +x (d_start).
fn feed_joint(feed: &urdf_rs::Joint, path: &Path) -> Result<JointModel, RobotError> {
    let item = format!("joint `{}`", feed.name);
    if feed.joint_type != urdf_rs::JointType::Prismatic {
        return Err(item_error(
            path,
            item,
            "the first joint must be the prismatic feed joint",
        ));
    }
    let axis = feed.axis.xyz.0;
    if (axis[0] - 1.0).abs() > 1e-9 || axis[1].abs() > 1e-9 || axis[2].abs() > 1e-9 {
        return Err(item_error(
            path,
            item,
            "field `axis`: the feed joint must move along +x",
        ));
    }
    joint_limits(feed, path)
}

/// A joint after the feed: revolute about z, straight pose within its limits.
fn revolute_joint(j: &urdf_rs::Joint, path: &Path) -> Result<JointModel, RobotError> {
    let item = || format!("joint `{}`", j.name);
    if j.joint_type != urdf_rs::JointType::Revolute {
        return Err(item_error(
            path,
            item(),
            "field `type`: every joint after the feed must be revolute",
        ));
    }
    let a = j.axis.xyz.0;
    if a[0].abs() > 1e-9 || a[1].abs() > 1e-9 || (a[2].abs() - 1.0).abs() > 1e-9 {
        return Err(item_error(
            path,
            item(),
            "field `axis`: revolute joints must turn about z (planar snake)",
        ));
    }
    let model = joint_limits(j, path)?;
    if !(model.lower < 0.0 && model.upper > 0.0) {
        return Err(item_error(
            path,
            item(),
            "field `limit`: the straight pose (0) must lie within the limits",
        ));
    }
    Ok(model)
}

/// A joint's limits, each a finite number, lower below upper, a positive effort.
fn joint_limits(j: &urdf_rs::Joint, path: &Path) -> Result<JointModel, RobotError> {
    let item = || format!("joint `{}`", j.name);
    let l = &j.limit;
    for (field, v) in [
        ("limit.lower", l.lower),
        ("limit.upper", l.upper),
        ("limit.effort", l.effort),
        ("limit.velocity", l.velocity),
    ] {
        if !v.is_finite() {
            return Err(item_error(
                path,
                item(),
                format!("field `{field}` must be a finite number"),
            ));
        }
    }
    if l.lower >= l.upper {
        return Err(item_error(
            path,
            item(),
            "field `limit`: `lower` must be below `upper`",
        ));
    }
    if l.effort <= 0.0 {
        return Err(item_error(
            path,
            item(),
            "field `limit.effort` must be positive: it bounds the motor force",
        ));
    }
    Ok(JointModel {
        name: j.name.clone(),
        lower: l.lower,
        upper: l.upper,
        effort: l.effort,
        velocity: l.velocity,
    })
}

/// The link joint `j` carries: its capsule radius, and its length to the
/// `next` joint (the capsule's own length for the last link).
fn carried_link(
    robot: &urdf_rs::Robot,
    j: &urdf_rs::Joint,
    next: Option<&urdf_rs::Joint>,
    path: &Path,
) -> Result<LinkModel, RobotError> {
    let link = robot
        .links
        .iter()
        .find(|l| l.name == j.child.link)
        .ok_or_else(|| item_error(path, format!("joint `{}`", j.name), "child link missing"))?;
    let item = || format!("link `{}`", link.name);
    let (radius, capsule_length) = match link.collision.first().map(|c| &c.geometry) {
        Some(urdf_rs::Geometry::Capsule { radius, length })
        | Some(urdf_rs::Geometry::Cylinder { radius, length }) => (*radius, *length),
        _ => {
            return Err(item_error(
                path,
                item(),
                "field `collision`: expected a capsule (or cylinder) along the link",
            ));
        }
    };
    let length = match next {
        Some(next) => {
            let o = next.origin.xyz.0;
            if o[1].abs() > 1e-9 || o[2].abs() > 1e-9 || !o[0].is_finite() || o[0] <= 0.0 {
                return Err(item_error(
                    path,
                    format!("joint `{}`", next.name),
                    "field `origin`: the next joint must lie on the link's +x axis",
                ));
            }
            o[0]
        }
        None => capsule_length,
    };
    if !(radius > 0.0 && radius.is_finite() && length > 0.0 && length.is_finite()) {
        return Err(item_error(
            path,
            item(),
            "field `collision`: radius and length must be positive",
        ));
    }
    Ok(LinkModel {
        name: link.name.clone(),
        length,
        radius,
        mass: link.inertial.mass.value,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn default_snake() -> SnakeModel {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/snake.urdf");
        SnakeModel::load(&path).expect("the default snake")
    }

    #[test]
    fn the_default_snake_is_18_links_of_155_mm_with_19_key_nodes() {
        let s = default_snake();
        assert_eq!(s.links.len(), 18);
        assert_eq!(s.joints.len(), 18);
        assert_eq!(s.key_node_count(), 19);
        assert!((s.max_link_length() - 0.155).abs() < 1e-12);
        assert!((s.link_radius() - 0.02).abs() < 1e-12);
        assert!((s.body_length() - 18.0 * 0.155).abs() < 1e-9);
    }

    #[test]
    fn the_margin_terms_follow_the_chord_geometry() {
        let s = default_snake();
        let (l, theta) = (s.max_link_length(), s.max_deflection());
        // A chord of length L turning by theta lies on a circle of radius L / (2 sin(theta / 2)).
        let r = s.min_radius();
        assert!((r - l / (2.0 * (theta / 2.0).sin())).abs() < 1e-12);
        // The sagitta of that chord; README: 32.1 mm for the default snake.
        let sagitta = r - (r * r - l * l / 4.0).sqrt();
        assert!((s.chord_allowance() - sagitta).abs() < 1e-12);
        assert!(
            (s.chord_allowance() - 0.0321).abs() < 5e-5,
            "{}",
            s.chord_allowance()
        );
    }

    #[test]
    fn a_branching_urdf_is_refused_naming_the_link() {
        let text = r#"<robot name="y">
            <link name="base"/><link name="a"/><link name="b"/>
            <joint name="j1" type="prismatic"><parent link="base"/><child link="a"/>
              <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
            <joint name="j2" type="prismatic"><parent link="base"/><child link="b"/>
              <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
        </robot>"#;
        let robot = urdf_rs::read_from_string(text).expect("valid URDF");
        let e = SnakeModel::from_urdf(&robot, Path::new("y.urdf")).expect_err("a branch");
        assert_eq!(e.item.as_deref(), Some("link `base`"));
        assert!(
            e.message.contains("more than one child joint"),
            "{}",
            e.message
        );
    }
}
