"""Random inputs to every function of the package that takes arrays (issue 16, item 5): the
frame and element conversions, the metrics, the guidance laws and the OEM writer, each called
with arrays of
every dtype, shape, memory layout and value class (NaN, infinities, extremes, denormals),
Python objects where arrays belong, virtual arrays too large to materialise, and bad scalar
and string options.

The invariant, for every call: either a result whose floating-point arrays are finite (the
collision times may be ``inf``, which means "never"), or an exception of the package
(``ScenarioError`` for bad input, another ``SwarmError`` for a computation that failed), or
``MemoryError`` for an array that cannot be held. Never another exception type, a warning, a
NaN in a result or a crash of the interpreter. The generator is seeded (``SWARM_FUZZ_SEED``,
default 0) and the number of calls per function is ``SWARM_FUZZ_PY_CASES`` (default 400, about
two seconds for all of them). The long run of docs/FUZZING.md: 5 seeds x 5,000 calls of each
function, no failure.
"""

from __future__ import annotations

import functools
import math
import os
from dataclasses import fields, is_dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest
import swarmrs
from swarmrs import frames, guidance, metrics

SEED = int(os.environ.get("SWARM_FUZZ_SEED", "0"))
CASES = int(os.environ.get("SWARM_FUZZ_PY_CASES", "400"))

#: A chief in hybrid elements [r_m, vx_m_s, h_m2_s, raan_rad, inc_rad, argl_rad] (the nominal
#: 500 km, 45 deg orbit) and the same chief's ECI state, for inputs near the valid domain.
CHIEF_HYBRID = np.array([6.878e6, 0.0, 5.2357e10, 0.0, math.radians(45.0), 0.0])
CHIEF_ECI = np.array([6.878e6, 0.0, 0.0, 0.0, 5381.0, 5381.0])

SPECIALS = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    math.nan,
    math.inf,
    -math.inf,
    1e308,
    -1e308,
    5e-324,
    1e-300,
    1e30,
    7e6,
    2 * math.pi,
]


def _values(rng: np.random.Generator, shape: tuple[int, ...], near: np.ndarray | None) -> Any:
    """Float values of `shape`: near a valid input with noise, uniform, or special values."""
    kind = rng.integers(0, 4)
    if kind == 0 and near is not None and shape and shape[-1] == near.shape[-1]:
        noise = rng.normal(0.0, 1.0, shape) * np.abs(near) * 10.0 ** rng.uniform(-6, 0)
        return np.broadcast_to(near, shape) + noise
    if kind == 1:
        return rng.uniform(-1e7, 1e7, shape)
    if kind == 2:
        return rng.choice(SPECIALS, size=shape)
    a = np.asarray(rng.normal(0.0, 1.0, shape) * 10.0 ** rng.uniform(-10, 10, shape))
    mask = rng.random(shape) < 0.05
    a[mask] = rng.choice(SPECIALS, size=int(mask.sum()))
    return a


def _shape(rng: np.random.Generator, want: tuple[int, ...]) -> tuple[int, ...]:
    """The wanted shape most of the time, else a random one (0 to 4 axes of 0 to 7)."""
    if rng.random() < 0.6:
        return want
    return tuple(int(d) for d in rng.integers(0, 8, size=rng.integers(0, 5)))


#: The probability that an argument is drawn well-formed, set per call (see the test): near 1
#: most calls reach the computation with one argument wrong at most, or none.
GOOD = [0.5]


def _well_formed(rng: np.random.Generator, want: tuple[int, ...], near: np.ndarray | None) -> Any:
    """A valid-looking array of shape `want`: near `near` (noise of 1e-6 to 10 %) or uniform,
    as float64, float32, a Fortran-ordered or strided view, or a nested list."""
    if near is not None:
        scale = 10.0 ** rng.uniform(-6, -1)
        a = np.broadcast_to(near, want) * (1.0 + scale * rng.normal(0.0, 1.0, want))
    else:
        a = rng.uniform(-1e4, 1e4, want)
    layout = int(rng.integers(0, 5))
    if layout == 1:
        return a.astype(np.float32)
    if layout == 2:
        return np.asfortranarray(a)
    if layout == 3:
        return np.repeat(a, 2, axis=-1)[..., ::2]
    if layout == 4:
        return a.tolist()
    return a


def _array(rng: np.random.Generator, want: tuple[int, ...], near: np.ndarray | None = None) -> Any:
    """An argument where an array of shape `want` belongs: a float64 array most of the time,
    else another dtype, memory layout, a Python object, or a virtual array too large to hold."""
    if rng.random() < GOOD[0]:
        return _well_formed(rng, want, near)
    shape = _shape(rng, want)
    base = np.asarray(_values(rng, shape, near), dtype=np.float64)
    kind = int(rng.integers(0, 16))
    if kind <= 5:
        return base
    if kind == 6:
        with np.errstate(over="ignore"):
            return base.astype(np.float32)
    if kind == 7:
        with np.errstate(invalid="ignore", over="ignore"):
            return np.nan_to_num(base, nan=0, posinf=0, neginf=0).astype(np.int64)
    if kind == 8:
        return base > 0
    if kind == 9:
        return base + 1j
    if kind == 10:
        return np.asfortranarray(base) if base.ndim > 1 else base[::-1] if base.ndim else base
    if kind == 11:
        # A non-contiguous view of a larger array.
        big = np.repeat(base, 2, axis=-1) if base.ndim else base
        return big[..., ::2] if base.ndim else big
    if kind == 12:
        return base.tolist()
    if kind == 13:
        # Python objects where numbers belong.
        return rng.choice(
            np.array([None, "x", "1.5", b"ab", [1, [2]], {"a": 1}, object()], dtype=object)
        )
    if kind == 14:
        # An array of 10^12 rows that exists only as a broadcast view (8 TB if copied).
        return np.broadcast_to(np.float64(1.0), (10**12, *want[1:]))
    return np.array(base, dtype=object)


def _scalar(rng: np.random.Generator, good: float) -> Any:
    """A number option: a good value, a special float, or something that is not a number."""
    kind = int(rng.integers(0, 6))
    if kind <= 1 or rng.random() < GOOD[0]:
        return good * 10.0 ** rng.uniform(-1, 1)
    if kind == 2:
        return float(rng.choice(SPECIALS))
    if kind == 3:
        return rng.choice(np.array([None, "x", "2.0", 1j, 10**400, [1.0], True, -5], dtype=object))
    if kind == 4:
        return np.float32(good)
    return -good


def _choice(rng: np.random.Generator, good: list[str]) -> Any:
    """A string option: one of the valid ones, a near miss, or not a string."""
    kind = int(rng.integers(0, 4))
    if kind <= 1 or rng.random() < GOOD[0]:
        return str(rng.choice(good))
    if kind == 2:
        return str(rng.choice(good)).upper() + rng.choice(["", " ", "\0", "é"])
    return rng.choice(np.array([None, 3, 1.5, b"j2", ["j2"]], dtype=object))


def _check_finite(value: Any, where: str, allow_inf: bool = False) -> None:
    """Every float in `value` (an array, a dataclass of arrays, tuples) is finite (or +inf
    where `allow_inf`)."""
    if value is None or isinstance(value, (int, str)):
        return
    if is_dataclass(value):
        for f in fields(value):
            inf_ok = f.name.startswith("first_collision")
            _check_finite(getattr(value, f.name), f"{where}.{f.name}", inf_ok)
        return
    if isinstance(value, tuple):
        for i, v in enumerate(value):
            _check_finite(v, f"{where}[{i}]", allow_inf)
        return
    a = np.asarray(value)
    assert a.dtype.kind in "fiub", f"{where}: dtype {a.dtype}"
    if a.dtype.kind == "f":
        bad = np.isnan(a) | (np.isinf(a) & ~(allow_inf & (a > 0)))
        assert not bad.any(), f"{where}: {int(bad.sum())} non-finite values"


def _call(name: str, f: Callable[[], Any], allow_inf: bool = False) -> str:
    """Calls `f` and checks the invariant; returns the outcome's class for the tally."""
    try:
        out = f()
    except swarmrs.ScenarioError as e:
        assert str(e), f"{name}: an empty error message"
        return "ScenarioError"
    except swarmrs.SwarmError as e:
        return type(e).__name__
    except MemoryError:
        return "MemoryError"
    _check_finite(out, name, allow_inf)
    return "ok"


def _frames_cases(rng: np.random.Generator) -> list[tuple[str, Callable[[], Any]]]:
    n = int(rng.integers(1, 6))
    near_elements = np.array([7e6, 0.01, 0.8, 0.1, 0.2, 0.3])
    near_hybrid = CHIEF_HYBRID
    deputies = _array(rng, (n, 6), CHIEF_ECI)
    chief = _array(rng, (6,), CHIEF_ECI)
    model = _choice(rng, ["j2", "kepler"])
    return [
        ("classical_to_eci", lambda: frames.classical_to_eci(_array(rng, (n, 6), near_elements))),
        ("eci_to_classical", lambda: frames.eci_to_classical(_array(rng, (n, 6), CHIEF_ECI))),
        ("eci_to_hybrid", lambda: frames.eci_to_hybrid(_array(rng, (n, 6), CHIEF_ECI))),
        ("hybrid_to_eci", lambda: frames.hybrid_to_eci(_array(rng, (n, 6), near_hybrid))),
        ("eci_to_lvlh", lambda: frames.eci_to_lvlh(chief, deputies, model=model)),
        ("lvlh_to_eci", lambda: frames.lvlh_to_eci(chief, deputies, model=model)),
    ]


def _metrics_cases(rng: np.random.Generator) -> list[tuple[str, Callable[[], Any]]]:
    nt, n = int(rng.integers(1, 9)), int(rng.integers(1, 6))
    near_pos = np.array([100.0, 200.0, 50.0])
    positions = _array(rng, (nt, n, 3), near_pos)
    velocities = None if rng.random() < 0.3 else _array(rng, (nt, n, 3), near_pos * 1e-3 + 0.01)
    t = np.sort(rng.uniform(0.0, 6000.0, nt)) if rng.random() < GOOD[0] else _array(rng, (nt,))
    convention = _choice(rng, ["abs_y", "signed_y"])
    period = _scalar(rng, 5668.0)
    distance = _scalar(rng, 1.0)
    return [
        ("drift", lambda: metrics.drift(positions, t, period, convention=convention)),
        (
            "collisions",
            lambda: metrics.collisions(
                positions, t, collision_distance_m=distance, velocities=velocities
            ),
        ),
    ]


def _export_cases(rng: np.random.Generator, folder: Path) -> list[tuple[str, Callable[[], Any]]]:
    nt = int(rng.integers(1, 9))
    if rng.random() < GOOD[0]:
        t: Any = np.sort(rng.uniform(0.0, 6000.0, nt)) + np.arange(nt)
    else:
        t = _array(rng, (nt,))
    states = _array(rng, (nt, 6), CHIEF_ECI)
    epoch = _choice(rng, ["2025-03-01T12:00:00 UTC", "2024-01-01T00:00:00.5 TT"])
    name = _choice(rng, ["CHIEF", "SAT 1"])

    def write() -> None:
        swarmrs.export.write_oem_states(folder / "fuzz.oem", epoch, name, t, states)

    return [("write_oem_states", write)]


def _guidance_cases(rng: np.random.Generator) -> list[tuple[str, Callable[[], Any]]]:
    n = int(rng.integers(1, 6))
    law = _choice(rng, [name for name in guidance.LAWS] + ["eq41", "eq22"])
    chief = _array(rng, (6,), CHIEF_HYBRID)
    positions = _array(rng, (n, 3), np.array([100.0, 200.0, 50.0]))
    velocities = None if rng.random() < 0.5 else _array(rng, (n, 3), np.array([0.1, 0.1, 0.1]))
    model = _choice(rng, ["j2", "kepler"])
    frame = _choice(rng, ["paper", "actual"])
    limit = None if rng.random() < 0.5 else _scalar(rng, 10.0)
    return [
        (
            "burn",
            lambda: guidance.burn(
                law,
                chief,
                positions,
                velocities,
                model=model,
                keplerian_energy_frame=frame,
                tan_theta0_limit=limit,
            ),
        )
    ]


@pytest.mark.parametrize(
    ("stream", "family"),
    list(enumerate([_frames_cases, _metrics_cases, _guidance_cases, _export_cases])),
)
def test_random_arrays_give_a_finite_result_or_a_package_error(
    stream: int,
    family: Callable[..., list[tuple[str, Callable[[], Any]]]],
    tmp_path: Path,
) -> None:
    rng = np.random.default_rng([SEED, stream])
    if family is _export_cases:
        family = functools.partial(_export_cases, folder=tmp_path)
    tally: dict[str, dict[str, int]] = {}
    for case in range(CASES):
        # Half the calls mostly well-formed, half mostly not.
        GOOD[0] = 0.95 if case % 2 == 0 else 0.3
        for name, f in family(rng):
            outcome = _call(name, f, allow_inf=name == "collisions")
            counts = tally.setdefault(name, {})
            counts[outcome] = counts.get(outcome, 0) + 1
    # The generator must reach both sides of the invariant for every function, or it tests
    # nothing: some calls succeed and some are refused.
    for name, counts in tally.items():
        assert counts.get("ok", 0) > 0, f"{name}: no call succeeded ({counts})"
        assert counts.get("ScenarioError", 0) > 0, f"{name}: nothing was refused ({counts})"
    print(tally)
