"""Shared fixtures: repository paths, the CLI binary, short scenarios."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"

# While a Rust computation runs on one Python thread, another Python thread keeps ticking only
# if the GIL is released. Counting ticks (not timing) keeps the GIL tests independent of how
# loaded the machine is: a slower machine makes the computation longer and the count larger.
# Scripts that use it define their jobs after this prelude and print count_ticks(job).
TICK_COUNTER = textwrap.dedent(
    """
    import threading, time
    def count_ticks(job):
        started, done = threading.Event(), threading.Event()
        def work():
            started.set()
            job()
            done.set()
        t = threading.Thread(target=work)
        t.start()
        started.wait()
        ticks = 0
        while not done.is_set():
            time.sleep(0.001)
            ticks += 1
        t.join()
        return ticks
    """
)


def interrupt_child(code: str, *args: str, after_s: float, timeout_s: float) -> tuple[str, float]:
    """Runs `code` in a child Python, sends it SIGINT `after_s` seconds after it prints
    `started`, and returns (the rest of its stdout, seconds from the signal to its exit).

    The child first restores Python's KeyboardInterrupt handler: a CI shell that starts jobs in
    the background passes SIGINT on as ignored, and Python then installs none. A child that
    outlives `timeout_s` after the signal is killed, so a failing test leaves no run behind."""
    prelude = "import signal\nsignal.signal(signal.SIGINT, signal.default_int_handler)\n"
    p = subprocess.Popen(
        [sys.executable, "-c", prelude + code, *args], stdout=subprocess.PIPE, text=True
    )
    try:
        assert p.stdout is not None and p.stdout.readline().strip() == "started"
        time.sleep(after_s)
        sent = time.perf_counter()
        p.send_signal(signal.SIGINT)
        out, _ = p.communicate(timeout=timeout_s)
        return out, time.perf_counter() - sent
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()


def run_example(script: str, out: Path, *args: str) -> list[str]:
    """Runs examples/SCRIPT with ARGS and `--out OUT`; returns the PNG names it wrote, sorted."""
    subprocess.run(
        [sys.executable, str(EXAMPLES / script), *args, "--out", str(out)],
        check=True,
        capture_output=True,
    )
    return sorted(p.name for p in out.glob("*.png"))


@pytest.fixture(scope="session")
def cli() -> str:
    """The swarm-cli binary: $SWARM_CLI, or release/swarm-cli under $CARGO_TARGET_DIR or
    target/ (built if missing): examples/_cli.py."""
    sys.path.insert(0, str(EXAMPLES))
    from _cli import swarm_cli

    return swarm_cli()


def short_nominal(deputies: int = 60, orbits: float = 5.0, **replace: str) -> str:
    """examples/nominal.toml with fewer deputies and orbits, as TOML text."""
    text = (EXAMPLES / "nominal.toml").read_text()
    text = text.replace("deputies = 500", f"deputies = {deputies}").replace(
        "orbits = 500.0", f"orbits = {orbits}"
    )
    for old, new in replace.items():
        text = text.replace(old, new)
    return text


def run_cli(cli: str, tmp: Path, text: str, *extra: str) -> Path:
    """Runs `swarm-cli run` on scenario text; returns the output folder."""
    scenario = tmp / "scenario.toml"
    scenario.write_text(text)
    out = tmp / "out"
    subprocess.run([cli, "run", str(scenario), "--out", str(out), "--quiet", *extra], check=True)
    return out


def without_timing(summary: dict) -> dict:
    """A summary without its timing keys (`*time_s`), the only non-deterministic ones."""
    return {k: v for k, v in summary.items() if not k.endswith("time_s")}


def load_summary(out: Path) -> dict:
    return json.loads((out / "summary.json").read_text())
