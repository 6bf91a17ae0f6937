//! With hindsight, how much of a scene's time any body could keep its tip at
//! x_end on GTVP's own paths: a reading aid for the task figure of
//! `gtvp stress` (the share of time at x_end), not a bound.
//!
//! The candidates are GTVP's plans, replanned every [`PERIOD`] as the
//! controller does and kept every [`KEEP`]-th. Each is judged at every
//! [`PERIOD`] of the scene against the obstacles of that instant, with the
//! planner's margin and the shared validity rule (a body lying on a path at
//! x_end keeps the safety distance). From `from` (when the run's tip first
//! reached x_end) a dynamic programme over the instants finds the sequence
//! of valid candidates that costs least, where staying on a candidate costs
//! nothing, moving to one within `DEFORM_LIMIT_AT_END` of it everywhere costs
//! nothing (the controller blends such a move at x_end), and any other move
//! costs retracting to where the two part by more than the controller's
//! jump limit and deploying along the new one, at the controller's retreat
//! and deploy speeds. An instant with no valid candidate costs its period
//! and a full deployment after it. The estimate is one minus the cost over
//! the time from `from` to the end.
//!
//! Why not a bound: the candidates are a sample of the paths that exist,
//! and the cost leaves out the time the body takes to change shape and what
//! the obstacles do to it while it retracts; the hindsight (every candidate
//! is judged against where the obstacles will be) is what no controller has.
//!
//! `cargo run --release --example path_cover -- SCENE FROM`
use gtvp::planner::bezier::sample_path;
use gtvp::planner::validity::check_path;
use gtvp::planner::{PathPlanner, PlanningProblem};
use gtvp::robot::ArcLengthPath;
use gtvp::scene::Setup;
use gtvp::sim::controller::{DEFORM_LIMIT_AT_END, JUMP_LIMIT};

/// The controller's replan period and the grid of instants judged (s).
const PERIOD: f64 = 0.1;
/// Every KEEP-th plan becomes a candidate.
const KEEP: usize = 3;
/// Spacing of the samples that compare two paths (m).
const SPACING: f64 = 0.02;

struct Candidate {
    planned_at: f64,
    /// The plan sampled every [`SPACING`].
    path: ArcLengthPath,
    /// Whether the path is valid at each instant.
    valid: Vec<bool>,
}

impl Candidate {
    fn length(&self) -> f64 {
        self.path.length()
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let name = args.next().ok_or("usage: path_cover SCENE FROM")?;
    let from: f64 = args.next().map_or(Ok(0.0), |s| s.parse())?;
    let setup = Setup::load(&name, None)?;
    let scene = &setup.scene;
    let steps = (scene.duration / PERIOD).round() as usize;
    let problems: Vec<PlanningProblem> = (0..=steps)
        .map(|j| scene.problem_at(j as f64 * PERIOD))
        .collect();
    let candidates = candidates(&setup, &problems)?;
    let deploy = scene.task.deploy_speed;
    let retreat = (3.0 * deploy).min(setup.robot.feed.velocity);
    let mut costs = Costs {
        memo: vec![vec![None; candidates.len()]; candidates.len()],
        retreat,
        deploy,
    };
    let first = ((from / PERIOD).ceil() as usize).min(steps);
    let (cost, none) = least_cost(&candidates, &mut costs, first..=steps);
    let window = scene.duration - first as f64 * PERIOD;
    let one_path = candidates
        .iter()
        .filter(|c| c.valid[first..].iter().all(|&v| v))
        .map(|c| c.planned_at)
        .next();
    println!(
        "{}: {} candidates; from {:.1} s: least cost {:.2} s ({:.1} s with no valid candidate), one path valid throughout: {}; estimated share at x_end {:.1} %",
        scene.name,
        candidates.len(),
        first as f64 * PERIOD,
        cost,
        none,
        one_path.map_or("none".to_string(), |t| format!("the plan of {t:.1} s")),
        100.0 * (1.0 - cost / window).clamp(0.0, 1.0)
    );
    Ok(())
}

/// GTVP's plans along the scene, one planner carrying its memory from tick to tick.
fn candidates(
    setup: &Setup,
    problems: &[PlanningProblem],
) -> Result<Vec<Candidate>, Box<dyn std::error::Error>> {
    let mut planner = setup.gtvp()?;
    let margin = setup.params.margin;
    let mut out = Vec::new();
    for (j, problem) in problems.iter().enumerate() {
        let plan = PathPlanner::plan(&mut planner, problem, 0.0);
        if j % KEEP != 0 || !plan.is_feasible() {
            continue;
        }
        let path = ArcLengthPath::from_points(sample_path(&plan.pieces, SPACING));
        let valid = problems
            .iter()
            .map(|p| check_path(&plan.pieces, p, margin).is_valid())
            .collect();
        out.push(Candidate {
            planned_at: j as f64 * PERIOD,
            path,
            valid,
        });
    }
    Ok(out)
}

/// The least total cost (s) of being on a valid candidate at every instant
/// of `instants`, and the time with none valid (s).
fn least_cost(
    candidates: &[Candidate],
    costs: &mut Costs,
    instants: std::ops::RangeInclusive<usize>,
) -> (f64, f64) {
    let deploy = costs.deploy;
    let n = candidates.len();
    // Cost so far of being on each candidate now; infinite where it is not valid.
    let mut best: Option<Vec<f64>> = None;
    let (mut carried, mut none) = (0.0, 0.0);
    for j in instants {
        let valid: Vec<bool> = candidates.iter().map(|c| c.valid[j]).collect();
        if !valid.iter().any(|&v| v) {
            none += PERIOD;
            carried = best
                .take()
                .map_or(carried, |b| b.into_iter().fold(f64::INFINITY, f64::min))
                + PERIOD;
            continue;
        }
        let next: Vec<f64> = (0..n)
            .map(|b| {
                if !valid[b] {
                    return f64::INFINITY;
                }
                match &best {
                    Some(prev) => (0..n)
                        .filter(|&a| prev[a].is_finite())
                        .map(|a| prev[a] + costs.get(candidates, a, b))
                        .fold(f64::INFINITY, f64::min),
                    // The first instant, or the first after none was valid:
                    // from where the body is (at x_end, or retracted).
                    None if carried > 0.0 => carried + candidates[b].length() / deploy,
                    None => 0.0,
                }
            })
            .collect();
        best = Some(next);
    }
    let total = best.map_or(carried, |b| b.into_iter().fold(f64::INFINITY, f64::min));
    (total, none)
}

/// The change costs, computed when first asked for.
struct Costs {
    memo: Vec<Vec<Option<f64>>>,
    retreat: f64,
    deploy: f64,
}

impl Costs {
    fn get(&mut self, candidates: &[Candidate], a: usize, b: usize) -> f64 {
        if a == b {
            return 0.0;
        }
        *self.memo[a][b].get_or_insert_with(|| {
            change_cost(&candidates[a], &candidates[b], self.retreat, self.deploy)
        })
    }
}

/// Moving the body from `a` onto `b` (s): nothing within the blend limit,
/// else retracting along `a` to where `b` departs from it by more than the
/// jump limit, then deploying along `b`.
fn change_cost(a: &Candidate, b: &Candidate, retreat: f64, deploy: f64) -> f64 {
    // Each sample's distance from the other path.
    let gaps = |from: &Candidate, to: &Candidate| -> Vec<f64> {
        let to = &to.path;
        from.path
            .points()
            .iter()
            .map(|&p| {
                to.nearest(p, f64::INFINITY)
                    .map_or(f64::INFINITY, |n| n.distance)
            })
            .collect()
    };
    let (gaps_a, gaps_b) = (gaps(a, b), gaps(b, a));
    let widest = gaps_a.iter().chain(&gaps_b).copied().fold(0.0, f64::max);
    if widest <= DEFORM_LIMIT_AT_END {
        return 0.0;
    }
    let part = |gaps: &[f64], c: &Candidate| {
        gaps.iter()
            .position(|&g| g > JUMP_LIMIT)
            .map_or(c.length(), |i| c.path.arc_lengths()[i])
    };
    let s = part(&gaps_a, a).min(part(&gaps_b, b));
    (a.length() - s).max(0.0) / retreat + (b.length() - s).max(0.0) / deploy
}
