"""Hostile inputs at the Python boundary (issue 16, item 5): paths are str or os.PathLike
(never an int read as a file descriptor), every input error is a ScenarioError, and a
conversion without a finite result raises instead of returning NaN."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import swarmrs
from conftest import EXAMPLES, ROOT, short_nominal
from swarmrs import frames
from swarmrs.errors import ScenarioError

#: A chief in the nominal 500 km circular orbit at i = 45 deg (ECI, m and m/s).
CHIEF = np.array([6878137.0, 0.0, 0.0, 0.0, 7612.6 * np.sqrt(0.5), 7612.6 * np.sqrt(0.5)])

LOADERS: list[Callable[[Any], object]] = [
    swarmrs.Scenario.load,
    swarmrs.FormationScenario.load,
    swarmrs.TrackingScenario.load,
    swarmrs.run,
    swarmrs.propagate,
    swarmrs.run_formation,
    swarmrs.run_tracking,
]


@pytest.mark.parametrize("bad", [1, 0, True, None, 2.5, b"examples/nominal.toml"])
@pytest.mark.parametrize("load", LOADERS, ids=lambda f: f.__qualname__)
def test_a_path_that_is_not_a_str_or_pathlike_is_refused(
    load: Callable[[Any], object], bad: object
) -> None:
    with pytest.raises(ScenarioError, match="path: expected a str or os.PathLike"):
        load(bad)
    # File descriptors 0 and 1 were not read or closed.
    os.fstat(0)
    os.fstat(1)
    print("stdout still open", file=sys.stdout, flush=True)


def test_a_sweep_spec_or_out_of_the_wrong_type_is_refused(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match="spec: expected TOML text, a path or a dict"):
        swarmrs.sweep(1)  # type: ignore[arg-type]
    with pytest.raises(ScenarioError, match="out: expected a str or os.PathLike"):
        swarmrs.sweep(EXAMPLES / "altitude.toml", out=3)  # type: ignore[arg-type]
    os.fstat(1)


def test_paths_as_str_and_pathlike_both_load() -> None:
    a = swarmrs.Scenario.load(EXAMPLES / "nominal.toml")
    b = swarmrs.Scenario.load(str(EXAMPLES / "nominal.toml"))
    assert a == b


NATIVE_ARGUMENT_ERRORS: dict[str, Callable[[], object]] = {
    "shape": lambda: swarmrs._swarmrs.eci_to_hybrid(np.zeros((3, 5))),
    "model": lambda: frames.eci_to_lvlh(CHIEF, np.ones((1, 6)), model="x"),
    "elements range": lambda: frames.classical_to_eci(np.array([[7e6, 1.5, 0, 0, 0, 0]])),
    "hybrid range": lambda: frames.hybrid_to_eci(np.array([[-1.0, 0, 1e10, 0, 0, 0]])),
}


@pytest.mark.parametrize("call", NATIVE_ARGUMENT_ERRORS.values(), ids=NATIVE_ARGUMENT_ERRORS)
def test_the_native_modules_argument_errors_are_scenario_errors(
    call: Callable[[], object],
) -> None:
    with pytest.raises(ScenarioError) as e:
        call()
    assert e.value.kind == "input"


DEGENERATE: dict[str, tuple[Callable[[], object], str]] = {
    "eci_to_classical at the origin": (
        lambda: frames.eci_to_classical(np.zeros((1, 6))),
        "states: row 0 has no finite conversion",
    ),
    "eci_to_classical, radial velocity": (
        lambda: frames.eci_to_classical(np.array([[7e6, 0, 0, 0, 0, 0], [7e6, 0, 0, 100, 0, 0]])),
        "states: row 0 has no finite conversion",
    ),
    "eci_to_hybrid, r x v = 0": (
        lambda: frames.eci_to_hybrid(np.vstack([CHIEF, [7e6, 0, 0, 100, 0, 0]])),
        "states: row 1 has no finite conversion",
    ),
    "classical_to_eci, a denormal semi-major axis": (
        lambda: frames.classical_to_eci(np.array([[1e-320, 0.0, 0, 0, 0, 0]])),
        "elements: row 0 has no finite conversion",
    ),
    "eci_to_lvlh, a chief at the origin": (
        lambda: frames.eci_to_lvlh(np.zeros(6), np.ones((1, 6))),
        "chief: ",
    ),
    "lvlh_to_eci, a chief with r x v = 0": (
        lambda: frames.lvlh_to_eci(np.array([7e6, 0, 0, 100, 0, 0]), np.ones((1, 6))),
        "chief: ",
    ),
}


@pytest.mark.parametrize("case", DEGENERATE.values(), ids=DEGENERATE)
def test_a_degenerate_state_raises_instead_of_returning_nan(
    case: tuple[Callable[[], object], str],
) -> None:
    call, message = case
    with pytest.raises(ScenarioError, match=message):
        call()


def test_conversions_of_valid_states_stay_finite_and_round_trip() -> None:
    rng = np.random.default_rng(16)
    deputies = CHIEF + rng.normal(0.0, 1.0, (50, 6)) * [1e3, 1e3, 1e3, 1.0, 1.0, 1.0]
    for convert, back in [
        (frames.eci_to_classical, frames.classical_to_eci),
        (frames.eci_to_hybrid, frames.hybrid_to_eci),
    ]:
        there = convert(deputies)
        assert np.all(np.isfinite(there))
        # Round trip to 1e-4 m: these orbits are near-circular (e ~ 1e-4), where the argument
        # of perigee and true anomaly are each ill-conditioned (~1/e x 1e-16 x 7e6 m = 1e-5 m).
        np.testing.assert_allclose(back(there), deputies, rtol=0, atol=1e-4)
    lvlh = frames.eci_to_lvlh(CHIEF, deputies)
    np.testing.assert_allclose(frames.lvlh_to_eci(CHIEF, lvlh), deputies, rtol=0, atol=1e-6)


def test_collisions_over_many_chunks_equal_the_runs_own_windows() -> None:
    # 64 deputies x 3001 samples x 6 values = 1.15e6 values: two of the chunks
    # metrics.collisions works in (so Ctrl-C can stop it between them). The run measured the
    # same samples in its own propagation windows: the two must agree exactly.
    # A 30 m collision distance, so that 64 deputies meet at all.
    text = short_nominal(deputies=64, orbits=50.0).replace(
        'collision_check = "sampled"', 'collision_check = "continuous"'
    )
    text = text.replace("collision_distance_m = 1.0", "collision_distance_m = 30.0")
    r = swarmrs.run(swarmrs.Scenario.from_toml(text), keep_trajectories=True)
    assert r.states is not None and r.t_s is not None
    assert r.states.size > 1 << 20
    c = swarmrs.metrics.collisions(
        r.states[:, :, :3], r.t_s, collision_distance_m=30.0, velocities=r.states[:, :, 3:]
    )
    np.testing.assert_array_equal(c.collision_fraction_sampled, r.collision_fraction_sampled)
    assert c.collision_fraction_continuous is not None
    assert r.collision_fraction_continuous is not None
    np.testing.assert_array_equal(c.collision_fraction_continuous, r.collision_fraction_continuous)
    assert r.collision_fraction_continuous[-1] > 0.0, "the check must find something"


def test_threads_that_cannot_be_started_raise_swarm_error() -> None:
    # 1000 engine threads need 2 GB of stacks alone, over an address-space limit of 1 GB
    # above what the interpreter already maps: a SwarmError naming RAYON_NUM_THREADS, not a
    # PanicException (the run's own memory, 38 MB, fits). They are refused before any starts.
    code = (
        "import resource, swarmrs\n"
        "kb = [int(l.split()[1]) for l in open('/proc/self/status') if l.startswith('VmSize')]\n"
        "limit = (kb[0] << 10) + 2**30\n"
        "resource.setrlimit(resource.RLIMIT_AS, (limit, resource.RLIM_INFINITY))\n"
        "s = swarmrs.Scenario.load('examples/nominal.toml')\n"
        "try:\n"
        "    swarmrs.run(s)\n"
        "except swarmrs.SwarmError as e:\n"
        "    print(type(e).__name__, e)\n"
    )
    env = dict(os.environ, RAYON_NUM_THREADS="1000", OPENBLAS_NUM_THREADS="1")
    done = subprocess.run(
        [sys.executable, "-c", code], check=False, cwd=ROOT, capture_output=True, text=True, env=env
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.startswith("SwarmError cannot start the engine's threads"), done.stdout
    assert "RAYON_NUM_THREADS = 1000" in done.stdout
    assert "1000 thread stacks need about 2.1 GB" in done.stdout


def test_a_sweep_whose_files_cannot_fit_on_the_disk_is_refused_before_the_folder(
    tmp_path: Path,
) -> None:
    # 10^5 deputies x 600,000 samples with every state kept: about 8,000,000 GB of states.csv, more
    # than any disk; the memory of one point (about 250 MB) fits, so the output is what is
    # refused, as swarm-cli sweep does, before anything is created.
    text = (EXAMPLES / "nominal.toml").read_text()
    for old, new in [("deputies = 500", "deputies = 100000"), ("orbits = 500.0", "orbits = 1e4")]:
        assert old in text
        text = text.replace(old, new)
    out = tmp_path / "out"
    with pytest.raises(ScenarioError, match="free space on the disk of") as e:
        swarmrs.sweep(
            text, {"chief.inclination_deg": [40.0, 50.0]}, out=out, keep_trajectories=True
        )
    assert str(e.value).startswith("output.samples_per_orbit: makes the output about"), e.value
    assert not out.exists()


def test_a_sweep_whose_points_cannot_fit_in_memory_at_once_is_a_memory_error(
    tmp_path: Path,
) -> None:
    # 10^7 deputies (the largest allowed) need about 25 GB per point: refused as MemoryError
    # naming swarm.deputies, as swarmrs.run is, before the folder is created.
    text = (EXAMPLES / "nominal.toml").read_text().replace("deputies = 500", "deputies = 10000000")
    out = tmp_path / "out"
    with pytest.raises(MemoryError, match="swarm.deputies"):
        swarmrs.sweep(text, {"chief.inclination_deg": [40.0, 50.0]}, out=out)
    assert not out.exists()
