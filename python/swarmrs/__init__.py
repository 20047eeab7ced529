"""swarmrs: spacecraft-swarm propagation under J2 and drag at Rust speed.

The same engine as the ``swarm-cli`` tool (Morgan et al., "Swarm-Keeping Strategies for
Spacecraft under J2 and Atmospheric Drag Perturbations"), from Python and numpy::

    import swarmrs
    scenario = swarmrs.Scenario.load("examples/nominal.toml")
    result = swarmrs.run(scenario)          # the CLI's summary.json in result.summary
    swarmrs.plot.collision_fraction(result)

Multi-burn guidance (Morgan et al. Section V.B, a ``[maneuvers]`` table) under J2 and drag::

    r = swarmrs.run("examples/multiburn.toml")
    r.burn_t_s, r.burn_deputy, r.burn_delta_v_m_s   # every re-burn (the CLI's burns.csv)
    r.reburns, r.total_delta_v_m_s                  # per deputy (deputies.csv)

Vadali et al.'s formation design and control (``swarm-cli formation``)::

    f = swarmrs.run_formation(swarmrs.FormationScenario.load("examples/vadali_i49_balanced.toml"))
    f.summary["formation_cost_per_year_m2_s3"]
    swarmrs.plot.formation_cost(f)          # the paper's Figs. 5-8

Tracking a J2-invariant reference vs the HCW PRO with an impulsive LQR (Morgan et al. Section
V.C, ``swarm-cli track``), with and without navigation/actuator errors::

    t = swarmrs.run_tracking(swarmrs.TrackingScenario.load("examples/tracking.toml"))
    t.summary["tracking"]                   # delta-V per orbit per reference (summary.json)
    t.cases["delta_v_per_orbit_m_s"]        # one entry per case (cases.csv)
    t.history_delta_v_m_s                   # every impulse (history.csv, output.history)

CCSDS OEM files of a run with ``[chief] epoch`` (``swarm-cli run --oem``)::

    r = swarmrs.run(scenario, keep_trajectories=True, frame="eci")
    swarmrs.export.write_oem("oem", r, deputies=[0, 1])   # chief.oem, deputy_0.oem, ...

Submodules: :mod:`swarmrs.frames` (conversions), :mod:`swarmrs.export` (OEM files), :mod:`swarmrs.guidance` (the burn laws),
:mod:`swarmrs.metrics` (drift and collisions of any trajectory), :mod:`swarmrs.tracking`
(the cases.csv / history.csv column names), :mod:`swarmrs.plot`
(matplotlib, imported lazily). Units are SI and are part of every name.
"""

from __future__ import annotations

from typing import Any

from . import export, frames, guidance, metrics
from ._swarmrs import __version__
from .errors import (
    ErrorEstimateError,
    IntegrationError,
    ModelDomainError,
    NoFiniteBurnError,
    NonFiniteStateError,
    ReentryError,
    ScenarioError,
    StepLimitError,
    StepSizeUnderflowError,
    SwarmError,
)
from .formation import FormationResult, run_formation
from .runs import PropagationResult, RunResult, propagate, run
from .scenario import FormationScenario, Scenario, TrackingScenario
from .sweeps import SWEEP_METRICS, sweep
from .tracking import TrackingResult, run_tracking

__all__ = [
    "SWEEP_METRICS",
    "ErrorEstimateError",
    "FormationResult",
    "FormationScenario",
    "IntegrationError",
    "ModelDomainError",
    "NoFiniteBurnError",
    "NonFiniteStateError",
    "PropagationResult",
    "ReentryError",
    "RunResult",
    "Scenario",
    "ScenarioError",
    "StepLimitError",
    "StepSizeUnderflowError",
    "SwarmError",
    "TrackingResult",
    "TrackingScenario",
    "__version__",
    "export",
    "frames",
    "guidance",
    "metrics",
    "plot",
    "propagate",
    "run",
    "run_formation",
    "run_tracking",
    "sweep",
]


def __getattr__(name: str) -> Any:
    # swarmrs.plot imports matplotlib only when first used.
    if name == "plot":
        import importlib

        return importlib.import_module(".plot", __name__)
    raise AttributeError(f"module 'swarmrs' has no attribute {name!r}")
