//! The `gtvp` command line. Errors are reported once, here.

use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};

use gtvp::planner::GtvpPlanner;
use gtvp::robot::SnakeModel;
use gtvp::scene::{self, Scene};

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
    },
    /// List the scenes.
    Scenes,
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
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
        } => plan(&scene, at, json, robot),
        Command::Scenes => {
            for (name, path) in scene::list() {
                let line = match Scene::load(&path.display().to_string()) {
                    Ok(s) => format!("{:<16} {}", name, s.description),
                    Err(e) => format!("{name:<16} (does not load: {e})"),
                };
                println!("{line}");
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}

fn plan(scene: &str, at: f64, json: bool, robot: Option<std::path::PathBuf>) -> Result<ExitCode> {
    let scene = Scene::load(scene)?;
    if !at.is_finite() || at < 0.0 || at > scene.duration {
        bail!(
            "--at {at}: must be within the scene's span 0..{} s",
            scene.duration
        );
    }
    let robot = SnakeModel::load(robot.as_deref().unwrap_or(&scene.robot_urdf))?;
    let params = scene.planner_params(
        robot.link_radius(),
        robot.chord_allowance(),
        robot.min_radius(),
    );
    let mut planner = GtvpPlanner::new(params)
        .map_err(anyhow::Error::msg)
        .context("planner parameters")?;
    let started = std::time::Instant::now();
    let plan = planner.plan(&scene.problem_at(at));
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
        println!("scene {} at t = {at} s: {:?}", scene.name, plan.status);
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
                planner.params().order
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
