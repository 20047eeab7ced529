"""Shared fixtures: repository paths, the CLI binary, short scenarios."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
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
    """The swarm-cli binary: $SWARM_CLI, or target/release/swarm-cli (built if missing)."""
    exe = os.environ.get("SWARM_CLI")
    if exe:
        return exe
    path = ROOT / "target" / "release" / "swarm-cli"
    if not path.exists():
        subprocess.run(["cargo", "build", "--release", "-p", "swarm-cli"], cwd=ROOT, check=True)
    return str(path)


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
