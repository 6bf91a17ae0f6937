"""Sweeps from Python, locally or on a Ray cluster.

    python -m gtvp.sweep SPEC.toml [--backend local|ray] [--address ADDR] [--jobs J] [--out FILE.parquet]

Both backends run the same Rust trial function (``gtvp sweep``'s) and give
the same rows in trial order, keyed by ``trial_id``; only the wall and plan
times differ. Ray is an optional extra: ``pip install gtvp[ray]``.
"""

from __future__ import annotations

import argparse
import sys
import types
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from . import _native

#: Columns that depend on the machine's speed, not on the trial.
TIMED = ("wall_seconds", "plan_time_median_us", "plan_time_p99_us")


def _table(ipc: bytes) -> pa.Table:
    return pa.ipc.open_stream(ipc).read_all()


def run_local(spec: str | Path, jobs: int = 0) -> pa.Table:
    """Every trial on ``jobs`` threads of this machine (0: one per core)."""
    return _table(_native.sweep_local(str(spec), int(jobs)))


def run_trial(spec: str, index: int) -> bytes:
    """Trial ``index`` of ``spec``, its row as Arrow IPC (what a Ray task runs)."""
    return _native.sweep_trial(spec, index)


def run_ray(spec: str | Path, address: str | None = None) -> pa.Table:
    """Every trial as a Ray task on the cluster at ``address`` (or the one
    ``ray.init`` finds or starts); rows keyed by ``trial_id``, in trial order."""
    import ray

    if not ray.is_initialized():
        ray.init(address=address)
    spec = str(Path(spec).resolve())
    ids = _native.sweep_trials(spec)
    task = ray.remote(run_trial)
    rows = ray.get([task.remote(spec, i) for i in range(len(ids))])
    by_id = {}
    for ipc in rows:
        row = _table(ipc)
        by_id[row.column("trial_id")[0].as_py()] = row
    missing = [i for i in ids if i not in by_id]
    if missing:
        raise RuntimeError(f"{spec}: trials {missing} returned no row")
    return pa.concat_tables([by_id[i] for i in ids])


def deterministic(table: pa.Table) -> pa.Table:
    """The table without the columns that depend on the machine's speed."""
    return table.drop_columns([c for c in TIMED if c in table.column_names])


def run_sweep(
    spec: str | Path,
    backend: str = "local",
    out: str | Path | None = None,
    jobs: int = 0,
    address: str | None = None,
) -> pa.Table:
    if backend == "local":
        table = run_local(spec, jobs)
    elif backend == "ray":
        table = run_ray(spec, address)
    else:
        raise ValueError(f"backend {backend!r}: use 'local' or 'ray'")
    if out is not None:
        Path(out).parent.mkdir(parents=True, exist_ok=True)
        pq.write_table(table, str(out))
    return table


class _CallableModule(types.ModuleType):
    """``gtvp.sweep(spec, backend=..., out=...)`` calls :func:`run_sweep`."""

    def __call__(self, spec: str | Path, backend: str = "local", out: str | Path | None = None, **options: Any) -> pa.Table:
        """Run a sweep spec; a pyarrow Table with the CLI's rows, in trial order.

        ``backend="local"`` runs on every core (``jobs=N`` to choose);
        ``backend="ray"`` runs each trial as a Ray task on the cluster
        ``ray.init`` connects to (``address=...``). ``out`` also writes Parquet.
        """
        return run_sweep(spec, backend=backend, out=out, **options)


sys.modules[__name__].__class__ = _CallableModule


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m gtvp.sweep", description=__doc__.split("\n\n")[0])
    parser.add_argument("spec")
    parser.add_argument("--backend", choices=["local", "ray"], default="local")
    parser.add_argument("--address", default=None, help="Ray cluster address (default: ray.init's)")
    parser.add_argument("--jobs", type=int, default=0, help="local threads (default: one per core)")
    parser.add_argument("--out", default=None, help="Parquet file to write")
    args = parser.parse_args(argv)
    try:
        table = run_sweep(args.spec, args.backend, args.out, args.jobs, args.address)
    except _native.GtvpError as e:
        print(f"error: {e}")
        return 1
    failed = sum(table.column("failed").to_pylist())
    print(f"{table.num_rows} trials, {failed} failed" + (f"; {args.out}" if args.out else ""))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
