"""The swarm-cli binary the example scripts and the Python tests run: $SWARM_CLI, or
release/swarm-cli under $CARGO_TARGET_DIR (relative to the repository if not absolute) or the
repository's target/ (built with cargo if missing). Standard library only."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def swarm_cli() -> str:
    """The path of the swarm-cli binary (building it if needed)."""
    exe = os.environ.get("SWARM_CLI")
    if exe:
        return exe
    target = Path(os.environ.get("CARGO_TARGET_DIR") or ROOT / "target")
    path = (target if target.is_absolute() else ROOT / target) / "release" / "swarm-cli"
    if not path.exists():
        subprocess.run(["cargo", "build", "--release", "-p", "swarm-cli"], cwd=ROOT, check=True)
    return str(path)
