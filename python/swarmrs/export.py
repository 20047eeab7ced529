"""Standard exports of returned trajectories: CCSDS OEM 2.0 files for GMAT, Orekit, STK and
the PyPI ``oem`` package, and CZML documents for Cesium (formatted by the core, as
``swarm-cli run --oem --czml`` writes them)."""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from . import _swarmrs
from ._arrays import as_f64, as_name
from .errors import ScenarioError
from .runs import PropagationResult, RunResult

__all__ = ["write_czml", "write_oem", "write_oem_states"]


def _indices(deputies: Iterable[int], n: int) -> list[int]:
    out: list[int] = []
    for j in deputies:
        if isinstance(j, bool) or not isinstance(j, (int, np.integer)):
            raise ScenarioError(f"deputies: {j!r} is not a deputy index")
        if not 0 <= int(j) < n:
            raise ScenarioError(
                f"deputies: deputy {j} does not exist: the result has {n} deputies, 0 to {n - 1}"
            )
        out.append(int(j))
    return sorted(set(out))


def _exportable(result: RunResult | PropagationResult, what: str) -> str:
    """The epoch of ``result``, if it has ECI trajectories and an epoch; else ScenarioError."""
    if result.frame != "eci" or result.t_s is None or result.states is None or result.chief is None:
        raise ScenarioError(
            f'result: {what} need ECI trajectories: run with frame="eci" '
            "(and keep_trajectories=True for swarmrs.run)"
        )
    if result.epoch is None:
        raise ScenarioError(
            f"chief.epoch: {what} need the epoch of t = 0: give [chief] epoch, e.g. "
            'epoch = "2025-03-01T12:00:00 UTC"'
        )
    return result.epoch


def write_oem(
    directory: str | os.PathLike[str],
    result: RunResult | PropagationResult,
    *,
    deputies: Iterable[int] = (),
    chief: bool = True,
) -> list[Path]:
    """Writes CCSDS OEM 2.0 files (KVN) of the chief (``chief.oem``) and of ``deputies``
    (``deputy_J.oem``) into ``directory`` (created if missing), the files ``swarm-cli run
    --oem`` writes: ECI states in km and km/s (the frame of docs/MODELS.md, "Trajectories in
    ECI", labelled EME2000), epochs in the time scale of ``[chief] epoch``.

    ``result`` comes from :func:`swarmrs.run` with ``keep_trajectories=True`` or from
    :func:`swarmrs.propagate`, both with ``frame="eci"``, of a scenario with ``[chief] epoch``.
    Returns the paths written; each file appears only when complete.
    """
    if result.frame != "eci" or result.t_s is None or result.states is None or result.chief is None:
        raise ScenarioError(
            'result: OEM files need ECI trajectories: run with frame="eci" '
            "(and keep_trajectories=True for swarmrs.run)"
        )
    epoch = result.epoch
    if epoch is None:
        raise ScenarioError(
            "chief.epoch: an OEM export needs the epoch of t = 0: give [chief] epoch, e.g. "
            'epoch = "2025-03-01T12:00:00 UTC"'
        )
    folder = Path(os.fspath(directory))
    folder.mkdir(parents=True, exist_ok=True)
    t_s = as_f64(result.t_s, "t_s", (None,))
    objects: list[tuple[str, str, np.ndarray]] = []
    if chief:
        objects.append(("CHIEF", "chief.oem", result.chief))
    for j in _indices(deputies, result.states.shape[1]):
        objects.append((f"DEPUTY_{j}", f"deputy_{j}.oem", result.states[:, j, :]))
    written = []
    for name, file, states in objects:
        s = as_f64(states, "states", (None, 6))
        written.append(Path(_swarmrs.write_oem(folder / file, epoch, name, t_s, s)))
    return written


def write_oem_states(
    path: str | os.PathLike[str], epoch: str, object_name: str, t_s: Any, states: Any
) -> Path:
    """Writes one object's CCSDS OEM 2.0 file at ``path``, as :func:`write_oem` does: ``t_s``
    (n,) strictly increasing seconds after ``epoch`` (ISO 8601 with a time scale, as
    ``[chief] epoch``), ``states`` (n, 6) ECI ``[x, y, z, vx, vy, vz]`` [m, m/s]. Raises
    :class:`ScenarioError` naming the argument for bad input."""
    t = as_f64(t_s, "t_s", (None,))
    s = as_f64(states, "states", (None, 6))
    return Path(
        _swarmrs.write_oem(
            os.fspath(path), as_name(epoch, "epoch"), as_name(object_name, "object_name"), t, s
        )
    )


def write_czml(path: str | os.PathLike[str], result: RunResult | PropagationResult) -> Path:
    """Writes a CZML document for Cesium at ``path`` (the ``swarm.czml`` of ``swarm-cli run
    --czml``): a clock over the run, the chief and every deputy as points with their sampled
    ECI positions (``referenceFrame`` INERTIAL, Lagrange interpolation) and, for a
    :class:`RunResult`, each collided deputy red from its first collision on. ``result`` as
    for :func:`write_oem`."""
    epoch = _exportable(result, "CZML documents")
    assert result.t_s is not None and result.states is not None and result.chief is not None
    first = result.first_collision_s if isinstance(result, RunResult) else None
    return Path(
        _swarmrs.write_czml(os.fspath(path), epoch, result.t_s, result.chief, result.states, first)
    )
