//! What the controller predicts of the obstacles, from what it observes.
//!
//! A real robot sees obstacles; it does not know their motion laws. So the
//! controller keeps, per obstacle, the poses it observed (the reference
//! point, the mean of a polygon's vertices or a circle's centre, and the
//! heading of the first vertex about it) at least [`SPACING`] apart, and
//! estimates from the last three velocity, acceleration and angular
//! velocity by finite differences. A shape τ seconds ahead is the last
//! observed one turned by ω τ about its reference point and moved by
//! v τ + a τ² / 2: exact for translating, rotating and uniformly accelerating
//! obstacles, and for circling or oscillating ones within the third-order
//! term over the horizon (the controller decides again every replan).
//!
//! `Prediction::Laws` reads the scene's motion laws instead: an oracle to
//! compare against (`--predict laws`), not what a robot could do.

use crate::geometry::{Pose2, Vec2, WorldShape};
use crate::named::Named;
use crate::planner::Obstacle;
use crate::scene::Scene;

/// Observations used for the estimates are at least this far apart (s).
pub const SPACING: f64 = 0.05;

/// How the controller predicts obstacles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Prediction {
    /// From observed poses (the default: what a robot can do).
    #[default]
    Observed,
    /// From the scene's motion laws (an oracle).
    Laws,
}

impl Prediction {
    pub fn name(self) -> &'static str {
        match self {
            Prediction::Observed => "observed",
            Prediction::Laws => "laws",
        }
    }
}

impl Named for Prediction {
    const WHAT: &'static str = "prediction";
    const CHOICES: &'static [Self] = &[Prediction::Observed, Prediction::Laws];

    fn name(self) -> &'static str {
        Prediction::name(self)
    }
}

crate::from_str_by_name!(Prediction);

#[derive(Debug, Clone, Copy)]
struct Observed {
    t: f64,
    reference: Vec2,
    heading: f64,
}

/// One obstacle's track.
#[derive(Debug, Clone)]
struct Track {
    /// The last observed shape.
    shape: WorldShape,
    t: f64,
    /// Up to three observations, oldest first, [`SPACING`] apart at least.
    history: Vec<Observed>,
    velocity: Vec2,
    acceleration: Vec2,
    omega: f64,
    /// Largest distance of the shape from its reference point (m).
    reach: f64,
}

/// Predictions of every obstacle.
#[derive(Debug, Clone)]
pub struct Forecast(Source);

#[derive(Debug, Clone)]
enum Source {
    Observed { tracks: Vec<Track> },
    Laws { scene: Box<Scene>, t: f64 },
}

fn reference_and_heading(shape: &WorldShape) -> (Vec2, f64, f64) {
    match shape {
        WorldShape::Circle { center, radius } => (*center, 0.0, *radius),
        WorldShape::Polygon { vertices, .. } => {
            let c = vertices.iter().sum::<Vec2>() / vertices.len().max(1) as f64;
            let d = vertices.first().map_or(Vec2::zeros(), |v| v - c);
            let reach = vertices.iter().map(|v| (v - c).norm()).fold(0.0, f64::max);
            (c, d.y.atan2(d.x), reach)
        }
    }
}

/// The angle `b - a` wrapped into (-π, π].
fn angle_between(a: f64, b: f64) -> f64 {
    let d = (b - a).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

impl Forecast {
    pub fn new(prediction: Prediction, scene: &Scene) -> Self {
        Forecast(match prediction {
            Prediction::Observed => Source::Observed { tracks: vec![] },
            Prediction::Laws => Source::Laws {
                scene: Box::new(scene.clone()),
                t: 0.0,
            },
        })
    }

    /// Take in the obstacles as observed at time `t`.
    pub fn observe(&mut self, t: f64, obstacles: &[Obstacle]) {
        match &mut self.0 {
            Source::Laws { t: now, .. } => *now = t,
            Source::Observed { tracks } => {
                if tracks.len() != obstacles.len() {
                    *tracks = obstacles
                        .iter()
                        .map(|o| {
                            let (reference, heading, reach) = reference_and_heading(&o.shape);
                            Track {
                                shape: o.shape.clone(),
                                t,
                                history: vec![Observed {
                                    t,
                                    reference,
                                    heading,
                                }],
                                velocity: Vec2::zeros(),
                                acceleration: Vec2::zeros(),
                                omega: 0.0,
                                reach,
                            }
                        })
                        .collect();
                    return;
                }
                for (track, o) in tracks.iter_mut().zip(obstacles) {
                    track.update(t, &o.shape);
                }
            }
        }
    }

    /// The obstacle `i` as predicted `tau` seconds after the last observation.
    /// Obstacle `i`'s shape `tau` seconds ahead, or `now` when it has not
    /// been observed yet.
    pub fn shape_or(&self, i: usize, tau: f64, now: &WorldShape) -> WorldShape {
        self.shape_at(i, tau).unwrap_or_else(|| now.clone())
    }

    pub fn shape_at(&self, i: usize, tau: f64) -> Option<WorldShape> {
        match &self.0 {
            Source::Observed { tracks } => tracks.get(i).map(|tr| tr.predict(tau)),
            Source::Laws { scene, t } => scene.obstacles.get(i).map(|o| {
                let pose = scene.pose_at(o, t + tau);
                o.shape.placed(&pose)
            }),
        }
    }

    /// An upper bound of how fast any point of obstacle `i` moves over the
    /// next `horizon` seconds, as predicted (m/s).
    pub fn speed_bound(&self, i: usize, horizon: f64) -> f64 {
        match &self.0 {
            Source::Observed { tracks } => tracks.get(i).map_or(0.0, |tr| {
                tr.velocity.norm() + tr.acceleration.norm() * horizon + tr.omega.abs() * tr.reach
            }),
            Source::Laws { scene, t } => scene.obstacles.get(i).map_or(0.0, |o| {
                // Largest displacement over 0.1 s steps of the horizon.
                let steps = (horizon / 0.1).ceil().max(1.0) as usize;
                let reach = o.shape.bounding_radius();
                let pose = |tt: f64| scene.pose_at(o, tt);
                (0..steps)
                    .map(|k| {
                        let (a, b) = (pose(t + k as f64 * 0.1), pose(t + (k + 1) as f64 * 0.1));
                        ((b.translation - a.translation).norm()
                            + angle_between(a.angle, b.angle).abs() * reach)
                            / 0.1
                    })
                    .fold(0.0, f64::max)
            }),
        }
    }

    pub fn len(&self) -> usize {
        match &self.0 {
            Source::Observed { tracks } => tracks.len(),
            Source::Laws { scene, .. } => scene.obstacles.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl Track {
    fn update(&mut self, t: f64, shape: &WorldShape) {
        self.shape = shape.clone();
        self.t = t;
        let (reference, heading, reach) = reference_and_heading(shape);
        self.reach = reach;
        let latest = Observed {
            t,
            reference,
            heading,
        };
        match self.history.last() {
            Some(last) if t - last.t < SPACING => return,
            _ => {}
        }
        self.history.push(latest);
        if self.history.len() > 3 {
            self.history.remove(0);
        }
        let h = &self.history;
        let rate = |a: &Observed, b: &Observed| {
            let dt = b.t - a.t;
            (
                (b.reference - a.reference) / dt,
                angle_between(a.heading, b.heading) / dt,
            )
        };
        match h.len() {
            2 => {
                (self.velocity, self.omega) = rate(&h[0], &h[1]);
            }
            3 => {
                let (v1, _) = rate(&h[0], &h[1]);
                let (v2, w2) = rate(&h[1], &h[2]);
                let mid = 0.5 * (h[2].t - h[0].t);
                self.acceleration = (v2 - v1) / mid;
                // The velocity at the latest observation.
                self.velocity = v2 + self.acceleration * (0.5 * (h[2].t - h[1].t));
                self.omega = w2;
            }
            _ => {}
        }
    }

    fn predict(&self, tau: f64) -> WorldShape {
        let (reference, _, _) = reference_and_heading(&self.shape);
        let shift = self.velocity * tau + self.acceleration * (0.5 * tau * tau);
        let turn = Pose2::new(Vec2::zeros(), self.omega * tau);
        let moved = |p: Vec2| reference + shift + turn.transform(p - reference);
        match &self.shape {
            WorldShape::Circle { center, radius } => WorldShape::Circle {
                center: moved(*center),
                radius: *radius,
            },
            WorldShape::Polygon { vertices, class } => WorldShape::Polygon {
                vertices: vertices.iter().map(|v| moved(*v)).collect(),
                class: *class,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Shape, ShapeClass};

    fn square_at(t: f64) -> Obstacle {
        // Translating at (30, -20) mm/s and turning at 0.4 rad/s.
        let pose = Pose2::new(Vec2::new(0.5 + 0.03 * t, 0.2 - 0.02 * t), 0.4 * t);
        Obstacle {
            name: "sq".into(),
            shape: Shape::polygon(
                vec![
                    Vec2::new(-0.1, -0.1),
                    Vec2::new(0.1, -0.1),
                    Vec2::new(0.1, 0.1),
                    Vec2::new(-0.1, 0.1),
                ],
                ShapeClass::Polygon,
            )
            .placed(&pose),
        }
    }

    #[test]
    fn a_translating_rotating_obstacle_is_predicted_exactly() {
        let mut f = Forecast(Source::Observed { tracks: vec![] });
        for k in 0..=30 {
            let t = k as f64 / 60.0;
            f.observe(t, &[square_at(t)]);
        }
        let t0 = 30.0 / 60.0;
        let predicted = f.shape_at(0, 2.0).expect("one obstacle");
        let truth = square_at(t0 + 2.0).shape;
        let (WorldShape::Polygon { vertices: p, .. }, WorldShape::Polygon { vertices: q, .. }) =
            (predicted, truth)
        else {
            panic!("polygons")
        };
        for (a, b) in p.iter().zip(&q) {
            assert!((a - b).norm() < 1e-9, "{a:?} vs {b:?}");
        }
        assert!(f.speed_bound(0, 2.0) >= 0.036);
    }

    #[test]
    fn a_circling_obstacle_is_predicted_within_the_third_order_term() {
        // Radius 0.2 m at 0.05 m/s: the jerk is v^3 / R^2 = 3.1e-3 m/s^3.
        let at = |t: f64| {
            let a = 0.25 * t;
            Obstacle {
                name: "c".into(),
                shape: WorldShape::Circle {
                    center: Vec2::new(0.2 * a.cos(), 0.2 * a.sin()),
                    radius: 0.1,
                },
            }
        };
        let mut f = Forecast(Source::Observed { tracks: vec![] });
        for k in 0..=60 {
            f.observe(k as f64 / 60.0, &[at(k as f64 / 60.0)]);
        }
        let Some(WorldShape::Circle { center, .. }) = f.shape_at(0, 1.0) else {
            panic!("a circle")
        };
        let WorldShape::Circle { center: truth, .. } = at(2.0).shape else {
            panic!("a circle")
        };
        // v^3/R^2 tau^3 / 6 = 0.5 mm, and the finite differences add a little.
        assert!(
            (center - truth).norm() < 1.5e-3,
            "{}",
            (center - truth).norm()
        );
    }
}
