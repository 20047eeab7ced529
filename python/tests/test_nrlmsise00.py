"""NRLMSISE-00 as a scenario's atmosphere (issue 14, item 5): selected and driven from Python as
from a TOML file, the same numbers as the CLI, refused with the key named where it cannot run,
and the relative model against the inertial truth that evaluates the model per spacecraft."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
import swarmrs
from conftest import EXAMPLES

EPOCH = "2025-03-01T12:00:00 UTC"
HIGH = {"f107_sfu": 230.0, "f107a_sfu": 200.0, "ap": 30.0}


def _drag(deputies: int = 20, orbits: float = 2.0, **replace: object) -> swarmrs.Scenario:
    keys: dict[str, object] = {
        "chief__epoch": EPOCH,
        "drag__atmosphere": "nrlmsise00",
        "swarm__deputies": deputies,
        "output__orbits": orbits,
    }
    return swarmrs.Scenario.load(EXAMPLES / "drag.toml").replace(**(keys | replace))


def test_a_run_matches_the_cli(cli: str, tmp_path: Path) -> None:
    s = _drag(drag__space_weather=HIGH)
    path = tmp_path / "s.toml"
    path.write_text(s.to_toml())
    subprocess.run([cli, "run", str(path), "--out", str(tmp_path / "out"), "-q"], check=True)
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    r = swarmrs.run(s)
    assert r.summary["drift_rate_m_per_orbit"] == summary["drift_rate_m_per_orbit"]
    assert np.isfinite(r.mean_drift_curve_m).all()


def test_the_atmosphere_changes_the_run() -> None:
    """Over the first 10 orbits the density's variation along the orbit drives the drift
    (docs/REPRODUCTION.md, "Fig. 9 under NRLMSISE-00"): measured with 20 deputies, 0.013
    m/orbit with the table, 0.44 under NRLMSISE-00 at low activity and 4.1 at high."""
    exponential = swarmrs.run(_drag(orbits=10.0, drag__atmosphere="exponential_smooth"))
    low = swarmrs.run(
        _drag(orbits=10.0, drag__space_weather={"f107_sfu": 70.0, "f107a_sfu": 70.0, "ap": 4.0})
    )
    high = swarmrs.run(_drag(orbits=10.0, drag__space_weather=HIGH))
    drift = [r.summary["drift_rate_m_per_orbit"] for r in (exponential, low, high)]
    assert drift[0] < 0.05
    assert 0.2 < drift[1] < 1.0
    assert 2.0 < drift[2] < 8.0


def test_bad_input_names_the_key() -> None:
    with pytest.raises(swarmrs.ScenarioError, match=r"^drag\.atmosphere.*needs chief\.epoch"):
        swarmrs.Scenario.load(EXAMPLES / "drag.toml").replace(drag__atmosphere="nrlmsise00")
    with pytest.raises(swarmrs.ScenarioError, match=r"^drag\.space_weather\.f107_sfu.*50 to 400"):
        _drag(drag__space_weather={"f107_sfu": 500.0})
    with pytest.raises(swarmrs.ScenarioError, match=r"^drag\.space_weather\.ap.*0 to 400"):
        _drag(drag__space_weather={"ap": -1.0})
    with pytest.raises(swarmrs.ScenarioError, match=r"^drag\.space_weather"):
        _drag(drag__atmosphere="exponential", drag__space_weather=HIGH)
    with pytest.raises(swarmrs.ScenarioError, match=r"^drag\.atmosphere.*track"):
        swarmrs.TrackingScenario.load(EXAMPLES / "tracking.toml").replace(
            chief__epoch=EPOCH, drag__atmosphere="nrlmsise00"
        )


def test_propagate_agrees_with_the_inertial_truth() -> None:
    """Two deputies 1 km from the chief for two orbits at high activity: the relative model
    (deputies' density from the chief's local model) against the inertial formulation (the
    model at each spacecraft), the tests/relative_vs_inertial.rs comparison from Python.
    Measured: 3.2e-6 m (the truth's integration at rtol 1e-12); bound 3e-5 m."""
    text = (
        f'[chief]\nepoch = "{EPOCH}"\n[dynamics]\nmodel = "j2_drag"\n'
        '[integrator]\nmethod = "dop853"\nrtol = 1e-12\natol = 1e-9\n'
        "[output]\norbits = 2.0\nsamples_per_orbit = 30\n"
        '[drag]\natmosphere = "nrlmsise00"\n[drag.space_weather]\n'
        "f107_sfu = 230.0\nf107a_sfu = 200.0\nap = 30.0\n"
        "[[deputy]]\nposition_m = [0.0, 1000.0, 0.0]\nvelocity_m_s = [0.0, 0.0, 0.0]\n"
        "[[deputy]]\nposition_m = [500.0, 0.0, 300.0]\nvelocity_m_s = [0.0, -1.08, 0.0]\n"
        "cd = 3.0\n"
    )
    s = swarmrs.Scenario.from_toml(text)
    relative = swarmrs.propagate(s)
    truth = swarmrs.propagate(s.replace(dynamics__formulation="inertial"))
    gap = np.abs(relative.states[..., :3] - truth.states[..., :3]).max()
    assert gap < 3e-5, gap
