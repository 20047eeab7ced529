"""The plotting functions run headless and draw the expected axes."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import swarmrs
from conftest import short_nominal


def test_plots_return_figures_with_the_expected_axes() -> None:
    s = swarmrs.Scenario.from_toml(short_nominal(deputies=30, orbits=2.0))
    r = swarmrs.run(s, keep_trajectories=True)
    r17 = swarmrs.run(s.replace(guidance__law="energy_concentric_pro"))
    fig = swarmrs.plot.collision_fraction([r, r17])
    ax = fig.axes[0]
    assert ax.get_xlabel() == "orbits" and ax.get_ylabel() == "collision fraction"
    assert len(ax.lines) == 2
    fig = swarmrs.plot.drift(r)
    assert fig.axes[0].get_ylabel() == "mean drift [m]"
    fig = swarmrs.plot.pro_xy(r, deputies=5)
    assert len(fig.axes[0].lines) == 5
    fig = swarmrs.plot.snapshot_3d(r.deployment_m)
    assert fig.axes[0].name == "3d"
