"""Plots of the paper's figures (matplotlib, imported only when a plot is made).

Every function returns the matplotlib ``Figure``; pass ``ax`` to draw into an existing axes.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from .runs import RunResult

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["collision_fraction", "drift", "pro_xy", "snapshot_3d"]


def _axes(ax: Axes | None, projection: str | None = None) -> Axes:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(6.4, 4.2))
    return fig.add_subplot(111, projection=projection)


def _runs(results: RunResult | Sequence[RunResult]) -> Sequence[RunResult]:
    return [results] if isinstance(results, RunResult) else list(results)


def collision_fraction(
    results: RunResult | Sequence[RunResult],
    *,
    labels: Sequence[str] | None = None,
    continuous: bool = False,
    ax: Axes | None = None,
) -> Figure:
    """CF against orbits for one or several runs (Morgan Figs. 3b, 4b, 6b-9b, 11b)."""
    a = _axes(ax)
    for k, r in enumerate(_runs(results)):
        cf = (
            r.collision_fraction_continuous
            if continuous and r.collision_fraction_continuous is not None
            else r.collision_fraction_sampled
        )
        a.plot(r.orbits, cf, label=labels[k] if labels else r.label)
    a.set_xlabel("orbits")
    a.set_ylabel("collision fraction")
    a.set_ylim(-0.02, 1.02)
    a.legend()
    return cast("Figure", a.figure)


def drift(
    results: RunResult | Sequence[RunResult],
    *,
    labels: Sequence[str] | None = None,
    ax: Axes | None = None,
) -> Figure:
    """Mean drift [m] against orbits for one or several runs (Morgan Figs. 3a, 4a, 6a-9a, 11a)."""
    a = _axes(ax)
    for k, r in enumerate(_runs(results)):
        a.plot(r.orbits, r.mean_drift_curve_m, label=labels[k] if labels else r.label)
    a.set_xlabel("orbits")
    a.set_ylabel("mean drift [m]")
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
