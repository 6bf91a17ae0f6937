//! The Python package's tests (crates/gtvp-py/tests, pytest), run by
//! `cargo test` so that the README's one test command covers both: a
//! virtualenv under target/ with the pinned test dependencies (maturin,
//! numpy, pyarrow, pytest, Ray), the bindings built into it by `maturin
//! develop` (the dev profile: it reuses the dependencies `cargo test` just
//! built), then pytest against the binary this test run built. Skipped,
//! saying so, where no Python 3.11 or newer is installed.

use std::path::{Path, PathBuf};
use std::process::Command;

/// What the virtualenv gets, pinned (Ray as in the `ray` extra).
const REQUIREMENTS: [&str; 5] = [
    "maturin==1.16.0",
    "numpy==2.4.*",
    "pyarrow==26.*",
    "pytest==9.*",
    "ray==2.60.1",
];

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A Python of at least 3.11 on PATH.
fn python() -> Option<PathBuf> {
    ["python3.11", "python3", "python"]
        .into_iter()
        .find_map(|name| {
            let out = Command::new(name)
                .args(["-c", "import sys; print(sys.version_info >= (3, 11))"])
                .output()
                .ok()?;
            (String::from_utf8_lossy(&out.stdout).trim() == "True").then(|| PathBuf::from(name))
        })
}

fn run(cmd: &mut Command, what: &str) {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot start: {e}"));
    assert!(
        out.status.success(),
        "{what} failed ({}):\n{}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn the_python_package_passes_its_tests() {
    let Some(python) = python() else {
        eprintln!("skipped: no Python 3.11 or newer on PATH");
        return;
    };
    let venv = root().join("target/py-venv");
    let bin = venv.join("bin");
    if !bin.join("pytest").is_file() {
        run(
            Command::new(&python).args(["-m", "venv"]).arg(&venv),
            "python -m venv",
        );
        run(
            Command::new(bin.join("pip"))
                .args(["install", "--quiet", "--disable-pip-version-check"])
                .args(REQUIREMENTS),
            "pip install",
        );
    }
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    run(
        Command::new(bin.join("maturin"))
            .args(["develop", "--quiet", "-m"])
            .arg(root().join("crates/gtvp-py/Cargo.toml"))
            .env("VIRTUAL_ENV", &venv)
            .env("PATH", &path),
        "maturin develop",
    );
    run(
        Command::new(bin.join("python"))
            .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
            .arg(root().join("crates/gtvp-py/tests"))
            .env("GTVP_BIN", env!("CARGO_BIN_EXE_gtvp"))
            .env("PATH", &path)
            .current_dir(root()),
        "pytest",
    );
}
