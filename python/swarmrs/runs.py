"""Running scenarios: the swarm experiment and plain propagations (sweeps: ``sweeps``)."""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from . import _swarmrs
from ._arrays import Array, IntArray, as_name
from .errors import IntegrationError
from .scenario import Scenario

__all__ = ["PropagationResult", "RunResult", "propagate", "run"]


def _time_utc(epoch: str | None, t_s: Array | None) -> Array | None:
    """The core's UTC labels of ``t_s`` after ``epoch`` as a numpy array of str."""
    if epoch is None or t_s is None:
        return None
    return np.asarray(_swarmrs.iso_utc(epoch, np.asarray(t_s, dtype=np.float64)))


@dataclass(frozen=True, eq=False)
class RunResult:
    """The result of :func:`run`: the summary (exactly the CLI's summary.json), per-sample
    curves, per-deputy values, the re-burns of a multi-burn run and, with
    ``keep_trajectories``, the samples (``t_s``, ``states``, ``chief``): every sample, or every
    k-th and the last with ``output.trajectory_every = k``.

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
    - ``sweep_metrics``: the row of sweep.csv (``swarmrs.SWEEP_METRICS``).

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
    frame: str = "lvlh"
    label: str = field(default="", compare=False)

    @property
    def epoch(self) -> str | None:
        """The instant of t = 0 (``[chief] epoch``, ISO 8601 and time scale), or ``None``."""
        e = self.summary.get("epoch")
        return e if isinstance(e, str) else None

    @property
    def time_utc(self) -> Array | None:
        """The UTC times of the samples ``t_s`` (ISO 8601 with ``Z``, to the nanosecond; the
        files' ``time_utc`` column with ``output.time_utc``), or ``None`` without an epoch or
        kept trajectories. ``numpy.datetime64(s.rstrip("Z"))`` reads one (but not a leap
        second's 60)."""
        return _time_utc(self.epoch, self.t_s)


class _Bar(Protocol):
    """What :func:`run` uses of a tqdm bar: ``total``, ``n``, ``update`` and ``refresh``."""

    total: float | None
    n: float

    def update(self, n: float = 1) -> object: ...
    def refresh(self) -> object: ...


#: ``progress(orbits_done, orbits_total)``, or a tqdm-like bar (``update``/``total``).
RunProgress = Callable[[float, float], object] | _Bar


def _orbit_callback(progress: RunProgress | None) -> Callable[[float, float], object] | None:
    """The native callback of ``progress``: itself if callable, else a tqdm-like bar's update."""
    if progress is None or callable(progress):
        return progress
    bar = progress

    def update(done: float, total: float) -> None:
        if bar.total != total:
            bar.total = total
            bar.refresh()
        bar.update(done - bar.n)

    return update


def _result(d: dict[str, Any], label: str = "", frame: str = "lvlh") -> RunResult:
    summary = json.loads(d.pop("summary_json"))
    return RunResult(summary=summary, label=label or summary["law"], frame=frame, **d)


def run(
    scenario: Scenario | str | os.PathLike[str],
    *,
    keep_trajectories: bool = False,
    progress: RunProgress | None = None,
    frame: str = "lvlh",
) -> RunResult:
    """Runs the experiment of a ``run`` scenario: deploy, burn, propagate (re-burning on the
    ``[maneuvers]`` schedule, if any), measure; like ``swarm-cli run``.

    ``scenario`` is a :class:`Scenario` or the path of a TOML file. The GIL is released while it
    runs (other Python threads go on) and Ctrl-C interrupts it within a window (an orbit or
    less). Raises :class:`ScenarioError` for bad input and :class:`IntegrationError` if the
    propagation fails part-way; the latter carries the results up to the failure in
    ``.partial``.

    ``frame="eci"`` returns ``states`` and ``chief`` as Earth-centred inertial states
    ``[x, y, z, vx, vy, vz]`` [m, m/s] instead of LVLH states and hybrid elements (the frame of
    the inertial formulation; docs/MODELS.md, "Trajectories in ECI").

    ``progress`` is ``progress(orbits_done, orbits_total)`` or a tqdm bar (``tqdm()``, whose
    total is set to the orbits): called about every 20 ms while the run goes on and once at its
    end, from this thread, while the run holds no GIL. An exception it raises cancels the run.
    """
    s = scenario if isinstance(scenario, Scenario) else Scenario.load(scenario)
    frame = as_name(frame, "frame")
    try:
        d = _swarmrs.run(s._native, keep_trajectories, _orbit_callback(progress), frame)
    except IntegrationError as e:
        partial = getattr(e, "partial", None)
        if isinstance(partial, dict):
            e.partial = _result(partial, frame=frame)
        raise
    return _result(d, frame=frame)


@dataclass(frozen=True, eq=False)
class PropagationResult:
    """The result of :func:`propagate`: ``t_s`` (n_t,), ``states`` (n_t, n, 6) LVLH and
    ``chief`` (n_t, 6) hybrid elements, the numbers of the CLI's states.csv and chief.csv
    (every sample, or every k-th and the last with ``output.trajectory_every = k``), in
    ``frame``; ``epoch`` is ``[chief] epoch`` (ISO 8601 and time scale) or ``None``."""

    t_s: Array
    states: Array
    chief: Array
    deputy_steps: int
    chief_steps: int
    epoch: str | None = None
    frame: str = "lvlh"

    @property
    def time_utc(self) -> Array | None:
        """The UTC times of ``t_s``, as :attr:`RunResult.time_utc`; ``None`` without an
        epoch."""
        return _time_utc(self.epoch, self.t_s)


def propagate(
    scenario: Scenario | str | os.PathLike[str],
    *,
    progress: RunProgress | None = None,
    frame: str = "lvlh",
) -> PropagationResult:
    """Propagates the ``[[deputy]]`` states of a scenario (no burn, no metrics); with
    ``frame="eci"`` the states and the chief are returned as ECI states, as in :func:`run`.

    ``progress`` is called as in :func:`run`: ``progress(orbits_done, orbits_total)`` or a
    tqdm bar, from this thread while the propagation holds no GIL; an exception it raises
    cancels the propagation.
    """
    s = scenario if isinstance(scenario, Scenario) else Scenario.load(scenario)
    frame = as_name(frame, "frame")
    d = _swarmrs.propagate(s._native, _orbit_callback(progress), frame)
    return PropagationResult(frame=frame, **d)
