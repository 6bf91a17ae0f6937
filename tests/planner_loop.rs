//! The one planner interface runs the scene loop with each planner: the
//! same controller, physics and measurement, seeded and reproducible.

use gtvp::planner::PlannerKind;
use gtvp::scene::Setup;
use gtvp::sim::controller::Adoption;
use gtvp::sim::run::{RunOptions, RunSummary, run};

fn run_with(kind: PlannerKind, seed: u64, adoption: Adoption, duration: f64) -> RunSummary {
    let setup = Setup::load("five_obstacles", None).unwrap_or_else(|e| panic!("{e}"));
    let options = RunOptions {
        duration: Some(duration),
        planner: kind,
        seed,
        adoption,
        ..RunOptions::default()
    };
    run(&setup, &options, &mut []).unwrap_or_else(|e| panic!("{}: {e}", kind.name()))
}

/// What a run leaves once the timings are taken out.
fn fingerprint(s: &RunSummary) -> String {
    let mut s = s.clone();
    s.wall_seconds = 0.0;
    s.sim_seconds_per_wall_second = 0.0;
    s.plan_time_us = Default::default();
    s.timing.clear();
    serde_json::to_string(&s).expect("serialisable")
}

#[test]
fn every_planner_drives_the_scene_loop_and_the_checked_controller_keeps_the_body_clear() {
    for kind in PlannerKind::ALL {
        // 12 s: the first deployment (GTVP reaches x_end at 10.4 s) and more than 100 replans.
        let s = run_with(kind, 5, Adoption::Checked, 12.0);
        let what = kind.name();
        assert_eq!(s.planner, what);
        assert_eq!(s.replans, 120, "{what}");
        assert_eq!(s.infeasible_ticks, 0, "{what}");
        // Every replan was timed: no zero or unmeasured time among them.
        let t = &s.plan_time_us;
        assert!(
            t.min > 0.0 && t.min <= t.median && t.median <= t.max && t.max.is_finite(),
            "{what}: {t:?}"
        );
        // Whatever the planner, the checked controller only takes plans that keep the body clear.
        assert_eq!(s.contact_steps, 0, "{what}");
        assert!(
            s.min_clearance.value >= s.safety_distance,
            "{what}: {} m at t = {}",
            s.min_clearance.value,
            s.min_clearance.t
        );
        assert_eq!(s.diverged_at, None, "{what}");
        if kind == PlannerKind::Gtvp {
            assert!(
                s.deployed_at.is_some_and(|t| t < 11.0),
                "{:?}",
                s.deployed_at
            );
            assert_eq!(s.rejected_ticks, 0);
        } else {
            // Random paths 0.1 s apart differ by far more than the 30 mm a
            // key node may jump: refused, or taken as checked deformations.
            assert!(
                s.rejected_ticks + s.deformations > 10,
                "{what}: {} rejected, {} deformations",
                s.rejected_ticks,
                s.deformations
            );
        }
    }
}

#[test]
fn following_every_rrt_plan_bends_the_snake_past_its_limits_where_gtvp_needs_no_clamping() {
    let gtvp = run_with(PlannerKind::Gtvp, 1, Adoption::Always, 12.0);
    let rrt = run_with(PlannerKind::Rrt, 1, Adoption::Always, 12.0);
    assert_eq!(gtvp.clamped_steps, 0);
    assert!(gtvp.largest_deflection < 90f64.to_radians());
    assert!(rrt.clamped_steps > 0, "{}", rrt.clamped_steps);
    assert!(rrt.largest_deflection > 90f64.to_radians());
    assert_eq!(rrt.rejected_ticks, 0, "every feasible plan is taken");
}

#[test]
fn a_seeded_sampling_run_repeats_and_another_seed_differs() {
    let a = run_with(PlannerKind::RrtConnect, 9, Adoption::Checked, 4.0);
    let b = run_with(PlannerKind::RrtConnect, 9, Adoption::Checked, 4.0);
    let c = run_with(PlannerKind::RrtConnect, 10, Adoption::Checked, 4.0);
    assert_eq!(fingerprint(&a), fingerprint(&b));
    assert_ne!(fingerprint(&a), fingerprint(&c));
}
