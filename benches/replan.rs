//! One GTVP replan of the five-obstacle scene, certification included, at
//! instants of the active window (t = 83..100 s, where the straight line is
//! blocked). The planner is warmed by the plan 0.1 s earlier, as it is when
//! replanning every tick.
//!
//! `cargo bench --bench replan` runs criterion, then times every tick of the
//! window individually (20 passes of 171 ticks) and prints median, p99 and
//! max, which criterion does not report.

use std::hint::black_box;
use std::time::Instant;

use criterion::{BatchSize, Criterion, criterion_group};
use gtvp::planner::{GtvpPlanner, PathPlanner};
use gtvp::scene::{Scene, Setup};

// The binary's allocator (src/main.rs), so the figures are the binary's.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn setup() -> (Scene, GtvpPlanner) {
    let setup = Setup::load("five_obstacles", None).expect("the reference scene loads");
    let planner = setup.gtvp().expect("valid parameters");
    (setup.scene, planner)
}

fn replan(c: &mut Criterion) {
    let (scene, base) = setup();
    let mut group = c.benchmark_group("replan_five_obstacles");
    for t in [83.0, 86.0, 90.0, 94.0, 97.0, 100.0] {
        let problem = scene.problem_at(t);
        let mut warm = base.clone();
        warm.plan(&scene.problem_at(t - 0.1), 0.0);
        group.bench_function(format!("t={t}"), |b| {
            b.iter_batched_ref(
                || warm.clone(),
                |p| black_box(p.plan(black_box(&problem), 0.0)),
                BatchSize::SmallInput,
            )
        });
    }
    group.finish();
}

fn window_percentiles() {
    let (scene, base) = setup();
    let ticks: Vec<f64> = (830..=1000).map(|i| i as f64 / 10.0).collect();
    let problems: Vec<_> = ticks.iter().map(|&t| scene.problem_at(t)).collect();
    let mut times = Vec::with_capacity(ticks.len() * 20);
    for _ in 0..20 {
        let mut planner = base.clone();
        planner.plan(&scene.problem_at(82.9), 0.0);
        for p in &problems {
            let start = Instant::now();
            black_box(planner.plan(black_box(p), 0.0));
            times.push(start.elapsed().as_secs_f64() * 1e6);
        }
    }
    times.sort_by(f64::total_cmp);
    let q = |f: f64| times[((times.len() - 1) as f64 * f).round() as usize];
    println!(
        "replan over t = 83.0..100.0 s, {} plans: median {:.1} us, p99 {:.1} us, max {:.1} us",
        times.len(),
        q(0.5),
        q(0.99),
        q(1.0)
    );
}

criterion_group!(benches, replan);

fn main() {
    benches();
    window_percentiles();
    Criterion::default().configure_from_args().final_summary();
}
