"""The README as a test (issue 16, item 6): every command line it shows is either run here,
or listed below with the place that runs it (or why it is not run); its Python blocks run as
written; its Rust block is the example it names; its command synopses only use options the
commands have. A README line that is added without a test fails
`test_every_readme_command_is_run_or_accounted_for`."""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT

README = (ROOT / "README.md").read_text(encoding="utf-8")

#: Commands shown in the README and not run by this file: where they run, or why not.
ELSEWHERE: dict[str, str] = {
    "cargo build -p swarm-model --no-default-features": ".ci/run (the no_std build)",
    "cargo clippy --all-targets -D warnings": ".ci/run",
    "cargo fmt --check": ".ci/run",
    "cargo test --release -p swarm-model --test no_allocation": "cargo test --workspace",
    "cargo test --release -p swarm-tests --test relative_vs_inertial -- --nocapture": (
        "cargo test --workspace (it also checks the README's table)"
    ),
    'cargo test --workspace --release && python3 -m pip install ".[test]" && '
    "python3 -m pytest python/tests": "the test command: this file is part of it",
    "pip install": "part of the test command",
    "pip install .": "part of the test command",
    "python3 -m venv .venv && . .venv/bin/activate": "the environment the tests run in",
    "python3 examples/compare_outputs.py": "builds two revisions: a manual check (about 18 min)",
    "python3 examples/reproduce_tables.py": "minutes; its numbers are in docs/REPRODUCTION.md",
    "python3 examples/reproduce_drag.py": "minutes; its numbers are in docs/REPRODUCTION.drag.md",
    "python3 examples/vadali_reproduce.py": "minutes; docs/REPRODUCTION.vadali.md",
    "python3 examples/fig8_energy_matched.py": "500 orbits of 500 deputies plus a figure: manual",
    "python3 examples/multiburn_figures.py": "test_examples.py runs its short mode",
    "python3 examples/vadali_figures.py": "test_examples.py runs its short mode",
    "swarm-cli": "the tool's name",
    "cargo run --release -p swarm-core --example propagate_scenario": (
        "compiled by cargo test --workspace; its code is the README's Rust block (checked below)"
    ),
    "cargo run --release -p swarm-tests --example flight_loop": (
        "compiled by cargo test --workspace; tests/flight_loop.rs checks its loop's numbers"
    ),
}

#: Commands this file runs (from the repository root, `--out` into a temporary folder).
RUN_HERE = {
    "cargo run --release -p swarm-cli -- run examples/nominal.toml --out out/nominal",
    "swarm-cli track examples/tracking.toml --out out/tracking",
    "swarm-cli run examples/epoch_oem.toml --out out/oem --oem 0,1 --czml",
}

#: The synopsis of each command in the README's table of commands.
SYNOPSIS = re.compile(r"^swarm-cli (run|sweep|propagate|track|formation) [A-Z]+\.toml ")


def readme_commands() -> set[str]:
    """Every command line of the README: the lines of its `sh` blocks and the inline code spans
    that start with a tool name (whitespace normalised, so a span may wrap)."""
    found: set[str] = set()
    for lang, body in re.findall(r"```(\w*)\n(.*?)```", README, flags=re.DOTALL):
        if lang in ("sh", ""):
            found.update(line.strip() for line in body.splitlines() if line.strip())
    prose = re.sub(r"```.*?```", "", README, flags=re.DOTALL)
    for span in re.findall(r"`([^`]+)`", prose):
        s = " ".join(span.split())
        if re.match(r"(swarm-cli|cargo|python3|pip|maturin)\b", s):
            found.add(s)
    return found


def test_every_readme_command_is_run_or_accounted_for() -> None:
    commands = readme_commands()
    unaccounted = sorted(
        c for c in commands if c not in ELSEWHERE and c not in RUN_HERE and not SYNOPSIS.match(c)
    )
    assert not unaccounted, f"README commands without a test: {unaccounted}"
    # And nothing listed here has left the README.
    stale = sorted((set(ELSEWHERE) | RUN_HERE) - commands)
    assert not stale, f"listed here but no longer in the README: {stale}"


def _with_out(argv: list[str], out: Path) -> list[str]:
    return [str(out) if k > 0 and argv[k - 1] == "--out" else a for k, a in enumerate(argv)]


@pytest.mark.parametrize("command", sorted(RUN_HERE))
def test_readme_command_runs(command: str, cli: str, tmp_path: Path) -> None:
    argv = _with_out(shlex.split(command), tmp_path / "out")
    if argv[0] == "swarm-cli":
        argv[0] = cli
    elif argv[:5] == ["cargo", "run", "--release", "-p", "swarm-cli"]:
        argv = [cli, *argv[6:]]
    done = subprocess.run(argv, check=False, cwd=ROOT, capture_output=True, text=True, timeout=1200)
    assert done.returncode == 0, f"{command}: {done.stderr[-2000:]}"
    if "--out" in argv:
        manifest = (tmp_path / "out" / "manifest.json").read_text()
        assert '"status": "completed"' in manifest


def test_the_python_blocks_run_as_written(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    blocks = re.findall(r"```python\n(.*?)```", README, flags=re.DOTALL)
    assert len(blocks) >= 2
    script = "import matplotlib\nmatplotlib.use('Agg')\n" + "\n".join(blocks)
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run(
        [sys.executable, "-c", script],
        check=False,
        cwd=ROOT,
        capture_output=True,
        text=True,
        env=env,
    )
    assert done.returncode == 0, done.stderr[-3000:]


def test_the_rust_block_is_the_example_it_names() -> None:
    (block,) = re.findall(r"```rust\n(.*?)```", README, flags=re.DOTALL)
    example = (ROOT / "crates/swarm-core/examples/propagate_scenario.rs").read_text()
    lines = [line.strip() for line in example.splitlines()]
    at = 0
    for line in (x.strip() for x in block.splitlines() if x.strip()):
        assert line in lines[at:], f"README's Rust line not in the example (in order): {line}"
        at = lines.index(line, at) + 1


@pytest.mark.parametrize("synopsis", sorted(c for c in readme_commands() if SYNOPSIS.match(c)))
def test_each_synopsis_uses_only_options_the_command_has(synopsis: str, cli: str) -> None:
    command = synopsis.split()[1]
    done = subprocess.run([cli, command, "--help"], capture_output=True, text=True, check=True)
    for option in re.findall(r"--[a-z][a-z-]*", synopsis):
        assert option in done.stdout, f"{synopsis}: {option} is not an option of {command}"
