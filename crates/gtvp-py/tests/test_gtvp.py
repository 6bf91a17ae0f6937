"""The Python package against the CLI: same plans, same summaries, same
errors, same sweep rows locally and on a real local Ray cluster."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import gtvp
from gtvp.sweep import deterministic

ROOT = Path(__file__).resolve().parents[3]
#: The CLI the Rust tests built (tests/python.rs passes it), or a cargo build.
GTVP_BIN = os.environ.get("GTVP_BIN", str(ROOT / "target" / "debug" / "gtvp"))

#: The small sweep the Rust tests run too (16 trials).
SPEC = ROOT / "tests" / "data" / "small_sweep.toml"


def cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([GTVP_BIN, *args], cwd=ROOT, capture_output=True, text=True, check=False)


@pytest.fixture(scope="session")
def spec() -> Path:
    return SPEC


def test_load_and_plan_at_95_s_as_the_cli_does() -> None:
    scene = gtvp.Scene.load("five_obstacles")
    assert scene.units == "mm" and scene.duration == 100.0
    plan = scene.plan(95.0)
    assert plan.feasible and plan.method == "gtvp"
    assert plan.certified_clearance >= plan.margin > 0
    cli_plan = json.loads(cli("plan", "five_obstacles", "--at", "95", "--json").stdout)
    assert plan.info["status"] == cli_plan["status"]
    assert plan.info["certified_clearance"] == pytest.approx(cli_plan["certified_clearance"], abs=1e-9)
    for piece, segment in zip(plan.control_points, cli_plan["segments"], strict=True):
        np.testing.assert_allclose(piece, np.asarray(segment["control_points"]), atol=1e-9)
    # The samples run from x_start to x_end (mm) and stay on the pieces' hulls' union.
    points = plan.sample(200)
    assert points.shape == (200, 2)
    np.testing.assert_allclose(points[0], plan.control_points[0][0], atol=1e-9)
    np.testing.assert_allclose(points[-1], plan.control_points[-1][-1], atol=1e-9)
    blocking = {n: f for n, f in plan.features.items() if f["blocking"]}
    assert blocking, "at 95 s obstacles block the line"
    for f in blocking.values():
        assert f["E"].shape[1] == 2 and f["O0"] is not None


def test_with_params_checks_ranges_and_changes_the_plan() -> None:
    scene = gtvp.Scene.load("five_obstacles")
    seven = scene.with_params(order=7)
    assert seven.params["order"] == 7 and scene.params["order"] == 5
    assert len(seven.plan(95.0).control_points[0]) == 8
    with pytest.raises(gtvp.GtvpError, match="`order` must be between 2 and 12"):
        scene.with_params(order=40)
    outlines = scene.obstacles_at(95.0)
    assert len(outlines) == 5 and all(o.shape[1] == 2 for o in outlines.values())


def test_simulate_gives_the_cli_summary_and_per_step_arrays(tmp_path: Path) -> None:
    scene = gtvp.Scene.load("crossing")
    run = gtvp.simulate(scene, duration=10.0)
    out = tmp_path / "summary.json"
    done = cli("scene", "crossing", "--duration", "10", "--no-record", "--quiet", "--summary", str(out))
    assert done.returncode == 0, done.stderr
    expected = json.loads(out.read_text())
    timed = {"timing", "wall_seconds", "sim_seconds_per_wall_second", "plan_time_us"}
    assert {k: v for k, v in run.summary.items() if k not in timed} == {
        k: v for k, v in expected.items() if k not in timed
    }
    steps = run.summary["steps"]
    assert run.t.shape == run.min_clearance.shape == (steps,)
    assert run.node_clearance.shape[0] == steps and len(run.mode) == steps
    assert run.min_clearance.min() == pytest.approx(run.summary["min_clearance"]["value"])
    assert set(run.mode) <= {"deploying", "holding", "retreating"}


def test_simulate_records_the_cli_recording(tmp_path: Path) -> None:
    rrd = tmp_path / "c.rrd"
    gtvp.simulate(gtvp.Scene.load("crossing"), duration=2.0, record=rrd)
    assert rrd.stat().st_size > 10_000


def test_a_bad_scene_raises_the_cli_message(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    good = (ROOT / "scenes" / "circle.toml").read_text()
    bad.write_text(good.replace('units = "mm"', 'units = "furlong"'))
    with pytest.raises(gtvp.GtvpError) as raised:
        gtvp.Scene.load(bad)
    done = cli("plan", str(bad), "--at", "0")
    assert done.returncode == 1
    assert str(raised.value) in done.stderr
    assert "field `units`" in str(raised.value)
    with pytest.raises(gtvp.GtvpError, match="unknown planner `prm`"):
        gtvp.Scene.load("circle").plan(0.0, planner="prm")


def test_sweep_local_equals_the_cli_table(spec: Path, tmp_path: Path) -> None:
    import pyarrow.parquet as pq

    table = gtvp.sweep(spec, jobs=2)
    assert table.num_rows == 2 * 2 * 2 * 2
    out = tmp_path / "cli.parquet"
    done = cli("sweep", str(spec), "--quiet", "--out", str(out))
    assert done.returncode == 0, done.stderr
    assert deterministic(pq.read_table(out)).equals(deterministic(table))


@pytest.fixture(scope="session")
def ray_cluster():
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, object_store_memory=200_000_000)
    yield ray
    ray.shutdown()


def test_sweep_on_a_local_ray_cluster_equals_the_local_table(spec: Path, ray_cluster) -> None:
    local = gtvp.sweep(spec, backend="local")
    remote = gtvp.sweep(spec, backend="ray")
    assert remote.column("trial_id").to_pylist() == local.column("trial_id").to_pylist()
    assert deterministic(remote).equals(deterministic(local))


def test_python_m_gtvp_sweep_runs_the_spec(spec: Path) -> None:
    import sys

    done = subprocess.run(
        [sys.executable, "-m", "gtvp.sweep", str(spec), "--jobs", "1"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("16 trials, ")


def test_the_tune_trainable_evaluates_one_grid_point() -> None:
    from gtvp.tune import evaluate, spec_text

    config = {"units": "mm", "duration": 3.0, "scenes": ["crossing"], "scale": 1.5, "order": 7}
    assert "[planner]\nscale = [1.5]\norder = [7]\n" in spec_text(config)
    metrics = evaluate(config)
    assert metrics["trials"] == 1
    assert 0.0 <= metrics["failure_rate"] <= 1.0
    assert 15.0 < metrics["median_min_clearance"] < 2000.0
