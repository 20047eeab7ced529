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


def as_f64(x: Any, name: str, shape: tuple[int | None, ...]) -> Array:
    """``x`` as a C-contiguous float64 array of the given shape (``None`` = any length)."""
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
