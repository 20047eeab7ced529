"""The GIL is released during computations, and Ctrl-C interrupts a long run."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

from conftest import TICK_COUNTER, interrupt_child, short_nominal

TICKS = TICK_COUNTER + textwrap.dedent(
    """
    import numpy as np, swarmrs
    s = swarmrs.Scenario.from_toml(open(0).read())
    chief = swarmrs.run(s.replace(output__orbits=0.01, swarm__deputies=2), keep_trajectories=True).chief[0]
    p = np.random.default_rng(0).normal(0.0, 500.0, (200_000, 3))
    jobs = {
        "guidance": lambda: [swarmrs.guidance.j2_energy_matching(chief, p) for _ in range(5)],
        "run": lambda: swarmrs.run(s.replace(output__orbits=100.0, swarm__deputies=200)),
        "run_with_progress": lambda: swarmrs.run(
            s.replace(output__orbits=100.0, swarm__deputies=200), progress=lambda d, t: None
        ),
    }
    for name, job in jobs.items():
        print(name, count_ticks(job))
    """
)


def test_gil_is_released_while_rust_computes() -> None:
    out = subprocess.run(
        [sys.executable, "-c", TICKS],
        input=short_nominal(),
        capture_output=True,
        text=True,
        check=True,
    )
    ticks = {line.split()[0]: int(line.split()[1]) for line in out.stdout.splitlines()}
    # A held GIL would allow at most the one or two ticks before the call enters Rust; each job
    # takes well over 50 ms even on a fast machine, so a released GIL gives dozens of ticks.
    for name in ("guidance", "run", "run_with_progress"):
        assert ticks[name] >= 20, f"{name}: only {ticks[name]} ticks while Rust was computing"


def test_ctrl_c_interrupts_a_long_run_within_a_second(tmp_path: Path) -> None:
    path = tmp_path / "long.toml"
    path.write_text(short_nominal(deputies=500, orbits=100000.0))
    code = (
        "import sys, swarmrs\n"
        "s = swarmrs.Scenario.load(sys.argv[1])\n"
        "print('started', flush=True)\n"
        "try:\n"
        "    swarmrs.run(s)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted')\n"
    )
    out, elapsed = interrupt_child(code, str(path), after_s=1.0, timeout_s=10.0)
    assert "interrupted" in out
    assert elapsed < 1.0, f"took {elapsed:.2f} s to stop"
