"""Scenarios: the TOML files of the CLI, as Python objects."""

from __future__ import annotations

import json
import os
from typing import TYPE_CHECKING, Any, ClassVar, Protocol

from . import _swarmrs
from .errors import ScenarioError

if TYPE_CHECKING:
    from typing_extensions import Self

__all__ = ["FormationScenario", "Scenario", "TrackingScenario"]


def _drop_none(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _drop_none(v) for k, v in value.items() if v is not None}
    if isinstance(value, (list, tuple)):
        return [_drop_none(v) for v in value]
    return value


def file_path(path: object, name: str = "path") -> str:
    """``path`` as a file-system path: a ``str`` or an ``os.PathLike`` of ``str``. Anything
    else (an ``int`` would open a file descriptor, ``bytes``, ``None``) is a
    :class:`ScenarioError` naming the argument."""
    if isinstance(path, (str, os.PathLike)) and not isinstance(path, bool):
        p = os.fspath(path)
        if isinstance(p, str):
            return p
    raise ScenarioError(
        f"{name}: expected a str or os.PathLike path, got {type(path).__name__} {path!r}"
    )


def _set_dotted(table: dict[str, Any], key: str, value: Any) -> None:
    parts = key.split(".")
    for p in parts[:-1]:
        table = table.setdefault(p, {})
    table[parts[-1]] = value


class _NativeTables(Protocol):
    """What the native scenario classes have in common."""

    def to_toml(self) -> str: ...
    def to_json(self) -> str: ...


class _NativeParser(Protocol):
    """A native scenario class: its parsers."""

    def from_toml(self, text: str) -> _NativeTables: ...
    def from_dict(self, tables: dict[str, Any]) -> _NativeTables: ...


class _Tables:
    """A validated set of TOML tables held by a native scenario; the constructors, conversions,
    ``replace``, equality and pickling shared by :class:`Scenario`,
    :class:`FormationScenario` and :class:`TrackingScenario`. Each subclass names its native
    class in ``_NATIVE``."""

    __slots__ = ("_native",)
    _native: _NativeTables
    _NATIVE: ClassVar[_NativeParser]

    @classmethod
    def _parse_toml(cls, text: str) -> _NativeTables:
        return cls._NATIVE.from_toml(text)

    @classmethod
    def _parse_dict(cls, tables: dict[str, Any]) -> _NativeTables:
        return cls._NATIVE.from_dict(_drop_none(tables))

    def __init__(self, **tables: Any) -> None:
        self._native = self._parse_dict(tables)

    @classmethod
    def _wrap(cls, native: _NativeTables) -> Self:
        s = cls.__new__(cls)
        s._native = native
        return s

    @classmethod
    def from_toml(cls, text: str) -> Self:
        """Parses and validates TOML text."""
        return cls._wrap(cls._parse_toml(text))

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Self:
        """Reads and validates a TOML file (``path``: a ``str`` or ``os.PathLike``; an
        ``int`` is refused, never read as a file descriptor)."""
        with open(file_path(path), encoding="utf-8") as f:
            return cls.from_toml(f.read())

    @classmethod
    def from_dict(cls, tables: dict[str, Any]) -> Self:
        """From a dict of tables (``None`` values are left out), read straight into the
        schema."""
        return cls._wrap(cls._parse_dict(tables))

    def to_dict(self) -> dict[str, Any]:
        """Every table and key, defaults included (JSON-compatible; keys without a value are
        left out)."""
        result: dict[str, Any] = _drop_none(json.loads(self._native.to_json()))
        return result

    def to_toml(self) -> str:
        """Every table and key as TOML text; ``from_toml(s.to_toml()) == s``."""
        return self._native.to_toml()

    def replace(self, **dotted: Any) -> Self:
        """A copy with keys replaced, given with dots as double underscores:
        ``s.replace(chief__inclination_deg=30.0)``; validated like a new scenario."""
        tables = self.to_dict()
        for key, value in dotted.items():
            _set_dotted(tables, key.replace("__", "."), value)
        return type(self).from_dict(tables)

    def __reduce__(self) -> Any:
        return (type(self).from_toml, (self.to_toml(),))

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, _Tables)
            and type(other) is type(self)
            and self.to_toml() == other.to_toml()
        )

    def __hash__(self) -> int:
        return hash(self.to_toml())


class Scenario(_Tables):
    """A validated scenario, the same schema as the CLI's TOML files (README, "The scenario
    file"): ``[chief]``, ``[dynamics]``, ``[integrator]``, ``[output]``, ``[drag]`` and either
    ``[swarm]``/``[guidance]``/``[metrics]`` (for :func:`swarmrs.run`) or ``[[deputy]]``
    tables (for :func:`swarmrs.propagate`).

    Build one from TOML text (:meth:`from_toml`), a file (:meth:`load`), a dict
    (:meth:`from_dict`) or keyword arguments, one per table::

        Scenario(chief={"altitude_km": 500.0}, swarm={"deputies": 100}, guidance={"law": "eq41"})

    Invalid input raises :class:`swarmrs.ScenarioError` (a ``ValueError``) naming the key.
    Scenarios are immutable and picklable, so they can be sent to Dask, Ray or process pools.
    """

    __slots__ = ()
    _native: _swarmrs.NativeScenario

    _NATIVE = _swarmrs.NativeScenario

    @property
    def kind(self) -> str:
        """``"run"`` (a deployed swarm) or ``"propagate"`` (given ``[[deputy]]`` states)."""
        return self._native.kind()

    @property
    def period_s(self) -> float:
        """Period of the initial osculating chief orbit [s]."""
        return self._native.period_s()

    def __repr__(self) -> str:
        d = self.to_dict()
        swarm = d.get("swarm")
        what = (
            f"{swarm['deputies']} deputies"
            if swarm
            else f"{len(d.get('deputy', []))} given deputies"
        )
        return f"<Scenario {what}, {d['dynamics']['model']}, {d['output']['orbits']} orbits>"


class FormationScenario(_Tables):
    """A validated formation scenario after Vadali et al., the schema of
    ``swarm-cli formation`` (docs/FORMATION.md, "Scenario file and outputs"): ``[chief]``
    (mean elements), ``[formation]`` (the PCO: ``radius_m``, ``phases_deg``), ``[control]``
    (the fuel-balanced LQR; leave it out for free flight), ``[integrator]`` and ``[output]``.

    Built like :class:`Scenario`: :meth:`load`, :meth:`from_toml`, :meth:`from_dict`,
    keyword arguments per table, and :meth:`replace`::

        s = FormationScenario.load("examples/vadali_i49_balanced.toml")
        s.replace(chief__inclination_deg=70.0, control__phase_rate="zero")

    Invalid input raises :class:`swarmrs.ScenarioError` naming the key and the allowed range.
    Run it with :func:`swarmrs.run_formation`.
    """

    __slots__ = ()
    _native: _swarmrs.NativeFormationScenario

    _NATIVE = _swarmrs.NativeFormationScenario

    @property
    def mode(self) -> str:
        """``"controlled"`` (with ``[control]``) or ``"free"``."""
        return self._native.mode()

    @property
    def period_s(self) -> float:
        """The chief's mean period ``2 pi / n0`` [s], the unit of ``output.orbits``."""
        return self._native.period_s()

    def __repr__(self) -> str:
        d = self.to_dict()
        return (
            f"<FormationScenario {len(d['formation']['phases_deg'])} deputies, "
            f"i0 = {d['chief']['inclination_deg']} deg, {self.mode}, "
            f"{d['output']['orbits']} orbits>"
        )


class TrackingScenario(_Tables):
    """A validated tracking scenario after Morgan et al., Section V.C, the schema of
    ``swarm-cli track`` (docs/TRACKING.md, "Scenario keys"): ``[chief]``, ``[dynamics]`` (the
    truth model, ``"j2"`` or ``"j2_drag"``), ``[integrator]``, ``[drag]``, ``[reference]``
    (the deputies' LVLH positions at t = 0 and the Fourier fit of the closed J2 reference),
    ``[controller]`` (the impulsive discrete LQR on the HCW model), ``[errors]`` (navigation
    and actuator errors of the cases with errors), ``[cases]`` and ``[output]``.

    Built like :class:`Scenario`: :meth:`load`, :meth:`from_toml`, :meth:`from_dict`,
    keyword arguments per table, and :meth:`replace`::

        s = TrackingScenario.load("examples/tracking.toml")
        s.replace(output__orbits=5.0, cases__references=["j2_invariant", "hcw_pro"])

    Invalid input raises :class:`swarmrs.ScenarioError` naming the key and the allowed range.
    Run it with :func:`swarmrs.run_tracking`.
    """

    __slots__ = ()
    _native: _swarmrs.NativeTrackingScenario

    _NATIVE = _swarmrs.NativeTrackingScenario

    @property
    def period_s(self) -> float:
        """Period of the initial osculating chief orbit [s], the unit of ``output.orbits``."""
        return self._native.period_s()

    @property
    def positions_m(self) -> list[tuple[float, float, float]]:
        """The deputies' LVLH positions at t = 0 [m]: ``reference.positions_m``, or the
        seeded draw of ``reference.swarm``."""
        return [(p[0], p[1], p[2]) for p in self._native.positions_m()]

    @property
    def n_deputies(self) -> int:
        """The number of deputies."""
        return len(self._native.positions_m())

    @property
    def cases(self) -> list[tuple[str, bool, bool, bool]]:
        """The cases in run order (the rows of cases.csv): ``(reference, drag, controlled,
        errors)``."""
        return self._native.cases()

    def __repr__(self) -> str:
        d = self.to_dict()
        return (
            f"<TrackingScenario {self.n_deputies} deputies, {len(self.cases)} cases, "
            f"{d['dynamics']['model']}, {d['output']['orbits']} orbits>"
        )
