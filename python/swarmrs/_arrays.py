"""Argument normalisation shared by the wrappers: every array becomes a C-contiguous float64
array (float32 and non-contiguous inputs are converted, not refused) and its shape is checked,
with errors naming the argument."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import ScenarioError

#: The array types of the package's results.
Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


def _is_complex(x: Any) -> bool:
    """Whether `x` is a complex numpy array or scalar, which numpy would cast to float64 by
    dropping the imaginary part with only a warning (Python complex numbers and lists of them
    fail the conversion on their own)."""
    dtype = getattr(x, "dtype", None)
    return isinstance(dtype, np.dtype) and dtype.kind == "c"


def as_f64(x: Any, name: str, shape: tuple[int | None, ...]) -> Array:
    """``x`` as a C-contiguous float64 array of the given shape (``None`` = any length)."""
    if _is_complex(x):
        raise ScenarioError(f"{name}: complex values; expected real numbers (float64)")
    try:
        a = np.ascontiguousarray(x, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ScenarioError(f"{name}: cannot be read as an array of float64 ({e})") from None
    if a.ndim != len(shape) or any(s is not None and s != d for s, d in zip(shape, a.shape)):
        want = (
            "("
            + ", ".join("n" if s is None else str(s) for s in shape)
            + ("," if len(shape) == 1 else "")
            + ")"
        )
        raise ScenarioError(f"{name}: expected shape {want}, got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ScenarioError(f"{name}: contains NaN or infinite values")
    return a


def as_float(x: Any, name: str) -> float:
    """``x`` as a Python float (its range is checked by the engine, which names it too)."""
    if isinstance(x, (str, bytes)) or _is_complex(x):
        raise ScenarioError(f"{name}: expected a real number, got {type(x).__name__} {x!r:.40}")
    try:
        return float(x)
    except (TypeError, ValueError, OverflowError) as e:
        raise ScenarioError(f"{name}: expected a real number ({e})") from None


def as_name(x: Any, name: str) -> str:
    """``x``, a string option (its value is checked by the engine, which lists the choices)."""
    if not isinstance(x, str):
        raise ScenarioError(f"{name}: expected a string, got {type(x).__name__} {x!r:.40}")
    return x
