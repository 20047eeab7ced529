"""Sweeps into a result folder, on this machine or on a ``dask.distributed`` cluster.

The folder, the point records and the table are the core's (``swarm-results``, the code
``swarm-cli sweep`` runs): a sweep run here, resumed, or run on Dask writes the same files and
returns the same table.
"""

from __future__ import annotations

import concurrent.futures
import importlib
import os
import sys
import tempfile
from collections.abc import Callable, Iterator
from concurrent.futures import Executor
from typing import Any

import numpy as np

from . import _swarmrs
from .errors import ScenarioError
from .scenario import _drop_none, file_path

__all__ = ["SWEEP_METRICS", "sweep"]

#: The metric columns of the sweep table (the core's, as in the CLI's sweep.csv):
#: ``total_delta_v_m_s`` includes the re-burns, ``reburns`` counts them.
SWEEP_METRICS: tuple[str, ...] = tuple(_swarmrs.SWEEP_METRICS)

#: ``progress(done, total, failed)``: called after each finished point.
Progress = Callable[[int, int, int], object]


def _source(spec: str | os.PathLike[str] | dict[str, Any]) -> str | dict[str, Any]:
    if isinstance(spec, dict):
        return dict(_drop_none(spec))
    if isinstance(spec, os.PathLike) or (
        isinstance(spec, str) and "\n" not in spec and os.path.exists(spec)
    ):
        with open(file_path(spec, "spec"), encoding="utf-8") as f:
            return f.read()
    if not isinstance(spec, str):
        raise ScenarioError(
            f"spec: expected TOML text, a path or a dict, got {type(spec).__name__} {spec!r}"
        )
    return spec


def _mode(resume: bool, force: bool) -> str:
    if resume and force:
        raise ValueError("resume and force: choose one (force clears the folder first)")
    return "resume" if resume else "force" if force else "fresh"


def run_point_task(
    input_text: str,
    index: int,
    keep_trajectories: bool,
    format: str,
    threads: int | None,
    frame: str = "lvlh",
) -> tuple[int, str, list[tuple[str, bytes]]]:
    """Runs one sweep point where it is called (a Dask worker, a pool process) and returns
    ``(index, record_json, files)`` for the folder; module level, so it pickles by name."""
    record, files = _swarmrs.sweep_point(
        input_text, index, keep_trajectories, format, threads, frame
    )
    return index, record, [(name, bytes(data)) for name, data in files]


def _finished(futures: list[Any], client: Any) -> Iterator[Any]:
    if client is not None:
        # Imported by name: dask is an optional dependency (swarmrs[dask]).
        distributed: Any = importlib.import_module("distributed")
        yield from distributed.as_completed(futures)
    else:
        yield from concurrent.futures.as_completed(futures)


def _run_elsewhere(
    native: _swarmrs.NativeSweep,
    submit: Callable[..., Any],
    client: Any,
    keep_trajectories: bool,
    format: str,
    threads: int | None,
    progress: Progress | None,
    frame: str,
) -> None:
    """Submits every pending point and commits each as it finishes: a lost worker loses only
    the points it was running (Dask runs them again elsewhere)."""
    text = native.input_text
    futures = [
        submit(run_point_task, text, i, keep_trajectories, format, threads, frame)
        for i in native.pending()
    ]
    try:
        for fut in _finished(futures, client):
            index, record, files = fut.result()
            done, total, failed, _ = native.commit(index, record, files)
            if progress is not None:
                progress(done, total, failed)
    except BaseException as e:
        for fut in futures:
            fut.cancel()
        native.abort("cancelled" if isinstance(e, KeyboardInterrupt) else "internal", repr(e))
        raise


def _columns(table: list[tuple[str, Any]]) -> dict[str, Any]:
    columns: dict[str, Any] = {}
    for name, values in table:
        columns[name] = values if isinstance(values, np.ndarray) else np.array(values, dtype=object)
    return columns


def sweep(
    spec: str | os.PathLike[str] | dict[str, Any],
    grid: dict[str, Any] | None = None,
    *,
    out: str | os.PathLike[str] | None = None,
    resume: bool = False,
    force: bool = False,
    jobs: int = 1,
    threads: int | None = None,
    client: Any = None,
    executor: Executor | None = None,
    keep_trajectories: bool = False,
    format: str = "csv",
    progress: Progress | None = None,
    as_dataframe: bool = False,
    frame: str = "lvlh",
) -> Any:
    """Runs a sweep, like ``swarm-cli sweep``, into the result folder ``out``.

    ``spec`` is a ``run`` scenario with a ``[sweep]`` table (TOML text, a path, or a dict of
    tables), or, with ``grid``, a scenario without one and ``grid`` the ``[sweep]`` table:
    ``{"chief.inclination_deg": [30.0, 60.0], "mode": "zip", "replicates": 4}``
    (docs/SWEEPS.md). Points run:

    - here, ``jobs`` at a time, each on ``threads`` threads (default: the cores divided among
      the jobs);
    - on a ``dask.distributed`` ``client`` (any cluster), one task per point, each streamed to
      ``out`` as it finishes; ``threads`` then sets the threads per task (default: the worker
      process's pool);
    - or on a ``concurrent.futures`` ``executor``. A process pool may fork: every process
      builds its own thread pool, so a forked worker does not wait on its parent's threads.

    ``out`` must be missing or empty unless ``force`` (clear a swarmrs folder first) or
    ``resume`` (keep the finished points of the same sweep, run the rest); without ``out`` the
    sweep runs in a temporary folder that is removed afterwards. Every point's folder holds
    what ``swarm-cli run`` writes (``format="parquet"`` for the per-sample series,
    ``keep_trajectories`` for the samples, ``frame="eci"`` for them in ECI, as ``swarm-cli
    sweep --frame eci``). ``progress(done, total, failed)`` is called
    after each point.

    Returns the table of sweep.csv, column by column (numbers as numpy arrays with NaN where
    absent, text as object arrays with None): ``point``, ``status`` (``completed`` or
    ``failed: <kind>``), the swept keys in file order, ``replicate`` and ``seed`` with
    ``replicates``, :data:`SWEEP_METRICS` and ``error``; a pandas DataFrame with
    ``as_dataframe=True``. A failed point is a row, not an exception.
    """
    source = _source(spec)
    if grid is not None:
        grid = dict(_drop_none(grid))
    if client is not None and executor is not None:
        raise ValueError("client and executor: choose one")
    mode = _mode(resume, force)
    scratch = tempfile.TemporaryDirectory(prefix="swarmrs-sweep-") if out is None else None
    folder = scratch.name if scratch is not None else file_path(out, "out")
    try:
        native = _swarmrs.NativeSweep(
            source,
            grid,
            folder,
            mode,
            jobs,
            threads,
            keep_trajectories,
            format,
            list(sys.argv),
            frame,
        )
        if client is not None or executor is not None:
            submit = (
                (lambda *a: client.submit(*a, pure=False))
                if client is not None
                else executor.submit  # type: ignore[union-attr]
            )
            _run_elsewhere(
                native, submit, client, keep_trajectories, format, threads, progress, frame
            )
        elif not native.run_local(progress):
            raise KeyboardInterrupt
        table = _columns(native.finish())
    finally:
        if scratch is not None:
            scratch.cleanup()
    if as_dataframe:
        pd: Any = importlib.import_module("pandas")
        return pd.DataFrame(table)
    return table
