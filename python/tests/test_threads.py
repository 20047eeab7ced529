"""The GIL is released during computations, and Ctrl-C interrupts a long run."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

from conftest import short_nominal

# A computation that runs on the calling thread (the guidance laws over 200,000 deputies, no
# thread pool): two Python threads can use two cores only if the GIL is released.
TIMING = textwrap.dedent(
    """
    import threading, time, numpy as np, swarmrs
    s = swarmrs.Scenario.from_toml(open(0).read())
    chief = swarmrs.run(s.replace(output__orbits=0.01, swarm__deputies=2), keep_trajectories=True).chief[0]
    p = np.random.default_rng(0).normal(0.0, 500.0, (200_000, 3))
    work = lambda: [swarmrs.guidance.j2_energy_matching(chief, p) for _ in range(5)]
    work()
    t0 = time.perf_counter(); work(); one = time.perf_counter() - t0
    threads = [threading.Thread(target=work) for _ in range(2)]
    t0 = time.perf_counter()
    [t.start() for t in threads]; [t.join() for t in threads]
    two = time.perf_counter() - t0
    print(one, two)
    """
)


def test_two_threads_run_in_parallel() -> None:
    if (os.cpu_count() or 1) < 2:
        import pytest

        pytest.skip("needs two cores")
    env = dict(os.environ)
    text = short_nominal()
    out = subprocess.run(
        [sys.executable, "-c", TIMING],
        input=text,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    one, two = map(float, out.stdout.split())
    # Serialised by the GIL, two runs would take 2x one; in parallel about 1x. The margin
    # absorbs a loaded machine.
    assert two < 1.7 * one, f"one run {one:.3f} s, two in parallel {two:.3f} s"


def test_ctrl_c_interrupts_a_long_run_within_a_second(tmp_path: Path) -> None:
    path = tmp_path / "long.toml"
    path.write_text(short_nominal(deputies=500, orbits=100000.0))
    code = (
        "import sys, swarmrs\n"
        "try:\n"
        "    swarmrs.run(swarmrs.Scenario.load(sys.argv[1]))\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted')\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code, str(path)], stdout=subprocess.PIPE, text=True)
    time.sleep(2.0)
    sent = time.perf_counter()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=10)
    elapsed = time.perf_counter() - sent
    assert "interrupted" in out
    assert elapsed < 1.0, f"took {elapsed:.2f} s to stop"
