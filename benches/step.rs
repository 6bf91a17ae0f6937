//! The parts of a run on the five-obstacle scene, each on its own (issue
//! 10's budget): one rapier physics step of the world (the 18-link
//! multibody and the five kinematic prisms), one measurement of the
//! simulated bodies (parry3d), then whole runs replanning every physics
//! step, headless and recorded to an .rrd file, whose own time budget gives
//! the controller's replan and whose wall times give the recording's cost.
//!
//! `cargo bench --bench step` runs criterion for the step, the measurement
//! and the joint options of the physics, then the runs, and prints the
//! figures the README quotes.

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group};
use gtvp::record::{Recorder, Sink};
use gtvp::scene::Setup;
use gtvp::sim::SimWorld;
use gtvp::sim::measure::measure;
use gtvp::sim::run::{Observer, RunOptions, RunSummary, run};

// The binary's allocator (src/main.rs), so the figures are the binary's.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn setup() -> Setup {
    Setup::load("five_obstacles", None).expect("the reference scene loads")
}

fn physics_and_measurement(c: &mut Criterion) {
    let setup = setup();
    let scene = &setup.scene;
    let mut world = SimWorld::new(scene, &setup.robot, &setup.urdf).expect("the world builds");
    let shapes: Vec<_> = scene.obstacles.iter().map(|o| o.shape.clone()).collect();
    // The obstacles move on along their laws while the snake holds.
    let mut t = 0.0;
    c.bench_function("physics_step_five_obstacles", |b| {
        b.iter(|| {
            t += scene.dt;
            world.move_obstacles(scene, t);
            world.step(t).expect("the step runs");
        })
    });
    c.bench_function("measure_five_obstacles", |b| {
        b.iter(|| black_box(measure(black_box(&world), &shapes)))
    });
}

/// The options for the snake's joints in rapier, on the bare URDF chain (no
/// obstacles, no motors, gravity along the revolute axes): the reduced-
/// coordinate multibody the world uses, with one solver iteration (the
/// world's) and four (rapier's default), against impulse joints between
/// free bodies with the same iterations. What a step costs, not how well
/// each tracks.
fn physics_options(c: &mut Criterion) {
    use rapier3d::prelude::*;
    use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot};
    let setup = setup();
    let options = || UrdfLoaderOptions {
        create_colliders_from_collision_shapes: true,
        make_roots_fixed: true,
        ..Default::default()
    };
    let mut group = c.benchmark_group("physics_options_snake");
    for (name, multibody, iterations) in [
        ("multibody_1_iteration", true, 1),
        ("multibody_4_iterations", true, 4),
        ("impulse_joints_1_iteration", false, 1),
        ("impulse_joints_4_iterations", false, 4),
    ] {
        let (robot, _) =
            UrdfRobot::from_file(&setup.urdf, options(), None).expect("the URDF loads");
        let mut world = PhysicsWorld::new();
        world.gravity = rapier3d::math::Vector::new(0.0, 0.0, -9.81);
        world.integration_parameters.dt = setup.scene.dt as rapier3d::math::Real;
        world.integration_parameters.num_solver_iterations = iterations;
        if multibody {
            robot.insert_using_multibody_joints(
                &mut world.bodies,
                &mut world.colliders,
                &mut world.multibody_joints,
                UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
            );
        } else {
            robot.insert_using_impulse_joints(
                &mut world.bodies,
                &mut world.colliders,
                &mut world.impulse_joints,
            );
        }
        for (_, body) in world.bodies.iter_mut() {
            *body.activation_mut() = RigidBodyActivation::cannot_sleep();
        }
        group.bench_function(name, |b| b.iter(|| world.step()));
    }
    group.finish();
}

/// The scene replanning every physics step, watched by `observers`.
fn run_every_step(setup: &Setup, observers: &mut [&mut dyn Observer]) -> RunSummary {
    let options = RunOptions {
        replan_period: Some(setup.scene.dt),
        ..Default::default()
    };
    run(setup, &options, observers).expect("the run completes")
}

fn whole_runs() {
    let setup = setup();
    let headless = run_every_step(&setup, &mut []);
    println!(
        "five_obstacles, 100 s replanning every step, headless: {:.2} s wall, {:.0}x real time",
        headless.wall_seconds, headless.sim_seconds_per_wall_second
    );
    let r = &headless.plan_time_us;
    println!(
        "  controller replan (plan, placing, checks, retries): median {:.1} us, p99 {:.1} us, max {:.0} us",
        r.median, r.p99, r.max
    );
    for part in &headless.timing {
        println!(
            "  {:<24} median {:>7.1} us, p99 {:>7.1} us, total {:.3} s",
            part.part.name(),
            part.us.median,
            part.us.p99,
            part.total_s
        );
    }

    let rrd = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("bench_five_obstacles.rrd");
    let started = Instant::now();
    let mut recorder = Recorder::new(&setup.scene, &Sink::Save(rrd)).expect("the recording opens");
    let recorded = run_every_step(&setup, &mut [&mut recorder]);
    recorder.finish().expect("the recording is written");
    let wall = started.elapsed().as_secs_f64();
    println!(
        "  recorded to an .rrd: {wall:.2} s wall ({:.2} s in the run), {:.2}x the headless run, {:.1} us per physics step more",
        recorded.wall_seconds,
        wall / headless.wall_seconds,
        (wall - headless.wall_seconds) / recorded.steps as f64 * 1e6
    );
}

criterion_group!(benches, physics_and_measurement, physics_options);

fn main() {
    benches();
    whole_runs();
    Criterion::default().configure_from_args().final_summary();
}
