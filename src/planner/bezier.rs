//! Bezier curves: the paper's Section 3.6 (Step 6).
//!
//! * de Casteljau's repeated interpolation, Eqs. 11-15: [`Bezier::eval`].
//! * The Bernstein matrix form p(kappa) = P K1(1-kappa) K2(kappa) H^T, Eqs. 16-21,
//!   and its first and second derivatives, Eqs. 22-25, with the basis
//!   precomputed for a fixed set of sample parameters: [`BernsteinBasis`].
//! * Radius of curvature, Eq. 26: [`radius_of_curvature`].
//!
//! The paper writes the curve parameter as kappa and the scale coefficient as
//! k; here the curve parameter is `s` (in [0, 1]) to keep both apart. Its
//! Eq. 16 indexes P from 1 and calls n+1 points a curve of order n; so do we
//! ("order" = degree).

use crate::geometry::Vec2;

/// A planar Bezier curve of degree `points.len() - 1`.
#[derive(Debug, Clone, PartialEq)]
pub struct Bezier {
    pub points: Vec<Vec2>,
}

impl Bezier {
    pub fn new(points: Vec<Vec2>) -> Self {
        debug_assert!(!points.is_empty());
        Self { points }
    }

    pub fn degree(&self) -> usize {
        self.points.len() - 1
    }

    /// p(s) by de Casteljau (Eq. 14: P_i^j = (1-s) P_i^{j-1} + s P_{i+1}^{j-1}).
    pub fn eval(&self, s: f64) -> Vec2 {
        let mut work: [Vec2; 16] = [Vec2::zeros(); 16];
        let n = self.points.len();
        if n > work.len() {
            return self.split(s).0.points[n - 1];
        }
        work[..n].copy_from_slice(&self.points);
        for j in 1..n {
            for i in 0..n - j {
                work[i] = work[i] * (1.0 - s) + work[i + 1] * s;
            }
        }
        work[0]
    }

    /// The two halves at `s`, each a Bezier curve of the same degree (the
    /// triangle of de Casteljau points gives both control polygons).
    pub fn split(&self, s: f64) -> (Bezier, Bezier) {
        let n = self.points.len();
        let mut work = self.points.clone();
        let mut left = Vec::with_capacity(n);
        let mut right = Vec::with_capacity(n);
        left.push(work[0]);
        right.push(work[n - 1]);
        for j in 1..n {
            for i in 0..n - j {
                work[i] = work[i] * (1.0 - s) + work[i + 1] * s;
            }
            left.push(work[0]);
            right.push(work[n - 1 - j]);
        }
        right.reverse();
        (Bezier::new(left), Bezier::new(right))
    }

    /// The hodograph dp/ds, a Bezier curve of one degree less.
    pub fn derivative(&self) -> Bezier {
        let n = self.degree() as f64;
        if self.points.len() == 1 {
            return Bezier::new(vec![Vec2::zeros()]);
        }
        Bezier::new(self.points.windows(2).map(|w| (w[1] - w[0]) * n).collect())
    }
}

/// Bernstein basis, first and second derivatives, evaluated once for a fixed
/// list of parameters (Eqs. 19-25: "the matrix related to kappa can be solved in
/// advance"). Row `r` of each matrix holds the weights of the n+1 control
/// points at sample `r` (row-major, `degree + 1` columns).
#[derive(Debug, Clone)]
pub struct BernsteinBasis {
    pub degree: usize,
    pub params: Vec<f64>,
    pub b0: Vec<f64>,
    pub b1: Vec<f64>,
    pub b2: Vec<f64>,
}

impl BernsteinBasis {
    pub fn new(degree: usize, samples: usize) -> Self {
        let params: Vec<f64> = (0..samples)
            .map(|i| i as f64 / (samples - 1).max(1) as f64)
            .collect();
        let n = degree;
        let (mut b0, mut b1, mut b2) = (Vec::new(), Vec::new(), Vec::new());
        for &s in &params {
            for i in 0..=n {
                let i = i as isize;
                b0.push(bernstein_or_zero(n, i, s));
                // d/ds B_{n,i} = n (B_{n-1,i-1} - B_{n-1,i}) (Eq. 24 collected by control point).
                b1.push(if n >= 1 {
                    n as f64 * (bernstein_or_zero(n - 1, i - 1, s) - bernstein_or_zero(n - 1, i, s))
                } else {
                    0.0
                });
                b2.push(if n >= 2 {
                    (n * (n - 1)) as f64
                        * (bernstein_or_zero(n - 2, i - 2, s)
                            - 2.0 * bernstein_or_zero(n - 2, i - 1, s)
                            + bernstein_or_zero(n - 2, i, s))
                } else {
                    0.0
                });
            }
        }
        Self {
            degree,
            params,
            b0,
            b1,
            b2,
        }
    }

    /// Points, first and second derivatives of `curve` at the sample parameters.
    pub fn sample(
        &self,
        curve: &Bezier,
        pts: &mut Vec<Vec2>,
        d1: &mut Vec<Vec2>,
        d2: &mut Vec<Vec2>,
    ) {
        debug_assert_eq!(curve.degree(), self.degree);
        let cols = self.degree + 1;
        let cp = &curve.points[..cols];
        for (m, out) in [(&self.b0, pts), (&self.b1, d1), (&self.b2, d2)] {
            out.clear();
            for row in m.chunks_exact(cols) {
                let (mut x, mut y) = (0.0, 0.0);
                for i in 0..cols {
                    x += row[i] * cp[i].x;
                    y += row[i] * cp[i].y;
                }
                out.push(Vec2::new(x, y));
            }
        }
    }
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// B_{n,i}(s) = C(n, i) (1-s)^{n-i} s^i (Eq. 16's weight lambda_i times K1 K2).
pub fn bernstein(n: usize, i: usize, s: f64) -> f64 {
    binomial(n, i) * (1.0 - s).powi((n - i) as i32) * s.powi(i as i32)
}

fn bernstein_or_zero(n: usize, i: isize, s: f64) -> f64 {
    if i < 0 || i as usize > n {
        0.0
    } else {
        bernstein(n, i as usize, s)
    }
}

/// Points along a chain of pieces, about `spacing` (m) apart or closer (each
/// piece gets enough samples for its control polygon's length).
pub fn sample_path(pieces: &[Bezier], spacing: f64) -> Vec<Vec2> {
    let mut out = Vec::new();
    for piece in pieces {
        let hull: f64 = piece.points.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
        let n = ((hull / spacing).ceil() as usize).max(1);
        let first = usize::from(!out.is_empty());
        for i in first..=n {
            out.push(piece.eval(i as f64 / n as f64));
        }
    }
    out
}

/// Radius of curvature from first and second derivatives (Eq. 26); infinite on
/// straight stretches.
pub fn radius_of_curvature(d1: Vec2, d2: Vec2) -> f64 {
    let n2 = d1.norm_squared();
    let num = n2 * n2.sqrt();
    let den = (d1.x * d2.y - d2.x * d1.y).abs();
    if den == 0.0 { f64::INFINITY } else { num / den }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quintic() -> Bezier {
        Bezier::new(vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.5, 2.0),
            Vec2::new(3.0, 2.5),
            Vec2::new(4.0, -1.0),
            Vec2::new(5.0, 0.0),
        ])
    }

    #[test]
    fn matrix_form_agrees_with_de_casteljau() {
        let c = quintic();
        let basis = BernsteinBasis::new(5, 33);
        let (mut p, mut d1, mut d2) = (vec![], vec![], vec![]);
        basis.sample(&c, &mut p, &mut d1, &mut d2);
        let h = 1e-6;
        for (i, &s) in basis.params.iter().enumerate() {
            assert!((p[i] - c.eval(s)).norm() < 1e-12);
            assert!((d1[i] - c.derivative().eval(s)).norm() < 1e-9);
            assert!((d2[i] - c.derivative().derivative().eval(s)).norm() < 1e-9);
            if s > h && s < 1.0 - h {
                let fd = (c.eval(s + h) - c.eval(s - h)) / (2.0 * h);
                assert!((fd - d1[i]).norm() < 1e-5);
            }
        }
    }

    #[test]
    fn split_halves_trace_the_same_curve() {
        let c = quintic();
        let (l, r) = c.split(0.3);
        for k in 0..=10 {
            let s = k as f64 / 10.0;
            assert!((l.eval(s) - c.eval(0.3 * s)).norm() < 1e-12);
            assert!((r.eval(s) - c.eval(0.3 + 0.7 * s)).norm() < 1e-12);
        }
    }

    #[test]
    fn radius_of_a_circle_arc_is_its_radius() {
        // Quarter circle of radius 2 at s: p = 2(cos, sin), p' = 2(-sin, cos) a, p'' = -2(cos, sin) a^2.
        let (a, s): (f64, f64) = (1.7, 0.4);
        let d1 = Vec2::new(-s.sin(), s.cos()) * 2.0 * a;
        let d2 = Vec2::new(-s.cos(), -s.sin()) * 2.0 * a * a;
        assert!((radius_of_curvature(d1, d2) - 2.0).abs() < 1e-12);
    }
}
