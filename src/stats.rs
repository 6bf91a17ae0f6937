//! The one statistics type: the distribution of a sample, with quantiles
//! by linear interpolation between order statistics (numpy's default), so
//! "p99 plan time" means the same in `gtvp scene`, `compare` and `stress`.

/// Distribution of a sample (all zero for an empty one).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Stats {
    pub min: f64,
    pub q1: f64,
    pub median: f64,
    pub q3: f64,
    pub p99: f64,
    pub max: f64,
    pub mean: f64,
}

impl Stats {
    pub fn of(v: &[f64]) -> Self {
        if v.is_empty() {
            return Self::default();
        }
        let mut v = v.to_vec();
        v.sort_by(f64::total_cmp);
        let q = |f: f64| {
            // Linear interpolation between order statistics.
            let x = (v.len() - 1) as f64 * f;
            let (i, frac) = (x.floor() as usize, x - x.floor());
            v[i] + (v[(i + 1).min(v.len() - 1)] - v[i]) * frac
        };
        Self {
            min: v[0],
            q1: q(0.25),
            median: q(0.5),
            q3: q(0.75),
            p99: q(0.99),
            max: v[v.len() - 1],
            mean: v.iter().sum::<f64>() / v.len() as f64,
        }
    }
}
