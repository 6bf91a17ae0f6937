//! Every planner of the comparison on the five-obstacle scene at t = 100 s
//! (Figure 14's instant), the same problem for all: GTVP cold (no memory of
//! earlier ticks) and the sampling baselines with their generators running
//! on from plan to plan, so each iteration is a fresh random search.
//!
//! `cargo bench --bench planners`; `gtvp compare` reports the same
//! comparison with distributions.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use gtvp::planner::{BaselineParams, PlannerKind};
use gtvp::scene::Setup;

// The binary's allocator (src/main.rs), so the figures are the binary's.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn planners(c: &mut Criterion) {
    let setup = Setup::load("five_obstacles", None).expect("the reference scene loads");
    let problem = setup.scene.problem_at(100.0);
    let mut group = c.benchmark_group("plan_five_obstacles_t100");
    for kind in PlannerKind::ALL {
        let mut planner = setup
            .planner(kind, &BaselineParams::default(), 1)
            .expect("valid parameters");
        if kind == PlannerKind::RrtStar {
            group.sample_size(20);
        }
        group.bench_function(kind.name(), |b| {
            b.iter(|| {
                if kind == PlannerKind::Gtvp {
                    // Cold, as in Figure 14's independent runs.
                    planner = setup
                        .planner(kind, &BaselineParams::default(), 1)
                        .expect("valid parameters");
                }
                black_box(planner.plan(black_box(&problem), 0.0))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, planners);
criterion_main!(benches);
