"""The swarm-cli binary the example scripts run: $SWARM_CLI, or the repository's
target/release/swarm-cli (built with cargo if missing). Standard library only."""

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
    path = ROOT / "target" / "release" / "swarm-cli"
    if not path.exists():
        subprocess.run(["cargo", "build", "--release", "-p", "swarm-cli"], cwd=ROOT, check=True)
    return str(path)
