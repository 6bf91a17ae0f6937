//! Fuzzed scene files: every shipped scene mutated (numbers made extreme,
//! NaN or infinite; motion laws undefined or infinite at some instant;
//! degenerate shapes; many obstacles; lines dropped; text cut short), then
//! loaded, planned at several instants and run for a few steps. Every case
//! ends with a result or an error that names the file, never a panic, and
//! the whole test stays under a memory cap (this binary's allocator refuses
//! to grow past it, which aborts the test).
//!
//! 1000 cases from a fixed seed (deterministic).

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use gtvp::planner::PathPlanner;
use gtvp::robot::SnakeModel;
use gtvp::scene::{Scene, Setup};
use gtvp::sim::run::{RunOptions, run};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use proptest::test_runner::{Config, RngAlgorithm, RngSeed, TestRng, TestRunner};

/// The most this test binary may hold allocated at once.
const MEMORY_CAP: usize = 3 << 30;

struct Capped;

static ALLOCATED: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator; only counts and refuses.
unsafe impl GlobalAlloc for Capped {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if ALLOCATED.fetch_add(layout.size(), Ordering::Relaxed) + layout.size() > MEMORY_CAP {
            ALLOCATED.fetch_sub(layout.size(), Ordering::Relaxed);
            return std::ptr::null_mut();
        }
        // SAFETY: the caller's layout contract is passed on unchanged.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        ALLOCATED.fetch_sub(layout.size(), Ordering::Relaxed);
        // SAFETY: `ptr` came from `alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Capped = Capped;

fn project() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The shipped scenes' texts, with the robot path made absolute.
fn bases() -> Vec<(String, String)> {
    let urdf = project().join("robots/snake.urdf");
    let mut out = Vec::new();
    let mut paths: Vec<PathBuf> = std::fs::read_dir(project().join("scenes"))
        .expect("scenes")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    for p in paths {
        let text = std::fs::read_to_string(&p).expect("scene text");
        let text = text.replace(
            "\"../robots/snake.urdf\"",
            &format!("{:?}", urdf.display().to_string()),
        );
        let name = p.file_stem().and_then(|s| s.to_str()).unwrap_or("scene");
        out.push((name.to_string(), text));
    }
    out
}

/// One mutation of a scene text.
#[derive(Debug, Clone)]
enum Mutation {
    /// Replace the k-th number with a hostile value.
    Number(usize, &'static str),
    /// Replace the k-th motion law with a hostile expression.
    Law(usize, &'static str),
    /// Repeat the first obstacle this many times (renamed).
    Many(usize),
    /// Replace the k-th shape with a degenerate one.
    Shape(usize, &'static str),
    /// Drop the k-th line.
    DropLine(usize),
    /// Cut the text at this fraction of its length.
    Cut(f64),
}

const NUMBERS: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "0",
    "-0.0",
    "1e-300",
    "-1",
    "1e12",
    "-1e12",
    "9223372036854775807",
    "-9223372036854775808",
    "3.5",
    "1e9",
    "0.0001",
];

const LAWS: &[&str] = &[
    "1/(t-5)",
    "1/(t - 12.345)",
    "sqrt(t-3)",
    "ln(t)",
    "1e308*t*t",
    "tan(t)",
    "exp(t*100)",
    "0/0",
    "t^1000",
    "1e12",
    "-1e12 + t",
    "1000*signum(t-10)",
    "floor(t)*500",
];

const SHAPES: &[&str] = &[
    "{ type = \"polygon\", vertices = [[0, 0], [1, 0], [2, 0]] }",
    "{ type = \"polygon\", vertices = [[0, 0], [0, 0], [0, 0], [1, 1]] }",
    "{ type = \"polygon\", vertices = [[0, 0], [100, 100], [100, 0], [0, 100]] }",
    "{ type = \"polygon\", vertices = [[0, 0], [1e-9, 0], [0, 1e-9]] }",
    "{ type = \"circle\", radius = 1e-12 }",
    "{ type = \"circle\", radius = 1e15 }",
    "{ type = \"rectangle\", width = 0, height = 10 }",
    "{ type = \"star\", points = 100, outer_radius = 100, inner_radius = 99.999 }",
    "{ type = \"star\", points = 5, outer_radius = 10, inner_radius = 20 }",
    "{ type = \"regular_polygon\", sides = 256, radius = 150 }",
    "{ type = \"regular_polygon\", sides = 1000, radius = 150 }",
    "{ type = \"regular_polygon\", sides = 2, radius = 150 }",
    "{ type = \"l_shape\", size = 200, thickness = 199.9999 }",
    "{ type = \"circle\", radius = 5000 }",
];

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (0usize..200, prop::sample::select(NUMBERS)).prop_map(|(k, v)| Mutation::Number(k, v)),
        3 => (0usize..20, prop::sample::select(LAWS)).prop_map(|(k, v)| Mutation::Law(k, v)),
        1 => (2usize..40).prop_map(Mutation::Many),
        2 => (0usize..8, prop::sample::select(SHAPES)).prop_map(|(k, v)| Mutation::Shape(k, v)),
        1 => (0usize..60).prop_map(Mutation::DropLine),
        1 => (0.0f64..1.0).prop_map(Mutation::Cut),
    ]
}

/// Byte ranges of the numbers in `text` outside quotes and comments.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for (start_of_line, line) in text.split_inclusive('\n').scan(0usize, |at, l| {
        let s = *at;
        *at += l.len();
        Some((s, l))
    }) {
        let code = line.split('#').next().unwrap_or("");
        let bytes = code.as_bytes();
        let mut in_string = false;
        let mut i = 0;
        while i < bytes.len() {
            let c = bytes[i];
            if c == b'"' {
                in_string = !in_string;
                i += 1;
                continue;
            }
            let starts = c.is_ascii_digit()
                || (c == b'-' && bytes.get(i + 1).is_some_and(|d| d.is_ascii_digit()));
            if !in_string && starts && (i == 0 || !bytes[i - 1].is_ascii_alphanumeric()) {
                let j = (i + 1..bytes.len())
                    .find(|&j| {
                        !(bytes[j].is_ascii_digit()
                            || matches!(bytes[j], b'.' | b'e' | b'E' | b'-' | b'+'))
                    })
                    .unwrap_or(bytes.len());
                out.push((start_of_line + i, start_of_line + j));
                i = j;
            } else {
                i += 1;
            }
        }
    }
    out
}

fn apply(text: &str, m: &Mutation) -> String {
    match m {
        Mutation::Number(k, v) => {
            let spans = numbers(text);
            if spans.is_empty() {
                return text.to_string();
            }
            let (a, b) = spans[k % spans.len()];
            format!("{}{}{}", &text[..a], v, &text[b..])
        }
        Mutation::Law(k, v) => {
            let laws: Vec<usize> = text
                .match_indices("\nx = \"")
                .chain(text.match_indices("\ny = \""))
                .chain(text.match_indices("\ntheta = \""))
                .map(|(i, s)| i + s.len())
                .collect();
            if laws.is_empty() {
                return text.to_string();
            }
            let a = laws[k % laws.len()];
            let b = text[a..].find('"').map_or(text.len(), |e| a + e);
            format!("{}{}{}", &text[..a], v, &text[b..])
        }
        Mutation::Many(n) => {
            let Some(a) = text.find("[[obstacles]]") else {
                return text.to_string();
            };
            let block_end = text[a + 1..]
                .find("[[obstacles]]")
                .map_or(text.len(), |e| a + 1 + e);
            let block = &text[a..block_end];
            let mut out = text.to_string();
            for i in 0..*n {
                out.push('\n');
                out.push_str(&block.replacen("name = \"", &format!("name = \"copy{i}_"), 1));
            }
            out
        }
        Mutation::Shape(k, v) => {
            let shapes: Vec<usize> = text
                .match_indices("\nshape = ")
                .map(|(i, s)| i + s.len())
                .collect();
            if shapes.is_empty() {
                return text.to_string();
            }
            let a = shapes[k % shapes.len()];
            let b = text[a..].find('\n').map_or(text.len(), |e| a + e);
            format!("{}{}{}", &text[..a], v, &text[b..])
        }
        Mutation::DropLine(k) => {
            let lines: Vec<&str> = text.lines().collect();
            let drop = k % lines.len().max(1);
            lines
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != drop)
                .map(|(_, l)| *l)
                .collect::<Vec<_>>()
                .join("\n")
        }
        Mutation::Cut(f) => {
            let mut at = (text.len() as f64 * f) as usize;
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            text[..at].to_string()
        }
    }
}

/// Load, plan at three instants and run a few steps; an error must name the file.
fn exercise(
    name: &str,
    text: &str,
    path: &Path,
    robot: &SnakeModel,
) -> Result<&'static str, String> {
    let scene = match Scene::from_str(text, path) {
        Ok(scene) => scene,
        Err(e) => {
            let msg = e.to_string();
            if !msg.contains(&path.display().to_string()) {
                return Err(format!("{name}: the error does not name the file: {msg}"));
            }
            return Ok("refused at load");
        }
    };
    let setup = Setup::with_robot(scene, robot.clone(), project().join("robots/snake.urdf"));
    let scene = &setup.scene;
    let mut planner = match setup.gtvp() {
        Ok(p) => p,
        Err(_) => return Ok("bad parameters"),
    };
    for t in [0.0, scene.duration * 0.37, scene.duration] {
        let plan = PathPlanner::plan(&mut planner, &scene.problem_at(t), 0.0);
        let kept = plan.certified_clearance >= plan.margin;
        if plan.is_feasible() && !kept {
            return Err(format!(
                "{name}: a feasible plan below its margin at t = {t}"
            ));
        }
        if !plan.is_feasible() && plan.infeasible.as_ref().is_none_or(|i| i.reason.is_empty()) {
            return Err(format!("{name}: a refusal without a reason at t = {t}"));
        }
    }
    let options = RunOptions {
        duration: Some(scene.dt * 6.0),
        ..RunOptions::default()
    };
    match run(&setup, &options, &mut []) {
        Ok(_) => Ok("ran"),
        Err(e) if !e.to_string().is_empty() => Ok("run refused"),
        Err(_) => Err(format!("{name}: an empty run error")),
    }
}

#[test]
fn mutated_scene_files_end_in_a_result_or_a_clear_error() {
    let bases = bases();
    let robot = SnakeModel::load(&project().join("robots/snake.urdf")).expect("robot");
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz_scenes");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let config = Config {
        cases: 1000,
        // Shrunk failures are kept and replayed first on every run (commit the file).
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "tests/proptest-regressions/fuzz_scenes.txt",
        ))),
        rng_seed: RngSeed::Fixed(0x6675_7a7a),
        ..Config::default()
    };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[0x5c; 32]);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let outcomes = std::cell::RefCell::new(std::collections::BTreeMap::<&str, usize>::new());
    let strategy = (0..bases.len(), prop::collection::vec(mutation(), 1..4));
    let result = runner.run(&strategy, |(b, mutations)| {
        let (name, base) = &bases[b];
        let text = mutations.iter().fold(base.clone(), |t, m| apply(&t, m));
        let path = dir.join(format!("{name}_fuzzed.toml"));
        let outcome = exercise(name, &text, &path, &robot)
            .map_err(|e| TestCaseError::fail(format!("{e}\nmutations {mutations:?}")))?;
        *outcomes.borrow_mut().entry(outcome).or_default() += 1;
        Ok(())
    });
    let outcomes = outcomes.into_inner();
    eprintln!("fuzz outcomes: {outcomes:?}");
    if let Err(e) = result {
        panic!("{e}");
    }
    // The mutations reach every stage: some files are refused, some plan and run.
    assert!(
        outcomes.get("refused at load").copied().unwrap_or(0) > 100,
        "{outcomes:?}"
    );
    assert!(
        outcomes.get("ran").copied().unwrap_or(0) > 100,
        "{outcomes:?}"
    );
    assert_eq!(outcomes.values().sum::<usize>(), 1000);
}
