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
    if b.len() < 2 {
        return a.iter().map(|p| (p - b[0]).norm()).fold(0.0, f64::max);
    }
    let segments = b.len() - 1;
    let seg = |p: Vec2, k: usize| point_segment_distance_squared(p, b[k], b[k + 1]);
    // Pass 1: consecutive points of `a` have nearby closest segments on `b`;
    // walking from the previous one while the distance falls gives each
    // point an upper bound (a distance to a real segment) and a start.
    let mut j = 0usize;
    let mut bounds: Vec<(f64, usize)> = Vec::with_capacity(a.len());
    for p in a {
        let mut best = seg(*p, j);
        loop {
            let forward = (j + 1 < segments).then(|| seg(*p, j + 1));
            let backward = (j > 0).then(|| seg(*p, j - 1));
            match (forward, backward) {
                (Some(f), _) if f < best => {
                    best = f;
                    j += 1;
                }
                (_, Some(bk)) if bk < best => {
                    best = bk;
                    j -= 1;
                }
                _ => break,
            }
        }
        bounds.push((best, j));
    }
    // Pass 2, exact: points by falling bound; a point whose bound is below
    // the largest exact distance so far cannot raise it (nor can any later
    // one), and a point's scan of all segments, outwards from its start,
    // stops as soon as one is nearer than that largest distance.
    let mut order: Vec<usize> = (0..a.len()).collect();
    order.sort_unstable_by(|&x, &y| bounds[y].0.total_cmp(&bounds[x].0));
    let mut worst = 0.0f64;
    for i in order {
        let (mut best, start) = bounds[i];
        if best <= worst {
            break;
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
