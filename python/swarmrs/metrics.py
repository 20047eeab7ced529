"""The swarm metrics of Morgan et al. (Section II) on any sampled trajectory, for example one
computed elsewhere."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from . import _swarmrs
from ._arrays import Array, as_f64, as_float, as_name

__all__ = ["Collisions", "collisions", "drift"]


def drift(positions: Any, t_s: Any, period_s: float, *, convention: str = "abs_y") -> Array:
    """Drift of each deputy [m]: the maximum along-track position over the run minus its
    maximum during the first orbit (``t <= period_s``), of ``|y|`` (``"abs_y"``, the paper's
    convention) or of ``y`` (``"signed_y"``).

    ``positions`` is ``(n_t, n, 3)`` LVLH positions or ``(n_t, n)`` along-track positions [m];
    ``t_s`` the ``(n_t,)`` sample times [s]."""
    a = (
        as_f64(positions, "positions", (None, None, 3))
        if getattr(positions, "ndim", 3) == 3
        else None
    )
    y = a[:, :, 1] if a is not None else as_f64(positions, "positions", (None, None))
    t = as_f64(t_s, "t_s", (y.shape[0],))
    out: Array = _swarmrs.drift(
        as_f64(y, "positions", (None, None)),
        t,
        as_float(period_s, "period_s"),
        as_name(convention, "convention"),
    )
    return out


@dataclass(frozen=True, eq=False)
class Collisions:
    """Collision metrics (Eqs. 2-3): CF after each sample, each deputy's first-collision time
    [s] (``inf``: never) and the closest approach ``(distance_m, t_s, i, j)``; the continuous
    fields are ``None`` unless velocities were given."""

    collision_fraction_sampled: Array
    collision_fraction_continuous: Array | None
    first_collision_sampled_s: Array
    first_collision_continuous_s: Array | None
    closest_sampled: tuple[float, float, int, int] | None
    closest_continuous: tuple[float, float, int, int] | None


def collisions(
    positions: Any, t_s: Any, *, collision_distance_m: float = 1.0, velocities: Any | None = None
) -> Collisions:
    """Collision fraction of ``positions`` ``(n_t, n, 3)`` [m] sampled at ``t_s`` ``(n_t,)``
    with collision distance X: pairs closer than X at a sample (the paper's definition) and,
    with ``velocities`` ``(n_t, n, 3)`` [m/s], also between samples on the cubic Hermite
    interpolant of positions and velocities."""
    p = as_f64(positions, "positions", (None, None, 3))
    t = as_f64(t_s, "t_s", (p.shape[0],))
    v = None if velocities is None else as_f64(velocities, "velocities", p.shape)
    d = _swarmrs.collisions(p, t, as_float(collision_distance_m, "collision_distance_m"), v)
    return Collisions(**d)
