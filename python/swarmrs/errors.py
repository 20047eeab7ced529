"""Exceptions raised by swarmrs.

Every error of the native core arrives as one of these, chosen by its kind in one place (the
native module's ``errors.rs``); a Rust panic never crosses into Python (it becomes
``SwarmError``). Every instance carries ``kind``, the core's name of the error kind
(``"input"``, ``"below_surface"``, ``"step_size_underflow"``, ...); a failed integration also
``t_s`` (when) and ``deputy`` (which deputy, where known), else ``None``.

- :class:`ScenarioError` (a ``ValueError``): bad input; nothing ran.
- :class:`IntegrationError` (a ``RuntimeError``): a run failed part-way; ``partial`` holds the
  results up to the failure. Its subclasses tell why:
  :class:`ReentryError` (a spacecraft went below the surface),
  :class:`StepSizeUnderflowError`, :class:`NonFiniteStateError`,
  :class:`ErrorEstimateError` (the fixed-step Adams stepper's error guard),
  :class:`StepLimitError`, :class:`ModelDomainError` (a state outside a model's domain),
  :class:`NoFiniteBurnError` (a re-burn's law had no finite solution).
"""

from __future__ import annotations

__all__ = [
    "ErrorEstimateError",
    "IntegrationError",
    "ModelDomainError",
    "NoFiniteBurnError",
    "NonFiniteStateError",
    "ReentryError",
    "ScenarioError",
    "StepLimitError",
    "StepSizeUnderflowError",
    "SwarmError",
]


class SwarmError(Exception):
    """Base class of every swarmrs error."""

    #: The core's name of the error kind.
    kind: str = "internal"
    #: When the integration failed [s] (``None``: not an integration failure, or not known).
    t_s: float | None = None
    #: Which deputy failed (``None``: not known, or the chief).
    deputy: int | None = None


class ScenarioError(SwarmError, ValueError):
    """Invalid input: a scenario key out of range, an unknown key or law, a bad array.

    The message starts with the offending key or argument, e.g. ``chief.eccentricity: ...``.
    """

    kind = "input"


class IntegrationError(SwarmError, RuntimeError):
    """A propagation failed while running; the subclasses say why.

    When raised by :func:`swarmrs.run`, ``partial`` holds the results up to the failure
    (a :class:`swarmrs.RunResult`), if any.
    """

    partial: object = None


class ReentryError(IntegrationError):
    """A spacecraft went below the Earth's surface (drag decayed its orbit)."""

    kind = "below_surface"


class StepSizeUnderflowError(IntegrationError):
    """The integrator's step size fell below the resolution of time."""

    kind = "step_size_underflow"


class NonFiniteStateError(IntegrationError):
    """A state or its error estimate became NaN or infinite."""

    kind = "non_finite_state"


class ErrorEstimateError(IntegrationError):
    """The fixed-step Adams stepper's error estimate exceeded the tolerance (raise
    ``integrator.adams_steps_per_sample`` or use ``deputy_stepper = "method"``)."""

    kind = "error_estimate"


class StepLimitError(IntegrationError):
    """The integrator reached its step limit."""

    kind = "step_limit"


class ModelDomainError(IntegrationError):
    """A state left the domain of a model (e.g. the Brouwer-Lyddane theory's)."""

    kind = "model_domain"


class NoFiniteBurnError(IntegrationError):
    """A re-burn's guidance law had no finite solution for a deputy."""

    kind = "no_finite_burn"
