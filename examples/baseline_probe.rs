//! Plan time and path length of the sampling baselines at one instant, over
//! a range of their main parameter, 50 seeds each:
//! `cargo run --release --example baseline_probe -- [SCENE] [T] [MARGIN_MM]`.
//! RRT-Connect over its step (the `rrt` crate checks points only, so the
//! step trades speed for the clearance demanded at the points), RRT* over
//! its sample budget. MARGIN_MM overrides the robot's centre-line margin (the
//! spec's 35 mm, say, to compare with other planners' published figures).

use std::time::Instant;

use gtvp::planner::{BaselineParams, PlannerKind};
use gtvp::scene::Setup;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let setup = Setup::load(args.get(1).map_or("five_obstacles", |s| s.as_str()), None)?;
    let scene = &setup.scene;
    let t: f64 = args.get(2).map_or(Ok(100.0), |s| s.parse())?;
    let mut params = setup.params.clone();
    if let Some(m) = args.get(3) {
        params.margin = m.parse::<f64>()? / 1e3;
    }
    let problem = scene.problem_at(t);
    println!(
        "{} at t = {t} s, margin {:.1} mm, 50 seeds each",
        scene.name,
        params.margin * 1e3
    );
    let probe = |kind: PlannerKind, what: String, baseline: BaselineParams| {
        let (mut times, mut lengths) = (vec![], vec![]);
        for seed in 0..50 {
            let Ok(mut p) = kind.build(&params, &baseline, seed) else {
                return;
            };
            let started = Instant::now();
            let plan = p.plan(&problem, 0.0);
            times.push(started.elapsed().as_secs_f64() * 1e6);
            if plan.is_feasible() {
                lengths.push(plan.metrics().length * 1e3);
            }
        }
        times.sort_by(f64::total_cmp);
        lengths.sort_by(f64::total_cmp);
        println!(
            "{:<12} {what:<22} median {:>9.1} us, length median {:>5.0} mm, feasible {}/50",
            kind.name(),
            times[25],
            lengths.get(lengths.len() / 2).copied().unwrap_or(f64::NAN),
            lengths.len()
        );
    };
    for step in [0.025, 0.05, 0.1, 0.15] {
        let point = (params.margin.powi(2) + step * step / 4.0).sqrt();
        probe(
            PlannerKind::RrtConnect,
            format!("step {:.0} (points {:.1})", step * 1e3, point * 1e3),
            BaselineParams {
                connect_step: step,
                ..BaselineParams::default()
            },
        );
    }
    for samples in [1000, 3000, 10_000] {
        probe(
            PlannerKind::RrtStar,
            format!("{samples} samples"),
            BaselineParams {
                star_samples: samples,
                ..BaselineParams::default()
            },
        );
    }
    Ok(())
}
