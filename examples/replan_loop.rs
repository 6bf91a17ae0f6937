//! Replans the five-obstacle scene's active window repeatedly (for profiling).
use gtvp::planner::GtvpPlanner;
use gtvp::robot::SnakeModel;
use gtvp::scene::Scene;

fn main() {
    let scene = Scene::load("five_obstacles").expect("scene");
    let robot = SnakeModel::load(&scene.robot_urdf).expect("robot");
    let params = scene.planner_params_for(&robot);
    let problems: Vec<_> = (830..=1000)
        .map(|i| scene.problem_at(i as f64 / 10.0))
        .collect();
    let mut planner = GtvpPlanner::new(params).expect("params");
    let passes: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(50);
    let mut n = 0;
    for _ in 0..passes {
        for p in &problems {
            n += planner.plan(p).pieces.len();
        }
    }
    println!("{n}");
}
