"""The figure scripts of examples/ run in their short modes and write their PNGs."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from conftest import EXAMPLES

pytest.importorskip("matplotlib")


def test_vadali_figures_quick(tmp_path: Path) -> None:
    subprocess.run(
        [
            sys.executable,
            str(EXAMPLES / "vadali_figures.py"),
            "--orbits",
            "4",
            "--out",
            str(tmp_path),
        ],
        check=True,
        capture_output=True,
    )
    names = sorted(p.name for p in tmp_path.glob("*.png"))
    assert names == [
        "fig01_02_pco_yz.png",
        "fig05_cost_i49.png",
        "fig06_cost_i54.png",
        "fig07_cost_i42.png",
        "fig08_cost_i70.png",
        "fig09_10_controls_i70.png",
        "fig11_control_difference_i70.png",
    ]


def test_multiburn_figures_short(tmp_path: Path) -> None:
    subprocess.run(
        [
            sys.executable,
            str(EXAMPLES / "multiburn_figures.py"),
            "--orbits",
            "3",
            "--deputies",
            "20",
            "--out",
            str(tmp_path),
        ],
        check=True,
        capture_output=True,
    )
    names = sorted(p.name for p in tmp_path.glob("*.png"))
    assert names == [
        "drag_vs_multiburn.png",
        "fig09_drag.png",
        "fig11_multiburn.png",
        "reburn_delta_v.png",
    ]
