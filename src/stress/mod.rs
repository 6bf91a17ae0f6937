//! `gtvp stress`: random scene families, each scene planned at random
//! instants and run headless, in parallel over the cores.
//!
//! Per scene ([`evaluate`]):
//! * **completeness** at `instants` random instants (one per equal slice of
//!   the span): RRT* with two seeds is the reference; where it finds a valid
//!   path, a fresh GTVP must too. Every GTVP path is judged by the shared rule
//!   (`planner::validity`) and by the independent dense check ([`dense`]):
//!   a certified path that the dense check finds below the margin is a
//!   silent violation;
//! * **safety and task** over a full run with the checked controller:
//!   clearance measured on the simulated bodies at every step, contacts,
//!   steps below the safety distance, divergence, and the fraction of the
//!   time with a feasible plan that the tip spends within 5 mm of x_end
//!   after it first got there.
//!
//! A scene fails when GTVP refuses where the reference found a path, when a
//! path violates silently, or when the body touched, came below the safety
//! distance or diverged; failing scenes are written to the output directory
//! as scene files that `gtvp scene` reruns.

pub mod dense;

use std::path::{Path, PathBuf};
use std::time::Instant;

use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

pub use crate::scene::family::{Family, GeneratedScene, default_robot, generate};

use crate::planner::validity::check_path;
use crate::planner::{BaselineParams, ParamError, PathPlanner, PlannerKind, PlanningProblem};
use crate::robot::SnakeModel;
use crate::scene::{Scene, Setup};
use crate::sim::run::{RunError, RunOptions, run};

pub use crate::sim::run::AT_END;
/// Spacing of the dense check's samples along the path (m).
pub const DENSE_SPACING: f64 = 0.0005;
/// RRT* seeds that make the reference.
pub const REFERENCE_SEEDS: [u64; 2] = [1, 2];

/// What to generate and how to run it.
#[derive(Debug, Clone)]
pub struct StressOptions {
    /// The index of the first scene: scenes `first..first + count` (scene i
    /// is the same whatever the others, so one found failing can be run
    /// again alone).
    pub first: usize,
    pub count: usize,
    pub seed: u64,
    /// One family, or all in turn (scene i of family i mod 10).
    pub family: Option<Family>,
    /// Span of each scene (s).
    pub duration: f64,
    /// Worker threads; 0 for one per core.
    pub jobs: usize,
    /// Planning instants per scene for the completeness check.
    pub instants: usize,
    /// Where failing scenes are written.
    pub out: PathBuf,
    /// Write every scene to `out`, not only the failing ones.
    pub write_all: bool,
    pub robot: PathBuf,
    /// The controller's anticipation in every run (s; 0: none).
    pub anticipation: f64,
}

/// One instant of the completeness check.
#[derive(Debug, Clone, serde::Serialize)]
pub struct InstantOutcome {
    pub t: f64,
    /// RRT* (either seed) found a valid path.
    pub reference_found: bool,
    /// GTVP returned a path, and how ("gtvp" or "guided").
    pub gtvp_method: Option<String>,
    /// GTVP's path passed the shared rule.
    pub gtvp_valid: bool,
    /// Certified clearance and the dense check's clearance of GTVP's path (m).
    pub certified_clearance: Option<f64>,
    pub dense_clearance: Option<f64>,
    pub silent_violation: bool,
    pub gtvp_plan_us: f64,
}

/// What the run showed.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RunOutcome {
    pub min_clearance: f64,
    pub min_clearance_t: f64,
    pub contact_steps: usize,
    /// Steps whose clearance was below the safety distance.
    pub below_safety_steps: usize,
    /// Of those, the steps during an approach listed as unavoidable.
    pub unavoidable_below_safety_steps: usize,
    pub infeasible_ticks: usize,
    pub rejected_ticks: usize,
    pub retreats: usize,
    pub diverged_at: Option<f64>,
    /// Of the steps after the tip first reached x_end with a feasible plan,
    /// the fraction with the tip within [`AT_END`] of x_end.
    pub tip_at_end_fraction: Option<f64>,
    /// Plans that passed an obstacle on the other side than the one before.
    pub side_switches: usize,
}

impl RunOutcome {
    /// A plan existed at every replan, passing every obstacle on the same
    /// side throughout: the tip can stay at x_end once there.
    pub fn one_class_throughout(&self) -> bool {
        self.infeasible_ticks == 0 && self.side_switches == 0
    }
}

/// One scene's outcome.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SceneOutcome {
    pub name: String,
    pub family: Family,
    pub index: usize,
    pub obstacles: usize,
    pub instants: Vec<InstantOutcome>,
    pub run: Option<RunOutcome>,
    /// Why the scene fails; empty when it passes.
    pub failures: Vec<String>,
    pub wall_seconds: f64,
    /// The scene file's text (written out when the scene fails).
    #[serde(skip)]
    pub text: String,
}

impl SceneOutcome {
    pub fn failed(&self) -> bool {
        !self.failures.is_empty()
    }
}

#[derive(Debug, thiserror::Error)]
pub enum StressError {
    #[error(transparent)]
    Robot(#[from] crate::robot::RobotError),
    #[error("cannot write {path}: {source}")]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot start {jobs} worker threads: {message}")]
    Threads { jobs: usize, message: String },
}

/// The family of scene `index`.
pub fn family_of(options: &StressOptions, index: usize) -> Family {
    options
        .family
        .unwrap_or(Family::ALL[index % Family::ALL.len()])
}

/// Generate and evaluate every scene, `on_done` called as each finishes (in
/// any order); the outcomes are returned in index order and failing scenes
/// are written to `options.out`.
pub fn stress(
    options: &StressOptions,
    on_done: &(dyn Fn(&SceneOutcome) + Sync),
) -> Result<Vec<SceneOutcome>, StressError> {
    use rayon::prelude::*;
    let robot = SnakeModel::load(&options.robot)?;
    let urdf = std::path::absolute(&options.robot).unwrap_or_else(|_| options.robot.clone());
    let urdf_text = urdf.display().to_string();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs)
        .build()
        .map_err(|e| StressError::Threads {
            jobs: options.jobs,
            message: e.to_string(),
        })?;
    let outcomes: Vec<SceneOutcome> = pool.install(|| {
        (options.first..options.first.saturating_add(options.count))
            .into_par_iter()
            .map(|i| {
                let generated = generate(
                    family_of(options, i),
                    options.seed,
                    i,
                    options.duration,
                    &urdf_text,
                );
                let outcome = evaluate(&generated, &robot, &urdf, options);
                on_done(&outcome);
                outcome
            })
            .collect()
    });
    write_scenes(&outcomes, options)?;
    Ok(outcomes)
}

/// Write the failing scenes (every scene with `write_all`) to `out`, each
/// headed by why it failed.
fn write_scenes(outcomes: &[SceneOutcome], options: &StressOptions) -> Result<(), StressError> {
    let out = options.out.as_path();
    let written: Vec<&SceneOutcome> = outcomes
        .iter()
        .filter(|o| options.write_all || o.failed())
        .collect();
    if written.is_empty() {
        return Ok(());
    }
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| StressError::Write { path, source }
    };
    std::fs::create_dir_all(out).map_err(io(out))?;
    for o in written {
        let path = out.join(format!("{}.toml", o.name));
        let mut text = String::new();
        for f in &o.failures {
            text.push_str(&format!("# failed: {f}\n"));
        }
        if options.anticipation > 0.0 && !o.failures.is_empty() {
            // The file cannot carry the flag the run was made with.
            text.push_str(&format!(
                "# run with `gtvp scene FILE --anticipate {}` to repeat it\n",
                options.anticipation
            ));
        }
        text.push_str(&o.text);
        std::fs::write(&path, text).map_err(io(&path))?;
    }
    Ok(())
}

/// Evaluate one generated scene: completeness at random instants, then a full run.
pub fn evaluate(
    generated: &GeneratedScene,
    robot: &SnakeModel,
    urdf: &Path,
    options: &StressOptions,
) -> SceneOutcome {
    let started = Instant::now();
    let mut outcome = SceneOutcome {
        name: generated.name.clone(),
        family: generated.family,
        index: generated.index,
        obstacles: 0,
        instants: vec![],
        run: None,
        failures: vec![],
        wall_seconds: 0.0,
        text: generated.text.clone(),
    };
    let path = options.out.join(format!("{}.toml", generated.name));
    let setup = match Scene::from_str(&generated.text, &path) {
        Ok(scene) => Setup::with_robot(scene, robot.clone(), urdf.to_path_buf()),
        Err(e) => {
            outcome
                .failures
                .push(format!("the generated scene does not load: {e}"));
            return outcome;
        }
    };
    let scene = &setup.scene;
    outcome.obstacles = scene.obstacles.len();
    let mut rng = StdRng::seed_from_u64(options.seed ^ 0x5EED ^ generated.index as u64);
    let n = options.instants;
    for j in 0..n {
        let t = scene.duration * (j as f64 + rng.gen_range(0.0..1.0)) / n as f64;
        match check_instant(&setup, t) {
            Ok(instant) => {
                if instant.reference_found && !instant.gtvp_valid {
                    outcome.failures.push(format!(
                        "t = {t:.2} s: GTVP found no valid path where RRT* did"
                    ));
                }
                if instant.silent_violation {
                    outcome.failures.push(format!(
                        "t = {t:.2} s: the path certified {} but the dense check measures {}",
                        scene
                            .units
                            .length(instant.certified_clearance.unwrap_or(f64::NAN)),
                        scene
                            .units
                            .length(instant.dense_clearance.unwrap_or(f64::NAN))
                    ));
                }
                outcome.instants.push(instant);
            }
            Err(e) => outcome.failures.push(format!("t = {t:.2} s: {e}")),
        }
    }
    match run_scene(&setup, options.anticipation) {
        Ok(r) => {
            run_failures(&r, scene, &mut outcome.failures);
            outcome.run = Some(r);
        }
        Err(e) => outcome.failures.push(format!("the run failed: {e}")),
    }
    outcome.wall_seconds = started.elapsed().as_secs_f64();
    outcome
}

fn run_failures(r: &RunOutcome, scene: &Scene, failures: &mut Vec<String>) {
    if r.contact_steps > 0 {
        failures.push(format!("contacts in {} steps", r.contact_steps));
    }
    if r.below_safety_steps > 0 {
        failures.push(format!(
            "{} steps below the safety distance {} ({} during approaches listed as unavoidable; closest {} at t = {:.2} s)",
            r.below_safety_steps,
            scene.units.length(scene.task.safety_distance),
            r.unavoidable_below_safety_steps,
            scene.units.length(r.min_clearance),
            r.min_clearance_t
        ));
    }
    if let Some(t) = r.diverged_at {
        failures.push(format!("the physics diverged at t = {t:.2} s"));
    }
}

/// The completeness check at one instant.
pub fn check_instant(setup: &Setup, t: f64) -> Result<InstantOutcome, ParamError> {
    let margin = setup.params.margin;
    let problem = setup.scene.problem_at(t);
    let reference_found = REFERENCE_SEEDS.iter().try_fold(false, |found, &seed| {
        if found {
            return Ok(true);
        }
        let mut planner = setup.planner(PlannerKind::RrtStar, &BaselineParams::default(), seed)?;
        Ok::<bool, ParamError>(valid(&planner.plan(&problem, 0.0).pieces, &problem, margin))
    })?;
    let mut gtvp = setup.gtvp()?;
    let started = Instant::now();
    let plan = PathPlanner::plan(&mut gtvp, &problem, 0.0);
    let gtvp_plan_us = started.elapsed().as_secs_f64() * 1e6;
    let mut out = InstantOutcome {
        t,
        reference_found,
        gtvp_method: None,
        gtvp_valid: false,
        certified_clearance: None,
        dense_clearance: None,
        silent_violation: false,
        gtvp_plan_us,
    };
    if plan.is_feasible() {
        let dense = dense::dense_clearance(&plan.pieces, &problem.obstacles, DENSE_SPACING);
        out.gtvp_method = Some(plan.method.name().to_string());
        out.gtvp_valid = valid(&plan.pieces, &problem, margin);
        out.certified_clearance = Some(plan.certified_clearance);
        out.dense_clearance = Some(dense);
        // The certified bound must not exceed what the samples measure, and
        // a path said to keep the margin must keep it.
        out.silent_violation =
            plan.certified_clearance > dense + 1e-9 || (out.gtvp_valid && dense < margin - 1e-9);
    }
    Ok(out)
}

fn valid(pieces: &[crate::planner::Bezier], problem: &PlanningProblem, margin: f64) -> bool {
    check_path(pieces, problem, margin).is_valid()
}

fn run_scene(setup: &Setup, anticipation: f64) -> Result<RunOutcome, RunError> {
    let options = RunOptions {
        anticipation,
        ..RunOptions::default()
    };
    let s = run(setup, &options, &mut [])?;
    Ok(RunOutcome {
        min_clearance: s.min_clearance.value,
        min_clearance_t: s.min_clearance.t,
        contact_steps: s.contact_steps,
        below_safety_steps: s.below_safety_steps,
        unavoidable_below_safety_steps: s.unavoidable_below_safety_steps,
        infeasible_ticks: s.infeasible_ticks,
        rejected_ticks: s.rejected_ticks,
        retreats: s.retreats,
        diverged_at: s.diverged_at,
        tip_at_end_fraction: s.tip_at_end_fraction,
        side_switches: s.side_switches,
    })
}

/// Totals over a set of outcomes (one family, or all).
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct Totals {
    pub scenes: usize,
    pub failed: usize,
    pub instants: usize,
    pub reference_found: usize,
    /// Instants where the reference found a path and GTVP returned a valid one.
    pub gtvp_found: usize,
    pub guided: usize,
    /// GTVP found a valid path where the reference did not.
    pub gtvp_only: usize,
    pub silent_violations: usize,
    pub min_clearance: f64,
    pub contact_scenes: usize,
    pub below_safety_scenes: usize,
    /// Scenes below the safety distance at some step outside an approach
    /// listed as unavoidable, and scenes with such an approach.
    pub avoidable_below_safety_scenes: usize,
    pub unavoidable_scenes: usize,
    pub diverged_scenes: usize,
    /// Median of the tip-at-end fraction (0 where the tip never got to
    /// x_end) over the scenes with a plan throughout, and over those of them
    /// with one plan class throughout (no side switch), with their count.
    pub tip_at_end_median: Option<f64>,
    pub tip_at_end_one_class: Option<f64>,
    pub one_class_scenes: usize,
    pub wall_seconds: f64,
}

impl Totals {
    pub fn of<'a>(outcomes: impl Iterator<Item = &'a SceneOutcome>) -> Self {
        let mut t = Totals {
            min_clearance: f64::INFINITY,
            ..Totals::default()
        };
        let (mut fractions, mut one_class) = (Vec::new(), Vec::new());
        for o in outcomes {
            t.scenes += 1;
            t.failed += usize::from(o.failed());
            t.wall_seconds += o.wall_seconds;
            for i in &o.instants {
                t.instants += 1;
                t.reference_found += usize::from(i.reference_found);
                t.gtvp_found += usize::from(i.reference_found && i.gtvp_valid);
                t.gtvp_only += usize::from(!i.reference_found && i.gtvp_valid);
                t.guided += usize::from(i.gtvp_method.as_deref() == Some("guided"));
                t.silent_violations += usize::from(i.silent_violation);
            }
            if let Some(r) = &o.run {
                t.min_clearance = t.min_clearance.min(r.min_clearance);
                t.contact_scenes += usize::from(r.contact_steps > 0);
                t.below_safety_scenes += usize::from(r.below_safety_steps > 0);
                t.avoidable_below_safety_scenes +=
                    usize::from(r.below_safety_steps > r.unavoidable_below_safety_steps);
                t.unavoidable_scenes += usize::from(r.unavoidable_below_safety_steps > 0);
                t.diverged_scenes += usize::from(r.diverged_at.is_some());
                let f = r.tip_at_end_fraction.unwrap_or(0.0);
                if r.infeasible_ticks == 0 {
                    fractions.push(f);
                }
                if r.one_class_throughout() {
                    one_class.push(f);
                }
            }
        }
        let median = |v: &[f64]| (!v.is_empty()).then(|| crate::stats::Stats::of(v).median);
        t.tip_at_end_median = median(&fractions);
        t.tip_at_end_one_class = median(&one_class);
        t.one_class_scenes = one_class.len();
        t
    }

    /// GTVP's share of the instants where the reference found a path.
    pub fn completeness(&self) -> Option<f64> {
        (self.reference_found > 0).then(|| self.gtvp_found as f64 / self.reference_found as f64)
    }
}

fn percent(f: Option<f64>) -> String {
    f.map_or("-".to_string(), |f| format!("{:.1} %", f * 100.0))
}

/// The table printed at the end: one row per family, and the total.
pub fn table(outcomes: &[SceneOutcome]) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| family | scenes | failed | instants | RRT* found | GTVP valid there | guided | GTVP only | silent | min clearance (mm) | contact scenes | below-safety scenes (avoidable / unavoidable) | diverged | tip at x_end, median: one class (scenes) / plan throughout |"
    );
    let _ = writeln!(
        s,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    let mut row = |name: &str, t: &Totals| {
        let pct = t
            .completeness()
            .map_or("-".to_string(), |c| format!("{:.1} %", c * 100.0));
        let _ = writeln!(
            s,
            "| {name} | {} | {} | {} | {} | {} ({pct}) | {} | {} | {} | {} | {} | {} ({} / {}) | {} | {} ({}) / {} |",
            t.scenes,
            t.failed,
            t.instants,
            t.reference_found,
            t.gtvp_found,
            t.guided,
            t.gtvp_only,
            t.silent_violations,
            if t.min_clearance.is_finite() {
                format!("{:.1}", t.min_clearance * 1e3)
            } else {
                "-".into()
            },
            t.contact_scenes,
            t.below_safety_scenes,
            t.avoidable_below_safety_scenes,
            t.unavoidable_scenes,
            t.diverged_scenes,
            percent(t.tip_at_end_one_class),
            t.one_class_scenes,
            percent(t.tip_at_end_median),
        );
    };
    for family in Family::ALL {
        let of = || outcomes.iter().filter(|o| o.family == family);
        if of().next().is_some() {
            row(family.name(), &Totals::of(of()));
        }
    }
    row("all", &Totals::of(outcomes.iter()));
    s
}
