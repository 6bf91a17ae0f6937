//! Plan time and path length of a sampling baseline at one instant, for a
//! range of one parameter: `cargo run --release --example baseline_probe -- SCENE T`.

use std::time::Instant;

use gtvp::planner::{BaselineParams, PlannerKind};
use gtvp::robot::SnakeModel;
use gtvp::scene::Scene;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let scene = Scene::load(args.get(1).map_or("five_obstacles", |s| s.as_str()))?;
    let t: f64 = args.get(2).map_or(Ok(100.0), |s| s.parse())?;
    let robot = SnakeModel::load(&scene.robot_urdf)?;
    let params = scene.planner_params_for(&robot);
    let problem = scene.problem_at(t);
    for step in [0.025, 0.05, 0.1, 0.15] {
        let baseline = BaselineParams {
            connect_step: step,
            ..BaselineParams::default()
        };
        let (mut times, mut lengths) = (vec![], vec![]);
        for seed in 0..200 {
            let mut p = PlannerKind::RrtConnect.build(&params, &baseline, seed)?;
            let started = Instant::now();
            let plan = p.plan(&problem, 0.0);
            times.push(started.elapsed().as_secs_f64() * 1e6);
            if plan.is_feasible() {
                lengths.push(plan.metrics.length * 1e3);
            }
        }
        times.sort_by(f64::total_cmp);
        lengths.sort_by(f64::total_cmp);
        println!(
            "rrt-connect step {:.0} mm: median {:.1} us, length median {:.0} mm, feasible {}/200",
            step * 1e3,
            times[100],
            lengths.get(lengths.len() / 2).copied().unwrap_or(f64::NAN),
            lengths.len()
        );
    }
    Ok(())
}
