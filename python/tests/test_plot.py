"""The plotting functions run headless and draw the expected axes."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import pytest
import swarmrs
from conftest import EXAMPLES, short_nominal


def test_plots_return_figures_with_the_expected_axes() -> None:
    s = swarmrs.Scenario.from_toml(short_nominal(deputies=30, orbits=2.0))
    r = swarmrs.run(s, keep_trajectories=True)
    r17 = swarmrs.run(s.replace(guidance__law="energy_concentric_pro"))
    fig = swarmrs.plot.collision_fraction([r, r17])
    ax = fig.axes[0]
    assert ax.get_xlabel() == "orbits" and ax.get_ylabel() == "collision fraction"
    assert len(ax.lines) == 2
    # Laws by their equation, and N, X and the sampling from the runs (issue 14, item 7).
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend == ["Eq. 41, J2 energy matching", "Eq. 17, energy concentric PRO"]
    assert ax.get_title() == "N = 30, X = 1 m, 60 samples/orbit, sampled check"
    fig = swarmrs.plot.collision_fraction([r, r17], labels=["a", "b"])
    assert [t.get_text() for t in fig.axes[0].get_legend().get_texts()] == ["a", "b"]
    r10 = swarmrs.run(s.replace(swarm__deputies=10))
    fig = swarmrs.plot.collision_fraction([r, r10])
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert (
        legend[1] == "Eq. 41, J2 energy matching (N = 10, X = 1 m, 60 samples/orbit, sampled check)"
    )
    assert fig.axes[0].get_title() == ""
    fig = swarmrs.plot.drift(r)
    assert fig.axes[0].get_ylabel() == "mean drift [m]"
    assert fig.axes[0].get_yscale() == "linear"
    assert fig.axes[0].get_title() == "N = 30, 60 samples/orbit"
    assert swarmrs.plot.drift([r, r17], log=True).axes[0].get_yscale() == "log"
    assert swarmrs.guidance.law_title("none") == "no burn"
    assert swarmrs.guidance.LAW_TITLES["hcw_period_matching"] == "Eq. 5, HCW period matching"
    fig = swarmrs.plot.pro_xy(r, deputies=5)
    assert len(fig.axes[0].lines) == 5
    fig = swarmrs.plot.snapshot_3d(r.deployment_m)
    assert fig.axes[0].name == "3d"


def test_formation_plots_draw_every_deputy() -> None:
    s = swarmrs.FormationScenario.load(EXAMPLES / "vadali_i49_balanced.toml").replace(
        output__orbits=2.0, output__history_orbits=2.0, output__states=True
    )
    r = swarmrs.run_formation(s)
    r0 = swarmrs.run_formation(s.replace(control__phase_rate="zero"))
    fig = swarmrs.plot.formation_cost([r, r0])
    ax = fig.axes[0]
    assert ax.get_xlabel() == "orbits" and len(ax.lines) == 2 * 7
    assert len(ax.get_legend().get_texts()) == 2
    # Deputies in distinct colours (by alpha(0), with a colour bar), runs by line style.
    colours = {tuple(line.get_color()) for line in ax.lines[:7]}
    assert len(colours) == 7
    assert {line.get_linestyle() for line in ax.lines[7:]} == {"--"}
    assert fig.axes[1].get_ylabel() == "alpha(0) [deg]"
    assert swarmrs.plot.formation_cost(r, log=True).axes[0].get_yscale() == "log"
    fig = swarmrs.plot.formation_cost(r, scaled_to_year=False)
    assert fig.axes[0].get_ylabel() == "cost [m²/s³]"
    fig = swarmrs.plot.formation_controls(r, deputy=3, axis="z", orbits=1.0)
    lines = fig.axes[0].lines
    assert len(lines) == 2 and max(lines[0].get_xdata()) <= 1.0 + 1e-9
    fig = swarmrs.plot.formation_control_difference(r)
    assert len(fig.axes[0].lines) == 3
    fig = swarmrs.plot.pco_yz(r, deputies=[0, 6])
    assert len(fig.axes[0].lines) == 2
    with pytest.raises(ValueError, match="axis"):
        swarmrs.plot.formation_controls(r, axis="w")
    with pytest.raises(ValueError, match="deputy"):
        swarmrs.plot.formation_control_difference(r, deputy=7)
    with pytest.raises(ValueError, match="states=True"):
        swarmrs.plot.pco_yz(swarmrs.run_formation(s, states=False))


def test_plots_of_a_multiburn_run() -> None:
    s = swarmrs.Scenario.load(EXAMPLES / "multiburn.toml").replace(
        output__orbits=2.0, swarm__deputies=10
    )
    r = swarmrs.run(s)
    assert r.burn_t_s.size == 2 * 10
    fig = swarmrs.plot.collision_fraction(r, continuous=True)
    assert len(fig.axes[0].lines) == 1
