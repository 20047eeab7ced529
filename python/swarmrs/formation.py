"""Formation design and control after Vadali et al. (``swarm-cli formation``): a PCO
formation flown free or kept by the fuel-balanced LQR with feed-forward (Eq. 72) on the
inertial J2 truth model."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _swarmrs
from ._arrays import Array
from .runs import RunProgress, _orbit_callback
from .scenario import FormationScenario

__all__ = ["YEAR_S", "FormationResult", "run_formation"]


#: Seconds per Julian year, the yearly extrapolation of costs [s] (as in the CLI).
YEAR_S = 365.25 * 86400.0


@dataclass(frozen=True, eq=False)
class FormationResult:
    """The result of :func:`run_formation`: the numbers of the CLI's files as arrays.

    - ``summary``: exactly the CLI's summary.json (per deputy under ``"deputies"``);
    - cost.csv: ``t_s`` (n_t,), ``cost_m2_s3`` (n_t, n) the cumulative ``int |u|^2 dt`` of
      each deputy (Eq. 65 summed over time) and ``cost_per_year_m2_s3`` (n_t, n) its
      extrapolation to a year at ``t`` (0 at t = 0);
    - controls.csv: ``control_t_s`` (n_h,), ``control_m_s2`` and ``feedforward_m_s2``
      (n_h, n, 3): the total control and its feed-forward part ``[u_x, u_y, u_z]`` in LVLH at
      every control update up to ``output.history_orbits`` (empty in free flight);
    - states.csv (``states=True``): ``states``, ``filtered_states``, ``reference_states``
      (n_t, n, 6): the true LVLH state ``[x, y, z, x', y', z']`` [m, m/s], the filtered state
      the LQR sees (Eq. 62; the true state in free flight) and the reference (zeros in free
      flight).

    Deputy ``j`` is ``formation.phases_deg[j]``; time is in seconds, :attr:`orbits` in mean
    periods ``2 pi / n0``.
    """

    summary: dict[str, Any]
    t_s: Array
    cost_m2_s3: Array
    cost_per_year_m2_s3: Array
    control_t_s: Array
    control_m_s2: Array
    feedforward_m_s2: Array
    states: Array | None = None
    filtered_states: Array | None = None
    reference_states: Array | None = None
    label: str = field(default="")

    @property
    def period_s(self) -> float:
        """The chief's mean period ``2 pi / n0`` [s]."""
        period: float = self.summary["period_s"]
        return period

    @property
    def orbits(self) -> Array:
        """Sample times in mean periods (the ``orbit`` column of cost.csv)."""
        orbits: Array = self.t_s / self.period_s
        return orbits

    @property
    def control_orbits(self) -> Array:
        """Control update times in mean periods (the ``orbit`` column of controls.csv)."""
        orbits: Array = self.control_t_s / self.period_s
        return orbits

    @property
    def feedback_m_s2(self) -> Array:
        """Total minus feed-forward control (n_h, n, 3) [m/s^2] (the paper's Fig. 11)."""
        feedback: Array = self.control_m_s2 - self.feedforward_m_s2
        return feedback

    @property
    def alpha0_deg(self) -> Array:
        """Each deputy's initial phase alpha(0) [deg]."""
        return np.array([d["alpha0_deg"] for d in self.summary["deputies"]], dtype=np.float64)

    @property
    def cost_scaled_to_year_m2_s3(self) -> Array:
        """The cumulative cost scaled by one year over the run's length (n_t, n): the curves
        of the paper's Figs. 5-8, ending at each deputy's yearly cost."""
        scaled: Array = self.cost_m2_s3 * (YEAR_S / self.summary["duration_s"])
        return scaled


def _label(summary: dict[str, Any]) -> str:
    if summary["mode"] == "free":
        return f"free, i0 = {summary['chief_inclination_deg']} deg"
    rate = summary["deputies"][0]["alpha_dot_deg_day"] if summary["deputies"] else 0.0
    return f"i0 = {summary['chief_inclination_deg']} deg, alpha' = {rate:.2f} deg/day"


def run_formation(
    scenario: FormationScenario | str | os.PathLike[str],
    *,
    states: bool | None = None,
    label: str = "",
    progress: RunProgress | None = None,
) -> FormationResult:
    """Runs a formation scenario like ``swarm-cli formation``: the PCO initial conditions
    (Eqs. 24-31), then free flight or the LQR with feed-forward and the averaging filter on the
    inertial J2 truth model.

    ``scenario`` is a :class:`FormationScenario` or the path of a TOML file. ``states`` keeps
    the per-sample states (default: the scenario's ``output.states``). The GIL is released
    while it runs and Ctrl-C interrupts it within a sample interval. Raises
    :class:`ScenarioError` for bad input and :class:`IntegrationError` if the filter or the
    truth integration fails. ``progress`` is as in :func:`swarmrs.run` (a callable
    ``progress(orbits_done, orbits_total)`` or a tqdm bar).
    """
    s = scenario if isinstance(scenario, FormationScenario) else FormationScenario.load(scenario)
    d = _swarmrs.run_formation(s._native, _orbit_callback(progress))
    summary: dict[str, Any] = json.loads(d.pop("summary_json"))
    keep = s.to_dict()["output"]["states"] if states is None else states
    if not keep:
        for k in ("states", "filtered_states", "reference_states"):
            d[k] = None
    return FormationResult(summary=summary, label=label or _label(summary), **d)
