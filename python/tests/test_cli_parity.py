"""The Python package gives the CLI's numbers to the last digit."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
import swarmrs
from conftest import load_summary, run_cli, short_nominal, without_timing


def test_run_summary_equals_the_cli_summary(cli: str, tmp_path: Path) -> None:
    text = short_nominal()
    out = run_cli(cli, tmp_path, text)
    result = swarmrs.run(swarmrs.Scenario.from_toml(text))
    cli_summary = load_summary(out)
    assert set(result.summary) == set(cli_summary)
    assert without_timing(result.summary) == without_timing(cli_summary)


def test_curves_equal_the_cli_files(cli: str, tmp_path: Path) -> None:
    text = short_nominal(deputies=40, orbits=3.0)
    out = run_cli(cli, tmp_path, text, "--keep-trajectories")
    r = swarmrs.run(swarmrs.Scenario.from_toml(text), keep_trajectories=True)
    with open(out / "collision_fraction.csv", newline="") as f:
        cf = np.array(
            [[float(row["t_s"]), float(row["collision_fraction"])] for row in csv.DictReader(f)]
        )
    np.testing.assert_array_equal(cf[:, 0], r.cf_t_s)
    np.testing.assert_array_equal(cf[:, 1], r.collision_fraction)
    with open(out / "states.csv", newline="") as f:
        rows = np.array([[float(v) for v in row] for row in csv.reader(f) if row[0] != "t_s"])
    assert r.states is not None and r.t_s is not None
    np.testing.assert_array_equal(rows[:, 2:].reshape(r.states.shape), r.states)
    np.testing.assert_array_equal(rows[:: r.states.shape[1], 0], r.t_s)


@pytest.mark.parametrize("law", sorted(swarmrs.guidance.LAWS))
def test_every_guidance_law_matches_the_engine(cli: str, tmp_path: Path, law: str) -> None:
    # The engine (through the CLI) deploys a random swarm and burns it with `law`; the Python
    # law applied to the same chief state and positions gives the same velocities exactly.
    text = short_nominal(deputies=25, orbits=0.05).replace(
        'law = "j2_energy_matching"', f'law = "{law}"'
    )
    text = text.replace("seed = 1", "seed = 17")
    out = run_cli(cli, tmp_path, text, "--keep-trajectories")
    with open(out / "chief.csv", newline="") as f:
        chief0 = np.array([float(v) for v in list(csv.reader(f))[1][1:]])
    with open(out / "deployment.csv", newline="") as f:
        positions = np.array([[float(v) for v in row[1:]] for row in list(csv.reader(f))[1:]])
    with open(out / "states.csv", newline="") as f:
        rows = [[float(v) for v in row] for row in list(csv.reader(f))[1:] if float(row[0]) == 0.0]
    after = np.array([r[5:8] for r in rows])
    burn = swarmrs.guidance.burn(law, chief0, positions)
    np.testing.assert_array_equal(burn.velocities_m_s, after)
    with open(out / "deputies.csv", newline="") as f:
        dv = np.array([float(row["delta_v_m_s"]) for row in csv.DictReader(f)])
    np.testing.assert_array_equal(burn.delta_v_sum_abs_m_s, dv)


def test_propagate_equals_the_cli(cli: str, tmp_path: Path) -> None:
    import subprocess

    src = (Path(__file__).resolve().parents[2] / "examples" / "propagate_nominal.toml").read_text()
    src = src.replace("orbits = 10.0", "orbits = 2.0")
    path = tmp_path / "p.toml"
    path.write_text(src)
    subprocess.run(
        [cli, "propagate", str(path), "--out", str(tmp_path / "o"), "--quiet"], check=True
    )
    p = swarmrs.propagate(path)
    with open(tmp_path / "o" / "states.csv", newline="") as f:
        rows = np.array([[float(v) for v in row] for row in list(csv.reader(f))[1:]])
    np.testing.assert_array_equal(rows[:, 2:].reshape(p.states.shape), p.states)
    with open(tmp_path / "o" / "chief.csv", newline="") as f:
        chief = np.array([[float(v) for v in row[1:]] for row in list(csv.reader(f))[1:]])
    np.testing.assert_array_equal(chief, p.chief)
