//! Python bindings of the workbench (module `gtvp._native`, wrapped by the
//! `gtvp` package in `python/gtvp`): a scene with its robot and planner
//! parameters, one plan at an instant, a headless run with per-step arrays,
//! and the sweep's trials. Everything is the library's own code: the
//! bindings convert, they do not compute. Lengths cross in the scene's
//! units (as the CLI prints them); errors raise `gtvp.GtvpError` with the
//! CLI's message (file, item, field, line and column).

use std::path::PathBuf;

use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use gtvp::export::plan_json::plan_to_json;
use gtvp::export::summary::summary_json;
use gtvp::named::Named;
use gtvp::planner::{BaselineParams, Plan, PlannerKind};
use gtvp::scene::Setup;
use gtvp::sim::run::{Observer, RunOptions, StepView, run};
use gtvp::sweep::table::results_table;
use gtvp::sweep::{SweepSpec, expand, run_trial};

pyo3::create_exception!(
    _native,
    GtvpError,
    PyValueError,
    "Bad input or a failed run, with the CLI's message."
);

fn error(e: impl std::fmt::Display) -> PyErr {
    GtvpError::new_err(e.to_string())
}

/// A JSON value as the Python object `json.loads` makes of it.
fn to_python<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    let json = py.import("json")?;
    json.call_method1("loads", (v.to_string(),))
}

/// One (n, 2) array of points per Bezier piece.
type Points<'py> = Vec<Bound<'py, PyArray2<f64>>>;

/// A scene with its robot and planner parameters (`gtvp.Scene`).
#[pyclass(module = "gtvp._native", frozen)]
struct Scene {
    setup: Setup,
}

#[pymethods]
impl Scene {
    /// Load a scene by name (as `gtvp scene` takes it) or path; `robot` replaces its URDF.
    #[staticmethod]
    #[pyo3(signature = (name_or_path, robot=None))]
    fn load(name_or_path: &str, robot: Option<PathBuf>) -> PyResult<Scene> {
        let setup = Setup::load(name_or_path, robot.as_deref()).map_err(error)?;
        Ok(Scene { setup })
    }

    #[getter]
    fn name(&self) -> String {
        self.setup.scene.name.clone()
    }

    /// "mm" or "m": the units every length of this scene crosses in.
    #[getter]
    fn units(&self) -> &'static str {
        self.setup.scene.units.symbol()
    }

    #[getter]
    fn duration(&self) -> f64 {
        self.setup.scene.duration
    }

    /// The planner parameters (lengths in the scene's units).
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for t in gtvp::planner::PlannerParams::TUNABLE {
            let per = if t.length {
                self.setup.scene.units.from_si()
            } else {
                1.0
            };
            if let Some(v) = self.setup.params.get(t.range.field) {
                d.set_item(t.range.field, v * per)?;
            }
        }
        Ok(d)
    }

    /// The scene with some tunable planner parameters changed (lengths in
    /// the scene's units), each checked against its range.
    #[pyo3(signature = (**params))]
    fn with_params(&self, params: Option<&Bound<'_, PyDict>>) -> PyResult<Scene> {
        let mut setup = self.setup.clone();
        if let Some(params) = params {
            for (k, v) in params.iter() {
                let field: String = k.extract()?;
                let value: f64 = v.extract()?;
                let length = gtvp::planner::PlannerParams::TUNABLE
                    .iter()
                    .any(|t| t.length && t.range.field == field);
                let si = if length {
                    value * setup.scene.units.to_si()
                } else {
                    value
                };
                setup
                    .params
                    .set(&field, si)
                    .map_err(|e| error(format!("{}: {e}", setup.scene.path.display())))?;
            }
        }
        setup
            .params
            .validate()
            .map_err(|e| error(format!("{}: {e}", setup.scene.path.display())))?;
        Ok(Scene { setup })
    }

    /// The obstacles at `t` (s): name and outline (an (n, 2) array, scene units).
    fn obstacles_at<'py>(
        &self,
        py: Python<'py>,
        t: f64,
    ) -> PyResult<Vec<(String, Bound<'py, PyArray2<f64>>)>> {
        let per = self.setup.scene.units.from_si();
        self.setup
            .scene
            .obstacles_at(t)
            .into_iter()
            .map(|o| {
                let rows: Vec<Vec<f64>> = o
                    .shape
                    .outline(64)
                    .iter()
                    .map(|p| vec![p.x * per, p.y * per])
                    .collect();
                let outline = PyArray2::from_vec2(py, &rows).map_err(error)?;
                Ok((o.name, outline))
            })
            .collect()
    }

    /// Plan once at `t` (s) with a fresh planner: the plan's JSON (as
    /// `gtvp plan --json`, scene units) and its pieces' control points.
    #[pyo3(signature = (t, planner="gtvp", seed=0))]
    fn plan_raw<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        planner: &str,
        seed: u64,
    ) -> PyResult<(Bound<'py, PyAny>, Points<'py>)> {
        if !t.is_finite() {
            return Err(error(format!("t {t}: must be a finite number of seconds")));
        }
        let kind = PlannerKind::parse(planner).map_err(error)?;
        let mut p = self
            .setup
            .planner(kind, &BaselineParams::default(), seed)
            .map_err(error)?;
        let problem = self.setup.scene.problem_at(t);
        let started = std::time::Instant::now();
        let plan: Plan = p.plan(&problem, 0.0);
        let us = started.elapsed().as_secs_f64() * 1e6;
        let units = self.setup.scene.units;
        let json = plan_to_json(&plan, t, units, us);
        let per = units.from_si();
        let pieces = plan
            .pieces
            .iter()
            .map(|b| {
                let rows: Vec<Vec<f64>> = b
                    .points
                    .iter()
                    .map(|p| vec![p.x * per, p.y * per])
                    .collect();
                PyArray2::from_vec2(py, &rows).map_err(error)
            })
            .collect::<PyResult<Vec<_>>>()?;
        Ok((to_python(py, &json)?, pieces))
    }

    /// Run the scene headless (the checked controller): the summary (as
    /// `--summary`, scene units) and per-step arrays. `record` writes the
    /// same Rerun recording as the CLI.
    #[pyo3(signature = (duration=None, planner="gtvp", seed=0, record=None))]
    fn simulate_raw<'py>(
        &self,
        py: Python<'py>,
        duration: Option<f64>,
        planner: &str,
        seed: u64,
        record: Option<PathBuf>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let options = RunOptions {
            duration,
            planner: PlannerKind::parse(planner).map_err(error)?,
            seed,
            ..RunOptions::default()
        };
        let setup = &self.setup;
        let per = setup.scene.units.from_si();
        let mut steps = Steps::default();
        let mut recorder = record
            .map(|p| gtvp::record::Recorder::new(&setup.scene, &gtvp::record::Sink::Save(p)))
            .transpose()
            .map_err(error)?;
        let summary = py.detach(|| {
            let mut observers: Vec<&mut dyn Observer> = vec![&mut steps];
            if let Some(r) = recorder.as_mut() {
                observers.push(r);
            }
            run(setup, &options, &mut observers).map_err(|e| e.to_string())
        });
        let summary = summary.map_err(error)?;
        if let Some(r) = recorder {
            r.finish().map_err(error)?;
        }
        let d = PyDict::new(py);
        d.set_item(
            "summary",
            to_python(py, &summary_json(&summary, &setup.scene))?,
        )?;
        d.set_item("t", PyArray1::from_vec(py, steps.t))?;
        let scaled = |v: Vec<f64>| v.into_iter().map(|x| x * per).collect::<Vec<f64>>();
        d.set_item(
            "min_clearance",
            PyArray1::from_vec(py, scaled(steps.min_clearance)),
        )?;
        let nodes: Vec<Vec<f64>> = steps.node_clearance.into_iter().map(scaled).collect();
        let nodes = if nodes.is_empty() {
            PyArray2::zeros(py, [0, setup.robot.key_node_count()], false)
        } else {
            PyArray2::from_vec2(py, &nodes).map_err(error)?
        };
        d.set_item("node_clearance", nodes)?;
        d.set_item("mode", steps.mode)?;
        Ok(d)
    }
}

/// Per-step arrays of a run.
#[derive(Default)]
struct Steps {
    t: Vec<f64>,
    min_clearance: Vec<f64>,
    node_clearance: Vec<Vec<f64>>,
    mode: Vec<&'static str>,
}

impl Observer for Steps {
    fn on_step(&mut self, v: &StepView<'_>) {
        self.t.push(v.t);
        self.min_clearance.push(v.measurement.min_clearance);
        self.node_clearance
            .push(v.measurement.node_clearance.clone());
        self.mode.push(v.controller.mode().name());
    }
}

/// The number of trials of the spec at `path`, and their ids in trial order.
#[pyfunction]
fn sweep_trials(path: PathBuf) -> PyResult<Vec<String>> {
    let spec = SweepSpec::load(&path).map_err(error)?;
    Ok(expand(&spec).iter().map(|t| t.id()).collect())
}

/// Run the whole sweep at `path` on `jobs` threads (0: one per core): the
/// results table as an Arrow IPC stream, and the trial count that failed.
#[pyfunction]
#[pyo3(signature = (path, jobs=0))]
fn sweep_local<'py>(py: Python<'py>, path: PathBuf, jobs: usize) -> PyResult<Bound<'py, PyBytes>> {
    let spec = SweepSpec::load(&path).map_err(error)?;
    let results = py
        .detach(|| gtvp::sweep::sweep(&spec, jobs, &|_| {}))
        .map_err(error)?;
    ipc(py, &results_table(&results, spec.units))
}

/// Run trial `index` of the spec at `path` alone (what one Ray task does):
/// its row as an Arrow IPC stream.
#[pyfunction]
fn sweep_trial<'py>(py: Python<'py>, path: PathBuf, index: usize) -> PyResult<Bound<'py, PyBytes>> {
    let spec = SweepSpec::load(&path).map_err(error)?;
    let trials = expand(&spec);
    let trial = trials.get(index).ok_or_else(|| {
        error(format!(
            "{}: no trial {index} (the spec has {})",
            path.display(),
            trials.len()
        ))
    })?;
    let result = py.detach(|| {
        let base =
            gtvp::sweep::trial::base_setup(&trial.scene, spec.duration, spec.robot.as_deref())
                .map_err(|e| e.to_string())?;
        Ok::<_, String>(run_trial(&base, trial))
    });
    let result = result.map_err(error)?;
    ipc(py, &results_table(&[result], spec.units))
}

fn ipc<'py>(py: Python<'py>, table: &gtvp::sweep::Table) -> PyResult<Bound<'py, PyBytes>> {
    let batch = table.to_record_batch().map_err(error)?;
    let mut bytes = Vec::new();
    {
        let mut w =
            arrow_ipc::writer::StreamWriter::try_new(&mut bytes, &batch.schema()).map_err(error)?;
        w.write(&batch).map_err(error)?;
        w.finish().map_err(error)?;
    }
    Ok(PyBytes::new(py, &bytes))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Scene>()?;
    m.add_function(wrap_pyfunction!(sweep_trials, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_local, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_trial, m)?)?;
    m.add("GtvpError", m.py().get_type::<GtvpError>())?;
    Ok(())
}
