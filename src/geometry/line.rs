//! The start-end line's frame and the exact part of it near a shape.
//!
//! The paper's Section 3.1 puts the x-axis from x_start to x_end and y
//! perpendicular to it. [`LineFrame`] is that frame: `u` along the line from
//! x_start, `w` to its left.

use super::{Vec2, WorldShape, cross};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineFrame {
    pub origin: Vec2,
    /// Unit vector from x_start towards x_end.
    pub axis: Vec2,
    /// Unit normal, `axis` turned +90 degrees.
    pub normal: Vec2,
    pub length: f64,
}

impl LineFrame {
    /// The frame of the segment `start`-`end`; `None` when they coincide.
    pub fn new(start: Vec2, end: Vec2) -> Option<Self> {
        let d = end - start;
        let length = d.norm();
        if length.is_nan() || length <= 0.0 {
            return None;
        }
        let axis = d / length;
        Some(Self {
            origin: start,
            axis,
            normal: Vec2::new(-axis.y, axis.x),
            length,
        })
    }

    /// World point to (u, w).
    #[inline]
    pub fn to_line(&self, p: Vec2) -> Vec2 {
        let d = p - self.origin;
        Vec2::new(d.dot(&self.axis), d.dot(&self.normal))
    }

    /// (u, w) to world point.
    #[inline]
    pub fn to_world(&self, q: Vec2) -> Vec2 {
        self.origin + self.axis * q.x + self.normal * q.y
    }

    #[inline]
    pub fn point_at(&self, u: f64) -> Vec2 {
        self.origin + self.axis * u
    }

    /// Signed distance of `p` from the line (> 0 on the left of start -> end).
    #[inline]
    pub fn side_of(&self, p: Vec2) -> f64 {
        cross(self.axis, p - self.origin)
    }

    /// The interval `[u_left, u_right]` of the segment (u in `[0, length]`) whose points
    /// are within `margin` of `shape`: Algorithm 2's x_left and x_right, exact.
    ///
    /// For a non-convex shape the near set may be several intervals; like the
    /// paper's two scans this returns the first entry and the last exit.
    pub fn near_interval(&self, shape: &WorldShape, margin: f64) -> Option<(f64, f64)> {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        let mut take = |iv: Option<(f64, f64)>| {
            if let Some((a, b)) = iv {
                let (a, b) = (a.max(0.0), b.min(self.length));
                if a <= b {
                    lo = lo.min(a);
                    hi = hi.max(b);
                }
            }
        };
        match shape {
            WorldShape::Circle { center, radius } => {
                take(self.disc_interval(*center, radius + margin))
            }
            WorldShape::Polygon { vertices, .. } => {
                if self.out_of_reach(vertices, margin) {
                    return None;
                }
                let n = vertices.len();
                for i in 0..n {
                    take(self.capsule_interval(vertices[i], vertices[(i + 1) % n], margin));
                }
                // An end point inside the polygon but farther than the margin from every edge.
                for u in [0.0, self.length] {
                    if shape.contains(self.point_at(u)) {
                        take(Some((u, u)));
                    }
                }
            }
        }
        (lo <= hi).then_some((lo, hi))
    }

    /// True when the hull of `vertices`, and so the polygon, lies wholly
    /// farther than `margin` to one side of the line or beyond an end of the
    /// segment: then no point of the segment is within `margin` of it. One
    /// projection per vertex, against three intervals per edge.
    fn out_of_reach(&self, vertices: &[Vec2], margin: f64) -> bool {
        let (mut lo, mut hi) = (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY));
        for v in vertices {
            let q = self.to_line(*v);
            lo = lo.inf(&q);
            hi = hi.sup(&q);
        }
        lo.y > margin || hi.y < -margin || lo.x > self.length + margin || hi.x < -margin
    }

    /// Line parameters inside the disc `(c, r)`.
    fn disc_interval(&self, c: Vec2, r: f64) -> Option<(f64, f64)> {
        let q = self.to_line(c);
        let h2 = r * r - q.y * q.y;
        (h2 >= 0.0).then(|| (q.x - h2.sqrt(), q.x + h2.sqrt()))
    }

    /// Line parameters within `r` of the segment `ab` (the capsule is convex, so one interval).
    fn capsule_interval(&self, a: Vec2, b: Vec2, r: f64) -> Option<(f64, f64)> {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for iv in [
            self.disc_interval(a, r),
            self.disc_interval(b, r),
            self.slab_interval(a, b, r),
        ]
        .into_iter()
        .flatten()
        {
            lo = lo.min(iv.0);
            hi = hi.max(iv.1);
        }
        (lo <= hi).then_some((lo, hi))
    }

    /// Line parameters inside the rectangle of half-width `r` around segment `ab`.
    fn slab_interval(&self, a: Vec2, b: Vec2, r: f64) -> Option<(f64, f64)> {
        let d = b - a;
        let len = d.norm();
        if len == 0.0 {
            return None;
        }
        let e = d / len;
        let n = Vec2::new(-e.y, e.x);
        // Constraints on the line point p(u) = origin + axis u:
        // 0 <= (p - a).e <= len and |(p - a).n| <= r.
        let mut lo = f64::NEG_INFINITY;
        let mut hi = f64::INFINITY;
        let o = self.origin - a;
        for (dir, off, min, max) in [(e, o.dot(&e), 0.0, len), (n, o.dot(&n), -r, r)] {
            let s = self.axis.dot(&dir);
            if s.abs() < 1e-300 {
                if off < min || off > max {
                    return None;
                }
            } else {
                let (t0, t1) = ((min - off) / s, (max - off) / s);
                lo = lo.max(t0.min(t1));
                hi = hi.min(t0.max(t1));
            }
        }
        (lo <= hi).then_some((lo, hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Pose2, Shape, point_shape_distance};

    #[test]
    fn near_interval_of_a_star_tip_touching_the_line() {
        let line = LineFrame::new(Vec2::zeros(), Vec2::new(2000.0, 0.0)).unwrap();
        let star =
            Shape::star(5, 150.0, 57.295).placed(&Pose2::new(Vec2::new(1250.0, -150.0), 0.0));
        let (a, b) = line.near_interval(&star, 35.0).unwrap();
        // The tip sits on the line: the interval is symmetric about it and its ends are at the margin.
        assert!(((a + b) / 2.0 - 1250.0).abs() < 1e-6);
        for u in [a, b] {
            assert!((point_shape_distance(line.point_at(u), &star) - 35.0).abs() < 1e-6);
        }
    }

    #[test]
    fn far_shape_has_no_interval() {
        let line = LineFrame::new(Vec2::zeros(), Vec2::new(10.0, 0.0)).unwrap();
        let c = WorldShape::Circle {
            center: Vec2::new(5.0, 3.0),
            radius: 1.0,
        };
        assert!(line.near_interval(&c, 1.5).is_none());
        let (a, b) = line.near_interval(&c, 2.5).unwrap();
        assert!((a - (5.0 - (3.5f64.powi(2) - 9.0).sqrt())).abs() < 1e-12);
        assert!((b - a - 2.0 * (3.5f64.powi(2) - 9.0).sqrt()).abs() < 1e-12);
    }
}
