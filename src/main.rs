//! The `gtvp` command line. Errors are reported once, here.

use std::process::ExitCode;

// mimalloc rather than glibc's malloc: the Rerun SDK frees on its batcher
// thread what this thread allocated for every log call, and glibc's arenas
// serialise those frees behind a lock (a recorded every-step run of
// five_obstacles spent 18 % of its main thread in malloc and free).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::{Args, Parser, Subcommand};

use gtvp::compare::CompareError;
use gtvp::planner::{BaselineParams, PlannerKind};
use gtvp::record::{Recorder, Sink};
use gtvp::scene::{self, Scene, Setup};
use gtvp::sim::controller::Adoption;
use gtvp::sim::run::{Observer, RunError, RunOptions, RunSummary, StepView};

/// The longest anticipation `--anticipate` takes (s).
const MAX_ANTICIPATION: f64 = 30.0;

/// `gtvp plan`: the plan is infeasible.
const EXIT_INFEASIBLE: u8 = 2;
/// `gtvp scene --check` failed, or `gtvp stress` found failing scenes.
const EXIT_CHECK_FAILED: u8 = 3;

#[derive(Parser)]
#[command(
    name = "gtvp",
    version,
    about = "GTVP path-planning workbench for snake manipulators among moving obstacles"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Plan once at time T and print the plan.
    Plan(PlanArgs),
    /// Simulate a scene: the snake follows the replanned path among the moving obstacles.
    Scene(SceneArgs),
    /// Compare GTVP with RRT, RRT-Connect and RRT* (the paper's Tables 1-2 and
    /// Figures 9, 13, 14): writes tables, SVG plots, results.json and report.md.
    Compare(CompareArgs),
    /// Random scene families: plan each at random instants (against RRT*) and
    /// run it headless, in parallel; failing scenes are written to OUT.
    Stress(StressArgs),
    /// Parameter sweep from a spec (TOML): every trial of the product run
    /// headless, in parallel; a Parquet table, a CSV beside it and heat maps.
    Sweep(SweepArgs),
    /// List the scenes.
    Scenes,
}

/// The scene and the robot that runs it.
#[derive(Args)]
struct SceneChoice {
    /// Scene name (scenes/NAME.toml) or path.
    scene: String,
    /// Robot URDF instead of the scene's.
    #[arg(long)]
    robot: Option<PathBuf>,
}

impl SceneChoice {
    fn load(&self) -> Result<Setup> {
        Ok(Setup::load(&self.scene, self.robot.as_deref())?)
    }
}

/// The planner and the seed of its random numbers.
#[derive(Args)]
struct PlannerChoice {
    /// Planner: gtvp, rrt, rrt-connect or rrt-star.
    #[arg(long, default_value = "gtvp")]
    planner: PlannerKind,
    /// Seed of a sampling planner's random numbers (same seed, same result).
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

#[derive(Args)]
struct PlanArgs {
    #[command(flatten)]
    scene: SceneChoice,
    #[command(flatten)]
    planner: PlannerChoice,
    /// Time of the plan (s).
    #[arg(long, default_value_t = 0.0)]
    at: f64,
    /// Print the plan as JSON (scene units).
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct SceneArgs {
    #[command(flatten)]
    scene: SceneChoice,
    #[command(flatten)]
    planner: PlannerChoice,
    /// Simulated span (s); the scene's by default.
    #[arg(long)]
    duration: Option<f64>,
    /// Physics step (s).
    #[arg(long)]
    dt: Option<f64>,
    /// Replan period (s); at most dt replans every step.
    #[arg(long)]
    replan_period: Option<f64>,
    /// When a new plan is taken: `checked` (the body stays clear and does not
    /// jump) or `always` (every feasible plan, the paper's protocol; unsafe).
    #[arg(long, default_value = "checked")]
    adopt: Adoption,
    /// How the controller predicts the obstacles: `observed` (from their
    /// observed poses, as a robot would) or `laws` (an oracle reading the
    /// scene's motion laws, to compare against).
    #[arg(long, default_value = "observed")]
    predict: gtvp::sim::forecast::Prediction,
    /// Anticipation (s, 0 to 30): plan round the obstacles as they sweep
    /// over this much of the forecast (then half and a quarter of it)
    /// before planning on them as they are; 0, the default, plans on them
    /// as they are, as the paper does.
    #[arg(long, default_value_t = 0.0)]
    anticipate: f64,
    /// Write the summary as JSON.
    #[arg(long)]
    summary: Option<PathBuf>,
    /// Write one JSON object per physics step.
    #[arg(long)]
    trace: Option<PathBuf>,
    /// Exit non-zero if the clearance fell below the safety distance, a contact
    /// happened, a joint left its limits or a replan was infeasible.
    #[arg(long)]
    check: bool,
    /// No progress bar and no table.
    #[arg(long)]
    quiet: bool,
    /// Write the Rerun recording to this file (default: recordings/SCENE.rrd).
    #[arg(long, conflicts_with_all = ["spawn", "connect", "no_record"])]
    save: Option<PathBuf>,
    /// Start a Rerun viewer and stream to it.
    #[arg(long, conflicts_with_all = ["connect", "no_record"])]
    spawn: bool,
    /// Stream to a running Rerun viewer.
    #[arg(long, num_args = 0..=1, default_missing_value = "rerun+http://127.0.0.1:9876/proxy", conflicts_with = "no_record")]
    connect: Option<String>,
    /// Do not record.
    #[arg(long)]
    no_record: bool,
    /// Pace the simulation to wall-clock time (times FACTOR, 1 by default) so a
    /// person can watch it in a viewer; off by default.
    #[arg(long, num_args = 0..=1, default_missing_value = "1.0", value_name = "FACTOR")]
    realtime: Option<f64>,
    /// Record only up to this time (s); the run goes on to its end (for a picture of a moment).
    #[arg(long, value_name = "T")]
    record_until: Option<f64>,
}

#[derive(Args)]
struct CompareArgs {
    #[command(flatten)]
    scene: SceneChoice,
    /// Window of the comparison, START..END in seconds (default: the scene's last 10 s).
    #[arg(long, value_parser = parse_window)]
    window: Option<(f64, f64)>,
    /// Plans per method at the window's end (Figure 14).
    #[arg(long, default_value_t = 50)]
    runs: usize,
    /// Seed of the sampling planners' random numbers.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output directory (default: compare/SCENE).
    #[arg(long)]
    out: Option<PathBuf>,
    /// RRT* samples per plan.
    #[arg(long, default_value_t = BaselineParams::default().star_samples)]
    star_samples: usize,
}

#[derive(Args)]
struct StressArgs {
    /// Scenes to generate.
    #[arg(long, default_value_t = 100)]
    count: usize,
    /// Index of the first scene (stress_FAMILY_SEED_I is scene I): with
    /// `--count 1`, one scene found failing is generated and run again alone.
    #[arg(long, default_value_t = 0)]
    first: usize,
    /// Seed of the generator (scene i depends on the seed and i only).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// One family (all in turn by default): circles, polygons, stars,
    /// l_shapes, random_polygons, rotating, crossing, tilted, blocked, mixed.
    #[arg(long)]
    family: Option<gtvp::stress::Family>,
    /// Span of each scene (s).
    #[arg(long, default_value_t = 60.0)]
    duration: f64,
    /// Worker threads (default: one per core).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
    /// Planning instants per scene checked against RRT*.
    #[arg(long, default_value_t = 5)]
    instants: usize,
    /// Where failing scenes and results.json go.
    #[arg(long, default_value = "stress")]
    out: PathBuf,
    /// Write every scene to OUT, not only the failing ones.
    #[arg(long)]
    write_all: bool,
    /// Robot URDF (default: robots/snake.urdf).
    #[arg(long)]
    robot: Option<PathBuf>,
    /// Anticipation of every run (s, 0 to 30), as `gtvp scene --anticipate`.
    #[arg(long, default_value_t = 0.0)]
    anticipate: f64,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

#[derive(Args)]
struct SweepArgs {
    /// The sweep spec (see sweeps/paper_k_n.toml and the README).
    spec: PathBuf,
    /// Worker threads (default: one per core).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
    /// The Parquet table; the CSV and the heat maps go beside it
    /// (default: sweeps/results/SPEC_NAME.parquet).
    #[arg(long)]
    out: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version are not errors; a bad flag is bad input, which exits with 1
            // (clap's own 2 would read as an infeasible plan).
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::FAILURE
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    let result = match cli.command {
        Command::Plan(args) => plan(args),
        Command::Scene(args) => simulate(args),
        Command::Compare(args) => compare(args),
        Command::Stress(args) => stress(args),
        Command::Sweep(args) => sweep(args),
        Command::Scenes => list_scenes(),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {:#}", in_flag_words(e));
            ExitCode::FAILURE
        }
    }
}

/// The library names the field it refuses; on the command line that field is a flag.
fn in_flag_words(e: anyhow::Error) -> anyhow::Error {
    let flag = |field: &str| format!("--{}", field.replace('_', "-"));
    if let Some(RunError::Timing { field, value }) = e.downcast_ref::<RunError>() {
        return anyhow::anyhow!(
            "{} {value}: must be a positive number of seconds",
            flag(field)
        );
    }
    match e.downcast_ref::<CompareError>() {
        Some(CompareError::Window {
            start,
            end,
            duration,
        }) => anyhow::anyhow!(
            "--window {start}..{end}: must be a span within the scene's 0..{duration} s"
        ),
        Some(CompareError::Runs) => anyhow::anyhow!("--runs must be at least 1"),
        _ => e,
    }
}

/// Print to standard output; a closed pipe (`gtvp ... | head`) is not an error.
fn print(text: &str) -> Result<()> {
    match writeln!(std::io::stdout().lock(), "{text}") {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}

fn list_scenes() -> Result<ExitCode> {
    let mut out = std::io::stdout().lock();
    for (name, path) in scene::list() {
        let line = match Scene::load(&path.display().to_string()) {
            Ok(s) => format!("{:<22} {}", name, s.description),
            Err(e) => format!("{name:<22} (does not load: {e})"),
        };
        // A closed pipe (`gtvp scenes | head`) ends the listing, not the process with a panic.
        if writeln!(out, "{line}").is_err() {
            break;
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn parse_window(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once("..")
        .ok_or_else(|| format!("`{s}`: write the window as START..END in seconds, e.g. 90..100"))?;
    let parse = |v: &str| {
        v.trim()
            .parse::<f64>()
            .map_err(|_| format!("`{s}`: `{v}` is not a number of seconds"))
    };
    Ok((parse(a)?, parse(b)?))
}

fn plan(args: PlanArgs) -> Result<ExitCode> {
    let setup = args.scene.load()?;
    let scene = &setup.scene;
    let at = args.at;
    if !at.is_finite() || at < 0.0 || at > scene.duration {
        bail!(
            "--at {at}: must be within the scene's span 0..{} s",
            scene.duration
        );
    }
    let mut planner = setup
        .planner(
            args.planner.planner,
            &BaselineParams::default(),
            args.planner.seed,
        )
        .context("planner parameters")?;
    let started = std::time::Instant::now();
    let plan = planner.plan(&scene.problem_at(at), 0.0);
    let micros = started.elapsed().as_secs_f64() * 1e6;
    if args.json {
        let json = gtvp::export::plan_json::plan_to_json(&plan, at, scene.units, micros);
        print(&serde_json::to_string_pretty(&json)?)?;
    } else {
        print(&gtvp::export::plan_text::plan_text(
            &plan,
            scene,
            at,
            args.planner.planner,
            micros,
        ))?;
    }
    Ok(if plan.is_feasible() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(EXIT_INFEASIBLE)
    })
}

fn compare(args: CompareArgs) -> Result<ExitCode> {
    let setup = args.scene.load()?;
    let duration = setup.scene.duration;
    let window = args
        .window
        .unwrap_or(((duration - 10.0).max(0.0), duration));
    let out = args
        .out
        .unwrap_or_else(|| PathBuf::from("compare").join(&setup.scene.name));
    let options = gtvp::compare::CompareOptions {
        window,
        runs: args.runs,
        seed: args.seed,
        out: out.clone(),
        baseline: BaselineParams {
            star_samples: args.star_samples,
            ..BaselineParams::default()
        },
    };
    let started = std::time::Instant::now();
    let r = gtvp::compare::compare(&setup, &options, &mut |stage| {
        eprintln!("[{:6.1} s] {stage}", started.elapsed().as_secs_f64());
    })?;
    print(&gtvp::compare::report::table1(&r))?;
    print(&gtvp::compare::report::table2(&r))?;
    print(&format!(
        "wrote {} in {}",
        gtvp::compare::FILES.join(", "),
        out.display()
    ))?;
    Ok(ExitCode::SUCCESS)
}

fn stress(args: StressArgs) -> Result<ExitCode> {
    let options = gtvp::stress::StressOptions {
        first: args.first,
        count: args.count,
        seed: args.seed,
        family: args.family,
        duration: args.duration,
        jobs: args.jobs,
        instants: args.instants,
        out: args.out,
        write_all: args.write_all,
        robot: args.robot.unwrap_or_else(gtvp::stress::default_robot),
        anticipation: anticipation(args.anticipate)?,
    };
    if !(options.duration.is_finite() && options.duration > 0.0 && options.duration <= 3600.0) {
        bail!(
            "--duration {}: must be a positive number of seconds, at most 3600",
            options.duration
        );
    }
    if options.count == 0 || options.instants == 0 {
        bail!("--count and --instants must be at least 1");
    }
    if options.first.checked_add(options.count).is_none() {
        bail!(
            "--first {} with --count {}: past the last scene index",
            options.first,
            options.count
        );
    }
    let bar = FailureBar::new(options.count, "scenes", args.quiet);
    let started = std::time::Instant::now();
    let outcomes = gtvp::stress::stress(&options, &|o| bar.done(o.failed()))?;
    bar.finish();
    let wall = started.elapsed().as_secs_f64();
    let results = write_stress_results(&options, &outcomes, wall)?;
    print(&gtvp::stress::table(&outcomes))?;
    print(&format!(
        "{} scenes in {wall:.1} s; results in {}",
        outcomes.len(),
        results.display()
    ))?;
    let failing: Vec<_> = outcomes.iter().filter(|o| o.failed()).collect();
    for o in &failing {
        eprintln!(
            "failed: {} ({}): {}",
            o.name,
            options.out.join(format!("{}.toml", o.name)).display(),
            o.failures.join("; ")
        );
    }
    Ok(if failing.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(EXIT_CHECK_FAILED)
    })
}

fn sweep(args: SweepArgs) -> Result<ExitCode> {
    let spec = gtvp::sweep::SweepSpec::load(&args.spec)?;
    let out = args.out.unwrap_or_else(|| {
        let stem = args.spec.file_stem().unwrap_or_default();
        PathBuf::from("sweeps/results")
            .join(stem)
            .with_extension("parquet")
    });
    let bar = FailureBar::new(spec.trial_count(), "trials", args.quiet);
    let started = std::time::Instant::now();
    let results = gtvp::sweep::sweep(&spec, args.jobs, &|r| bar.done(r.failed()))?;
    let failed = bar.finish();
    let wall = started.elapsed().as_secs_f64();
    let table = gtvp::sweep::table::results_table(&results, spec.units);
    let written = gtvp::sweep::write_results(&table, &spec, &out)?;
    print(&gtvp::sweep::summary_table(&table, spec.units))?;
    print(&format!(
        "{} trials ({} failed) in {wall:.1} s on {} threads; {} and {}, {} heat maps",
        results.len(),
        failed,
        if args.jobs == 0 {
            rayon::current_num_threads()
        } else {
            args.jobs
        },
        written.parquet.display(),
        written.csv.display(),
        written.heat_maps.len()
    ))?;
    for r in results.iter().filter(|r| r.summary.is_err()) {
        if let Err(e) = &r.summary {
            eprintln!("trial {} ({}): {e}", r.trial.index, r.trial.scene_name());
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// `results.json` of a stress run: the options, the totals and every scene.
fn write_stress_results(
    options: &gtvp::stress::StressOptions,
    outcomes: &[gtvp::stress::SceneOutcome],
    wall: f64,
) -> Result<PathBuf> {
    std::fs::create_dir_all(&options.out)
        .with_context(|| format!("cannot create {}", options.out.display()))?;
    let results = options.out.join("results.json");
    let json = serde_json::json!({
        "seed": options.seed,
        "first": options.first,
        "count": options.count,
        "duration": options.duration,
        "instants": options.instants,
        "wall_seconds": wall,
        "totals": gtvp::stress::Totals::of(outcomes.iter()),
        "scenes": outcomes,
    });
    std::fs::write(&results, serde_json::to_string_pretty(&json)?)
        .with_context(|| format!("cannot write {}", results.display()))?;
    Ok(results)
}

fn progress_bar(len: u64, template: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(len);
    bar.set_style(
        indicatif::ProgressStyle::with_template(template)
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}

/// A bar over scenes or trials finishing in any order, counting the failures.
struct FailureBar {
    bar: indicatif::ProgressBar,
    failed: std::sync::atomic::AtomicUsize,
}

impl FailureBar {
    fn new(len: usize, what: &str, quiet: bool) -> Self {
        let bar = progress_bar(
            len as u64,
            &format!("{{bar:40}} {{pos}}/{{len}} {what}  {{msg}}  eta {{eta}}"),
        );
        if quiet {
            bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
        }
        Self {
            bar,
            failed: std::sync::atomic::AtomicUsize::new(0),
        }
    }

    fn done(&self, failed: bool) {
        if failed {
            let n = self
                .failed
                .fetch_add(1, std::sync::atomic::Ordering::Relaxed)
                + 1;
            self.bar.set_message(format!("{n} failed"));
        }
        self.bar.inc(1);
    }

    /// Clear the bar; how many failed.
    fn finish(self) -> usize {
        self.bar.finish_and_clear();
        self.failed.into_inner()
    }
}

/// A progress bar over simulated time, for runs longer than a second of wall time.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
    started: std::time::Instant,
    total: u64,
}

impl Observer for Progress {
    fn on_step(&mut self, v: &StepView<'_>) {
        if self.bar.is_none() && self.started.elapsed().as_secs_f64() > 1.0 {
            self.bar = Some(progress_bar(
                self.total,
                "{bar:40} {pos}/{len} steps  t = {msg} s  eta {eta}",
            ));
        }
        if let Some(bar) = &self.bar
            && v.step.is_multiple_of(30)
        {
            bar.set_position(v.step as u64);
            bar.set_message(format!("{:.1}", v.t));
        }
    }
}

/// Holds the run back to wall-clock time times `factor` (`--realtime`).
struct Pacer {
    factor: f64,
    started: std::time::Instant,
}

impl Observer for Pacer {
    fn on_step(&mut self, v: &StepView<'_>) {
        let due = std::time::Duration::from_secs_f64(v.t / self.factor);
        if let Some(wait) = due.checked_sub(self.started.elapsed()) {
            std::thread::sleep(wait);
        }
    }
}

/// The `--anticipate` value, checked.
fn anticipation(seconds: f64) -> Result<f64> {
    if !(seconds.is_finite() && (0.0..=MAX_ANTICIPATION).contains(&seconds)) {
        bail!("--anticipate {seconds}: must be a number of seconds from 0 to {MAX_ANTICIPATION}");
    }
    Ok(seconds)
}

/// `gtvp scene`: run the scene with its observers, then the summary and the check.
fn simulate(args: SceneArgs) -> Result<ExitCode> {
    let setup = args.scene.load()?;
    let options = RunOptions {
        duration: args.duration,
        dt: args.dt,
        replan_period: args.replan_period,
        planner: args.planner.planner,
        seed: args.planner.seed,
        baseline: BaselineParams::default(),
        adoption: args.adopt,
        prediction: args.predict,
        anticipation: anticipation(args.anticipate)?,
    };
    let sink = match (args.save, args.spawn, args.connect, args.no_record) {
        (_, _, _, true) => None,
        (Some(path), _, _, _) => Some(Sink::Save(path)),
        (_, true, _, _) => Some(Sink::Spawn),
        (_, _, Some(url), _) => Some(Sink::Connect(url)),
        _ => Some(Sink::Save(gtvp::record::default_path(
            &setup.scene,
            options.planner,
        ))),
    };
    if let Some(f) = args.realtime
        && !(f.is_finite() && f > 0.0)
    {
        bail!("--realtime {f}: must be a positive factor of real time");
    }
    let s = run_observed(
        &setup,
        &options,
        &sink,
        args.trace.as_deref(),
        (args.quiet, args.realtime, args.record_until),
    )?;
    if let Some(p) = &args.summary {
        let json = gtvp::export::summary::summary_json(&s, &setup.scene);
        std::fs::write(p, serde_json::to_string_pretty(&json)?)
            .with_context(|| format!("cannot write {}", p.display()))?;
    }
    if !args.quiet {
        print(&gtvp::export::summary::summary_table(&s, &setup.scene))?;
        if let Some(Sink::Save(p)) = &sink {
            print(&format!(
                "recording: {}\n  view it with `rerun {}` (pip install rerun-sdk==0.36.3)",
                p.display(),
                p.display()
            ))?;
        }
    }
    let failures = s.check_failures();
    if args.check && !failures.is_empty() {
        for f in &failures {
            eprintln!("check failed: {f}");
        }
        return Ok(ExitCode::from(EXIT_CHECK_FAILED));
    }
    Ok(ExitCode::SUCCESS)
}

/// One run with the progress bar, the trace writer and the recorder watching.
fn run_observed(
    setup: &Setup,
    options: &RunOptions,
    sink: &Option<Sink>,
    trace: Option<&Path>,
    (quiet, realtime, record_until): (bool, Option<f64>, Option<f64>),
) -> Result<RunSummary> {
    let scene = &setup.scene;
    let mut recorder = sink
        .as_ref()
        .map(|s| Recorder::new(scene, s).map(|r| r.until(record_until)))
        .transpose()?;
    let total = (options.duration.unwrap_or(scene.duration) / options.dt.unwrap_or(scene.dt))
        .round() as u64;
    let mut progress = Progress {
        bar: None,
        started: std::time::Instant::now(),
        total,
    };
    let mut writer = match trace {
        Some(p) => {
            let f = std::fs::File::create(p)
                .with_context(|| format!("cannot create the trace file {}", p.display()))?;
            Some(gtvp::export::trace::TraceWriter::new(
                std::io::BufWriter::new(f),
            ))
        }
        None => None,
    };
    let mut pacer = realtime.map(|factor| Pacer {
        factor,
        started: std::time::Instant::now(),
    });
    let result = {
        let mut observers: Vec<&mut dyn Observer> = Vec::new();
        if !quiet {
            observers.push(&mut progress);
        }
        if let Some(p) = pacer.as_mut() {
            observers.push(p);
        }
        if let Some(w) = writer.as_mut() {
            observers.push(w);
        }
        if let Some(r) = recorder.as_mut() {
            observers.push(r);
        }
        gtvp::sim::run::run(setup, options, &mut observers)
    };
    if let Some(bar) = progress.bar.take() {
        bar.finish_and_clear();
    }
    let s = result?;
    if let (Some(w), Some(p)) = (writer, trace) {
        w.finish()
            .with_context(|| format!("cannot write the trace file {}", p.display()))?;
    }
    if let Some(r) = recorder {
        r.finish()?;
    }
    Ok(s)
}
