"""The GTVP workbench from Python: scenes, plans, headless runs and sweeps.

    import gtvp
    scene = gtvp.Scene.load("five_obstacles")
    plan = scene.plan(95.0)
    run = gtvp.simulate(scene, duration=10.0)
    print(plan.status, run.summary["min_clearance"]["value"])

Lengths are in the scene's units (``scene.units``), as the CLI prints them.
Errors raise :class:`GtvpError` with the CLI's message.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import _native
from ._native import GtvpError

__all__ = ["GtvpError", "Plan", "Run", "Scene", "simulate", "sweep"]

PLANNERS = ("gtvp", "rrt", "rrt-connect", "rrt-star")


class Scene:
    """A scene with its robot and the planner parameters for that robot."""

    def __init__(self, native: _native.Scene) -> None:
        self._native = native

    @staticmethod
    def load(name_or_path: str | Path, robot: str | Path | None = None) -> "Scene":
        """Load by name (``scenes/NAME.toml``) or path; ``robot`` replaces the scene's URDF."""
        return Scene(_native.Scene.load(str(name_or_path), None if robot is None else str(robot)))

    @property
    def name(self) -> str:
        return self._native.name

    @property
    def units(self) -> str:
        """``"mm"`` or ``"m"``."""
        return self._native.units

    @property
    def duration(self) -> float:
        return self._native.duration

    @property
    def params(self) -> dict[str, float]:
        """The tunable planner parameters (lengths in the scene's units)."""
        return self._native.params()

    def with_params(self, **params: float) -> "Scene":
        """The scene with planner parameters changed: ``scene.with_params(scale=1.6, order=7)``."""
        return Scene(self._native.with_params(**params))

    def obstacles_at(self, t: float) -> dict[str, np.ndarray]:
        """Each obstacle's outline at ``t`` (s), an (n, 2) array."""
        return dict(self._native.obstacles_at(float(t)))

    def plan(self, t: float, planner: str = "gtvp", seed: int = 0) -> "Plan":
        """Plan once at ``t`` (s) with a fresh planner."""
        info, pieces = self._native.plan_raw(float(t), planner, int(seed))
        return Plan(info=info, control_points=pieces)

    def __repr__(self) -> str:
        return f"Scene({self.name!r}, units={self.units!r})"


@dataclass(frozen=True)
class Plan:
    """One plan: ``info`` is the plan's JSON (as ``gtvp plan --json``)."""

    info: dict[str, Any]
    #: One (degree + 1, 2) array per Bezier piece.
    control_points: list[np.ndarray]

    @property
    def status(self) -> str:
        """``"certified"``, ``"repaired"`` or ``"infeasible"``."""
        return self.info["status"]

    @property
    def method(self) -> str:
        """``"gtvp"``, ``"guided"`` or ``"sampling"`` (the baselines)."""
        return self.info["method"]

    @property
    def feasible(self) -> bool:
        return self.status != "infeasible"

    @property
    def certified_clearance(self) -> float | None:
        return self.info["certified_clearance"]

    @property
    def margin(self) -> float:
        return self.info["margin"]

    @property
    def features(self) -> dict[str, dict[str, Any]]:
        """GTVP's points per obstacle: E (feature points), O0, C (fuzzy centre), K (amplified)."""
        return {
            o["name"]: {
                "E": np.asarray(o["feature_points"], dtype=float).reshape(-1, 2),
                "O0": None if o["center_point"] is None else np.asarray(o["center_point"]),
                "C": np.asarray(o["fuzzy_center"]),
                "K": np.asarray(o["amplified_points"], dtype=float).reshape(-1, 2),
                "side": o["side"],
                "blocking": o["blocking"],
            }
            for o in self.info["obstacles"]
        }

    def sample(self, n: int) -> np.ndarray:
        """``n`` points along the path (an (n, 2) array), equally spaced in each piece's parameter."""
        if n < 2:
            raise ValueError(f"n {n}: must be at least 2")
        if not self.control_points:
            return np.zeros((0, 2))
        pieces = len(self.control_points)
        u = np.linspace(0.0, float(pieces), n)
        index = np.minimum(u.astype(int), pieces - 1)
        s = u - index
        out = np.empty((n, 2))
        for k, points in enumerate(self.control_points):
            mask = index == k
            out[mask] = _bezier(points, s[mask])
        return out


def _bezier(points: np.ndarray, s: np.ndarray) -> np.ndarray:
    """De Casteljau at parameters ``s``."""
    p = np.repeat(points[None, :, :], len(s), axis=0)
    for _ in range(len(points) - 1):
        p = (1.0 - s)[:, None, None] * p[:, :-1] + s[:, None, None] * p[:, 1:]
    return p[:, 0, :]


@dataclass(frozen=True)
class Run:
    """A headless run: ``summary`` as ``gtvp scene --summary``, and per-step arrays."""

    summary: dict[str, Any]
    t: np.ndarray
    #: Smallest link/obstacle distance per step (scene units).
    min_clearance: np.ndarray
    #: Per step and key node (d1..dN+1), the clearance (scene units).
    node_clearance: np.ndarray
    #: The controller's mode per step: "deploying", "holding", "retreating".
    mode: list[str]


def simulate(
    scene: Scene,
    duration: float | None = None,
    planner: str = "gtvp",
    seed: int = 0,
    record: str | Path | None = None,
) -> Run:
    """Run ``scene`` headless; ``record="x.rrd"`` writes the CLI's Rerun recording too."""
    raw = scene._native.simulate_raw(
        None if duration is None else float(duration),
        planner,
        int(seed),
        None if record is None else str(record),
    )
    return Run(**raw)


# `gtvp.sweep(spec, ...)` and `python -m gtvp.sweep` are one name: the
# submodule is callable (a function of that name would be replaced by the
# submodule the moment anything imported it).
from . import sweep  # noqa: E402
