//! The planning problem at one instant and the planner's parameters (Step 1 and
//! Step 2 of Algorithm 1: x_start, d_start, x_end, d_end and Obs_Information).

use crate::geometry::{Vec2, WorldShape};

/// One obstacle at the planning instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    pub name: String,
    pub shape: WorldShape,
}

/// Start and end with their directions, and the obstacles' current poses.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanningProblem {
    pub start: Vec2,
    /// Unit vector d_start: the path leaves `start` along it (Eq. 1).
    pub start_direction: Vec2,
    pub end: Vec2,
    /// Unit vector d_end: the path arrives at `end` along it.
    pub end_direction: Vec2,
    pub obstacles: Vec<Obstacle>,
    /// The workspace: sampling planners draw from it and every planner's
    /// path must stay inside it (the validity rule of [`super::validity`]).
    pub bounds: Bounds,
}

impl PlanningProblem {
    /// Directions given as angles (radians, counter-clockwise from +x); the
    /// bounds are [`Bounds::around`] the start and end.
    pub fn new(
        start: Vec2,
        start_angle: f64,
        end: Vec2,
        end_angle: f64,
        obstacles: Vec<Obstacle>,
    ) -> Self {
        Self {
            start,
            start_direction: Vec2::new(start_angle.cos(), start_angle.sin()),
            end,
            end_direction: Vec2::new(end_angle.cos(), end_angle.sin()),
            obstacles,
            bounds: Bounds::around(start, end),
        }
    }

    pub fn with_bounds(mut self, bounds: Bounds) -> Self {
        self.bounds = bounds;
        self
    }
}

/// An axis-aligned box of the plane (m): OMPL's state-space bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub min: Vec2,
    pub max: Vec2,
}

impl Bounds {
    /// The box of `a` and `b`, padded on every side by half their distance
    /// (at least 0.5 m): room for detours as wide as half the task.
    pub fn around(a: Vec2, b: Vec2) -> Self {
        let pad = ((a - b).norm() / 2.0).max(0.5);
        let pad = Vec2::new(pad, pad);
        Self {
            min: a.inf(&b) - pad,
            max: a.sup(&b) + pad,
        }
    }

    pub fn contains(&self, p: Vec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    pub fn size(&self) -> Vec2 {
        self.max - self.min
    }

    pub fn area(&self) -> f64 {
        let s = self.size();
        s.x * s.y
    }
}

/// Which side of the start-end line the path passes an obstacle on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// Left of x_start -> x_end (+y in the paper's figures).
    Left,
    /// Right of x_start -> x_end.
    Right,
}

impl Side {
    /// +1 for left, -1 for right: the sign of w on that side.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    pub fn opposite(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }
}

/// How Judge_Side (Algorithm 3, line 4) picks a side.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum SidePolicy {
    /// The paper's rule: pass on the side of the line opposite the fuzzy center C.
    /// While C is within `hysteresis` (m) of the line the previous tick's side is kept.
    OppositeFuzzyCenter { hysteresis: f64 },
    /// Always this side.
    Fixed { side: Side },
}

/// How Algorithm 2 (Mid) finds x_left and x_right.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum MidMethod {
    /// Exact intersection of the segment with the margin region.
    Exact,
    /// The paper's scan with step `delta` (m), Eqs. 2-3.
    Stepping { delta: f64 },
}

/// Tunable parameters (Section 2's list: scale coefficient, feature-point count, ...).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlannerParams {
    /// Scale coefficient k of the homothety about O0 (Eq. 7). The paper uses 2
    /// on the obstacle itself; here it applies to the margin-inflated obstacle,
    /// which already carries the clearance, so a smaller k suffices.
    pub scale: f64,
    /// Degree n of every Bezier piece (the paper's Table 2 compares 3, 5, 7, 9).
    pub order: usize,
    /// Required clearance of the path's centre line (m).
    pub margin: f64,
    /// Smallest radius of curvature the robot can follow (m); reported against.
    pub min_radius: f64,
    pub side_policy: SidePolicy,
    pub mid: MidMethod,
    /// Rays through O0 for circles (Figure 2 uses 4, 60 degrees apart).
    pub circle_rays: usize,
    /// Longest leg of the control polygon (m); longer legs are subdivided so
    /// that each feature acts locally on the curve.
    pub leg: f64,
    /// Repair iterations before a plan is refused.
    pub max_repairs: usize,
    /// Largest scale coefficient a repair may reach.
    pub max_scale: f64,
    /// Factor by which a repair raises k.
    pub scale_step: f64,
    /// Tightness of the certified bound (m): the bound is within this of the true clearance.
    pub tolerance: f64,
}

impl Default for PlannerParams {
    fn default() -> Self {
        Self {
            scale: 1.3,
            order: 5,
            margin: 0.035,
            min_radius: 0.0,
            side_policy: SidePolicy::OppositeFuzzyCenter { hysteresis: 0.01 },
            mid: MidMethod::Exact,
            circle_rays: 4,
            leg: 0.1,
            max_repairs: 10,
            max_scale: 3.0,
            scale_step: 1.2,
            tolerance: 1e-4,
        }
    }
}

impl PlannerParams {
    /// Check ranges; the message names the field.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("margin", self.margin),
            ("leg", self.leg),
            ("tolerance", self.tolerance),
            ("scale_step", self.scale_step - 1.0),
        ];
        for (name, v) in positive {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("`{name}` must be a positive number"));
            }
        }
        if !(self.scale >= 1.0 && self.scale.is_finite()) {
            return Err("`scale` (k) must be at least 1".into());
        }
        if !(self.max_scale >= self.scale && self.max_scale.is_finite()) {
            return Err("`max_scale` must be at least `scale`".into());
        }
        if !(2..=12).contains(&self.order) {
            return Err("`order` must be between 2 and 12".into());
        }
        if self.circle_rays < 3 {
            return Err("`circle_rays` must be at least 3".into());
        }
        if !(self.min_radius >= 0.0 && self.min_radius.is_finite()) {
            return Err("`min_radius` must be a non-negative number".into());
        }
        if let MidMethod::Stepping { delta } = self.mid
            && !(delta > 0.0 && delta.is_finite())
        {
            return Err("`mid.delta` must be a positive number".into());
        }
        Ok(())
    }
}
