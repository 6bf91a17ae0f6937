//! Plans the five-obstacle scene every 0.1 s and prints, per tick, the status,
//! repairs, length, clearance and change (a quick look at the planner's behaviour).
use gtvp::planner::GtvpPlanner;
use gtvp::robot::SnakeModel;
use gtvp::scene::Scene;

fn main() {
    let name = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "five_obstacles".into());
    let scene = Scene::load(&name).expect("scene");
    let robot = SnakeModel::load(&scene.robot_urdf).expect("robot");
    let params = scene.planner_params_for(&robot);
    let mut planner = GtvpPlanner::new(params).expect("params");
    let ticks = (scene.duration * 10.0).round() as usize;
    for i in 0..=ticks {
        let t = i as f64 / 10.0;
        let plan = planner.plan(&scene.problem_at(t));
        let m = &plan.metrics;
        if !plan.repairs.is_empty() || i % 10 == 0 {
            println!(
                "t={t:5.1} {:?} repairs={} len={:.1} clr={:.1} R={:.1} change={:.1} {:?}",
                plan.status,
                plan.repairs.len(),
                m.length * 1e3,
                m.certified_clearance * 1e3,
                m.min_radius * 1e3,
                m.change_from_previous.unwrap_or(0.0) * 1e3,
                plan.repairs
                    .iter()
                    .map(|r| format!("{r:?}").chars().take(40).collect::<String>())
                    .collect::<Vec<_>>()
            );
        }
    }
}
