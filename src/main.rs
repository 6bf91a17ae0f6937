//! The `gtvp` command line. Errors are reported once, here.

use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};

use gtvp::planner::{BaselineParams, PlannerKind};
use gtvp::record::{Recorder, Sink};
use gtvp::robot::SnakeModel;
use gtvp::scene::{self, Scene};
use gtvp::sim::controller::Adoption;
use gtvp::sim::run::{Observer, RunOptions, StepView};
use std::path::PathBuf;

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
    Plan {
        /// Scene name (scenes/NAME.toml) or path.
        scene: String,
        /// Time of the plan (s).
        #[arg(long, default_value_t = 0.0)]
        at: f64,
        /// Print the plan as JSON (scene units).
        #[arg(long)]
        json: bool,
        /// Robot URDF instead of the scene's.
        #[arg(long)]
        robot: Option<std::path::PathBuf>,
        /// Planner: gtvp, rrt, rrt-connect or rrt-star.
        #[arg(long, default_value = "gtvp")]
        planner: PlannerKind,
        /// Seed of a sampling planner's random numbers.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Simulate a scene: the snake follows the replanned path among the moving obstacles.
    Scene {
        /// Scene name (scenes/NAME.toml) or path.
        scene: String,
        /// Simulated span (s); the scene's by default.
        #[arg(long)]
        duration: Option<f64>,
        /// Physics step (s).
        #[arg(long)]
        dt: Option<f64>,
        /// Replan period (s); at most dt replans every step.
        #[arg(long)]
        replan_period: Option<f64>,
        /// Robot URDF instead of the scene's.
        #[arg(long)]
        robot: Option<PathBuf>,
        /// Planner the controller replans with: gtvp, rrt, rrt-connect or rrt-star.
        #[arg(long, default_value = "gtvp")]
        planner: PlannerKind,
        /// Seed of a sampling planner's random numbers (same seed, same run).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// When a new plan is taken: `checked` (the body stays clear and does not
        /// jump) or `always` (every feasible plan, the paper's protocol; unsafe).
        #[arg(long, default_value = "checked")]
        adopt: Adoption,
        /// How the controller predicts the obstacles: `observed` (from their
        /// observed poses, as a robot would) or `laws` (an oracle reading the
        /// scene's motion laws, to compare against).
        #[arg(long, default_value = "observed")]
        predict: gtvp::sim::forecast::Prediction,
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
    },
    /// Compare GTVP with RRT, RRT-Connect and RRT* (the paper's Tables 1-2 and
    /// Figures 9, 13, 14): writes tables, SVG plots, results.json and report.md.
    Compare {
        /// Scene name (scenes/NAME.toml) or path.
        scene: String,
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
        /// Robot URDF instead of the scene's.
        #[arg(long)]
        robot: Option<PathBuf>,
        /// RRT* samples per plan.
        #[arg(long, default_value_t = BaselineParams::default().star_samples)]
        star_samples: usize,
    },
    /// Random scene families: plan each at random instants (against RRT*) and
    /// run it headless, in parallel; failing scenes are written to OUT.
    Stress {
        /// Scenes to generate.
        #[arg(long, default_value_t = 100)]
        count: usize,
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
        /// Robot URDF (default: robots/snake.urdf).
        #[arg(long)]
        robot: Option<PathBuf>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// List the scenes.
    Scenes,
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
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Plan {
            scene,
            at,
            json,
            robot,
            planner,
            seed,
        } => plan(&scene, at, json, robot, planner, seed),
        Command::Scene {
            scene,
            duration,
            dt,
            replan_period,
            robot,
            planner,
            seed,
            adopt,
            predict,
            summary,
            trace,
            check,
            quiet,
            save,
            spawn,
            connect,
            no_record,
        } => {
            let options = RunOptions {
                duration,
                dt,
                replan_period,
                robot,
                planner,
                seed,
                baseline: BaselineParams::default(),
                adoption: adopt,
                prediction: predict,
            };
            let sink = match (save, spawn, connect, no_record) {
                (_, _, _, true) => None,
                (Some(path), _, _, _) => Some(Sink::Save(path)),
                (_, true, _, _) => Some(Sink::Spawn),
                (_, _, Some(url), _) => Some(Sink::Connect(url)),
                _ => Some(Sink::Save(PathBuf::new())),
            };
            simulate(&scene, &options, summary, trace, check, quiet, sink)
        }
        Command::Compare {
            scene,
            window,
            runs,
            seed,
            out,
            robot,
            star_samples,
        } => {
            let scene = Scene::load(&scene)?;
            let window = window.unwrap_or(((scene.duration - 10.0).max(0.0), scene.duration));
            let out = out.unwrap_or_else(|| PathBuf::from("compare").join(&scene.name));
            let options = gtvp::compare::CompareOptions {
                window,
                runs,
                seed,
                out: out.clone(),
                robot,
                baseline: BaselineParams {
                    star_samples,
                    ..BaselineParams::default()
                },
            };
            let started = std::time::Instant::now();
            let r = gtvp::compare::compare(&scene, &options, &mut |stage| {
                eprintln!("[{:6.1} s] {stage}", started.elapsed().as_secs_f64());
            })?;
            println!("{}", gtvp::compare::report::table1(&r));
            println!("{}", gtvp::compare::report::table2(&r));
            println!(
                "wrote {} in {}",
                gtvp::compare::FILES.join(", "),
                out.display()
            );
            Ok(ExitCode::SUCCESS)
        }
        Command::Stress {
            count,
            seed,
            family,
            duration,
            jobs,
            instants,
            out,
            robot,
            quiet,
        } => {
            let options = gtvp::stress::StressOptions {
                count,
                seed,
                family,
                duration,
                jobs,
                instants,
                out,
                robot: robot.unwrap_or_else(gtvp::stress::default_robot),
            };
            stress(&options, quiet)
        }
        Command::Scenes => {
            use std::io::Write as _;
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
    }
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

fn plan(
    scene: &str,
    at: f64,
    json: bool,
    robot: Option<std::path::PathBuf>,
    kind: PlannerKind,
    seed: u64,
) -> Result<ExitCode> {
    let scene = Scene::load(scene)?;
    if !at.is_finite() || at < 0.0 || at > scene.duration {
        bail!(
            "--at {at}: must be within the scene's span 0..{} s",
            scene.duration
        );
    }
    let robot = SnakeModel::load(robot.as_deref().unwrap_or(&scene.robot_urdf))?;
    let params = scene.planner_params_for(&robot);
    let mut planner = kind
        .build(&params, &BaselineParams::default(), seed)
        .map_err(anyhow::Error::msg)
        .context("planner parameters")?;
    let started = std::time::Instant::now();
    let plan = planner.plan(&scene.problem_at(at), 0.0);
    let micros = started.elapsed().as_secs_f64() * 1e6;
    let k = scene.units.from_si();
    let unit = scene.units.symbol();
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(&gtvp::export::plan_json::plan_to_json(
                &plan, at, k, unit, micros
            ))?
        );
    } else {
        let m = &plan.metrics;
        println!(
            "scene {} at t = {at} s, {}: {:?}",
            scene.name,
            kind.label(),
            plan.status
        );
        println!(
            "  margin {:.1} {unit}, certified clearance {:.1} {unit}",
            plan.margin * k,
            m.certified_clearance * k
        );
        if plan.is_feasible() {
            println!(
                "  length {:.1} {unit}, min radius {:.1} {unit}, {:?}, {} pieces of order {}",
                m.length * k,
                m.min_radius * k,
                m.continuity,
                plan.pieces.len(),
                plan.pieces.first().map_or(0, |p| p.degree())
            );
        }
        for o in plan.obstacles.iter().filter(|o| o.blocking) {
            println!(
                "  {:<10} blocking, side {:?}, k = {:.2}",
                o.name,
                o.side.unwrap_or(gtvp::planner::Side::Left),
                o.scale.unwrap_or(0.0)
            );
        }
        for r in &plan.repairs {
            println!("  repair: {r:?}");
        }
        if let Some(i) = &plan.infeasible {
            println!(
                "  infeasible: {} (blocking: {})",
                i.reason,
                i.blocking.join(", ")
            );
        }
        println!("  planned in {micros:.0} us");
    }
    Ok(if plan.is_feasible() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(2)
    })
}

fn stress(options: &gtvp::stress::StressOptions, quiet: bool) -> Result<ExitCode> {
    if !(options.duration.is_finite() && options.duration > 0.0 && options.duration <= 3600.0) {
        bail!(
            "--duration {}: must be a positive number of seconds, at most 3600",
            options.duration
        );
    }
    if options.count == 0 || options.instants == 0 {
        bail!("--count and --instants must be at least 1");
    }
    let bar = indicatif::ProgressBar::new(options.count as u64);
    if quiet {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} scenes  {msg}  eta {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let failed = std::sync::atomic::AtomicUsize::new(0);
    let started = std::time::Instant::now();
    let outcomes = gtvp::stress::stress(options, &|o| {
        if o.failed() {
            let n = failed.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            bar.set_message(format!("{n} failed"));
        }
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    std::fs::create_dir_all(&options.out)
        .with_context(|| format!("cannot create {}", options.out.display()))?;
    let results = options.out.join("results.json");
    let json = serde_json::json!({
        "seed": options.seed,
        "count": options.count,
        "duration": options.duration,
        "instants": options.instants,
        "wall_seconds": wall,
        "totals": gtvp::stress::Totals::of(outcomes.iter()),
        "scenes": outcomes,
    });
    std::fs::write(&results, serde_json::to_string_pretty(&json)?)
        .with_context(|| format!("cannot write {}", results.display()))?;
    println!("{}", gtvp::stress::table(&outcomes));
    let failing: Vec<&gtvp::stress::SceneOutcome> =
        outcomes.iter().filter(|o| o.failed()).collect();
    println!(
        "{} scenes in {wall:.1} s; results in {}",
        outcomes.len(),
        results.display()
    );
    if failing.is_empty() {
        return Ok(ExitCode::SUCCESS);
    }
    for o in &failing {
        eprintln!(
            "failed: {} ({}): {}",
            o.name,
            options.out.join(format!("{}.toml", o.name)).display(),
            o.failures.join("; ")
        );
    }
    Ok(ExitCode::from(3))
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
            let bar = indicatif::ProgressBar::new(self.total);
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} steps  t = {msg} s  eta {eta}",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            self.bar = Some(bar);
        }
        if let Some(bar) = &self.bar
            && v.step.is_multiple_of(30)
        {
            bar.set_position(v.step as u64);
            bar.set_message(format!("{:.1}", v.t));
        }
    }
}

fn simulate(
    name: &str,
    options: &RunOptions,
    summary: Option<PathBuf>,
    trace: Option<PathBuf>,
    check: bool,
    quiet: bool,
    sink: Option<Sink>,
) -> Result<ExitCode> {
    let scene = Scene::load(name)?;
    // An empty save path stands for the default file.
    let sink = sink.map(|s| match s {
        Sink::Save(p) if p.as_os_str().is_empty() => {
            Sink::Save(gtvp::record::default_path(&scene, options.planner))
        }
        other => other,
    });
    let mut recorder = match &sink {
        Some(s) => Some(Recorder::new(&scene, s)?),
        None => None,
    };
    let total = (options.duration.unwrap_or(scene.duration) / options.dt.unwrap_or(scene.dt))
        .round() as u64;
    let mut progress = Progress {
        bar: None,
        started: std::time::Instant::now(),
        total,
    };
    let mut writer = match &trace {
        Some(p) => {
            let f = std::fs::File::create(p)
                .with_context(|| format!("cannot create the trace file {}", p.display()))?;
            Some(gtvp::export::trace::TraceWriter::new(
                std::io::BufWriter::new(f),
            ))
        }
        None => None,
    };
    let result = {
        let mut observers: Vec<&mut dyn Observer> = Vec::new();
        if !quiet {
            observers.push(&mut progress);
        }
        if let Some(w) = writer.as_mut() {
            observers.push(w);
        }
        if let Some(r) = recorder.as_mut() {
            observers.push(r);
        }
        gtvp::sim::run::run(&scene, options, &mut observers)
    };
    if let Some(bar) = progress.bar.take() {
        bar.finish_and_clear();
    }
    let s = result?;
    if let (Some(w), Some(p)) = (writer, &trace) {
        w.finish()
            .with_context(|| format!("cannot write the trace file {}", p.display()))?;
    }
    if let Some(r) = recorder {
        r.finish()?;
    }
    if let Some(p) = &summary {
        let json = gtvp::export::summary::summary_json(&s, &scene);
        std::fs::write(p, serde_json::to_string_pretty(&json)?)
            .with_context(|| format!("cannot write {}", p.display()))?;
    }
    if !quiet {
        println!("{}", gtvp::export::summary::summary_table(&s, &scene));
        if let Some(Sink::Save(p)) = &sink {
            println!(
                "recording: {}\n  view it with `rerun {}` (pip install rerun-sdk==0.36.3)",
                p.display(),
                p.display()
            );
        }
    }
    let failures = s.check_failures();
    if check && !failures.is_empty() {
        for f in &failures {
            eprintln!("check failed: {f}");
        }
        return Ok(ExitCode::from(3));
    }
    Ok(ExitCode::SUCCESS)
}
