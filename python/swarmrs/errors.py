"""Exceptions raised by swarmrs.

Every error of the native core arrives as one of these; a Rust panic never crosses into Python
(it becomes ``SwarmError``).
"""

from __future__ import annotations

__all__ = ["IntegrationError", "ScenarioError", "SwarmError"]


class SwarmError(Exception):
    """Base class of every swarmrs error."""


class ScenarioError(SwarmError, ValueError):
    """Invalid input: a scenario key out of range, an unknown key or law, a bad array.

    The message starts with the offending key or argument, e.g. ``chief.eccentricity: ...``.
    """


class IntegrationError(SwarmError, RuntimeError):
    """A propagation failed while running (a spacecraft below the surface, a step-size
    underflow).

    When raised by :func:`swarmrs.run`, ``partial`` holds the results up to the failure
    (a :class:`swarmrs.RunResult`), if any.
    """

    partial: object = None
