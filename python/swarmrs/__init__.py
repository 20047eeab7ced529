"""swarmrs: spacecraft-swarm propagation under J2 and drag at Rust speed.

The same engine as the ``swarm-cli`` tool (Morgan et al., "Swarm-Keeping Strategies for
Spacecraft under J2 and Atmospheric Drag Perturbations"), from Python and numpy::

    import swarmrs
    scenario = swarmrs.Scenario.load("examples/nominal.toml")
    result = swarmrs.run(scenario)          # the CLI's summary.json in result.summary
    swarmrs.plot.collision_fraction(result)

Submodules: :mod:`swarmrs.frames` (conversions), :mod:`swarmrs.guidance` (the burn laws),
:mod:`swarmrs.metrics` (drift and collisions of any trajectory), :mod:`swarmrs.plot`
(matplotlib, imported lazily). Units are SI and are part of every name.
"""

from __future__ import annotations

from typing import Any

from . import frames, guidance, metrics
from ._swarmrs import __version__
from .errors import IntegrationError, ScenarioError, SwarmError
from .runs import SWEEP_METRICS, PropagationResult, RunResult, propagate, run, sweep
from .scenario import Scenario

__all__ = [
    "SWEEP_METRICS",
    "IntegrationError",
    "PropagationResult",
    "RunResult",
    "Scenario",
    "ScenarioError",
    "SwarmError",
    "__version__",
    "frames",
    "guidance",
    "metrics",
    "plot",
    "propagate",
    "run",
    "sweep",
]


def __getattr__(name: str) -> Any:
    # swarmrs.plot imports matplotlib only when first used.
    if name == "plot":
        import importlib

        return importlib.import_module(".plot", __name__)
    raise AttributeError(f"module 'swarmrs' has no attribute {name!r}")
