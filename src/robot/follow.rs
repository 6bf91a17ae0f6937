//! Follow-the-leader: the paper's "repeated path method". Every key node of the
//! deployed body (the joint centres and the tip) lies on the current path,
//! consecutive nodes a link length apart (chord distance); the part of the
//! body not yet deployed waits behind the base on the ray opposite d_start.
//!
//! Given a path and the tip's arc-length position on it, [`FollowTheLeader`]
//! places the nodes from the tip backwards and turns them into joint targets:
//! the feed (the first joint centre's signed distance from x_start along
//! d_start) and each revolute joint's deflection. Targets beyond a joint's
//! limits are clamped and reported: the body then leaves the path there, which
//! the simulation's measured clearance shows.

use super::SnakeModel;
use crate::geometry::{Vec2, bounding_box, cross, point_box_distance};
use crate::planner::Bezier;

/// A path sampled densely with its cumulative arc length.
#[derive(Debug, Clone, Default)]
pub struct ArcLengthPath {
    points: Vec<Vec2>,
    /// `s[i]`: arc length from the start to `points[i]`.
    s: Vec<f64>,
    /// Bounding boxes (min, max) of the segments in runs of [`RUN`]: box `j`
    /// holds `points[j RUN ..= (j + 1) RUN]`, so a nearest-point query skips
    /// runs that cannot hold a nearer point.
    boxes: Vec<(Vec2, Vec2)>,
}

/// Segments per bounding box of [`ArcLengthPath::nearest`].
const RUN: usize = 16;

/// Slack (m) on the bounds the chord walks and the nearest-point query
/// skip by: well above the rounding of arc lengths summed over a path, well
/// below any distance the callers compare.
const SKIP_SLACK: f64 = 1e-9;

/// The point of a path nearest to a query point (the first such in the
/// path's order).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nearest {
    /// The segment it lies on, from its start to its end point.
    pub segment: (Vec2, Vec2),
    /// Arc length of the nearest point.
    pub arc: f64,
    pub distance: f64,
}

/// Samples per Bezier piece: pieces are about 10 cm long at most, so at a
/// radius of curvature of 50 mm the polyline stays within 0.1 mm of the curve.
const SAMPLES_PER_PIECE: usize = 12;

impl ArcLengthPath {
    pub fn from_pieces(pieces: &[Bezier]) -> Self {
        let mut points = Vec::with_capacity(pieces.len() * SAMPLES_PER_PIECE + 1);
        for piece in pieces {
            let first = usize::from(!points.is_empty());
            for i in first..=SAMPLES_PER_PIECE {
                points.push(piece.eval(i as f64 / SAMPLES_PER_PIECE as f64));
            }
        }
        Self::from_points(points)
    }

    pub fn from_points(points: Vec<Vec2>) -> Self {
        let mut s = Vec::with_capacity(points.len());
        let mut acc = 0.0;
        for (i, p) in points.iter().enumerate() {
            if i > 0 {
                acc += (p - points[i - 1]).norm();
            }
            s.push(acc);
        }
        let boxes = (0..points.len().saturating_sub(1))
            .step_by(RUN)
            .map(|first| bounding_box(&points[first..=(first + RUN).min(points.len() - 1)]))
            .collect();
        Self { points, s, boxes }
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    pub fn length(&self) -> f64 {
        self.s.last().copied().unwrap_or(0.0)
    }

    pub fn points(&self) -> &[Vec2] {
        &self.points
    }

    /// The arc length from the start to each of [`Self::points`].
    pub fn arc_lengths(&self) -> &[f64] {
        &self.s
    }

    /// The point at arc length `s` (clamped to the path).
    pub fn at(&self, s: f64) -> Vec2 {
        let i = self.segment_at(s);
        self.interpolate(i, s)
    }

    fn segment_at(&self, s: f64) -> usize {
        let n = self.points.len();
        if n < 2 {
            return 0;
        }
        self.s.partition_point(|&x| x <= s).clamp(1, n - 1) - 1
    }

    fn interpolate(&self, i: usize, s: f64) -> Vec2 {
        if self.points.len() < 2 {
            return self.points.first().copied().unwrap_or_default();
        }
        let (a, b) = (self.points[i], self.points[i + 1]);
        let len = self.s[i + 1] - self.s[i];
        let f = if len > 0.0 {
            ((s - self.s[i]) / len).clamp(0.0, 1.0)
        } else {
            0.0
        };
        a + (b - a) * f
    }

    /// The last point before arc length `s` that is `chord` away from `from`
    /// (searching backwards), with its arc length; `None` when the path's start
    /// is reached first. `from` is the path's point at `s` (every caller's):
    /// the walk starts a chord's arc length back, since the polyline is
    /// no shorter than the straight line, no point nearer in arc length is
    /// `chord` away.
    pub fn back_chord(&self, s: f64, from: Vec2, chord: f64) -> Option<(f64, Vec2)> {
        if self.points.len() < 2 {
            return None;
        }
        let i = self.segment_at(s);
        let skip_to = self.segment_at(s - chord + SKIP_SLACK);
        let here = (s, self.interpolate(i, s));
        self.back_chord_between((i, skip_to), here, from, chord)
    }

    /// [`Self::back_chord`] with its lookups done: `i = segment_at(s)`,
    /// `skip_to = segment_at(s - chord + SKIP_SLACK)`, and `here`, the arc
    /// length `s` with `interpolate(i, s)`.
    fn back_chord_between(
        &self,
        (mut i, skip_to): (usize, usize),
        here: (f64, Vec2),
        from: Vec2,
        chord: f64,
    ) -> Option<(f64, Vec2)> {
        let mut hi = here;
        if skip_to < i {
            hi = (self.s[skip_to + 1], self.points[skip_to + 1]);
            i = skip_to;
        }
        loop {
            let lo = (self.s[i], self.points[i]);
            if (lo.1 - from).norm() >= chord {
                // The distance to `from` crosses `chord` on [hi, lo].
                let f = chord_crossing(hi.1, lo.1, from, chord);
                return Some((hi.0 + (lo.0 - hi.0) * f, hi.1 + (lo.1 - hi.1) * f));
            }
            if i == 0 {
                return None;
            }
            hi = lo;
            i -= 1;
        }
    }
}

/// [`ArcLengthPath::segment_at`] for arc lengths that never decrease from
/// call to call: the partition point walks forward from the last one
/// instead of a binary search each time, and is the same.
#[derive(Default)]
struct SegmentWalk {
    below: usize,
}

impl SegmentWalk {
    fn segment_at(&mut self, path: &ArcLengthPath, s: f64) -> usize {
        let n = path.points.len();
        while self.below < n && path.s[self.below] <= s {
            self.below += 1;
        }
        self.below.clamp(1, n.max(2) - 1) - 1
    }
}

impl ArcLengthPath {
    /// The first point after arc length `s` that is `chord` away from `from`
    /// (searching forwards), with its arc length; `None` when the path's end
    /// is reached first. `from` is the path's point at `s`, as for
    /// [`Self::back_chord`], which lets the walk start a chord's arc length on.
    pub fn forward_chord(&self, s: f64, from: Vec2, chord: f64) -> Option<(f64, Vec2)> {
        if self.points.len() < 2 {
            return None;
        }
        let i = self.segment_at(s);
        let skip_to = self.segment_at(s + chord - SKIP_SLACK);
        let here = (s, self.interpolate(i, s));
        self.forward_chord_between((i, skip_to), here, from, chord)
    }

    /// [`Self::forward_chord`] with its lookups done, as for
    /// [`Self::back_chord_between`] (`skip_to = segment_at(s + chord - SKIP_SLACK)`).
    fn forward_chord_between(
        &self,
        (mut i, skip_to): (usize, usize),
        here: (f64, Vec2),
        from: Vec2,
        chord: f64,
    ) -> Option<(f64, Vec2)> {
        let n = self.points.len();
        let mut lo = here;
        if skip_to > i {
            lo = (self.s[skip_to], self.points[skip_to]);
            i = skip_to;
        }
        loop {
            let hi = (self.s[i + 1], self.points[i + 1]);
            if (hi.1 - from).norm() >= chord {
                // The distance to `from` crosses `chord` on [lo, hi].
                let f = chord_crossing(lo.1, hi.1, from, chord);
                return Some((lo.0 + (hi.0 - lo.0) * f, lo.1 + (hi.1 - lo.1) * f));
            }
            if i + 2 >= n {
                return None;
            }
            lo = hi;
            i += 1;
        }
    }

    /// The point of the path nearest to `c`, among the segments up to the
    /// first that ends beyond arc length `reach`; `None` when they all have
    /// zero length. The answer is the full scan's (the first nearest in the
    /// path's order), found in two passes over runs of `RUN` segments: the
    /// run whose bounding box is nearest gives a bound, then only the runs
    /// whose box is within that bound are scanned.
    pub fn nearest(&self, c: Vec2, reach: f64) -> Option<Nearest> {
        if self.points.len() < 2 {
            return None;
        }
        // A NaN reach stops no scan (every `arc > reach` is false): all segments.
        let reach = if reach.is_nan() { f64::INFINITY } else { reach };
        let last = self.s[1..]
            .partition_point(|&x| x <= reach)
            .min(self.points.len() - 2);
        let runs = last / RUN + 1;
        let segments = |run: usize| run * RUN..((run + 1) * RUN).min(last + 1);
        let (closest, _) = self.boxes[..runs]
            .iter()
            .map(|&b| point_box_distance(c, b))
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |a, (i, d)| if d < a.1 { (i, d) } else { a },
            );
        let bound = self
            .nearest_among(c, segments(closest), None)
            .map_or(f64::INFINITY, |b| b.distance);
        let mut best = None;
        for (run, &b) in self.boxes[..runs].iter().enumerate() {
            if point_box_distance(c, b) <= bound + SKIP_SLACK {
                best = self.nearest_among(c, segments(run), best);
            }
        }
        best
    }

    /// The scan of [`Self::nearest`] over `segments`, from `best` so far.
    fn nearest_among(
        &self,
        c: Vec2,
        segments: std::ops::Range<usize>,
        mut best: Option<Nearest>,
    ) -> Option<Nearest> {
        for i in segments {
            let (a, b) = (self.points[i], self.points[i + 1]);
            let d = b - a;
            let len = d.norm();
            if len > 0.0 {
                let f = ((c - a).dot(&d) / (len * len)).clamp(0.0, 1.0);
                let distance = (c - (a + d * f)).norm();
                if best.is_none_or(|b: Nearest| distance < b.distance) {
                    best = Some(Nearest {
                        segment: (a, b),
                        arc: self.s[i] + f * len,
                        distance,
                    });
                }
            }
        }
        best
    }
}

/// Where on the segment from `a` (inside the circle of radius `chord` about
/// `from`) to `b` (outside it) the segment leaves the circle, as the
/// fraction f of |a + (b - a) f - from| = chord.
fn chord_crossing(a: Vec2, b: Vec2, from: Vec2, chord: f64) -> f64 {
    let d = b - a;
    let e = a - from;
    let (qa, qb, qc) = (
        d.norm_squared(),
        2.0 * d.dot(&e),
        e.norm_squared() - chord * chord,
    );
    if qa > 0.0 {
        ((-qb + (qb * qb - 4.0 * qa * qc).max(0.0).sqrt()) / (2.0 * qa)).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// A path the body cannot lie on: with its node at arc length `arc` (m,
/// negative on the feed ray behind x_start), a joint would have to deflect
/// by `deflection` (rad) beyond its `limit`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unfollowable {
    pub arc: f64,
    pub deflection: f64,
    pub limit: f64,
}

/// Spacing of the node positions the followability check tries (m): a
/// tenth of the sampled polyline's pieces, well below the 155 mm links.
const FOLLOW_STEP: f64 = 0.004;

/// Tip steps (m) at which [`FollowTheLeader::placement_jump`] places the body.
pub const PLACEMENT_STEP: f64 = 0.01;
/// The most the feed may move per unit of the tip's move before the
/// placement counts as a jump: along a path the feed follows the tip about
/// one for one (more where chords shorten round a bend).
const PLACEMENT_STRETCH: f64 = 3.0;

/// Joint targets for one body pose.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BodyTargets {
    /// Key nodes from the base joint to the tip (the paper's d1..dN+1), as placed on the path.
    pub nodes: Vec<Vec2>,
    /// Feed joint position (m).
    pub feed: f64,
    /// Revolute joint targets (rad), clamped to the limits.
    pub joints: Vec<f64>,
    /// Largest deflection the path asked of a joint before clamping (rad).
    pub largest_deflection: f64,
    /// Joints whose target was clamped.
    pub clamped: usize,
    /// The key nodes where the clamped targets put them (forward kinematics
    /// from the feed): equal to `nodes` unless a joint was clamped.
    pub realized: Vec<Vec2>,
}

/// The mapping from a path to the snake's joint targets.
#[derive(Debug, Clone)]
pub struct FollowTheLeader {
    lengths: Vec<f64>,
    limits: Vec<(f64, f64)>,
    feed_limits: (f64, f64),
    start: Vec2,
    direction: Vec2,
}

impl FollowTheLeader {
    /// For `robot` with its base at `start`, feeding along `direction` (unit).
    pub fn new(robot: &SnakeModel, start: Vec2, direction: Vec2) -> Self {
        Self {
            lengths: robot.links.iter().map(|l| l.length).collect(),
            limits: robot.joints.iter().map(|j| (j.lower, j.upper)).collect(),
            feed_limits: (robot.feed.lower, robot.feed.upper),
            start,
            direction,
        }
    }

    /// Nodes and joint targets with the tip at arc length `s_tip` of `path`.
    pub fn targets(&self, path: &ArcLengthPath, s_tip: f64) -> BodyTargets {
        let n = self.lengths.len();
        let mut nodes = vec![Vec2::zeros(); n + 1];
        let s_tip = s_tip.clamp(0.0, path.length());
        let mut at = (
            s_tip,
            if path.is_empty() {
                self.start
            } else {
                path.at(s_tip)
            },
        );
        nodes[n] = at.1;
        let mut on_path = !path.is_empty();
        for k in (0..n).rev() {
            let chord = self.lengths[k];
            let from = nodes[k + 1];
            let next = if on_path {
                path.back_chord(at.0, from, chord)
            } else {
                None
            };
            nodes[k] = match next {
                Some((s, p)) => {
                    at = (s, p);
                    p
                }
                None => {
                    on_path = false;
                    self.behind_start(from, chord)
                }
            };
        }
        let mut joints = Vec::with_capacity(n);
        let mut largest: f64 = 0.0;
        let mut clamped = 0;
        let mut heading = self.direction;
        for k in 0..n {
            let link = nodes[k + 1] - nodes[k];
            let link = if link.norm() > 0.0 {
                link.normalize()
            } else {
                heading
            };
            let angle = cross(heading, link).atan2(heading.dot(&link));
            largest = largest.max(angle.abs());
            let (lo, hi) = self.limits[k];
            let target = angle.clamp(lo, hi);
            clamped += usize::from(target != angle);
            joints.push(target);
            heading = link;
        }
        let feed = (nodes[0] - self.start)
            .dot(&self.direction)
            .clamp(self.feed_limits.0, self.feed_limits.1);
        let realized = self.realize(feed, &joints);
        BodyTargets {
            nodes,
            feed,
            joints,
            largest_deflection: largest,
            clamped,
            realized,
        }
    }

    /// The key nodes for the feed position `feed` and the joint angles
    /// `joints` (forward kinematics from the base).
    pub fn realize(&self, feed: f64, joints: &[f64]) -> Vec<Vec2> {
        let mut realized = Vec::with_capacity(joints.len() + 1);
        let mut p = self.start + self.direction * feed;
        let mut angle = self.direction.y.atan2(self.direction.x);
        realized.push(p);
        for (q, l) in joints.iter().zip(&self.lengths) {
            angle += q;
            p += Vec2::new(angle.cos(), angle.sin()) * *l;
            realized.push(p);
        }
        realized
    }

    /// Where, moving the tip along `path` in steps of [`PLACEMENT_STEP`],
    /// the body's placement would jump: the tip's arc length and the feed's
    /// change there (m), when the feed moves by more than
    /// [`PLACEMENT_STRETCH`] times the tip's step. A node is placed a chord
    /// behind the next at the first point back along the path that far
    /// away; where the path bends back within a link length, that point
    /// can leap to a farther stretch of the path as the tip moves on, and
    /// the whole body behind it with it (stress_l_shapes_2_43 with
    /// anticipation: the feed's target moved 77 mm as the tip retreated
    /// 2.5 mm, and the tip swung to 5.2 mm from an obstacle).
    pub fn placement_jump(&self, path: &ArcLengthPath) -> Option<(f64, f64)> {
        let steps = (path.length() / PLACEMENT_STEP).ceil() as usize;
        let mut last: Option<f64> = None;
        for i in 0..=steps {
            let s = (i as f64 * PLACEMENT_STEP).min(path.length());
            let feed = self.targets(path, s).feed;
            if let Some(before) = last {
                let moved = (feed - before).abs();
                if moved > PLACEMENT_STRETCH * PLACEMENT_STEP {
                    return Some((s, moved));
                }
            }
            last = Some(feed);
        }
        None
    }

    /// Whether the body can lie on `path` with its tip anywhere along it and
    /// every joint within its limits (follow-the-leader never clamps).
    ///
    /// A joint's deflection depends only on where its node is: it is the
    /// angle between the chord back to the previous node (on the path or on
    /// the feed ray) and the chord ahead to the next. So every node position
    /// from the feed ray up to a link before the end is tried, every
    /// 4 mm (`FOLLOW_STEP`), for each distinct pair of link lengths meeting at a
    /// joint, against the tightest limit of the joints where that pair meets.
    pub fn followable(&self, path: &ArcLengthPath) -> Result<(), Unfollowable> {
        if path.is_empty() {
            return Ok(());
        }
        let mut pairs: Vec<(f64, f64, f64)> = Vec::new();
        for (k, &(lo, hi)) in self.limits.iter().enumerate() {
            let behind = self.lengths[k.saturating_sub(1)];
            let ahead = self.lengths[k];
            let limit = (-lo).min(hi);
            match pairs.iter_mut().find(|p| p.0 == behind && p.1 == ahead) {
                Some(p) => p.2 = p.2.min(limit),
                None => pairs.push((behind, ahead, limit)),
            }
        }
        for (behind, ahead, limit) in pairs {
            // The feed ray in front of the path, long enough for both chords.
            let lead = behind + ahead;
            let mut points = Vec::with_capacity(path.points().len() + 1);
            points.push(self.start - self.direction * lead);
            points.extend_from_slice(path.points());
            let extended = ArcLengthPath::from_points(points);
            // Below this, |cross| / dot is surely within the limit's tangent
            // and the deflection's atan2 is skipped; the slack is far above
            // the rounding of tan and atan2, so the verdict is atan2's.
            let within = if limit < std::f64::consts::FRAC_PI_2 {
                limit.tan() * (1.0 - 1e-9)
            } else {
                f64::INFINITY
            };
            // The node, the chord ahead and the chord behind all move
            // forward with u: their segments are walked to, not searched.
            let (mut at_node, mut at_ahead, mut at_behind) = (
                SegmentWalk::default(),
                SegmentWalk::default(),
                SegmentWalk::default(),
            );
            let mut u = lead - ahead;
            while u <= extended.length() {
                let i = at_node.segment_at(&extended, u);
                let node = extended.interpolate(i, u);
                let skip_ahead = at_ahead.segment_at(&extended, u + ahead - SKIP_SLACK);
                // The chords start from the node itself, found once.
                let Some((_, next)) =
                    extended.forward_chord_between((i, skip_ahead), (u, node), node, ahead)
                else {
                    break;
                };
                let skip_behind = at_behind.segment_at(&extended, u - behind + SKIP_SLACK);
                let back = extended
                    .back_chord_between((i, skip_behind), (u, node), node, behind)
                    .map_or(self.direction, |(_, p)| node - p);
                let fore = next - node;
                let (c, d) = (cross(back, fore), back.dot(&fore));
                if !(d > 0.0 && c.abs() < d * within) {
                    let deflection = c.atan2(d).abs();
                    if deflection > limit {
                        return Err(Unfollowable {
                            arc: u - lead,
                            deflection,
                            limit,
                        });
                    }
                }
                u += FOLLOW_STEP;
            }
        }
        Ok(())
    }

    /// The stretch of the feed ray behind x_start that a body of `length`
    /// can occupy: from x_start - d length to x_start.
    pub fn feed_ray(&self, length: f64) -> (Vec2, Vec2) {
        (self.start - self.direction * length, self.start)
    }

    /// The point on the ray behind x_start (x_start - d sigma, sigma >= 0) at distance `chord` from `from`.
    fn behind_start(&self, from: Vec2, chord: f64) -> Vec2 {
        let e = self.start - from;
        let b = -2.0 * e.dot(&self.direction);
        let c = e.norm_squared() - chord * chord;
        let sigma = ((-b + (b * b - 4.0 * c).max(0.0).sqrt()) / 2.0).max(0.0);
        self.start - self.direction * sigma
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arc(radius: f64, turn: f64) -> ArcLengthPath {
        let pts = (0..=2000)
            .map(|i| {
                let a = turn * i as f64 / 2000.0;
                Vec2::new(radius * a.sin(), radius * (1.0 - a.cos()))
            })
            .collect();
        ArcLengthPath::from_points(pts)
    }

    fn robot(links: usize, length: f64, limit: f64) -> SnakeModel {
        use super::super::{JointModel, LinkModel};
        SnakeModel {
            name: "test".into(),
            path: "test.urdf".into(),
            feed: JointModel {
                name: "feed".into(),
                lower: -10.0,
                upper: 10.0,
                effort: 1.0,
                velocity: 1.0,
            },
            links: (0..links)
                .map(|i| LinkModel {
                    name: format!("l{i}"),
                    length,
                    radius: 0.02,
                    mass: 0.1,
                })
                .collect(),
            joints: (0..links)
                .map(|i| JointModel {
                    name: format!("j{i}"),
                    lower: -limit,
                    upper: limit,
                    effort: 1.0,
                    velocity: 1.0,
                })
                .collect(),
        }
    }

    /// A random walk of `n` steps up to 40 mm (some of zero length), from
    /// the seed's digits: polylines with kinks, folds and repeated points.
    fn wiggle(seed: u64, n: usize) -> ArcLengthPath {
        let mut x = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let mut next = move || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut p = Vec2::zeros();
        let mut heading: f64 = 0.0;
        let mut pts = vec![p];
        for _ in 0..n {
            heading += (next() - 0.5) * 2.0;
            let step = if next() < 0.05 { 0.0 } else { 0.04 * next() };
            p += Vec2::new(heading.cos(), heading.sin()) * step;
            pts.push(p);
        }
        ArcLengthPath::from_points(pts)
    }

    /// The walks the chord searches skip: every point from `s` on.
    fn back_chord_by_every_point(
        path: &ArcLengthPath,
        s: f64,
        from: Vec2,
        chord: f64,
    ) -> Option<(f64, Vec2)> {
        let mut i = path.segment_at(s);
        let mut hi = (s, path.interpolate(i, s));
        loop {
            let lo = (path.s[i], path.points[i]);
            if (lo.1 - from).norm() >= chord {
                let f = chord_crossing(hi.1, lo.1, from, chord);
                return Some((hi.0 + (lo.0 - hi.0) * f, hi.1 + (lo.1 - hi.1) * f));
            }
            if i == 0 {
                return None;
            }
            hi = lo;
            i -= 1;
        }
    }

    fn forward_chord_by_every_point(
        path: &ArcLengthPath,
        s: f64,
        from: Vec2,
        chord: f64,
    ) -> Option<(f64, Vec2)> {
        let n = path.points.len();
        let mut i = path.segment_at(s);
        let mut lo = (s, path.interpolate(i, s));
        loop {
            let hi = (path.s[i + 1], path.points[i + 1]);
            if (hi.1 - from).norm() >= chord {
                let f = chord_crossing(lo.1, hi.1, from, chord);
                return Some((lo.0 + (hi.0 - lo.0) * f, lo.1 + (hi.1 - lo.1) * f));
            }
            if i + 2 >= n {
                return None;
            }
            lo = hi;
            i += 1;
        }
    }

    /// The nearest point by a scan of every segment up to `reach`.
    fn nearest_by_every_segment(path: &ArcLengthPath, c: Vec2, reach: f64) -> Option<Nearest> {
        let mut best = None;
        for i in 0..path.points.len().saturating_sub(1) {
            best = path.nearest_among(c, i..i + 1, best);
            if path.s[i + 1] > reach {
                break;
            }
        }
        best
    }

    #[test]
    fn the_chord_searches_and_the_nearest_point_agree_with_the_full_walks() {
        for seed in 0..200 {
            let path = wiggle(seed, 20 + (seed as usize * 7) % 300);
            let length = path.length();
            for k in 0..=20 {
                let s = length * k as f64 / 20.0;
                let from = path.at(s);
                for chord in [0.0, 0.01, 0.155, 0.6] {
                    assert_eq!(
                        path.back_chord(s, from, chord),
                        back_chord_by_every_point(&path, s, from, chord),
                        "back_chord, seed {seed}, s {s}, chord {chord}"
                    );
                    assert_eq!(
                        path.forward_chord(s, from, chord),
                        forward_chord_by_every_point(&path, s, from, chord),
                        "forward_chord, seed {seed}, s {s}, chord {chord}"
                    );
                }
                let c = from + Vec2::new(0.3 * (k as f64 - 10.0) / 10.0, 0.05 * seed as f64 % 0.4);
                for reach in [0.0, 0.5 * length, f64::INFINITY, f64::NAN, -1.0] {
                    assert_eq!(
                        path.nearest(c, reach),
                        nearest_by_every_segment(&path, c, reach),
                        "nearest, seed {seed}, point {c:?}, reach {reach}"
                    );
                }
            }
        }
    }

    /// Along an arc the body's placement moves with the tip; round a bend
    /// back tighter than a link, the node a chord behind leaps across it.
    #[test]
    fn the_placement_leaps_only_where_the_path_bends_back_within_a_link() {
        let snake = robot(10, 0.155, 3.0);
        let f = FollowTheLeader::new(&snake, Vec2::zeros(), Vec2::new(1.0, 0.0));
        assert_eq!(f.placement_jump(&arc(1.0, 1.5)), None);
        // 0.5 m out, a U-turn of 30 mm radius, 0.5 m back.
        let mut pts: Vec<Vec2> = (0..=500).map(|i| Vec2::new(i as f64 * 1e-3, 0.0)).collect();
        pts.extend((1..=100).map(|i| {
            let a = std::f64::consts::PI * i as f64 / 100.0;
            Vec2::new(0.5 + 0.03 * a.sin(), 0.03 * (1.0 - a.cos()))
        }));
        pts.extend((1..=500).map(|i| Vec2::new(0.5 - i as f64 * 1e-3, 0.06)));
        let hairpin = ArcLengthPath::from_points(pts);
        let (at, moved) = f.placement_jump(&hairpin).expect("a leap round the U-turn");
        assert!(at > 0.5 && moved > 3.0 * PLACEMENT_STEP, "{at} {moved}");
    }

    #[test]
    fn nodes_on_an_arc_are_a_chord_apart_and_deflect_evenly() {
        let (r, l) = (0.5, 0.05);
        let path = arc(r, 1.5);
        let snake = robot(10, l, 1.0);
        let f = FollowTheLeader::new(&snake, Vec2::zeros(), Vec2::new(1.0, 0.0));
        let t = f.targets(&path, path.length());
        for w in t.nodes.windows(2) {
            assert!(((w[1] - w[0]).norm() - l).abs() < 1e-9);
        }
        for p in &t.nodes {
            assert!(
                ((p - Vec2::new(0.0, r)).norm() - r).abs() < 1e-6,
                "node off the arc"
            );
        }
        // With the base on the feed ray, forward kinematics reproduces the nodes.
        let back = f.targets(&path, 0.4);
        assert!(back.feed < 0.0);
        for (a, b) in back.nodes.iter().zip(&back.realized) {
            assert!(
                (a - b).norm() < 1e-9,
                "forward kinematics reproduces the nodes"
            );
        }
        // Between chords on a circle of radius r the deflection is 2 asin(l / 2r).
        let expected = 2.0 * (l / (2.0 * r)).asin();
        for q in &t.joints[1..] {
            assert!((q - expected).abs() < 1e-5, "{q} vs {expected}");
        }
        assert_eq!(t.clamped, 0);
    }

    #[test]
    fn undeployed_links_wait_behind_the_base() {
        let path = arc(0.5, 1.0);
        let snake = robot(10, 0.05, 1.0);
        let f = FollowTheLeader::new(&snake, Vec2::zeros(), Vec2::new(1.0, 0.0));
        let t = f.targets(&path, 0.12);
        assert!(t.feed < 0.0, "the first joint is behind x_start");
        let behind = t.nodes.iter().filter(|p| p.x < -1e-12).count();
        assert!(behind >= 7);
        for p in t.nodes.iter().filter(|p| p.x < -1e-12) {
            assert!(p.y.abs() < 1e-12, "waiting nodes lie on the ray");
        }
        assert!((t.feed - t.nodes[0].x).abs() < 1e-12);
    }

    #[test]
    fn an_arc_is_followable_exactly_when_its_chord_deflection_is_within_the_limit() {
        // On a circle of radius r, chords of l deflect by 2 asin(l / 2r).
        let (r, l): (f64, f64) = (0.2, 0.155);
        let deflection = 2.0 * (l / (2.0 * r)).asin();
        let path = arc(r, 2.0);
        for (limit, followable) in [(deflection + 0.01, true), (deflection - 0.01, false)] {
            let snake = robot(12, l, limit);
            let f = FollowTheLeader::new(&snake, Vec2::zeros(), Vec2::new(1.0, 0.0));
            let check = f.followable(&path);
            assert_eq!(check.is_ok(), followable, "limit {limit}: {check:?}");
            if let Err(u) = check {
                assert!((u.deflection - deflection).abs() < 0.01, "{u:?}");
                assert!(u.arc > 0.0 && u.arc < path.length(), "{u:?}");
            }
            // And the targets agree: the tip at the end of the arc clamps exactly when refused.
            let t = f.targets(&path, path.length());
            assert_eq!(t.clamped == 0, followable);
        }
    }

    /// The followability sweep as it was written first: every node found by
    /// binary searches, every deflection by atan2.
    fn followable_by_searches(
        f: &FollowTheLeader,
        path: &ArcLengthPath,
    ) -> Result<(), Unfollowable> {
        let (behind, ahead) = (f.lengths[0], f.lengths[0]);
        let limit = f
            .limits
            .iter()
            .map(|&(lo, hi)| (-lo).min(hi))
            .fold(f64::INFINITY, f64::min);
        let lead = behind + ahead;
        let mut points = vec![f.start - f.direction * lead];
        points.extend_from_slice(path.points());
        let extended = ArcLengthPath::from_points(points);
        let mut u = lead - ahead;
        while u <= extended.length() {
            let node = extended.at(u);
            let Some((_, next)) = extended.forward_chord(u, node, ahead) else {
                break;
            };
            let back = extended
                .back_chord(u, node, behind)
                .map_or(f.direction, |(_, p)| node - p);
            let fore = next - node;
            let deflection = cross(back, fore).atan2(back.dot(&fore)).abs();
            if deflection > limit {
                return Err(Unfollowable {
                    arc: u - lead,
                    deflection,
                    limit,
                });
            }
            u += FOLLOW_STEP;
        }
        Ok(())
    }

    #[test]
    fn the_walked_sweep_is_the_searched_one() {
        let mut refused = 0;
        for seed in 0..120 {
            let wiggly = wiggle(seed, 40 + (seed as usize * 13) % 200);
            let smooth = arc(0.15 + 0.01 * (seed % 30) as f64, 1.0 + 0.02 * seed as f64);
            for path in [&wiggly, &smooth] {
                for limit in [0.3, 0.7, 1.2, 1.6, 2.5, 3.2] {
                    let snake = robot(8, 0.05 + 0.001 * seed as f64, limit);
                    let f = FollowTheLeader::new(&snake, Vec2::zeros(), Vec2::new(1.0, 0.0));
                    let walked = f.followable(path);
                    assert_eq!(
                        walked,
                        followable_by_searches(&f, path),
                        "seed {seed}, limit {limit}"
                    );
                    refused += usize::from(walked.is_err());
                }
            }
        }
        // Both verdicts are exercised, the refusals at their arcs.
        assert!(refused > 200 && refused < 1300, "{refused} refused of 1440");
    }

    #[test]
    fn a_kink_between_two_straight_legs_is_refused_where_it_is() {
        // Two legs meeting at 100 degrees, 0.5 m from x_start.
        let turn = 100f64.to_radians();
        let corner = Vec2::new(0.5, 0.0);
        let pts: Vec<Vec2> = (0..=100)
            .map(|i| Vec2::new(0.5 * i as f64 / 100.0, 0.0))
            .chain(
                (1..=100)
                    .map(|i| corner + Vec2::new(turn.cos(), turn.sin()) * (0.5 * i as f64 / 100.0)),
            )
            .collect();
        let path = ArcLengthPath::from_points(pts);
        let snake = robot(12, 0.155, 90f64.to_radians());
        let f = FollowTheLeader::new(&snake, Vec2::zeros(), Vec2::new(1.0, 0.0));
        let u = f.followable(&path).expect_err("a 100-degree kink");
        // The first node position refused is where the chords across the corner pass 90 degrees:
        // just before it (at the corner itself they deflect by the full 100).
        assert!(u.arc > 0.5 - 0.155 && u.arc <= 0.5, "{u:?}");
        assert!(
            u.deflection > u.limit && u.deflection <= turn + 1e-9,
            "{u:?}"
        );
        // The straight start is fine: the feed ray and the path's first leg line up.
        let straight = ArcLengthPath::from_points(vec![Vec2::zeros(), Vec2::new(1.0, 0.0)]);
        assert_eq!(f.followable(&straight), Ok(()));
    }

    #[test]
    fn deflections_beyond_the_limit_are_clamped_and_reported() {
        let path = arc(0.04, 3.0);
        let snake = robot(6, 0.05, 0.5);
        let f = FollowTheLeader::new(&snake, Vec2::zeros(), Vec2::new(1.0, 0.0));
        let t = f.targets(&path, path.length());
        assert!(t.clamped > 0);
        assert!(t.largest_deflection > 0.5);
        assert!(t.joints.iter().all(|q| q.abs() <= 0.5 + 1e-12));
    }
}
