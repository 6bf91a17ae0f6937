//! Clamped uniform B-splines, and their exact decomposition into Bezier pieces.
//!
//! This is how the planner composes the paper's single-obstacle Bezier curve
//! into a multi-obstacle path (Section 4 leaves that step vague, see
//! `planner` module docs). A clamped B-spline of degree n with exactly n+1
//! control points *is* the Bezier curve of Section 3.6 on those points; with
//! more points it is a chain of degree-n Bezier pieces joined with C^{n-1}
//! continuity (so G2 for n >= 3), each inside the convex hull of n+1
//! consecutive control points.

use super::bezier::Bezier;
use crate::geometry::Vec2;

/// A clamped B-spline with uniformly spaced interior knots on [0, 1].
#[derive(Debug, Clone)]
pub struct ClampedBSpline {
    pub degree: usize,
    pub control: Vec<Vec2>,
    pub knots: Vec<f64>,
}

impl ClampedBSpline {
    /// Needs at least `degree + 1` control points.
    pub fn new(degree: usize, control: Vec<Vec2>) -> Self {
        debug_assert!(control.len() > degree);
        let spans = control.len() - degree;
        let mut knots = Vec::with_capacity(control.len() + degree + 1);
        knots.extend(std::iter::repeat_n(0.0, degree + 1));
        knots.extend((1..spans).map(|i| i as f64 / spans as f64));
        knots.extend(std::iter::repeat_n(1.0, degree + 1));
        Self {
            degree,
            control,
            knots,
        }
    }

    /// Number of Bezier pieces (knot spans of non-zero length).
    pub fn piece_count(&self) -> usize {
        self.control.len() - self.degree
    }

    /// The Bezier pieces, in order (Piegl and Tiller's DecomposeCurve, A5.6).
    pub fn to_bezier_pieces(&self) -> Vec<Bezier> {
        let p = self.degree;
        let u = &self.knots;
        let pw = &self.control;
        let m = u.len() - 1;
        let mut pieces = Vec::with_capacity(self.piece_count());
        let mut a = p;
        let mut b = p + 1;
        let mut qw: Vec<Vec2> = pw[..=p].to_vec();
        let mut next = vec![Vec2::zeros(); p + 1];
        let mut alphas = vec![0.0; p + 1];
        while b < m {
            let i = b;
            while b < m && u[b + 1] == u[b] {
                b += 1;
            }
            let mult = b - i + 1;
            if mult < p {
                let numer = u[b] - u[a];
                for j in (mult + 1..=p).rev() {
                    alphas[j - mult - 1] = numer / (u[a + j] - u[a]);
                }
                let r = p - mult;
                for j in 1..=r {
                    let save = r - j;
                    let s = mult + j;
                    for k in (s..=p).rev() {
                        let alpha = alphas[k - s];
                        qw[k] = qw[k] * alpha + qw[k - 1] * (1.0 - alpha);
                    }
                    if b < m {
                        next[save] = qw[p];
                    }
                }
            }
            pieces.push(Bezier::new(qw.clone()));
            if b < m {
                for i in (p - mult)..=p {
                    next[i] = pw[b - p + i];
                }
                a = b;
                b += 1;
                qw.copy_from_slice(&next);
            }
        }
        pieces
    }

    /// Index of the first control point acting on piece `piece`, and the non-zero
    /// basis values N_{first..first+degree}(u) at the piece-local parameter `s`.
    pub fn basis_on_piece(&self, piece: usize, s: f64, out: &mut Vec<f64>) -> usize {
        let p = self.degree;
        let span = p + piece;
        let u = self.knots[span] + s * (self.knots[span + 1] - self.knots[span]);
        // Piegl and Tiller A2.2 (BasisFuns).
        out.clear();
        out.resize(p + 1, 0.0);
        let mut left = vec![0.0; p + 1];
        let mut right = vec![0.0; p + 1];
        out[0] = 1.0;
        for j in 1..=p {
            left[j] = u - self.knots[span + 1 - j];
            right[j] = self.knots[span + j] - u;
            let mut saved = 0.0;
            for r in 0..j {
                let temp = out[r] / (right[r + 1] + left[j - r]);
                out[r] = saved + right[r + 1] * temp;
                saved = left[j - r] * temp;
            }
            out[j] = saved;
        }
        span - p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn control() -> Vec<Vec2> {
        (0..9)
            .map(|i| Vec2::new(i as f64, ((i * 7) % 5) as f64 - 2.0))
            .collect()
    }

    #[test]
    fn n_plus_one_points_give_the_plain_bezier_curve() {
        let pts: Vec<Vec2> = control()[..6].to_vec();
        let pieces = ClampedBSpline::new(5, pts.clone()).to_bezier_pieces();
        assert_eq!(pieces.len(), 1);
        for (a, b) in pieces[0].points.iter().zip(&pts) {
            assert!((a - b).norm() < 1e-12);
        }
    }

    #[test]
    fn pieces_match_the_basis_sum_and_join_with_c2() {
        for degree in [3, 5, 7] {
            let spline = ClampedBSpline::new(degree, control());
            let pieces = spline.to_bezier_pieces();
            assert_eq!(pieces.len(), spline.piece_count());
            let mut basis = Vec::new();
            for (k, piece) in pieces.iter().enumerate() {
                for s in [0.0, 0.25, 0.5, 0.9] {
                    let first = spline.basis_on_piece(k, s, &mut basis);
                    let p: Vec2 = basis
                        .iter()
                        .enumerate()
                        .map(|(j, w)| spline.control[first + j] * *w)
                        .sum();
                    assert!(
                        (p - piece.eval(s)).norm() < 1e-9,
                        "degree {degree} piece {k} s {s}"
                    );
                }
            }
            for w in pieces.windows(2) {
                let (a, b) = (&w[0], &w[1]);
                assert!((a.eval(1.0) - b.eval(0.0)).norm() < 1e-9);
                assert!((a.derivative().eval(1.0) - b.derivative().eval(0.0)).norm() < 1e-8);
                let (a2, b2) = (a.derivative().derivative(), b.derivative().derivative());
                assert!((a2.eval(1.0) - b2.eval(0.0)).norm() < 1e-7);
            }
        }
    }
}
