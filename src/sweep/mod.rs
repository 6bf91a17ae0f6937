//! `gtvp sweep`: parameter sweeps over scenes, planners, the planner's
//! tunable parameters, the controller's settings, scene variants and seeds.
//!
//! The paper's conclusion leaves open "how to adjust multiple adjustable
//! parameters better" (Section 2's scale coefficient k, the order n, the
//! feature points); a sweep answers it empirically: which values keep the
//! snake safe and steady over many scenes.
//!
//! * [`spec`]: the spec file, checked once (file, item, field, line, column);
//! * [`trial`]: the Cartesian product in a fixed order, each trial with a
//!   stable id (a hash of its canonical parameters), and [`run_trial`], the
//!   one function that runs a trial headless (the Python bindings' Ray
//!   tasks call it too);
//! * [`table`]: one row per trial (Parquet and CSV), lengths in the spec's units;
//! * [`plot`]: heat maps per pair of swept parameters.
//!
//! Trials run in parallel over the cores (rayon); every run is
//! deterministic, so the table is the same for any number of jobs except
//! for the wall and plan times.

pub mod plot;
pub mod spec;
pub mod table;
pub mod trial;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

pub use spec::{SceneSource, SweepSpec};
pub use table::{Column, Table};
pub use trial::{Trial, TrialResult, expand, run_trial};

use crate::scene::Setup;

#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error(transparent)]
    Spec(#[from] crate::scene::SceneError),
    #[error("{spec}: scene `{scene}`: {message}")]
    Scene {
        spec: PathBuf,
        scene: String,
        message: String,
    },
    #[error("{spec}: trial {trial} ({canonical}): {message}")]
    Trial {
        spec: PathBuf,
        trial: usize,
        canonical: String,
        message: String,
    },
    #[error("cannot start {jobs} worker threads: {message}")]
    Threads { jobs: usize, message: String },
    #[error("cannot write {path}: {message}")]
    Write { path: PathBuf, message: String },
}

/// The base setup of every distinct scene of the spec, loaded once (a
/// missing scene or robot is an error before any trial runs).
pub fn base_setups(spec: &SweepSpec) -> Result<HashMap<SceneSource, Setup>, SweepError> {
    let mut setups = HashMap::new();
    for source in &spec.scenes {
        if setups.contains_key(source) {
            continue;
        }
        let setup =
            trial::base_setup(source, spec.duration, spec.robot.as_deref()).map_err(|e| {
                SweepError::Scene {
                    spec: spec.path.clone(),
                    scene: match source {
                        SceneSource::File(s) => s.clone(),
                        SceneSource::Generated { .. } => format!("{source:?}"),
                    },
                    message: e.to_string(),
                }
            })?;
        setups.insert(source.clone(), setup);
    }
    Ok(setups)
}

/// Every trial checked before any runs: its parameters together (e.g.
/// `max_scale` at least `scale`) on its scene.
fn check_trials(
    spec: &SweepSpec,
    trials: &[Trial],
    setups: &HashMap<SceneSource, Setup>,
) -> Result<(), SweepError> {
    for t in trials {
        let base = &setups[&t.scene];
        trial::trial_setup(base, t).map_err(|message| SweepError::Trial {
            spec: spec.path.clone(),
            trial: t.index,
            canonical: t.canonical(),
            message,
        })?;
    }
    Ok(())
}

/// Run every trial of `spec` on `jobs` threads (0: one per core),
/// `on_done` called as each finishes; the results come back in trial order.
pub fn sweep(
    spec: &SweepSpec,
    jobs: usize,
    on_done: &(dyn Fn(&TrialResult) + Sync),
) -> Result<Vec<TrialResult>, SweepError> {
    use rayon::prelude::*;
    let trials = expand(spec);
    let setups = base_setups(spec)?;
    check_trials(spec, &trials, &setups)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| SweepError::Threads {
            jobs,
            message: e.to_string(),
        })?;
    Ok(pool.install(|| {
        trials
            .par_iter()
            .map(|t| {
                let r = run_trial(&setups[&t.scene], t);
                on_done(&r);
                r
            })
            .collect()
    }))
}

/// What `gtvp sweep` writes: the Parquet file, the CSV beside it and the heat maps.
#[derive(Debug, Clone)]
pub struct Written {
    pub parquet: PathBuf,
    pub csv: PathBuf,
    pub heat_maps: Vec<PathBuf>,
}

/// Write the results table as Parquet at `out`, CSV beside it, and a heat
/// map per pair of swept parameters (`{stem}_{x}_{y}.svg`).
pub fn write_results(table: &Table, spec: &SweepSpec, out: &Path) -> Result<Written, SweepError> {
    let fail = |path: &Path| {
        let path = path.to_path_buf();
        move |message: String| SweepError::Write { path, message }
    };
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| fail(dir)(e.to_string()))?;
    }
    table.write_parquet(out).map_err(fail(out))?;
    let csv = out.with_extension("csv");
    std::fs::write(&csv, table.to_csv()).map_err(|e| fail(&csv)(e.to_string()))?;
    let u = spec.units.symbol();
    let clearance = format!("min_clearance_{u}");
    let safety = match table.column(&format!("safety_distance_{u}")) {
        Some(Column::Number(v)) => v.iter().flatten().copied().fold(f64::INFINITY, f64::min),
        _ => f64::NAN,
    };
    let stem = out.with_extension("");
    let heat_maps =
        plot::heat_maps(table, &stem, (&clearance, spec.units), safety).map_err(fail(&stem))?;
    Ok(Written {
        parquet: out.to_path_buf(),
        csv,
        heat_maps,
    })
}

/// The table printed at the end: per point of the swept values (over
/// scenes and seeds), trials, failures, median min clearance and plan time.
pub fn summary_table(table: &Table, units: crate::geometry::Units) -> String {
    use std::fmt::Write as _;
    let axes = plot::axis_columns(table);
    let u = units.symbol();
    let labels: Vec<Vec<String>> = axes.iter().map(|a| plot::labels(table, a)).collect();
    let failed = match table.column("failed") {
        Some(Column::Flag(v)) => v.clone(),
        _ => vec![],
    };
    let number = |name: &str| match table.column(name) {
        Some(Column::Number(v)) => v.clone(),
        _ => vec![None; table.rows()],
    };
    let (clear, plan) = (
        number(&format!("min_clearance_{u}")),
        number("plan_time_median_us"),
    );
    let mut points: Vec<(Vec<String>, Vec<usize>)> = Vec::new();
    for r in 0..table.rows() {
        let key: Vec<String> = labels.iter().map(|l| l[r].clone()).collect();
        match points.iter_mut().find(|(k, _)| *k == key) {
            Some((_, rows)) => rows.push(r),
            None => points.push((key, vec![r])),
        }
    }
    let mut s = String::new();
    let header: Vec<&str> = axes.iter().map(String::as_str).collect();
    let _ = writeln!(
        s,
        "| {}trials | failed | median min clearance ({u}) | median plan time (us) |",
        header.iter().map(|h| format!("{h} | ")).collect::<String>()
    );
    let _ = writeln!(s, "|{}---|---|---|---|", "---|".repeat(axes.len()));
    for (key, rows) in &points {
        let median = |v: &[Option<f64>], decimals: usize| {
            let x: Vec<f64> = rows.iter().filter_map(|&r| v[r]).collect();
            if x.is_empty() {
                "-".to_string()
            } else {
                format!("{:.*}", decimals, crate::stats::Stats::of(&x).median)
            }
        };
        let _ = writeln!(
            s,
            "| {}{} | {} | {} | {} |",
            key.iter().map(|k| format!("{k} | ")).collect::<String>(),
            rows.len(),
            rows.iter()
                .filter(|&&r| failed.get(r).copied().unwrap_or(false))
                .count(),
            median(&clear, units.decimals()),
            median(&plan, 1)
        );
    }
    s
}
