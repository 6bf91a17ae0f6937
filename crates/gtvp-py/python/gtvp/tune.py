"""Ray Tune: search GTVP's parameters beyond a grid.

:func:`trainable` runs one set of parameters over a fixed set of scenes
(the same Rust trials as ``gtvp sweep``) and reports the metrics Tune
optimises: ``failure_rate`` (contacts, steps below the safety distance,
divergence), ``median_min_clearance`` (scene units) and
``median_plan_time_us``. See ``examples/tune_k_n.py``.
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

import pyarrow.compute as pc

from .sweep import run_local

#: The keys of a Tune config that are not planner parameters.
SCENE_KEYS = ("scenes", "families", "duration", "units", "robot")


def _toml_value(v: Any) -> str:
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return repr(float(v)) if isinstance(v, float) else str(int(v))


def spec_text(config: dict[str, Any]) -> str:
    """A sweep spec of one grid point: the scenes of ``config`` and its
    planner parameters (every other key, one value each)."""
    lines = []
    for key in ("units", "duration", "robot", "scenes"):
        if key in config:
            lines.append(f"{key} = {_toml_value(config[key])}")
    for family in config.get("families", []):
        lines.append("[[families]]")
        lines.extend(f"{k} = {_toml_value(v)}" for k, v in family.items())
    lines.append("[planner]")
    for key, value in config.items():
        if key not in SCENE_KEYS:
            lines.append(f"{key} = [{_toml_value(value)}]")
    return "\n".join(lines) + "\n"


def evaluate(config: dict[str, Any]) -> dict[str, float]:
    """Run the config's trials (on one thread: Tune runs trials side by side)."""
    with tempfile.TemporaryDirectory() as d:
        spec = Path(d) / "trial.toml"
        spec.write_text(spec_text(config))
        table = run_local(spec, jobs=1)
    units = config.get("units", "m")
    clearance = table.column(f"min_clearance_{units}")
    return {
        "failure_rate": pc.mean(table.column("failed").cast("double")).as_py(),
        "median_min_clearance": pc.approximate_median(clearance).as_py(),
        "median_plan_time_us": pc.approximate_median(table.column("plan_time_median_us")).as_py(),
        "trials": table.num_rows,
    }


def trainable(config: dict[str, Any]) -> None:
    """A Ray Tune function trainable: one evaluation, reported once."""
    from ray import tune

    tune.report(evaluate(config))
