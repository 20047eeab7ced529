"""The figure scripts of examples/ run in their short modes and write their PNGs."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import run_example

pytest.importorskip("matplotlib")


def test_vadali_figures_quick(tmp_path: Path) -> None:
    names = run_example("vadali_figures.py", tmp_path, "--orbits", "4")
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
    names = run_example("multiburn_figures.py", tmp_path, "--orbits", "3", "--deputies", "20")
    assert names == [
        "drag_vs_multiburn.png",
        "fig09_drag.png",
        "fig11_multiburn.png",
        "reburn_delta_v.png",
    ]


def test_fig9_nrlmsise00_short(tmp_path: Path) -> None:
    table = tmp_path / "fig9.md"
    names = run_example(
        "fig9_nrlmsise00.py", tmp_path, "--orbits", "3", "--deputies", "20", "--output", str(table)
    )
    assert names == ["morgan_fig9_atmospheres.png"]
    rows = [line for line in table.read_text().splitlines() if line.startswith("| ")]
    assert [r.split(" | ")[0] for r in rows[1:]] == [
        "| smoothed Vallado table (exponential_smooth)",
        "| NRLMSISE-00, low activity (F10.7 70, Ap 4)",
        "| NRLMSISE-00, high activity (F10.7 230, Ap 30)",
    ]


def test_figure_gallery_short(tmp_path: Path) -> None:
    names = run_example("figure_gallery.py", tmp_path, "--orbits", "2", "--deputies", "20")
    assert names == [
        "morgan_fig1b_deployment.png",
        "morgan_fig5_pro_xy.png",
        "morgan_laws_collision_fraction.png",
        "morgan_laws_drift.png",
        "vadali_control_difference.png",
        "vadali_controls_y.png",
        "vadali_cost_i49.png",
        "vadali_pco_yz.png",
    ]
