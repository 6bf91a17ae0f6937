//! The body's placements along the motions the controller's forecasts
//! try, remembered from tick to tick.
//!
//! A forecast ([`crate::sim::controller`]'s `foresee`) moves the tip along
//! a path (deploy or hold for a replan period, then retreat at full speed)
//! and measures the body against the predicted obstacles every 20 ms. The
//! placements (follow-the-leader targets, slowed to the joints' speed
//! limits) depend only on the path, the start and the motion, not on the
//! obstacles; they were three fifths of a forecast's time. While the body
//! holds on an unchanged path, the verdict forecasts the same motion tick
//! after tick against newly predicted obstacles: in five_obstacles
//! replanning every step, 2625 of the 4633 forecasts that placed a body
//! repeated the motion of the forecast just before. The last motion's
//! placements are kept here, as far as a forecast has needed them, and
//! extended on demand, so a forecast gets exactly the placements it would
//! have computed. Keeping four motions hit no more often, and the
//! look-ahead measured slower with them (by about a fifth; the cause was
//! not isolated; more memory held between ticks is the likely one).

use crate::geometry::{Vec2, bounding_box};
use crate::robot::{ArcLengthPath, BodyTargets};

/// Motions remembered (the most recent first): see the module doc.
const REMEMBERED: usize = 1;

/// A motion: the tip from arc length `s0` along `path` at `speed` for
/// `first` seconds, then the retreat. Compared bit for bit.
struct Motion {
    points: Vec<Vec2>,
    s0: u64,
    speed: u64,
    first: u64,
}

impl Motion {
    fn is(&self, path: &ArcLengthPath, s0: f64, (speed, first): (f64, f64)) -> bool {
        self.s0 == s0.to_bits()
            && self.speed == speed.to_bits()
            && self.first == first.to_bits()
            && self.points.as_slice() == path.points()
    }
}

/// One placement of the body: its targets and their bounding box.
pub struct Body {
    pub targets: BodyTargets,
    pub bounds: (Vec2, Vec2),
}

impl Body {
    pub fn new(targets: BodyTargets) -> Self {
        let bounds = bounding_box(&targets.realized);
        Self { targets, bounds }
    }
}

/// The placements of one motion, step by step from its start.
#[derive(Default)]
pub struct Sequence {
    /// Per forecast step: the tip's arc length and which of `bodies`.
    steps: Vec<(f64, usize)>,
    /// The distinct placements (a body at rest is placed once).
    bodies: Vec<Body>,
    /// Per step, how far (m) its key nodes' move turned from the move
    /// before ([`Sequence::whip`]), worked out once as the step is placed.
    turns: Vec<f64>,
}

impl Sequence {
    /// Steps placed so far.
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// The tip's arc length and the body at step `k` (< `len`).
    pub fn step(&self, k: usize) -> (f64, &Body) {
        let (s, b) = self.steps[k];
        (s, &self.bodies[b])
    }

    /// How sharply the body turns at step `k` (m/s): the largest change of
    /// a key node's velocity from the step before `k` to the step into it,
    /// over steps `dt` apart; 0 where the tip starts, stops or is retracted
    /// in them (a start or a stop is no bend).
    pub fn whip(&self, k: usize, dt: f64) -> f64 {
        self.turns[k] / dt
    }

    /// The largest change (m) of a key node's move into the last step from
    /// its move into the step before; 0 as for [`Sequence::whip`].
    fn last_turn(&self) -> f64 {
        let Some(from) = self.steps.len().checked_sub(3) else {
            return 0.0;
        };
        let (a, b, c) = (self.steps[from], self.steps[from + 1], self.steps[from + 2]);
        let moving = a.0 != b.0 && b.0 != c.0 && a.0 > 0.0 && c.0 > 0.0;
        if !moving {
            return 0.0;
        }
        let nodes = |step: (f64, usize)| &self.bodies[step.1].targets.realized;
        let (a, b, c) = (nodes(a), nodes(b), nodes(c));
        a.iter()
            .zip(b)
            .zip(c)
            .map(|((a, b), c)| ((c - b) - (b - a)).norm())
            .fold(0.0, f64::max)
    }

    /// The last step's tip and body; `None` before the first.
    pub fn last(&self) -> Option<(f64, &Body)> {
        self.len().checked_sub(1).map(|k| self.step(k))
    }

    /// Place the next step: the tip at `s`, the body `moved` there, or the
    /// last body again when `moved` is `None` (at rest).
    pub fn push(&mut self, s: f64, moved: Option<BodyTargets>) {
        if let Some(targets) = moved {
            self.bodies.push(Body::new(targets));
        }
        self.steps.push((s, self.bodies.len().saturating_sub(1)));
        let turn = self.last_turn();
        self.turns.push(turn);
    }
}

/// The last [`REMEMBERED`] motions' placements.
#[derive(Default)]
pub struct Placements {
    motions: Vec<(Motion, Sequence)>,
}

impl Placements {
    /// The placements remembered for the motion, made the most recent; an
    /// empty sequence for a motion not remembered.
    pub fn of(&mut self, path: &ArcLengthPath, s0: f64, motion: (f64, f64)) -> &mut Sequence {
        match self
            .motions
            .iter()
            .position(|(m, _)| m.is(path, s0, motion))
        {
            Some(i) => self.motions[..=i].rotate_right(1),
            None => {
                if self.motions.len() == REMEMBERED {
                    self.motions.pop();
                }
                let m = Motion {
                    points: path.points().to_vec(),
                    s0: s0.to_bits(),
                    speed: motion.0.to_bits(),
                    first: motion.1.to_bits(),
                };
                self.motions.insert(0, (m, Sequence::default()));
            }
        }
        &mut self.motions[0].1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A one-node body at `p` with the tip at arc length `s`.
    fn at(sequence: &mut Sequence, s: f64, p: Option<Vec2>) {
        let moved = p.map(|p| BodyTargets {
            nodes: vec![p],
            feed: 0.0,
            joints: Vec::new(),
            largest_deflection: 0.0,
            clamped: 0,
            realized: vec![p],
        });
        sequence.push(s, moved);
    }

    #[test]
    fn a_turn_whips_and_a_straight_move_a_start_or_a_stop_does_not() {
        let dt = 0.02;
        let step = 0.6 * dt;
        let mut q = Sequence::default();
        // At rest, then straight along x, then a right-angle turn, then a stop.
        at(&mut q, 1.0, Some(Vec2::new(0.0, 0.0)));
        at(&mut q, 1.0, None);
        at(&mut q, 1.0 - step, Some(Vec2::new(step, 0.0)));
        at(&mut q, 1.0 - 2.0 * step, Some(Vec2::new(2.0 * step, 0.0)));
        at(&mut q, 1.0 - 3.0 * step, Some(Vec2::new(3.0 * step, 0.0)));
        at(&mut q, 1.0 - 4.0 * step, Some(Vec2::new(3.0 * step, step)));
        at(&mut q, 1.0 - 4.0 * step, None);
        let whips: Vec<f64> = (0..q.len()).map(|k| q.whip(k, dt)).collect();
        // Steps 0-1 have no two moves before them, 2 starts from rest, 6 stops.
        for k in [0, 1, 2, 3, 4, 6] {
            assert!(whips[k].abs() < 1e-12, "step {k}: {}", whips[k]);
        }
        // From (0.6, 0) to (0, 0.6) m/s: a turn of 0.6 * sqrt(2).
        assert!((whips[5] - 0.6 * 2f64.sqrt()).abs() < 1e-9, "{}", whips[5]);
    }
}
