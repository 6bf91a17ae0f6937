//! Times rapier steps for a robot with all joints driven straight while the feed deploys:
//! `cargo run --release --example physics_probe -- five_obstacles robots/snake.urdf`.
use gtvp::robot::SnakeModel;
use gtvp::scene::Scene;
use gtvp::sim::SimWorld;

fn main() {
    let scene = Scene::load(&std::env::args().nth(1).unwrap_or("five_obstacles".into())).unwrap();
    let urdf = std::env::args()
        .nth(2)
        .map(std::path::PathBuf::from)
        .unwrap_or(scene.robot_urdf.clone());
    let robot = SnakeModel::load(&urdf).unwrap();
    let mut w = SimWorld::new(&scene, &robot, &urdf).unwrap();
    if let Ok(it) = std::env::var("ITER") {
        w.physics.integration_parameters.num_solver_iterations = it.parse().unwrap();
    }
    let steps = 600;
    let t0 = std::time::Instant::now();
    for i in 0..steps {
        let t = i as f64 * scene.dt;
        w.move_obstacles(&scene, t);
        let feed = -robot.body_length() + 0.2 * t;
        w.drive(0, feed, 0.2);
        for j in 0..robot.joints.len() {
            w.drive(j + 1, 0.0, 0.0);
        }
        w.step(t).unwrap();
    }
    let per = t0.elapsed().as_secs_f64() / steps as f64 * 1e6;
    let feed = w.joint_position(&w.feed.clone());
    let tip = w.link_axis(w.links.last().unwrap()).unwrap().1;
    println!(
        "{} links: {per:.1} us per step; feed {feed:.4} (target {:.4}); tip {:?}",
        robot.links.len(),
        -robot.body_length() + 0.2 * 599.0 * scene.dt,
        tip
    );
}
