//! The planning problem at one instant (Step 1 and Step 2 of Algorithm 1:
//! x_start, d_start, x_end, d_end and Obs_Information). The planner's
//! tunable parameters are in [`params`](super::params).

use crate::geometry::{Units, Vec2, WorldShape};

/// One obstacle at the planning instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    pub name: String,
    pub shape: WorldShape,
}

/// The obstacles' shapes, for the geometry's queries over all of them.
pub fn shapes(obstacles: &[Obstacle]) -> impl Iterator<Item = &WorldShape> {
    obstacles.iter().map(|o| &o.shape)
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
    /// The units the planner's messages speak (the scene's; metres by default).
    pub units: Units,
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
            units: Units::default(),
        }
    }

    pub fn with_bounds(mut self, bounds: Bounds) -> Self {
        self.bounds = bounds;
        self
    }

    pub fn with_units(mut self, units: Units) -> Self {
        self.units = units;
        self
    }

    /// The same task among other obstacles (predicted, or swept over a
    /// horizon), without copying this problem's.
    pub fn among(&self, obstacles: Vec<Obstacle>) -> Self {
        Self {
            start: self.start,
            start_direction: self.start_direction,
            end: self.end,
            end_direction: self.end_direction,
            obstacles,
            bounds: self.bounds,
            units: self.units,
        }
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
