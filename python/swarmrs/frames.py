"""Element and frame conversions over arrays of states (SI units: m, m/s, rad).

Shapes: ``(n, 6)`` arrays, or a single ``(6,)`` state where noted. Classical elements are
``[a_m, e, inc_rad, raan_rad, argp_rad, nu_rad]``; ECI states ``[x, y, z, vx, vy, vz]``;
hybrid elements ``[r_m, vx_m_s, h_m2_s, raan_rad, inc_rad, argl_rad]``; LVLH states
``[x, y, z, x', y', z']`` (x radial, y along-track, z cross-track; velocities relative to the
rotating frame, Morgan et al. Eqs. 51-53).
"""

from __future__ import annotations

from typing import Any

from . import _swarmrs
from ._arrays import Array, as_f64, as_name

__all__ = [
    "classical_to_eci",
    "eci_to_classical",
    "eci_to_hybrid",
    "eci_to_lvlh",
    "hybrid_to_eci",
    "lvlh_to_eci",
]


def classical_to_eci(elements: Any) -> Array:
    """Classical elements ``(n, 6)`` to ECI states ``(n, 6)``."""
    out: Array = _swarmrs.classical_to_eci(as_f64(elements, "elements", (None, 6)))
    return out


def eci_to_classical(states: Any) -> Array:
    """ECI states ``(n, 6)`` to classical elements ``(n, 6)``."""
    out: Array = _swarmrs.eci_to_classical(as_f64(states, "states", (None, 6)))
    return out


def eci_to_hybrid(states: Any) -> Array:
    """ECI states ``(n, 6)`` to hybrid elements ``(n, 6)``."""
    out: Array = _swarmrs.eci_to_hybrid(as_f64(states, "states", (None, 6)))
    return out


def hybrid_to_eci(hybrid: Any) -> Array:
    """Hybrid elements ``(n, 6)`` to ECI states ``(n, 6)``."""
    out: Array = _swarmrs.hybrid_to_eci(as_f64(hybrid, "hybrid", (None, 6)))
    return out


def eci_to_lvlh(chief: Any, deputies: Any, *, model: str = "j2") -> Array:
    """Deputy ECI states ``(n, 6)`` to LVLH states ``(n, 6)`` relative to the chief's ECI state
    ``(6,)``; the frame's rotation rates follow the chief's force model ``model`` (``"kepler"``
    or ``"j2"``)."""
    out: Array = _swarmrs.eci_to_lvlh(
        as_f64(chief, "chief", (6,)),
        as_f64(deputies, "deputies", (None, 6)),
        as_name(model, "model"),
    )
    return out


def lvlh_to_eci(chief: Any, deputies: Any, *, model: str = "j2") -> Array:
    """The inverse of :func:`eci_to_lvlh`."""
    out: Array = _swarmrs.lvlh_to_eci(
        as_f64(chief, "chief", (6,)),
        as_f64(deputies, "deputies", (None, 6)),
        as_name(model, "model"),
    )
    return out
