//! What the controller predicts of the obstacles, from what it observes.
//!
//! A real robot sees obstacles; it does not know their motion laws. So the
//! controller keeps, per obstacle, the poses it observed (the reference
//! point, the mean of a polygon's vertices or a circle's centre, and the
//! heading of the first vertex about it) at least [`SPACING`] apart, and
//! estimates from the last three velocity, acceleration and angular
//! velocity by finite differences. A shape τ seconds ahead is the last
//! observed one turned by ω τ about its reference point and moved along a
//! heading that turns at a constant rate (the acceleration's part normal to
//! the velocity over the speed) at a speed that changes at a constant rate
//! (its part along the velocity): exact for translating, rotating and
//! circling obstacles and for those accelerating uniformly along a line,
//! within the third-order term for other motions, oscillating or curved
//! (the controller decides again every replan). Below `MIN_TURNING_SPEED` the
//! heading is not defined and the shift is v τ + a τ² / 2. The acceleration
//! is used only while the last three estimates agree within
//! `MANOEUVRE_JERK`: across a manoeuvre (a kink in the motion, a wall that
//! starts or stops) the differences read as a large acceleration that is not
//! there, and the prediction is the newest velocity alone until they agree.
//!
//! `Prediction::Laws` reads the scene's motion laws instead: an oracle to
//! compare against (`--predict laws`), not what a robot could do.

use crate::geometry::hull::convex_hull;
use crate::geometry::{Pose2, ShapeClass, Vec2, WorldShape};
use crate::named::Named;
use crate::planner::Obstacle;
use crate::scene::Scene;

/// Observations used for the estimates are at least this far apart (s).
pub const SPACING: f64 = 0.05;
/// Instants after now at which [`Forecast::swept`] takes an obstacle's outline.
const SWEEP_SAMPLES: usize = 6;
/// Sides of the polygon circumscribed about a circle in a sweep.
const SWEEP_CIRCLE_SIDES: usize = 16;
/// An obstacle forecast to move less than this (m) over a sweep's horizon
/// keeps its own shape.
const SWEEP_STILL: f64 = 0.005;
/// Below this speed (m/s) an obstacle's heading is not defined well enough
/// to turn: it is predicted by v τ + a τ² / 2.
const MIN_TURNING_SPEED: f64 = 1e-3;
/// Successive acceleration estimates that differ by more than this jerk
/// (m/s³) mark a manoeuvre, a kink in the motion: 20 times the largest
/// jerk of a circling or oscillating obstacle of the stress families
/// (v ω² at 50 mm/s round 100 mm), while a kink of 0.6 mm/s already
/// exceeds it.
const MANOEUVRE_JERK: f64 = 0.25;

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
    /// The last three acceleration estimates by finite differences (time,
    /// value), oldest first: `acceleration` is the newest only while they
    /// agree ([`MANOEUVRE_JERK`]).
    accelerations: Vec<(f64, Vec2)>,
    omega: f64,
    /// When the velocity and acceleration were estimated (the newest
    /// observation in `history`, up to [`SPACING`] before `t`).
    estimated_at: f64,
    /// Largest distance of the shape from its reference point (m).
    reach: f64,
    /// The last shape's reference point.
    reference: Vec2,
    /// `shift(t - estimated_at)`, where every prediction starts from: the
    /// same for every τ until the next observation.
    shift_at_age: Vec2,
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
                                accelerations: Vec::new(),
                                omega: 0.0,
                                estimated_at: t,
                                reach,
                                reference,
                                // At rest: no shift at any age.
                                shift_at_age: Vec2::zeros(),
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

    /// Obstacle `i`'s shape `tau` seconds ahead, or `now` when it has not
    /// been observed yet.
    pub fn shape_or(&self, i: usize, tau: f64, now: &WorldShape) -> WorldShape {
        self.shape_at(i, tau).unwrap_or_else(|| now.clone())
    }

    /// The obstacle `i` as predicted `tau` seconds after the last observation.
    pub fn shape_at(&self, i: usize, tau: f64) -> Option<WorldShape> {
        match &self.0 {
            Source::Observed { tracks } => tracks.get(i).map(|tr| tr.predict(tau)),
            Source::Laws { scene, t } => scene.obstacles.get(i).map(|o| {
                let pose = scene.pose_at(o, t + tau);
                o.shape.placed(&pose)
            }),
        }
    }

    /// A circle (centre, radius) that holds obstacle `i` as predicted `tau`
    /// seconds ahead, [`Self::shape_at`]'s shape, without placing the shape:
    /// the reference point moved as the shape is, and the reach about it.
    pub fn circle_at(&self, i: usize, tau: f64) -> Option<(Vec2, f64)> {
        match &self.0 {
            Source::Observed { tracks } => tracks
                .get(i)
                .map(|tr| (tr.reference + tr.displacement(tau), tr.reach)),
            Source::Laws { scene, t } => scene.obstacles.get(i).map(|o| {
                let pose = scene.pose_at(o, t + tau);
                (pose.translation, o.shape.bounding_radius())
            }),
        }
    }

    /// An upper bound of how fast any point of obstacle `i` moves over the
    /// next `horizon` seconds, as predicted (m/s).
    pub fn speed_bound(&self, i: usize, horizon: f64) -> f64 {
        match &self.0 {
            Source::Observed { tracks } => tracks.get(i).map_or(0.0, |tr| {
                let age = tr.age();
                tr.velocity.norm()
                    + tr.acceleration.norm() * (age + horizon)
                    + tr.omega.abs() * tr.reach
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

    /// The obstacles as they sweep over the next `horizon` seconds in the
    /// forecast: each the convex hull of its outline now and at
    /// [`SWEEP_SAMPLES`] instants ahead, circles as circumscribed polygons.
    /// A path clear of the sweep stays clear of the obstacle while it moves
    /// as forecast (up to what passes between the samples; a path from a
    /// sweep is still certified on the obstacles as they are). An obstacle
    /// forecast to move less than [`SWEEP_STILL`] keeps its own shape.
    pub fn swept(&self, obstacles: &[Obstacle], horizon: f64) -> Vec<Obstacle> {
        obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| {
                if self.speed_bound(i, horizon) * horizon < SWEEP_STILL {
                    return o.clone();
                }
                let mut points = Vec::new();
                outline_points(&o.shape, &mut points);
                for k in 1..=SWEEP_SAMPLES {
                    let tau = horizon * k as f64 / SWEEP_SAMPLES as f64;
                    outline_points(&self.shape_or(i, tau, &o.shape), &mut points);
                }
                Obstacle {
                    name: o.name.clone(),
                    shape: WorldShape::Polygon {
                        vertices: convex_hull(&points),
                        class: ShapeClass::Polygon,
                    },
                }
            })
            .collect()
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

/// The points whose hull holds `shape`: a polygon's vertices, the vertices
/// of a polygon circumscribed about a circle.
fn outline_points(shape: &WorldShape, out: &mut Vec<Vec2>) {
    match shape {
        WorldShape::Polygon { vertices, .. } => out.extend_from_slice(vertices),
        WorldShape::Circle { center, radius } => {
            let n = SWEEP_CIRCLE_SIDES as f64;
            let r = radius / (std::f64::consts::PI / n).cos();
            out.extend((0..SWEEP_CIRCLE_SIDES).map(|j| {
                let a = std::f64::consts::TAU * j as f64 / n;
                center + Vec2::new(a.cos(), a.sin()) * r
            }));
        }
    }
}

impl Track {
    fn update(&mut self, t: f64, shape: &WorldShape) {
        self.shape = shape.clone();
        self.t = t;
        let (reference, heading, reach) = reference_and_heading(shape);
        self.reach = reach;
        self.reference = reference;
        self.estimate(Observed {
            t,
            reference,
            heading,
        });
        self.shift_at_age = self.shift(self.age());
    }

    /// The estimates hold at `estimated_at`, up to [`SPACING`] before the
    /// last observation.
    fn age(&self) -> f64 {
        (self.t - self.estimated_at).max(0.0)
    }

    /// Take in `latest` when it is [`SPACING`] after the newest observation
    /// kept, and estimate again from the last three.
    fn estimate(&mut self, latest: Observed) {
        match self.history.last() {
            Some(last) if latest.t - last.t < SPACING => return,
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
                self.estimated_at = h[1].t;
            }
            3 => {
                let (v1, _) = rate(&h[0], &h[1]);
                let (v2, w2) = rate(&h[1], &h[2]);
                let (before, after) = (h[1].t - h[0].t, h[2].t - h[1].t);
                // Velocity and acceleration at the middle observation, by
                // central differences (second order). Carried to the newest
                // one, the acceleration's direction lagged a circling
                // obstacle's turn, which read as a tangential acceleration:
                // 3.6 mm off a 0.2 m circle 6 s ahead.
                let acceleration = (v2 - v1) / (0.5 * (before + after));
                self.accelerations.push((h[1].t, acceleration));
                if self.accelerations.len() > 3 {
                    self.accelerations.remove(0);
                }
                if self.acceleration_is_steady() {
                    self.acceleration = acceleration;
                    self.velocity = (v1 * after + v2 * before) / (before + after);
                    self.estimated_at = h[1].t;
                } else {
                    // A manoeuvre (a wall that starts or stops, a law with a
                    // kink): the differences across it read as an
                    // acceleration of up to the velocity's change over
                    // `SPACING`, 0.8 m/s² for a wall stopping from 39 mm/s,
                    // and carried seconds ahead it turned the wall back at
                    // the body (wall_stopping_read_as_turning_back_blocked). The
                    // newest velocity, without acceleration, until the
                    // estimates agree again.
                    self.acceleration = Vec2::zeros();
                    self.velocity = v2;
                    self.estimated_at = h[2].t;
                }
                self.omega = w2;
            }
            _ => {}
        }
    }

    /// Whether the last three acceleration estimates agree within
    /// [`MANOEUVRE_JERK`] (fewer than three: not yet known to).
    fn acceleration_is_steady(&self) -> bool {
        let a = &self.accelerations;
        a.len() == 3
            && a.windows(2).all(|w| {
                let ((t0, a0), (t1, a1)) = (w[0], w[1]);
                (a1 - a0).norm() <= MANOEUVRE_JERK * (t1 - t0)
            })
    }

    /// How far the reference point moves in `tau` seconds: along a heading
    /// that turns at the rate the acceleration's normal part gives
    /// (a_n / |v|), at a speed that changes by its tangential part a_t
    /// (constant turn rate and tangential acceleration). Exact for
    /// translating, circling and accelerating uniformly along a line; it
    /// agrees with v τ + a τ² / 2 to the second order (which was exact for
    /// any uniform acceleration, a thrown body's too, and no family has one). The plain
    /// quadratic sent a circling obstacle off along the tangent: a 178 mm
    /// circle at 0.254 rad/s was predicted 105 mm outside it 6 s ahead,
    /// across the start-end line, and the body retreated for side switches
    /// that never came (stress_random_polygons_2_454).
    fn shift(&self, tau: f64) -> Vec2 {
        let speed = self.velocity.norm();
        if speed < MIN_TURNING_SPEED {
            return self.velocity * tau + self.acceleration * (0.5 * tau * tau);
        }
        let along = self.velocity / speed;
        let normal = Vec2::new(-along.y, along.x);
        let tangential = self.acceleration.dot(&along);
        let turn = self.acceleration.dot(&normal) / speed;
        let x = turn * tau;
        // ∫0^τ (speed + a_t u) (cos(turn u), sin(turn u)) du, in (along, normal).
        let (i0, i1) = if x.abs() < 1e-3 {
            (
                Vec2::new(tau * (1.0 - x * x / 6.0), 0.5 * tau * x),
                Vec2::new(0.5 * tau * tau * (1.0 - x * x / 4.0), tau * tau * x / 3.0),
            )
        } else {
            let (sin, cos) = x.sin_cos();
            let w2 = turn * turn;
            (
                Vec2::new(sin / turn, (1.0 - cos) / turn),
                Vec2::new(
                    tau * sin / turn + (cos - 1.0) / w2,
                    -tau * cos / turn + sin / w2,
                ),
            )
        };
        let d = i0 * speed + i1 * tangential;
        along * d.x + normal * d.y
    }

    /// How far the reference point moves from the last shape in `tau`
    /// seconds. The estimates hold at `estimated_at`: the way on from the
    /// last shape starts that much later along the predicted track (a
    /// circling obstacle's heading has turned by ω times it).
    fn displacement(&self, tau: f64) -> Vec2 {
        self.shift(self.age() + tau) - self.shift_at_age
    }

    fn predict(&self, tau: f64) -> WorldShape {
        let (reference, shift) = (self.reference, self.displacement(tau));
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

    /// The circle the forecasts skip obstacles by holds the shape predicted
    /// for the same instant, which it never places: a translating, turning
    /// square observed at irregular instants (so the estimate has an age).
    #[test]
    fn the_predicted_circle_holds_the_predicted_shape() {
        let mut f = Forecast(Source::Observed { tracks: vec![] });
        for k in 0..=40 {
            let t = k as f64 / 60.0 + 0.004 * (k % 3) as f64;
            f.observe(t, &[square_at(t)]);
            for tau in [0.0, 0.02, 0.5, 3.0, 9.98] {
                let (c, r) = f.circle_at(0, tau).expect("one obstacle");
                let Some(WorldShape::Polygon { vertices, .. }) = f.shape_at(0, tau) else {
                    panic!("a polygon")
                };
                assert!(r > 0.14, "reach {r}");
                for v in vertices {
                    assert!(
                        (v - c).norm() <= r + 1e-12,
                        "tau {tau}: {} > {r}",
                        (v - c).norm()
                    );
                }
            }
        }
    }

    /// Observe `at` every 1/60 s for a second; the centre predicted
    /// `tau` seconds after the last observation against the truth.
    fn centre_error(at: impl Fn(f64) -> Obstacle, tau: f64) -> f64 {
        let mut f = Forecast(Source::Observed { tracks: vec![] });
        for k in 0..=60 {
            f.observe(k as f64 / 60.0, &[at(k as f64 / 60.0)]);
        }
        let Some(WorldShape::Circle { center, .. }) = f.shape_at(0, tau) else {
            panic!("a circle")
        };
        let WorldShape::Circle { center: truth, .. } = at(1.0 + tau).shape else {
            panic!("a circle")
        };
        (center - truth).norm()
    }

    fn disc(center: Vec2) -> Obstacle {
        Obstacle {
            name: "c".into(),
            shape: WorldShape::Circle {
                center,
                radius: 0.1,
            },
        }
    }

    /// The sweep holds the obstacle now and wherever it is forecast over the
    /// horizon; an obstacle at rest keeps its shape.
    #[test]
    fn the_sweep_holds_the_obstacle_over_its_horizon() {
        let moving = |t: f64| disc(Vec2::new(0.05 * t, 0.02 * t));
        let mut f = Forecast(Source::Observed { tracks: vec![] });
        for k in 0..=30 {
            let t = k as f64 / 60.0;
            f.observe(t, &[moving(t), disc(Vec2::new(1.0, 1.0))]);
        }
        let now = [moving(0.5), disc(Vec2::new(1.0, 1.0))];
        let swept = f.swept(&now, 2.0);
        let WorldShape::Polygon { vertices, .. } = &swept[0].shape else {
            panic!("a moving disc sweeps a polygon")
        };
        for tau in [0.0, 0.3, 1.0, 1.7, 2.0] {
            let WorldShape::Circle { center, radius } = moving(0.5 + tau).shape else {
                panic!("a disc")
            };
            // Every boundary point of the disc lies in the convex sweep.
            for j in 0..64 {
                let a = std::f64::consts::TAU * j as f64 / 64.0;
                let p = center + Vec2::new(a.cos(), a.sin()) * (radius - 1e-9);
                assert!(
                    crate::geometry::hull::in_convex(p, vertices),
                    "tau {tau}: {p:?} outside"
                );
            }
        }
        assert_eq!(swept[1], now[1], "an obstacle at rest keeps its shape");
        assert_eq!(swept[0].name, "c");
    }

    #[test]
    fn a_circling_obstacle_stays_on_its_circle_seconds_ahead() {
        // Radius 0.2 m at 0.25 rad/s (stress_random_polygons_2_454 circles
        // 0.178 m at 0.254 rad/s). 6 s ahead is 1.5 rad round: v τ + a τ²/2
        // would be R (ω τ)³ / 6 = 112 mm off the circle.
        let circling = |t: f64| {
            let a = 0.25 * t;
            disc(Vec2::new(0.2 * a.cos(), 0.2 * a.sin()))
        };
        for tau in [1.0, 3.0, 6.0] {
            let e = centre_error(circling, tau);
            assert!(e < 1e-3, "{tau} s ahead: {e}");
        }
    }

    #[test]
    fn an_obstacle_oscillating_along_a_line_is_predicted_along_it() {
        // 0.15 m amplitude at 0.3 rad/s along (0.6, 0.8): the heading does
        // not turn, the speed changes; the third-order term stays.
        let oscillating = |t: f64| disc(Vec2::new(0.6, 0.8) * (0.15 * (0.3 * t).sin()));
        let e = centre_error(oscillating, 2.0);
        // (0.15 * 0.3^3) * 2^3 / 6 = 5.4 mm at most for the jerk.
        assert!(e < 6e-3, "{e}");
        let accelerating = |t: f64| disc(Vec2::new(0.6, -0.8) * (0.1 * t + 0.02 * t * t));
        assert!(centre_error(accelerating, 3.0) < 1e-6);
    }

    /// A wall that stops (from 39 mm/s, as in
    /// wall_stopping_read_as_turning_back_blocked) is never forecast to turn back,
    /// and 0.2 s after it stopped it is forecast at rest; one that starts is
    /// forecast at its new speed as soon.
    #[test]
    fn a_wall_that_stops_or_starts_is_not_forecast_to_turn_back() {
        let ramp = |t: f64, t0: f64, t1: f64| (t.clamp(t0, t1) - t0) * 0.039;
        let stopping = |t: f64| disc(Vec2::new(0.0, -ramp(t, 0.0, 1.0)));
        let starting = |t: f64| disc(Vec2::new(0.0, -ramp(t, 1.0, 9.0)));
        for (name, at) in [
            ("stopping", &stopping as &dyn Fn(f64) -> Obstacle),
            ("starting", &starting),
        ] {
            let mut f = Forecast(Source::Observed { tracks: vec![] });
            for k in 0..=90 {
                let t = k as f64 / 60.0;
                f.observe(t, &[at(t)]);
                let (c, _) = f.circle_at(0, 3.0).expect("one obstacle");
                let WorldShape::Circle { center: now, .. } = at(t).shape else {
                    panic!("a disc")
                };
                // Never forecast to move up (against the wall's motion) nor
                // faster than it moves.
                let shift = c - now;
                assert!(shift.y <= 1e-9, "{name} t = {t:.3}: forecast {shift:?}");
                assert!(
                    shift.norm() <= 0.039 * 3.0 + 1e-9,
                    "{name} t = {t:.3}: {shift:?}"
                );
                if t >= 1.2 {
                    let WorldShape::Circle { center: truth, .. } = at(t + 3.0).shape else {
                        panic!("a disc")
                    };
                    assert!(
                        (c - truth).norm() < 1e-6,
                        "{name} t = {t:.3}: {c:?} vs {truth:?}"
                    );
                }
            }
        }
    }
}
