"""Running scenarios: the swarm experiment, plain propagations and sweeps."""

from __future__ import annotations

import json
import os
from concurrent.futures import Executor
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _swarmrs
from ._arrays import Array, IntArray
from .errors import IntegrationError
from .scenario import Scenario, _drop_none

__all__ = ["SWEEP_METRICS", "PropagationResult", "RunResult", "propagate", "run", "sweep"]


#: The metric columns of a sweep result after the swept keys (the core's, as in the CLI's
#: sweep.csv); ``mean_delta_v_m_s`` includes the re-burns of a multi-burn run.
SWEEP_METRICS: tuple[str, ...] = tuple(_swarmrs.SWEEP_METRICS)


@dataclass(frozen=True, eq=False)
class RunResult:
    """The result of :func:`run`: the summary (exactly the CLI's summary.json), per-sample
    curves, per-deputy values, the re-burns of a multi-burn run and, with
    ``keep_trajectories``, every sample.

    Units are in the names; ``states`` are LVLH ``[x, y, z, x', y', z']`` [m, m/s],
    ``chief`` the hybrid elements ``[r, v_x, h, Omega, i, theta]``.

    - collision_fraction.csv and drift.csv: ``cf_t_s`` (n_t,), ``orbits`` (the same in orbits
      of the initial chief period), ``collision_fraction`` (under the scenario's check),
      ``collision_fraction_sampled``, ``collision_fraction_continuous`` (``None`` under the
      sampled check) and ``mean_drift_curve_m`` (n_t,);
    - deputies.csv, one entry per deputy: ``deployment_m`` (n, 3), ``delta_v_m_s`` (n, 3) the
      initial burn's LVLH velocity change, ``initial_delta_v_m_s`` (n,) its size in the
      ``[metrics] delta_v`` convention (the CSV's ``delta_v_m_s`` column), ``drift_m``,
      ``first_collision_s`` (``inf``: never), ``reburns`` (int, the number of re-burns),
      ``reburn_delta_v_m_s`` (their sum, same convention), ``total_delta_v_m_s`` (initial
      plus re-burns) and ``half_cd_a_over_m_m2_kg`` (``1/2 C_d A/m``, used only with drag);
    - burns.csv, one entry per re-burn of ``[maneuvers]`` by time then deputy (empty without
      the table; the initial burn is not included): ``burn_t_s`` (n_b,), ``burn_deputy``
      (n_b,) int, ``burn_orbits`` (n_b,) the times in orbits, ``burn_chief_theta_deg`` (n_b,)
      the chief's argument of latitude in [0, 360) and ``burn_delta_v_m_s`` (n_b, 3) the LVLH
      velocity change. A sample at the time of a burn holds the state before it;
    - ``sweep_metrics``: the row of sweep.csv (:data:`SWEEP_METRICS`).

    Every column is the core's; nothing is recomputed here.
    """

    summary: dict[str, Any]
    cf_t_s: Array
    orbits: Array
    collision_fraction: Array
    collision_fraction_sampled: Array
    collision_fraction_continuous: Array | None
    mean_drift_curve_m: Array
    deployment_m: Array
    initial_states: Array
    delta_v_m_s: Array
    drift_m: Array
    first_collision_s: Array
    initial_delta_v_m_s: Array
    reburns: IntArray
    reburn_delta_v_m_s: Array
    total_delta_v_m_s: Array
    half_cd_a_over_m_m2_kg: Array
    burn_t_s: Array
    burn_orbits: Array
    burn_deputy: IntArray
    burn_chief_theta_deg: Array
    burn_delta_v_m_s: Array
    sweep_metrics: list[float | None]
    t_s: Array | None = None
    states: Array | None = None
    chief: Array | None = None
    label: str = field(default="", compare=False)


def _result(d: dict[str, Any], label: str = "") -> RunResult:
    summary = json.loads(d.pop("summary_json"))
    return RunResult(summary=summary, label=label or summary["law"], **d)


def run(
    scenario: Scenario | str | os.PathLike[str], *, keep_trajectories: bool = False
) -> RunResult:
    """Runs the experiment of a ``run`` scenario: deploy, burn, propagate (re-burning on the
    ``[maneuvers]`` schedule, if any), measure; like ``swarm-cli run``.

    ``scenario`` is a :class:`Scenario` or the path of a TOML file. The GIL is released while it
    runs (other Python threads go on) and Ctrl-C interrupts it within a window (an orbit or
    less). Raises :class:`ScenarioError` for bad input and :class:`IntegrationError` if the
    propagation fails part-way; the latter carries the results up to the failure in
    ``.partial``.
    """
    s = scenario if isinstance(scenario, Scenario) else Scenario.load(scenario)
    try:
        d = _swarmrs.run(s._native, keep_trajectories)
    except IntegrationError as e:
        partial = getattr(e, "partial", None)
        if isinstance(partial, dict):
            e.partial = _result(partial)
        raise
    return _result(d)


@dataclass(frozen=True, eq=False)
class PropagationResult:
    """The result of :func:`propagate`: ``t_s`` (n_t,), ``states`` (n_t, n, 6) LVLH and
    ``chief`` (n_t, 6) hybrid elements, the numbers of the CLI's states.csv and chief.csv."""

    t_s: Array
    states: Array
    chief: Array
    deputy_steps: int
    chief_steps: int


def propagate(scenario: Scenario | str | os.PathLike[str]) -> PropagationResult:
    """Propagates the ``[[deputy]]`` states of a scenario (no burn, no metrics)."""
    s = scenario if isinstance(scenario, Scenario) else Scenario.load(scenario)
    d = _swarmrs.propagate(s._native)
    return PropagationResult(**d)


def _run_point(toml_text: str) -> tuple[dict[str, Any], list[float | None]]:
    """Runs one sweep point (module level, so that process pools can pickle it): its summary
    and its sweep.csv metrics."""
    r = run(Scenario.from_toml(toml_text))
    return r.summary, r.sweep_metrics


def sweep(
    spec: str | os.PathLike[str] | dict[str, Any],
    *,
    executor: Executor | None = None,
    as_dataframe: bool = False,
) -> Any:
    """Runs a sweep: a ``run`` scenario plus a ``[sweep]`` table of ``"dotted.key" = [values]``,
    over the cartesian product (first key slowest), like ``swarm-cli sweep``.

    ``spec`` is TOML text, a path, or a dict with a ``"sweep"`` entry. Points are mapped over
    ``executor`` if given (any ``concurrent.futures.Executor``: a process pool, or a
    ``dask.distributed`` client's ``get_executor()``), else run in turn. Process pools must
    start their workers with ``spawn`` or ``forkserver``
    (``ProcessPoolExecutor(mp_context=multiprocessing.get_context("spawn"))``): a worker
    forked from a process that has already run swarmrs inherits a thread pool without
    threads and hangs. Returns a dict of
    columns (the swept keys, then :data:`SWEEP_METRICS`, then ``"summary"``: the list of
    summaries), or a pandas DataFrame with ``as_dataframe=True`` (pandas needed).
    """
    source: str | dict[str, Any]
    if isinstance(spec, dict):
        source = _drop_none(spec)
    elif isinstance(spec, os.PathLike) or (
        isinstance(spec, str) and "\n" not in spec and os.path.exists(spec)
    ):
        with open(spec, encoding="utf-8") as f:
            source = f.read()
    else:
        source = str(spec)
    keys, points = _swarmrs.sweep_points(source)
    tomls = [p[2] for p in points]
    results = list(executor.map(_run_point, tomls)) if executor else [_run_point(t) for t in tomls]
    summaries = [r[0] for r in results]
    columns: dict[str, Any] = {}
    for i, key in enumerate(keys):
        values = [json.loads(p[1])[i] for p in points]
        columns[key] = np.array(
            values, dtype=object if any(isinstance(v, str) for v in values) else np.float64
        )
    for k, m in enumerate(SWEEP_METRICS):
        columns[m] = np.array(
            [np.nan if r[1][k] is None else r[1][k] for r in results], dtype=np.float64
        )
    columns["summary"] = summaries
    if as_dataframe:
        import pandas as pd  # type: ignore[import-untyped]

        return pd.DataFrame({k: (list(v) if k == "summary" else v) for k, v in columns.items()})
    return columns
