"""Tracking a reference relative orbit after Morgan et al., Section V.C (``swarm-cli track``):
deputies following the closed J2-invariant reference (Eqs. 43-44), the natural J2 orbit or the
HCW concentric PRO (Eq. 14) under an impulsive discrete LQR designed on the HCW model, on the
J2 (+ drag) truth model, with and without navigation and actuator errors, and in free flight."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _swarmrs
from ._arrays import Array, IntArray
from .errors import IntegrationError
from .scenario import TrackingScenario

__all__ = ["CASES_COLUMNS", "HISTORY_COLUMNS", "TrackingResult", "run_tracking"]


#: The columns of the CLI's cases.csv, in its order (the keys of :attr:`TrackingResult.cases`;
#: the core's).
CASES_COLUMNS: tuple[str, ...] = tuple(_swarmrs.CASES_COLUMNS)

#: The columns of the CLI's history.csv, in its order (the core's).
HISTORY_COLUMNS: tuple[str, ...] = tuple(_swarmrs.HISTORY_COLUMNS)


@dataclass(frozen=True, eq=False)
class TrackingResult:
    """The result of :func:`run_tracking`: the numbers of the CLI's files as arrays.

    - ``summary``: exactly the CLI's summary.json (the controller and its gain, the J2
      reference's closure and diagnostics, ``free_drift``, ``tracking``, every case with every
      deputy's metrics under ``"cases"``, ``status``, ``failures``, ``wall_time_s``);
    - ``cases``: cases.csv as columns, one entry per case (:data:`CASES_COLUMNS`, in the CSV's
      order): ``case``, ``flights_ok`` and ``impulses_fired`` (int64; ``impulses_fired`` is the
      mean rounded down, as in the CSV), ``reference`` (str), ``drag``, ``controlled``,
      ``errors`` (bool), and float64 means over the deputies whose flight succeeded:
      ``delta_v_per_orbit_m_s`` (Euclidean norm of each applied impulse, summed, per orbit),
      ``delta_v_sum_abs_per_orbit_m_s`` (the paper's ``|dx'| + |dy'| + |dz'|``),
      ``delta_v_total_m_s``, ``rms_position_error_m``, ``max_position_error_m``,
      ``final_position_error_m``, ``deviation_rate_m_per_orbit``, ``eq1_drift_m_per_orbit``,
      and ``free_deviation_rate_m_per_orbit``, ``free_eq1_drift_m_per_orbit`` (the free flight
      of the same reference and drag setting; NaN where the CSV's cell is empty);
    - history.csv (``output.history = true``, else ``None``): one row per flight (case,
      deputy) that succeeded and control instant, in case then deputy order:
      ``history_case``, ``history_deputy`` (n_rows,) int64, ``history_t_s``,
      ``history_argl_rad`` (n_rows,) [s, rad], ``history_reference_states`` and
      ``history_states`` (n_rows, 6) the reference and the true LVLH state before the impulse
      ``[x, y, z, x', y', z']`` [m, m/s], ``history_delta_v_m_s`` (n_rows, 3) the impulse
      applied [m/s] and ``history_cumulative_delta_v_m_s`` (n_rows,) the running sum of the
      impulses' norms [m/s].
    """

    summary: dict[str, Any]
    cases: dict[str, NDArray[Any]]
    history_case: IntArray | None = None
    history_deputy: IntArray | None = None
    history_t_s: Array | None = None
    history_argl_rad: Array | None = None
    history_reference_states: Array | None = None
    history_states: Array | None = None
    history_delta_v_m_s: Array | None = None
    history_cumulative_delta_v_m_s: Array | None = None

    @property
    def status(self) -> str:
        """``"ok"``, or ``"failed: ..."`` naming the first failed flight."""
        status: str = self.summary["status"]
        return status

    @property
    def period_s(self) -> float:
        """Period of the initial osculating chief orbit [s] (the unit of the orbit counts)."""
        period: float = self.summary["chief"]["period_s"]
        return period

    @property
    def n_deputies(self) -> int:
        """The number of deputies."""
        n: int = self.summary["n_deputies"]
        return n

    @property
    def history_orbits(self) -> Array | None:
        """History times in orbits (the ``orbit`` column of history.csv)."""
        if self.history_t_s is None:
            return None
        orbits: Array = self.history_t_s / self.period_s
        return orbits

    def case_index(
        self, reference: str, *, drag: bool, controlled: bool = True, errors: bool = False
    ) -> int:
        """The index of a case (a row of :attr:`cases`, the ``case`` of the history).

        Raises ``KeyError`` if the scenario did not fly that case.
        """
        for c in self.summary["cases"]:
            if (c["reference"], c["drag"], c["controlled"], c["errors"]) == (
                reference,
                drag,
                controlled,
                errors,
            ):
                index: int = c["case"]
                return index
        raise KeyError(
            f"no case reference={reference!r}, drag={drag}, controlled={controlled}, "
            f"errors={errors}"
        )

    def deputy_metric(self, name: str) -> Array:
        """One flight metric of every case and deputy, (n_cases, n_deputies), from
        ``summary["cases"][c]["deputies"]`` (e.g. ``"delta_v_per_orbit_m_s"``); NaN where the
        flight failed."""
        return np.array(
            [
                [np.nan if m is None or m[name] is None else m[name] for m in c["deputies"]]
                for c in self.summary["cases"]
            ],
            dtype=np.float64,
        ).reshape(len(self.summary["cases"]), self.n_deputies)


def _result(d: dict[str, Any]) -> TrackingResult:
    summary: dict[str, Any] = json.loads(d.pop("summary_json"))
    cases = d.pop("cases")
    cases["reference"] = np.array(cases["reference"], dtype=np.str_)
    return TrackingResult(summary=summary, cases=cases, **d)


def run_tracking(
    scenario: TrackingScenario | str | os.PathLike[str], *, history: bool | None = None
) -> TrackingResult:
    """Runs a tracking scenario like ``swarm-cli track``: the chief of each truth model
    integrated once, each deputy's references (the closed J2 reference, the natural J2 orbit,
    the HCW PRO), the impulsive LQR designed, and every case x deputy flown (in parallel).

    ``scenario`` is a :class:`TrackingScenario` or the path of a TOML file. ``history`` keeps
    the per-impulse history (default: the scenario's ``output.history``); it does not change
    the other numbers.

    The GIL is released while it runs. Ctrl-C stops every flight at its next control interval
    and raises ``KeyboardInterrupt``.

    Raises :class:`ScenarioError` for bad input (including a deputy position where Eq. 41 has no
    real solution and a controller whose DARE has no stabilising solution) and
    :class:`IntegrationError` if a chief cannot be integrated or flights fail; in the latter
    case ``.partial`` is the :class:`TrackingResult` of the flights that succeeded (its
    ``status`` names the first failure), as the CLI still writes its files.
    """
    s = scenario if isinstance(scenario, TrackingScenario) else TrackingScenario.load(scenario)
    if history is not None and history != s.to_dict()["output"]["history"]:
        s = s.replace(output__history=history)
    try:
        d = _swarmrs.run_tracking(s._native)
    except IntegrationError as e:
        partial = getattr(e, "partial", None)
        if isinstance(partial, dict):
            e.partial = _result(partial)
        raise
    return _result(d)
