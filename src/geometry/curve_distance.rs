//! The distance between two sampled curves: the symmetric Hausdorff
//! distance of the polylines through the samples. It measures how far a
//! new plan moved from the previous one (the paper's "trajectory
//! mutation", Table 2) and ranks GTVP's candidates.

use super::Vec2;
use super::distance::point_segment_distance_squared;

/// Largest distance from either sampled curve to the other, as polylines.
pub fn curve_distance(a: &[Vec2], b: &[Vec2]) -> f64 {
    one_sided(a, b).max(one_sided(b, a))
}

fn one_sided(a: &[Vec2], b: &[Vec2]) -> f64 {
    if a.is_empty() {
        return 0.0;
    }
    if b.is_empty() {
        return f64::INFINITY;
    }
    if b.len() < 2 {
        return a.iter().map(|p| (p - b[0]).norm()).fold(0.0, f64::max);
    }
    let segments = b.len() - 1;
    let seg = |p: Vec2, k: usize| point_segment_distance_squared(p, b[k], b[k + 1]);
    // Pass 1: consecutive points of `a` have nearby closest segments on `b`;
    // walking from the previous one while the distance falls gives each
    // point an upper bound (a distance to a real segment) and a start. Once
    // a step forward helped, a step back cannot (it is where the walk came
    // from), so each point walks one way only.
    let mut j = 0usize;
    let mut bounds: Vec<(f64, usize)> = Vec::with_capacity(a.len());
    for p in a {
        let mut best = seg(*p, j);
        let mut moved = false;
        while j + 1 < segments {
            let f = seg(*p, j + 1);
            if f >= best {
                break;
            }
            (best, j, moved) = (f, j + 1, true);
        }
        while !moved && j > 0 {
            let bk = seg(*p, j - 1);
            if bk >= best {
                break;
            }
            (best, j) = (bk, j - 1);
        }
        bounds.push((best, j));
    }
    // Pass 2, exact: a point whose bound is at most the largest exact
    // distance so far cannot raise it. The point with the largest bound goes
    // first (it usually is the answer, and then every other is skipped), the
    // rest in order; a point's scan of all segments, outwards from its start,
    // stops as soon as one is nearer than that largest distance.
    let first = (0..a.len())
        .max_by(|&x, &y| bounds[x].0.total_cmp(&bounds[y].0))
        .unwrap_or(0);
    let mut worst = 0.0f64;
    for i in std::iter::once(first).chain((0..a.len()).filter(|&i| i != first)) {
        let (mut best, start) = bounds[i];
        if best <= worst {
            continue;
        }
        let reach = start.max(segments - 1 - start);
        'scan: for offset in 1..=reach {
            for k in [start.checked_add(offset), start.checked_sub(offset)] {
                let Some(k) = k.filter(|&k| k < segments) else {
                    continue;
                };
                best = best.min(seg(a[i], k));
                if best <= worst {
                    break 'scan;
                }
            }
        }
        worst = worst.max(best);
    }
    worst.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng, rngs::StdRng};

    fn brute_force(a: &[Vec2], b: &[Vec2]) -> f64 {
        let one = |a: &[Vec2], b: &[Vec2]| {
            a.iter()
                .map(|p| {
                    b.windows(2)
                        .map(|w| point_segment_distance_squared(*p, w[0], w[1]))
                        .fold(f64::INFINITY, f64::min)
                        .sqrt()
                })
                .fold(0.0, f64::max)
        };
        one(a, b).max(one(b, a))
    }

    /// A wandering polyline: the pruned walks see both near-identical
    /// neighbours (a small perturbation) and unrelated curves.
    fn walk(rng: &mut StdRng, n: usize, step: f64) -> Vec<Vec2> {
        let mut p = Vec2::zeros();
        (0..n)
            .map(|_| {
                p += Vec2::new(rng.gen_range(-0.2..1.0), rng.gen_range(-1.0..1.0)) * step;
                p
            })
            .collect()
    }

    #[test]
    fn the_pruned_distance_is_the_brute_force_one() {
        let mut rng = StdRng::seed_from_u64(11);
        for case in 0..300 {
            let n = rng.gen_range(2..60);
            let a = walk(&mut rng, n, 0.05);
            let b: Vec<Vec2> = if case % 2 == 0 {
                a.iter()
                    .map(|p| {
                        p + Vec2::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)) * 0.003
                    })
                    .collect()
            } else {
                let m = rng.gen_range(2..60);
                walk(&mut rng, m, 0.05)
            };
            let (fast, slow) = (curve_distance(&a, &b), brute_force(&a, &b));
            assert!(
                (fast - slow).abs() <= 1e-15,
                "case {case}: {fast} vs {slow}"
            );
        }
    }
}
