"""Scenarios: the TOML files of the CLI, as Python objects."""

from __future__ import annotations

import json
import os
from typing import Any

from . import _swarmrs

__all__ = ["Scenario"]


def _drop_none(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _drop_none(v) for k, v in value.items() if v is not None}
    if isinstance(value, (list, tuple)):
        return [_drop_none(v) for v in value]
    return value


def _set_dotted(table: dict[str, Any], key: str, value: Any) -> None:
    parts = key.split(".")
    for p in parts[:-1]:
        table = table.setdefault(p, {})
    table[parts[-1]] = value


class Scenario:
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

    __slots__ = ("_native",)

    def __init__(self, **tables: Any) -> None:
        self._native = _swarmrs.NativeScenario.from_json(json.dumps(_drop_none(tables)))

    @classmethod
    def _wrap(cls, native: _swarmrs.NativeScenario) -> Scenario:
        s = cls.__new__(cls)
        s._native = native
        return s

    @classmethod
    def from_toml(cls, text: str) -> Scenario:
        """Parses and validates TOML text."""
        return cls._wrap(_swarmrs.NativeScenario.from_toml(text))

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Scenario:
        """Reads and validates a TOML file."""
        with open(path, encoding="utf-8") as f:
            return cls.from_toml(f.read())

    @classmethod
    def from_dict(cls, tables: dict[str, Any]) -> Scenario:
        """From a dict of tables (``None`` values are left out)."""
        return cls._wrap(_swarmrs.NativeScenario.from_json(json.dumps(_drop_none(tables))))

    @staticmethod
    def _toml_of_dict(tables: dict[str, Any]) -> str:
        """TOML text of a dict of tables (no validation; used for sweep specs)."""
        text: str = _swarmrs.toml_of_json(json.dumps(_drop_none(tables)))
        return text

    def to_dict(self) -> dict[str, Any]:
        """Every table and key, defaults included (JSON-compatible)."""
        result: dict[str, Any] = json.loads(self._native.to_json())
        return result

    def to_toml(self) -> str:
        """Every table and key as TOML text; ``Scenario.from_toml(s.to_toml()) == s``."""
        text: str = self._native.to_toml()
        return text

    def replace(self, **dotted: Any) -> Scenario:
        """A copy with keys replaced, given with dots as double underscores or in a dict:
        ``s.replace(chief__inclination_deg=30.0)``."""
        tables = self.to_dict()
        for key, value in dotted.items():
            _set_dotted(tables, key.replace("__", "."), value)
        return Scenario.from_dict(tables)

    @property
    def kind(self) -> str:
        """``"run"`` (a deployed swarm) or ``"propagate"`` (given ``[[deputy]]`` states)."""
        kind: str = self._native.kind()
        return kind

    @property
    def period_s(self) -> float:
        """Period of the initial osculating chief orbit [s]."""
        period: float = self._native.period_s()
        return period

    def __reduce__(self) -> Any:
        return (Scenario.from_toml, (self.to_toml(),))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scenario) and self.to_toml() == other.to_toml()

    def __hash__(self) -> int:
        return hash(self.to_toml())

    def __repr__(self) -> str:
        d = self.to_dict()
        swarm = d.get("swarm")
        what = (
            f"{swarm['deputies']} deputies"
            if swarm
            else f"{len(d.get('deputy', []))} given deputies"
        )
        return f"<Scenario {what}, {d['dynamics']['model']}, {d['output']['orbits']} orbits>"
