//! `gtvp stress` in the test suite: a seeded run of 100 random scenes over
//! every family, and the regression scenes it found.
//!
//! Completeness is asserted outright (GTVP, construction or guided, finds a
//! valid path at every instant where RRT* with two seeds does, and no path
//! violates its certificate under the independent dense check). Safety of
//! the runs is asserted against the figures measured when the predictive
//! controller landed (a ratchet: they may only improve), since the
//! controller does not yet keep the safety distance in every scene of
//! every seed (none of these 100 comes below it now; one of 500 on seed
//! 4242 does).

use std::path::PathBuf;

use gtvp::planner::PathPlanner;
use gtvp::planner::validity::check_path;
use gtvp::scene::Setup;
use gtvp::stress::dense::dense_clearance;
use gtvp::stress::{StressOptions, Totals, default_robot, stress};

fn options(count: usize, duration: f64) -> StressOptions {
    StressOptions {
        first: 0,
        count,
        seed: 1,
        family: None,
        duration,
        jobs: 0,
        instants: 5,
        out: PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("stress"),
        write_all: false,
        robot: default_robot(),
        anticipation: 0.0,
    }
}

#[test]
fn a_seeded_stress_of_100_scenes_is_complete_and_certified() {
    let outcomes = stress(&options(100, 30.0), &|_| {}).expect("stress runs");
    assert_eq!(outcomes.len(), 100);
    for o in &outcomes {
        assert!(
            !o.failures.iter().any(|f| f.contains("does not load")),
            "{}: {:?}",
            o.name,
            o.failures
        );
        assert_eq!(o.instants.len(), 5, "{}", o.name);
    }
    let t = Totals::of(outcomes.iter());
    eprintln!("{}", gtvp::stress::table(&outcomes));
    assert_eq!(t.silent_violations, 0);
    assert!(t.reference_found >= 450, "{t:?}");
    assert_eq!(t.gtvp_found, t.reference_found, "{t:?}");
    // Every family is drawn, and the blocked family has instants without a path.
    assert_eq!(t.instants, 500);
    assert!(t.reference_found < t.instants, "{t:?}");
    // The ratchet on the runs (seed 1, 30 s): 23 failing scenes of 100 (9
    // with contacts, 2 diverged) when the predictive controller landed; 2
    // (no contact) once every command kept a full retreat open; 1 (14.8 mm)
    // with the deploy cap, the last-way-out deformation and the lag allowance;
    // none (the closest 17.7 mm) by stop 27, before and after its lag rules.
    assert_eq!(t.contact_scenes, 0, "{t:?}");
    assert_eq!(t.below_safety_scenes, 0, "{t:?}");
    assert!(
        t.avoidable_below_safety_scenes <= t.below_safety_scenes,
        "{t:?}"
    );
    assert_eq!(t.diverged_scenes, 0, "{t:?}");
    // The task where nothing forces a retreat (a plan throughout, no side
    // switch; 14 scenes): the tip stays at x_end once there.
    assert!(t.one_class_scenes >= 10, "{t:?}");
    assert!(t.tip_at_end_one_class.is_some_and(|f| f >= 0.95), "{t:?}");
}

#[test]
fn a_scene_run_alone_from_its_index_is_the_one_the_run_made() {
    let short = |first, count| StressOptions {
        first,
        instants: 1,
        ..options(count, 3.0)
    };
    let all = stress(&short(0, 3), &|_| {}).expect("stress runs");
    let alone = stress(&short(2, 1), &|_| {}).expect("stress runs");
    assert_eq!(alone.len(), 1);
    let (a, b) = (&alone[0], &all[2]);
    assert_eq!((a.index, &a.name, &a.text), (b.index, &b.name, &b.text));
    let clearance = |o: &gtvp::stress::SceneOutcome| o.run.as_ref().map(|r| r.min_clearance);
    assert_eq!(clearance(a), clearance(b));
    assert!(clearance(a).is_some(), "{:?}", a.failures);
}

#[test]
fn the_same_seed_generates_the_same_scenes() {
    use gtvp::stress::{Family, generate};
    for family in Family::ALL {
        let a = generate(family, 7, 3, 60.0, "robot.urdf");
        let b = generate(family, 7, 3, 60.0, "robot.urdf");
        let c = generate(family, 8, 3, 60.0, "robot.urdf");
        assert_eq!(a.text, b.text);
        assert_ne!(a.text, c.text);
    }
}

/// Regression: found by `gtvp stress --seed 1`; GTVP refused where RRT*
/// found a passage only a little wider than the margin.
fn guided_fallback_finds_the_narrow_passage(scene: &str, t: f64) {
    let setup = Setup::load(scene, None).expect("scene");
    let margin = setup.params.margin;
    let problem = setup.scene.problem_at(t);
    let mut planner = setup.gtvp().expect("params");
    let plan = planner.plan(&problem, 0.0);
    assert!(plan.is_feasible(), "{:?}", plan.infeasible);
    let check = check_path(&plan.pieces, &problem, margin);
    assert!(check.is_valid(), "{:?}", check.fault());
    let dense = dense_clearance(&plan.pieces, &problem.obstacles, 0.0005);
    assert!(dense >= margin, "dense {dense} margin {margin}");
    assert!(plan.certified_clearance <= dense + 1e-9);
}

#[test]
fn guided_fallback_finds_the_narrow_passage_between_stars() {
    guided_fallback_finds_the_narrow_passage("narrow_passage_stars", 32.27);
}

#[test]
fn guided_fallback_finds_the_narrow_passage_between_stars_2() {
    guided_fallback_finds_the_narrow_passage("narrow_passage_stars_2", 4.81);
}
