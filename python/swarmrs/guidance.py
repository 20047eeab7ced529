"""The guidance laws of Morgan et al. (Sections III-IV) as vectorised functions.

Each law takes the chief's hybrid elements ``(6,)`` ``[r_m, vx_m_s, h_m2_s, raan_rad,
inc_rad, argl_rad]`` and deputy LVLH positions ``(n, 3)`` [m] (velocities before the burn
default to zero, the paper's deployment) and returns a :class:`Burn`: velocities right after
the burn ``(n, 3)`` [m/s] and the delta-V of each burn in both conventions.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from . import _swarmrs
from ._arrays import Array, as_f64, as_float, as_name

__all__ = ["Burn", "burn", "LAWS", "LAW_TITLES", "law_title"] + [
    name for name, _ in _swarmrs.law_names()
]

#: Law name -> equation alias in Morgan et al. (``"eq41"``), ``""`` for ``none``.
LAWS: dict[str, str] = dict(_swarmrs.law_names())

#: Words of law names written as the paper writes them.
_ACRONYMS = {"hcw": "HCW", "j2": "J2", "pro": "PRO"}


def law_title(name: str) -> str:
    """The law ``name`` as a figure labels it: its equation in Morgan et al. and its name in
    words, ``"Eq. 41, J2 energy matching"``; ``"no burn"`` for ``none``; any other text as
    it is (a label the caller chose)."""
    alias = LAWS.get(name)
    if alias is None:
        return name
    if not alias:
        return "no burn"
    words = " ".join(_ACRONYMS.get(w, w) for w in name.split("_"))
    return f"Eq. {alias[2:]}, {words}"


#: Law name -> :func:`law_title`.
LAW_TITLES: dict[str, str] = {name: law_title(name) for name in LAWS}


@dataclass(frozen=True, eq=False)
class Burn:
    """Velocities after the burn [m/s] and delta-V per deputy [m/s] as the sum of absolute LVLH
    components (the paper's convention) and as the Euclidean norm."""

    velocities_m_s: Array
    delta_v_sum_abs_m_s: Array
    delta_v_euclidean_m_s: Array


def burn(
    law: str,
    chief: Any,
    positions: Any,
    velocities_before: Any | None = None,
    *,
    model: str = "j2",
    keplerian_energy_frame: str = "paper",
    tan_theta0_limit: float | None = None,
) -> Burn:
    """The burn of ``law`` (a name or an ``eqN`` alias, see :data:`LAWS`) for deputies at
    ``positions`` ``(n, 3)`` around a chief with hybrid elements ``chief`` ``(6,)``.

    ``model`` is the gravity the laws assume (``"j2"``, or ``"kepler"``: J2 terms off);
    ``keplerian_energy_frame`` the frame rotation of Eqs. 13/17 (``"paper"``: omega_x = 0 as
    printed, or ``"actual"``); ``tan_theta0_limit`` caps |tan(theta0)| in Eqs. 22/34/41.
    """
    p = as_f64(positions, "positions", (None, 3))
    v = (
        np.zeros_like(p)
        if velocities_before is None
        else as_f64(velocities_before, "velocities_before", (p.shape[0], 3))
    )
    limit = (
        float("inf") if tan_theta0_limit is None else as_float(tan_theta0_limit, "tan_theta0_limit")
    )
    out = _swarmrs.burn(
        as_name(law, "law"),
        as_f64(chief, "chief", (6,)),
        p,
        v,
        as_name(model, "model"),
        as_name(keplerian_energy_frame, "keplerian_energy_frame"),
        limit,
    )
    return Burn(*out)


def _law(name: str) -> Callable[..., Burn]:
    def f(chief: Any, positions: Any, velocities_before: Any | None = None, **options: Any) -> Burn:
        return burn(name, chief, positions, velocities_before, **options)

    f.__name__ = name
    alias = LAWS[name]
    f.__doc__ = (
        f"The ``{name}`` law{f' (Morgan Eq. {alias[2:]})' if alias else ''}: see :func:`burn`."
    )
    return f


for _name in LAWS:
    globals()[_name] = _law(_name)
del _name
