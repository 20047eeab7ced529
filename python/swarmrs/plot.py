"""Plots of the paper's figures (matplotlib, imported only when a plot is made).

Every function returns the matplotlib ``Figure``; pass ``ax`` to draw into an existing axes.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from .formation import FormationResult
from .guidance import law_title
from .runs import RunResult

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "collision_fraction",
    "drift",
    "formation_control_difference",
    "formation_controls",
    "formation_cost",
    "pco_yz",
    "pro_xy",
    "snapshot_3d",
]

_AXES = {"x": 0, "y": 1, "z": 2}
_AXIS_NAMES = {"x": "radial", "y": "along-track", "z": "cross-track"}


def _axes(ax: Axes | None, projection: str | None = None) -> Axes:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(6.4, 4.2))
    return fig.add_subplot(111, projection=projection)


def _runs(results: RunResult | Sequence[RunResult]) -> Sequence[RunResult]:
    return [results] if isinstance(results, RunResult) else list(results)


def _run_label(r: RunResult) -> str:
    """A run's legend entry: its label, or its law's equation and name when the label is the
    law's code name (the default)."""
    return law_title(r.label) if r.label == r.summary.get("law") else r.label


def _sampling(r: RunResult, continuous: bool = False) -> str:
    """What a run's curves are of: N deputies, collision distance X, samples per orbit and the
    check, from its summary."""
    s = r.summary
    check = "continuous" if continuous else "sampled"
    return (
        f"N = {s['n_deputies']}, X = {s['collision_distance_m']:g} m, "
        f"{s['samples_per_orbit']} samples/orbit, {check} check"
    )


def _label_runs(
    a: Axes, runs: Sequence[RunResult], labels: Sequence[str] | None, notes: Sequence[str]
) -> list[str]:
    """Legend entries for `runs`; their common `notes` (N, X, sampling) become the title, and
    notes that differ go into each entry."""
    names = list(labels) if labels else [_run_label(r) for r in runs]
    if len(set(notes)) == 1:
        a.set_title(notes[0], fontsize=9)
        return names
    return [f"{n} ({note})" for n, note in zip(names, notes)]


def collision_fraction(
    results: RunResult | Sequence[RunResult],
    *,
    labels: Sequence[str] | None = None,
    continuous: bool = False,
    ax: Axes | None = None,
) -> Figure:
    """CF against orbits for one or several runs (Morgan Figs. 3b, 4b, 6b-9b, 11b), each
    labelled by its law's equation (or ``labels``), with N, X, the sampling and the check
    noted (as the title when the runs share them)."""
    a = _axes(ax)
    runs = _runs(results)
    shown = [continuous and r.collision_fraction_continuous is not None for r in runs]
    names = _label_runs(a, runs, labels, [_sampling(r, c) for r, c in zip(runs, shown)])
    for r, c, name in zip(runs, shown, names):
        cont = r.collision_fraction_continuous
        cf = cont if c and cont is not None else r.collision_fraction_sampled
        a.plot(r.orbits, cf, label=name)
    a.set_xlabel("orbits")
    a.set_ylabel("collision fraction")
    a.set_ylim(-0.02, 1.02)
    a.legend()
    return cast("Figure", a.figure)


def drift(
    results: RunResult | Sequence[RunResult],
    *,
    labels: Sequence[str] | None = None,
    log: bool = False,
    ax: Axes | None = None,
) -> Figure:
    """Mean drift [m] against orbits for one or several runs (Morgan Figs. 3a, 4a, 6a-9a,
    11a), labelled as in :func:`collision_fraction`; ``log`` draws the drift on a log scale
    (laws whose drifts differ by decades, Figs. 6-8)."""
    a = _axes(ax)
    runs = _runs(results)
    notes = [
        f"N = {r.summary['n_deputies']}, {r.summary['samples_per_orbit']} samples/orbit"
        for r in runs
    ]
    for r, name in zip(runs, _label_runs(a, runs, labels, notes)):
        a.plot(r.orbits, r.mean_drift_curve_m, label=name)
    a.set_xlabel("orbits")
    a.set_ylabel("mean drift [m]")
    if log:
        a.set_yscale("log")
    a.legend()
    return cast("Figure", a.figure)


def pro_xy(
    result: RunResult, *, deputies: int = 10, orbits: float = 1.0, ax: Axes | None = None
) -> Figure:
    """The x-y projections of the first ``deputies`` PROs over the first ``orbits`` (Morgan
    Fig. 5); needs a run with ``keep_trajectories=True``."""
    if result.states is None or result.t_s is None:
        raise ValueError("result: run with keep_trajectories=True to plot relative orbits")
    a = _axes(ax)
    k = result.t_s <= orbits * result.summary["period_s"] + 1e-9
    for j in range(min(deputies, result.states.shape[1])):
        a.plot(result.states[k, j, 1], result.states[k, j, 0], lw=0.8)
    a.set_xlabel("y, along-track [m]")
    a.set_ylabel("x, radial [m]")
    a.set_aspect("equal", adjustable="datalim")
    return cast("Figure", a.figure)


def snapshot_3d(positions: Any, *, ax: Axes | None = None) -> Figure:
    """A 3-D snapshot of a swarm's LVLH positions ``(n, 3)`` [m] (Morgan Fig. 1b)."""
    p = np.asarray(positions, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"positions: expected shape (n, 3), got {p.shape}")
    a: Any = _axes(ax, projection="3d")
    a.scatter(p[:, 1], p[:, 0], p[:, 2], s=4)
    a.set_xlabel("y [m]")
    a.set_ylabel("x [m]")
    a.set_zlabel("z [m]")
    return cast("Figure", a.figure)


def _formations(results: FormationResult | Sequence[FormationResult]) -> Sequence[FormationResult]:
    return [results] if isinstance(results, FormationResult) else list(results)


def formation_cost(
    results: FormationResult | Sequence[FormationResult],
    *,
    labels: Sequence[str] | None = None,
    scaled_to_year: bool = True,
    log: bool = False,
    ax: Axes | None = None,
) -> Figure:
    """Each deputy's cumulative cost ``int |u|^2 dt`` against orbits (Vadali et al. Figs.
    5-8): one line per deputy, coloured by its initial phase alpha(0) (the colour bar), one
    line style per run (the legend). With ``scaled_to_year`` the cost is scaled by a year over
    the run's length (the paper's extrapolation to a year), so each curve ends at the deputy's
    yearly cost; ``log`` draws it on a log scale (costs that differ by decades)."""
    import matplotlib as mpl

    a = _axes(ax)
    runs = _formations(results)
    alphas = np.concatenate([r.alpha0_deg for r in runs])
    norm = mpl.colors.Normalize(vmin=float(alphas.min()), vmax=max(float(alphas.max()), 1.0))
    cmap = mpl.colormaps["viridis"]
    styles = ["-", "--", ":", "-."]
    for k, r in enumerate(runs):
        y = r.cost_scaled_to_year_m2_s3 if scaled_to_year else r.cost_m2_s3
        label = labels[k] if labels else r.label
        for j in range(y.shape[1]):
            a.plot(
                r.orbits,
                y[:, j],
                color=cmap(norm(r.alpha0_deg[j])),
                ls=styles[k % len(styles)],
                lw=0.9,
                label=label if j == 0 else None,
            )
    a.figure.colorbar(mpl.cm.ScalarMappable(norm=norm, cmap=cmap), ax=a, label="alpha(0) [deg]")
    a.set_xlabel("orbits")
    a.set_ylabel("cost, extrapolated to a year [m²/s³]" if scaled_to_year else "cost [m²/s³]")
    if log:
        a.set_yscale("log")
    a.legend()
    return cast("Figure", a.figure)


def _history_window(result: FormationResult, orbits: float | None) -> Any:
    o = result.control_orbits
    return o <= orbits + 1e-9 if orbits is not None else np.ones(o.shape, dtype=bool)


def formation_controls(
    result: FormationResult,
    *,
    deputy: int = 0,
    axis: str = "y",
    orbits: float | None = None,
    ax: Axes | None = None,
) -> Figure:
    """Total and feed-forward control of one deputy along one LVLH axis (``"x"``, ``"y"`` or
    ``"z"``) against orbits, over the recorded history or its first ``orbits`` (Vadali et al.
    Fig. 9: ``axis="y"``, Fig. 10: ``axis="z"``, for the deputy with alpha(0) = 0 at
    i0 = 70 deg)."""
    if axis not in _AXES:
        raise ValueError(f"axis: {axis!r} is not one of 'x', 'y', 'z'")
    if not 0 <= deputy < result.control_m_s2.shape[1]:
        raise ValueError(
            f"deputy: {deputy} is out of range (0 to {result.control_m_s2.shape[1] - 1})"
        )
    a = _axes(ax)
    k, i = _history_window(result, orbits), _AXES[axis]
    t = result.control_orbits[k]
    a.plot(t, result.control_m_s2[k, deputy, i], lw=0.9, label="total")
    a.plot(t, result.feedforward_m_s2[k, deputy, i], lw=0.9, ls="--", label="feed-forward")
    a.set_xlabel("orbits")
    a.set_ylabel(f"u_{axis}, {_AXIS_NAMES[axis]} [m/s²]")
    a.legend()
    return cast("Figure", a.figure)


def formation_control_difference(
    result: FormationResult,
    *,
    deputy: int = 0,
    orbits: float | None = None,
    ax: Axes | None = None,
) -> Figure:
    """Total minus feed-forward control of one deputy, each LVLH axis, against orbits
    (Vadali et al. Fig. 11)."""
    if not 0 <= deputy < result.control_m_s2.shape[1]:
        raise ValueError(
            f"deputy: {deputy} is out of range (0 to {result.control_m_s2.shape[1] - 1})"
        )
    a = _axes(ax)
    k = _history_window(result, orbits)
    t = result.control_orbits[k]
    for axis, i in _AXES.items():
        a.plot(t, result.feedback_m_s2[k, deputy, i], lw=0.9, label=f"u_{axis}")
    a.set_xlabel("orbits")
    a.set_ylabel("total - feed-forward [m/s²]")
    a.legend()
    return cast("Figure", a.figure)


def pco_yz(
    result: FormationResult,
    *,
    deputies: Sequence[int] | None = None,
    orbits: float | None = None,
    ax: Axes | None = None,
) -> Figure:
    """The y-z projection (along-track, cross-track) of the deputies' true relative orbits,
    over the run or its first ``orbits`` (Vadali et al. Figs. 1-3: a PCO is a circle of radius
    rho); needs ``run_formation(..., states=True)``."""
    if result.states is None:
        raise ValueError("result: run with run_formation(..., states=True) to plot relative orbits")
    a = _axes(ax)
    k = result.orbits <= orbits + 1e-9 if orbits is not None else slice(None)
    for j in deputies if deputies is not None else range(result.states.shape[1]):
        a.plot(
            result.states[k, j, 1],
            result.states[k, j, 2],
            lw=0.8,
            label=f"alpha(0) = {result.alpha0_deg[j]:g} deg",
        )
    a.set_xlabel("y, along-track [m]")
    a.set_ylabel("z, cross-track [m]")
    a.set_aspect("equal", adjustable="datalim")
    return cast("Figure", a.figure)
