//! Trials: the spec's Cartesian product in a fixed order, each named by a
//! stable id, and the one function that runs a trial (the CLI's local
//! sweep and the Python bindings' Ray tasks both call [`run_trial`]).

use std::path::Path;
use std::time::Instant;

use super::spec::{SceneSource, SweepSpec};

use crate::planner::{PlannerKind, PlannerParams};
use crate::scene::family::{Family, generate};
use crate::scene::{Scene, Setup, SetupError};
use crate::sim::controller::Adoption;
use crate::sim::forecast::Prediction;
use crate::sim::run::{RunOptions, RunSummary, run};

/// Span of a generated scene when the spec gives none (s), as `gtvp stress`.
pub const GENERATED_DURATION: f64 = 60.0;

/// One run of the sweep: a scene variant, a planner with its parameters, a
/// controller setting and a seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Position in the spec's product (rows are written in this order).
    pub index: usize,
    pub scene: SceneSource,
    pub size_scale: f64,
    pub speed_scale: f64,
    pub planner: PlannerKind,
    pub seed: u64,
    /// The swept planner parameters' values (SI), in [`PlannerParams::TUNABLE`] order.
    pub params: Vec<(&'static str, f64)>,
    pub replan_period: Option<f64>,
    pub dt: Option<f64>,
    pub adoption: Adoption,
    pub prediction: Prediction,
    pub duration: Option<f64>,
}

impl Trial {
    /// The trial's parameters as one canonical text: every choice that
    /// changes the run, in a fixed order, numbers in Rust's shortest
    /// round-trip form.
    pub fn canonical(&self) -> String {
        let scene = match &self.scene {
            SceneSource::File(s) => format!("scene={s}"),
            SceneSource::Generated {
                family,
                seed,
                index,
            } => format!("family={};scene_seed={seed};index={index}", family.name()),
        };
        let opt = |v: Option<f64>| v.map_or("scene".to_string(), |v| v.to_string());
        let mut s = format!(
            "{scene};size_scale={};speed_scale={};planner={};seed={};duration={};replan_period={};dt={};adoption={};prediction={}",
            self.size_scale,
            self.speed_scale,
            self.planner.name(),
            self.seed,
            opt(self.duration),
            opt(self.replan_period),
            opt(self.dt),
            self.adoption.name(),
            self.prediction.name(),
        );
        for (field, v) in &self.params {
            s += &format!(";{field}={v}");
        }
        s
    }

    /// A stable id: FNV-1a (64 bit) of [`Self::canonical`], in hex. The
    /// same parameters give the same id on any machine and in any order.
    pub fn id(&self) -> String {
        let hash = self
            .canonical()
            .bytes()
            .fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
                (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
            });
        format!("{hash:016x}")
    }

    /// The scene's name as the results show it.
    pub fn scene_name(&self) -> String {
        self.scene.name()
    }

    pub fn family(&self) -> Option<Family> {
        match self.scene {
            SceneSource::Generated { family, .. } => Some(family),
            SceneSource::File(_) => None,
        }
    }
}

/// Every trial of the spec, in order: scenes, then variants (size, speed),
/// planners, the planner grid (in [`PlannerParams::TUNABLE`] order, the last
/// parameter fastest), controller settings, and seeds fastest.
pub fn expand(spec: &SweepSpec) -> Vec<Trial> {
    let mut grid: Vec<Vec<(&'static str, f64)>> = vec![vec![]];
    for (field, values) in &spec.planner {
        grid = grid
            .into_iter()
            .flat_map(|point| {
                values.iter().map(move |&v| {
                    let mut p = point.clone();
                    p.push((*field, v));
                    p
                })
            })
            .collect();
    }
    let mut trials = Vec::with_capacity(spec.trial_count());
    for scene in &spec.scenes {
        for &size_scale in &spec.size_scale {
            for &speed_scale in &spec.speed_scale {
                for &planner in &spec.planners {
                    for params in &grid {
                        for &replan_period in &spec.replan_period {
                            for &dt in &spec.dt {
                                for &adoption in &spec.adoption {
                                    for &prediction in &spec.prediction {
                                        for &seed in &spec.seeds {
                                            trials.push(Trial {
                                                index: trials.len(),
                                                scene: scene.clone(),
                                                size_scale,
                                                speed_scale,
                                                planner,
                                                seed,
                                                params: params.clone(),
                                                replan_period,
                                                dt,
                                                adoption,
                                                prediction,
                                                duration: spec.duration,
                                            });
                                        }
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    trials
}

/// The scene a trial starts from, before its variant: loaded from its file,
/// or generated (with the robot named by absolute path).
pub fn base_setup(
    source: &SceneSource,
    duration: Option<f64>,
    robot: Option<&Path>,
) -> Result<Setup, SetupError> {
    match source {
        SceneSource::File(name) => Setup::load(name, robot),
        SceneSource::Generated {
            family,
            seed,
            index,
        } => {
            let urdf = robot.map_or_else(crate::scene::family::default_robot, Path::to_path_buf);
            let urdf = std::path::absolute(&urdf).unwrap_or(urdf);
            let generated = generate(
                *family,
                *seed,
                *index,
                duration.unwrap_or(GENERATED_DURATION),
                &urdf.display().to_string(),
            );
            let path = Path::new(&generated.name).with_extension("toml");
            let scene = Scene::from_str(&generated.text, &path)?;
            Ok(Setup::new(scene, None)?)
        }
    }
}

/// The setup a trial runs: its variant of `base`, its span, and its planner
/// parameters over the ones the robot implies (a swept `margin` replaces
/// the derived one). An error names the parameter.
pub fn trial_setup(base: &Setup, trial: &Trial) -> Result<Setup, String> {
    let mut scene = base.scene.varied(trial.size_scale, trial.speed_scale);
    if let Some(d) = trial.duration {
        scene.duration = d;
    }
    let mut setup = Setup::with_robot(scene, base.robot.clone(), base.urdf.clone());
    for (field, v) in &trial.params {
        setup.params.set(field, *v).map_err(|e| e.to_string())?;
    }
    setup.params.validate().map_err(|e| e.to_string())?;
    Ok(setup)
}

/// What a trial's run showed, or why it could not run.
#[derive(Debug, Clone)]
pub struct TrialResult {
    pub trial: Trial,
    /// The planner parameters the trial ran with (SI).
    pub params: PlannerParams,
    pub summary: Result<RunSummary, String>,
    pub wall_seconds: f64,
}

impl TrialResult {
    /// A trial fails when it could not run, or the body touched, came below
    /// the safety distance or the physics diverged.
    pub fn failed(&self) -> bool {
        match &self.summary {
            Err(_) => true,
            Ok(s) => s.contact_steps > 0 || s.below_safety_steps > 0 || s.diverged_at.is_some(),
        }
    }
}

/// Run one trial headless from its base setup.
pub fn run_trial(base: &Setup, trial: &Trial) -> TrialResult {
    let started = Instant::now();
    let setup = trial_setup(base, trial);
    let params = setup
        .as_ref()
        .map_or_else(|_| base.params.clone(), |s| s.params.clone());
    let options = RunOptions {
        dt: trial.dt,
        replan_period: trial.replan_period,
        planner: trial.planner,
        seed: trial.seed,
        adoption: trial.adoption,
        prediction: trial.prediction,
        ..RunOptions::default()
    };
    let summary = setup.and_then(|s| run(&s, &options, &mut []).map_err(|e| e.to_string()));
    TrialResult {
        trial: trial.clone(),
        params,
        summary,
        wall_seconds: started.elapsed().as_secs_f64(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> SweepSpec {
        SweepSpec::from_str(
            "scenes = [\"five_obstacles\"]\nseeds = [1, 2]\n[planner]\nscale = [1.2, 1.5]\norder = [3, 5, 7]\n",
            Path::new("t.toml"),
        )
        .expect("valid")
    }

    #[test]
    fn trials_are_the_product_in_order_with_distinct_stable_ids() {
        let trials = expand(&spec());
        assert_eq!(trials.len(), 2 * 3 * 2);
        assert_eq!(trials[0].params, vec![("scale", 1.2), ("order", 3.0)]);
        assert_eq!(trials[1].seed, 2, "seeds vary fastest");
        assert_eq!(trials[2].params, vec![("scale", 1.2), ("order", 5.0)]);
        let mut ids: Vec<String> = trials.iter().map(Trial::id).collect();
        assert_eq!(
            expand(&spec()).iter().map(Trial::id).collect::<Vec<_>>(),
            ids
        );
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), trials.len());
        // Pinned: the id must not change with the Rust version or the machine.
        assert_eq!(
            trials[0].canonical(),
            "scene=five_obstacles;size_scale=1;speed_scale=1;planner=gtvp;seed=1;duration=scene;replan_period=scene;dt=scene;adoption=checked;prediction=observed;scale=1.2;order=3"
        );
        // FNV-1a of that text, computed independently (Python).
        assert_eq!(trials[0].id(), "d91ae382572635a0");
    }

    #[test]
    fn a_swept_margin_replaces_the_derived_one_and_a_bad_combination_is_named() {
        let base = Setup::load("five_obstacles", None).expect("scene");
        let mut trial = expand(&spec()).remove(0);
        trial.params.push(("margin", 0.05));
        let setup = trial_setup(&base, &trial).expect("valid");
        assert_eq!(setup.params.margin, 0.05);
        assert_eq!(setup.params.order, 3);
        trial.params.push(("max_scale", 1.1));
        let e = trial_setup(&base, &trial).expect_err("max_scale below scale");
        assert!(e.contains("max_scale"), "{e}");
    }
}
