//! The sweep spec (TOML): which scenes, planners, parameter values,
//! controller settings, scene variants and seeds, read once and checked,
//! each error naming the file, the item and the field with line and column
//! (the scene files' [`SceneError`]).
//!
//! ```toml
//! description = "k x n"
//! units = "mm"                      # lengths below and in the results; default "m"
//! duration = 30.0                   # every scene's span (s); default each scene's own
//! scenes = ["five_obstacles"]       # names (as `gtvp scene`) or paths from this file
//! planners = ["gtvp"]               # default ["gtvp"]
//! seeds = [0]                       # sampling planners' seeds; default [0]
//!
//! [[families]]                      # generated scenes, as `gtvp stress` makes them
//! family = "crossing"
//! count = 2
//! seed = 1
//!
//! [planner]                         # a list of values per tunable parameter
//! scale = [1.1, 1.3, 2.0]
//! order = [3, 5, 7]
//!
//! [controller]
//! replan_period = [0.1]
//! adoption = ["checked"]
//!
//! [variants]
//! size_scale = [1.0, 1.5]
//! speed_scale = [1.0]
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use toml::Spanned;

use crate::geometry::Units;
use crate::named::Named;
use crate::planner::{PlannerKind, PlannerParams};
use crate::scene::SceneError;
use crate::scene::family::Family;
use crate::sim::controller::Adoption;
use crate::sim::forecast::Prediction;

/// Most trials a spec may expand to (each is a full run).
pub const MAX_TRIALS: usize = 100_000;
/// Most scenes one `[[families]]` entry may generate.
pub const MAX_GENERATED: usize = 10_000;
/// Longest span a sweep may give its scenes (s).
pub const MAX_DURATION: f64 = 3600.0;

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct SpecFile {
    #[serde(default)]
    description: String,
    units: Option<Spanned<String>>,
    duration: Option<Spanned<f64>>,
    robot: Option<String>,
    #[serde(default)]
    scenes: Vec<Spanned<String>>,
    #[serde(default)]
    families: Vec<FamilyDef>,
    planners: Option<Spanned<Vec<Spanned<String>>>>,
    seeds: Option<Spanned<Vec<u64>>>,
    #[serde(default)]
    planner: BTreeMap<String, Spanned<Vec<f64>>>,
    #[serde(default)]
    controller: ControllerDef,
    #[serde(default)]
    variants: VariantDef,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct FamilyDef {
    family: Spanned<String>,
    count: Spanned<usize>,
    #[serde(default = "first_seed")]
    seed: u64,
}

fn first_seed() -> u64 {
    1
}

#[derive(Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ControllerDef {
    replan_period: Option<Spanned<Vec<f64>>>,
    dt: Option<Spanned<Vec<f64>>>,
    adoption: Option<Spanned<Vec<Spanned<String>>>>,
    prediction: Option<Spanned<Vec<Spanned<String>>>>,
}

#[derive(Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct VariantDef {
    size_scale: Option<Spanned<Vec<f64>>>,
    speed_scale: Option<Spanned<Vec<f64>>>,
}

/// Where a trial's scene comes from.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum SceneSource {
    /// A scene by name or path, as `gtvp scene` takes it.
    File(String),
    /// Scene `index` of a `gtvp stress` family for `seed`.
    Generated {
        family: Family,
        seed: u64,
        index: usize,
    },
}

impl SceneSource {
    /// The scene's name as the results show it: the file's stem, or the
    /// generated scene's (`stress_FAMILY_SEED_INDEX`, as `gtvp stress` names it).
    pub fn name(&self) -> String {
        match self {
            SceneSource::File(s) => Path::new(s)
                .file_stem()
                .map_or(s.clone(), |n| n.to_string_lossy().into_owned()),
            SceneSource::Generated {
                family,
                seed,
                index,
            } => crate::scene::family::scene_name(*family, *seed, *index),
        }
    }
}

/// A checked sweep spec: every list non-empty, every value in its range, SI.
#[derive(Debug, Clone)]
pub struct SweepSpec {
    pub path: PathBuf,
    pub description: String,
    /// The units lengths are written in, in the spec and in the results.
    pub units: Units,
    /// Every scene's span (s), or each scene's own.
    pub duration: Option<f64>,
    /// A URDF replacing every scene's robot.
    pub robot: Option<PathBuf>,
    pub scenes: Vec<SceneSource>,
    pub planners: Vec<PlannerKind>,
    pub seeds: Vec<u64>,
    /// Per swept planner parameter, its values (SI), in [`PlannerParams::TUNABLE`] order.
    pub planner: Vec<(&'static str, Vec<f64>)>,
    /// `None`: the scene's own.
    pub replan_period: Vec<Option<f64>>,
    pub dt: Vec<Option<f64>>,
    pub adoption: Vec<Adoption>,
    pub prediction: Vec<Prediction>,
    pub size_scale: Vec<f64>,
    pub speed_scale: Vec<f64>,
}

impl SweepSpec {
    pub fn load(path: &Path) -> Result<SweepSpec, SceneError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| SceneError::new(path, format!("cannot read the sweep spec: {e}")))?;
        Self::from_str(&text, path)
    }

    /// Parse spec text; `path` names the file in errors and anchors relative scene paths.
    pub fn from_str(text: &str, path: &Path) -> Result<SweepSpec, SceneError> {
        let raw: SpecFile =
            toml::from_str(text).map_err(|e| SceneError::from_toml(&e, text, path))?;
        Reader { text, path }.convert(raw)
    }

    /// How many trials the spec expands to (saturating).
    pub fn trial_count(&self) -> usize {
        let grid: usize = self
            .planner
            .iter()
            .fold(1usize, |n, (_, v)| n.saturating_mul(v.len()));
        [
            self.scenes.len(),
            self.planners.len(),
            self.seeds.len(),
            self.replan_period.len(),
            self.dt.len(),
            self.adoption.len(),
            self.prediction.len(),
            self.size_scale.len(),
            self.speed_scale.len(),
        ]
        .into_iter()
        .fold(grid, usize::saturating_mul)
    }
}

struct Reader<'a> {
    text: &'a str,
    path: &'a Path,
}

impl Reader<'_> {
    fn err(
        &self,
        span: std::ops::Range<usize>,
        item: &str,
        field: &str,
        msg: String,
    ) -> SceneError {
        SceneError::new(self.path, msg)
            .at(self.text, Some(span.start))
            .item(item)
            .field(field)
    }

    fn convert(&self, raw: SpecFile) -> Result<SweepSpec, SceneError> {
        let units = match &raw.units {
            None => Units::Metres,
            Some(u) => Units::parse(u.get_ref()).ok_or_else(|| {
                self.err(
                    u.span(),
                    "sweep",
                    "units",
                    format!("unknown unit `{}`: use \"mm\" or \"m\"", u.get_ref()),
                )
            })?,
        };
        let duration = match &raw.duration {
            None => None,
            Some(d) => Some(self.duration(d, "sweep", "duration")?),
        };
        let mut scenes: Vec<SceneSource> = raw
            .scenes
            .iter()
            .map(|s| SceneSource::File(self.scene_path(s.get_ref())))
            .collect();
        for f in &raw.families {
            scenes.extend(self.family(f)?);
        }
        if scenes.is_empty() {
            return Err(SceneError::new(
                self.path,
                "no scenes: give `scenes = [...]` or at least one `[[families]]` entry",
            )
            .field("scenes"));
        }
        let spec = SweepSpec {
            path: self.path.to_path_buf(),
            description: raw.description,
            units,
            duration,
            robot: raw.robot.as_deref().map(|r| self.relative(r)),
            scenes,
            planners: self.names(&raw.planners, "sweep", "planners", PlannerKind::Gtvp)?,
            seeds: self.seeds(&raw.seeds)?,
            planner: self.planner_grid(&raw.planner, units)?,
            replan_period: self.times(&raw.controller.replan_period, "replan_period")?,
            dt: self.times(&raw.controller.dt, "dt")?,
            adoption: self.names(
                &raw.controller.adoption,
                "[controller]",
                "adoption",
                Adoption::default(),
            )?,
            prediction: self.names(
                &raw.controller.prediction,
                "[controller]",
                "prediction",
                Prediction::default(),
            )?,
            size_scale: self.scales(&raw.variants.size_scale, "size_scale")?,
            speed_scale: self.scales(&raw.variants.speed_scale, "speed_scale")?,
        };
        if spec.trial_count() > MAX_TRIALS {
            return Err(SceneError::new(
                self.path,
                format!(
                    "the spec expands to {} trials; a sweep may have at most {MAX_TRIALS}",
                    spec.trial_count()
                ),
            ));
        }
        Ok(spec)
    }

    /// A path relative to the spec's directory.
    fn relative(&self, p: &str) -> PathBuf {
        let dir = self.path.parent().unwrap_or(Path::new(""));
        dir.join(p)
    }

    /// A scene name stays a name; a path is taken from the spec's directory.
    fn scene_path(&self, s: &str) -> String {
        if s.ends_with(".toml") || s.contains(std::path::MAIN_SEPARATOR) {
            self.relative(s).display().to_string()
        } else {
            s.to_string()
        }
    }

    fn family(&self, f: &FamilyDef) -> Result<Vec<SceneSource>, SceneError> {
        let item = "[[families]]";
        let family = Family::parse(f.family.get_ref())
            .map_err(|m| self.err(f.family.span(), item, "family", m))?;
        let count = *f.count.get_ref();
        if !(1..=MAX_GENERATED).contains(&count) {
            return Err(self.err(
                f.count.span(),
                item,
                "count",
                format!("must be between 1 and {MAX_GENERATED}"),
            ));
        }
        Ok((0..count)
            .map(|index| SceneSource::Generated {
                family,
                seed: f.seed,
                index,
            })
            .collect())
    }

    fn duration(&self, d: &Spanned<f64>, item: &str, field: &str) -> Result<f64, SceneError> {
        let v = *d.get_ref();
        if v.is_finite() && v > 0.0 && v <= MAX_DURATION {
            Ok(v)
        } else {
            Err(self.err(
                d.span(),
                item,
                field,
                format!("{v}: must be a positive number of seconds, at most {MAX_DURATION}"),
            ))
        }
    }

    /// A list of named choices, or `[default]` when absent.
    fn names<T: Named>(
        &self,
        list: &Option<Spanned<Vec<Spanned<String>>>>,
        item: &str,
        field: &str,
        default: T,
    ) -> Result<Vec<T>, SceneError> {
        let Some(list) = list else {
            return Ok(vec![default]);
        };
        self.non_empty(list, item, field)?;
        list.get_ref()
            .iter()
            .map(|s| T::parse(s.get_ref()).map_err(|m| self.err(s.span(), item, field, m)))
            .collect()
    }

    fn non_empty<T>(
        &self,
        list: &Spanned<Vec<T>>,
        item: &str,
        field: &str,
    ) -> Result<(), SceneError> {
        if list.get_ref().is_empty() {
            Err(self.err(
                list.span(),
                item,
                field,
                "must list at least one value".into(),
            ))
        } else {
            Ok(())
        }
    }

    fn seeds(&self, seeds: &Option<Spanned<Vec<u64>>>) -> Result<Vec<u64>, SceneError> {
        let Some(seeds) = seeds else {
            return Ok(vec![0]);
        };
        self.non_empty(seeds, "sweep", "seeds")?;
        Ok(seeds.get_ref().clone())
    }

    /// `[planner]`: each key a tunable parameter, each value a list checked
    /// against the parameter's range (lengths in the spec's units).
    fn planner_grid(
        &self,
        grid: &BTreeMap<String, Spanned<Vec<f64>>>,
        units: Units,
    ) -> Result<Vec<(&'static str, Vec<f64>)>, SceneError> {
        let item = "[planner]";
        let names = || PlannerParams::TUNABLE.map(|t| t.range.field).join(", ");
        if let Some((key, values)) = grid.iter().find(|(k, _)| {
            PlannerParams::TUNABLE
                .iter()
                .all(|t| t.range.field != k.as_str())
        }) {
            return Err(self.err(
                values.span(),
                item,
                key,
                format!("not a tunable parameter: use one of {}", names()),
            ));
        }
        let mut out = Vec::new();
        for tunable in PlannerParams::TUNABLE {
            let field = tunable.range.field;
            let Some(values) = grid.get(field) else {
                continue;
            };
            self.non_empty(values, item, field)?;
            let to_si = if tunable.length { units.to_si() } else { 1.0 };
            let mut si = Vec::new();
            for &v in values.get_ref() {
                let mut probe = PlannerParams::default();
                probe.set(field, v * to_si).map_err(|e| {
                    self.err(
                        values.span(),
                        item,
                        field,
                        format!("{v}: {}", e.requirement),
                    )
                })?;
                si.push(v * to_si);
            }
            out.push((field, si));
        }
        Ok(out)
    }

    /// `[controller]` timings: positive seconds, or `[None]` for the scene's own.
    fn times(
        &self,
        list: &Option<Spanned<Vec<f64>>>,
        field: &str,
    ) -> Result<Vec<Option<f64>>, SceneError> {
        match list {
            None => Ok(vec![None]),
            Some(list) => Ok(self
                .bounded(list, "[controller]", field, "a positive number of seconds")?
                .into_iter()
                .map(Some)
                .collect()),
        }
    }

    /// `[variants]` scales: positive factors, or `[1]`.
    fn scales(
        &self,
        list: &Option<Spanned<Vec<f64>>>,
        field: &str,
    ) -> Result<Vec<f64>, SceneError> {
        match list {
            None => Ok(vec![1.0]),
            Some(list) => self.bounded(list, "[variants]", field, "a positive factor"),
        }
    }

    /// A non-empty list of values in (0, 10].
    fn bounded(
        &self,
        list: &Spanned<Vec<f64>>,
        item: &str,
        field: &str,
        what: &str,
    ) -> Result<Vec<f64>, SceneError> {
        self.non_empty(list, item, field)?;
        list.get_ref()
            .iter()
            .map(|&v| {
                if v.is_finite() && v > 0.0 && v <= 10.0 {
                    Ok(v)
                } else {
                    Err(self.err(
                        list.span(),
                        item,
                        field,
                        format!("{v}: must be {what}, at most 10"),
                    ))
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<SweepSpec, String> {
        SweepSpec::from_str(text, Path::new("sweeps/t.toml")).map_err(|e| e.to_string())
    }

    #[test]
    fn a_spec_expands_to_the_product_of_its_lists_in_si() {
        let spec = parse(
            r#"
units = "mm"
scenes = ["five_obstacles", "crossing"]
[planner]
order = [3, 5]
margin = [40, 60, 80]
[variants]
speed_scale = [1.0, 2.0]
"#,
        )
        .expect("valid");
        assert_eq!(spec.trial_count(), 2 * 2 * 3 * 2);
        assert_eq!(spec.planner[0], ("order", vec![3.0, 5.0]));
        assert_eq!(spec.planner[1].0, "margin");
        assert!((spec.planner[1].1[0] - 0.04).abs() < 1e-12);
        assert_eq!(spec.planners, vec![PlannerKind::Gtvp]);
        assert_eq!(spec.seeds, vec![0]);
    }

    #[test]
    fn bad_values_name_the_file_item_field_and_line() {
        let e = parse("scenes = [\"x\"]\n[planner]\norder = [3, 40]\n").expect_err("order 40");
        assert!(e.starts_with("sweeps/t.toml:3:"), "{e}");
        assert!(
            e.contains("[planner], field `order`: 40: must be between 2 and 12"),
            "{e}"
        );
        let e = parse("scenes = [\"x\"]\n[planner]\nk = [2]\n").expect_err("k");
        assert!(
            e.contains("field `k`: not a tunable parameter: use one of scale"),
            "{e}"
        );
        let e = parse("scenes = [\"x\"]\nplanners = [\"prm\"]\n").expect_err("prm");
        assert!(e.contains("field `planners`: unknown planner `prm`"), "{e}");
        let e = parse("[[families]]\nfamily = \"circles\"\ncount = 0\n").expect_err("count");
        assert!(
            e.contains("[[families]], field `count`: must be between 1"),
            "{e}"
        );
        let e = parse("scenes = [\"x\"]\nseeds = []\n").expect_err("seeds");
        assert!(
            e.contains("field `seeds`: must list at least one value"),
            "{e}"
        );
        let e = parse("scenes = [\"x\"]\n[variants]\nspeed_scale = [-1]\n").expect_err("speed");
        assert!(
            e.contains("[variants], field `speed_scale`: -1: must be a positive"),
            "{e}"
        );
        let e = parse("scene = [\"x\"]\n").expect_err("typo");
        assert!(e.contains("unknown field `scene`"), "{e}");
        assert!(parse("").expect_err("empty").contains("no scenes"));
    }

    #[test]
    fn a_spec_too_large_to_run_is_refused() {
        let e = parse(
            "[[families]]\nfamily = \"circles\"\ncount = 10000\n[planner]\norder = [3,4,5,6,7,8,9,10,11,12,2]\n",
        )
        .expect_err("110000 trials");
        assert!(e.contains("110000 trials"), "{e}");
    }
}
