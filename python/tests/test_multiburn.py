"""Multi-burn runs (Morgan et al., Section V.B, ``[maneuvers]``): the re-burns and the
per-deputy delta-V of ``swarm-cli run`` (burns.csv, deputies.csv, summary.json)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
import swarmrs
from conftest import EXAMPLES, load_summary, run_cli, short_nominal, without_timing

DEPUTIES_COLUMNS = [
    "deputy",
    "x0_m",
    "y0_m",
    "z0_m",
    "dvx_m_s",
    "dvy_m_s",
    "dvz_m_s",
    "delta_v_m_s",
    "drift_m",
    "first_collision_s",
    "reburns",
    "reburn_delta_v_m_s",
    "total_delta_v_m_s",
    "half_cd_a_over_m_m2_kg",
]


def short_multiburn(deputies: int = 40, orbits: float = 3.0, **replace: str) -> str:
    """examples/multiburn.toml with fewer deputies and orbits, as TOML text."""
    text = (EXAMPLES / "multiburn.toml").read_text()
    text = text.replace("deputies = 500", f"deputies = {deputies}").replace(
        "orbits = 500.0", f"orbits = {orbits}"
    )
    for old, new in replace.items():
        assert old in text, old
        text = text.replace(old, new)
    return text


def read_deputies(out: Path) -> dict[str, np.ndarray]:
    with open(out / "deputies.csv", newline="") as f:
        reader = csv.DictReader(f)
        assert reader.fieldnames == DEPUTIES_COLUMNS
        rows = list(reader)
    return {
        c: np.array([float(r[c]) if r[c] != "" else np.inf for r in rows]) for c in DEPUTIES_COLUMNS
    }


def read_burns(out: Path) -> np.ndarray:
    with open(out / "burns.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["t_s", "deputy", "chief_theta_deg", "dvx_m_s", "dvy_m_s", "dvz_m_s"]
    return np.array([[float(v) for v in row] for row in rows[1:]]).reshape(-1, 6)


def assert_deputies_equal(r: swarmrs.RunResult, dep: dict[str, np.ndarray]) -> None:
    n = r.drift_m.shape[0]
    np.testing.assert_array_equal(dep["deputy"], np.arange(n))
    np.testing.assert_array_equal(
        np.column_stack([dep[c] for c in DEPUTIES_COLUMNS[1:4]]), r.deployment_m
    )
    np.testing.assert_array_equal(
        np.column_stack([dep[c] for c in DEPUTIES_COLUMNS[4:7]]), r.delta_v_m_s
    )
    np.testing.assert_array_equal(dep["delta_v_m_s"], r.initial_delta_v_m_s)
    np.testing.assert_array_equal(dep["drift_m"], r.drift_m)
    np.testing.assert_array_equal(dep["first_collision_s"], r.first_collision_s)
    np.testing.assert_array_equal(dep["reburns"], r.reburns)
    np.testing.assert_array_equal(dep["reburn_delta_v_m_s"], r.reburn_delta_v_m_s)
    np.testing.assert_array_equal(dep["total_delta_v_m_s"], r.total_delta_v_m_s)
    np.testing.assert_array_equal(dep["half_cd_a_over_m_m2_kg"], r.half_cd_a_over_m_m2_kg)


def test_multiburn_run_equals_the_cli(cli: str, tmp_path: Path) -> None:
    text = short_multiburn()
    out = run_cli(cli, tmp_path, text)
    r = swarmrs.run(swarmrs.Scenario.from_toml(text))
    cli_summary = load_summary(out)
    assert set(r.summary) == set(cli_summary)
    assert without_timing(r.summary) == without_timing(cli_summary)
    assert r.summary["maneuvers"] is not None

    burns = read_burns(out)
    nb, n = burns.shape[0], 40
    # Three orbits from theta0 = 45 deg cross the equator northwards three times.
    assert nb == 3 * n
    assert r.burn_t_s.shape == (nb,) and r.burn_t_s.dtype == np.float64
    assert r.burn_deputy.shape == (nb,) and r.burn_deputy.dtype == np.int64
    assert r.burn_chief_theta_deg.shape == (nb,)
    assert r.burn_delta_v_m_s.shape == (nb, 3)
    np.testing.assert_array_equal(burns[:, 0], r.burn_t_s)
    np.testing.assert_array_equal(burns[:, 1], r.burn_deputy)
    np.testing.assert_array_equal(burns[:, 2], r.burn_chief_theta_deg)
    np.testing.assert_array_equal(burns[:, 3:], r.burn_delta_v_m_s)
    np.testing.assert_array_equal(r.burn_orbits, r.burn_t_s / r.summary["period_s"])
    # By time then deputy; at theta = 0 (or just below 360).
    assert np.all(np.diff(r.burn_t_s) >= 0.0)
    np.testing.assert_array_equal(r.burn_deputy, np.tile(np.arange(n), 3))
    theta = np.minimum(r.burn_chief_theta_deg, 360.0 - r.burn_chief_theta_deg)
    assert np.all(theta < 1e-6)

    dep = read_deputies(out)
    assert_deputies_equal(r, dep)
    np.testing.assert_array_equal(r.reburns, np.full(n, 3))
    assert r.reburns.dtype == np.int64
    # The per-deputy sums are those of the burns (sum |dv_i|, the default convention).
    per_burn = np.abs(r.burn_delta_v_m_s).sum(axis=1)
    sums = np.array([per_burn[r.burn_deputy == j].sum() for j in range(n)])
    np.testing.assert_allclose(r.reburn_delta_v_m_s, sums, rtol=1e-12)
    np.testing.assert_array_equal(r.total_delta_v_m_s, r.initial_delta_v_m_s + r.reburn_delta_v_m_s)
    np.testing.assert_allclose(
        r.summary["maneuvers"]["reburn_delta_v_per_deputy_mean_m_s"],
        r.reburn_delta_v_m_s.mean(),
        rtol=1e-12,
    )
    # Identical femtosats: 1/2 C_d A/m = 1/2 2.2 0.01 / 0.1.
    np.testing.assert_allclose(r.half_cd_a_over_m_m2_kg, 0.11, rtol=1e-15)


def test_euclidean_delta_v_convention_equals_the_cli(cli: str, tmp_path: Path) -> None:
    text = short_multiburn(
        deputies=15,
        orbits=2.0,
        **{
            'collision_check = "continuous"': 'collision_check = "continuous"\ndelta_v = "euclidean"'
        },
    )
    out = run_cli(cli, tmp_path, text)
    r = swarmrs.run(swarmrs.Scenario.from_toml(text))
    assert without_timing(r.summary) == without_timing(load_summary(out))
    assert_deputies_equal(r, read_deputies(out))
    per_burn = np.linalg.norm(r.burn_delta_v_m_s, axis=1)
    sums = np.array([per_burn[r.burn_deputy == j].sum() for j in range(15)])
    np.testing.assert_allclose(r.reburn_delta_v_m_s, sums, rtol=1e-12)
    np.testing.assert_allclose(r.initial_delta_v_m_s, np.linalg.norm(r.delta_v_m_s, axis=1))


def test_burns_with_trajectories_hold_the_state_before_the_burn(tmp_path: Path) -> None:
    text = short_multiburn(deputies=5, orbits=2.0)
    r = swarmrs.run(swarmrs.Scenario.from_toml(text), keep_trajectories=True)
    plain = swarmrs.run(swarmrs.Scenario.from_toml(text))
    # Keeping the trajectories changes nothing.
    np.testing.assert_array_equal(r.burn_t_s, plain.burn_t_s)
    np.testing.assert_array_equal(r.burn_delta_v_m_s, plain.burn_delta_v_m_s)
    assert without_timing(r.summary) == without_timing(plain.summary)
    assert r.states is not None and r.t_s is not None
    assert r.burn_t_s.shape == (2 * 5,)


def test_a_single_burn_run_has_no_reburns(cli: str, tmp_path: Path) -> None:
    text = short_nominal(deputies=20, orbits=1.0)
    out = run_cli(cli, tmp_path, text)
    r = swarmrs.run(swarmrs.Scenario.from_toml(text))
    assert not (out / "burns.csv").exists()
    assert r.burn_t_s.shape == (0,) and r.burn_deputy.shape == (0,)
    assert r.burn_delta_v_m_s.shape == (0, 3)
    np.testing.assert_array_equal(r.reburns, np.zeros(20, dtype=np.int64))
    np.testing.assert_array_equal(r.reburn_delta_v_m_s, np.zeros(20))
    np.testing.assert_array_equal(r.total_delta_v_m_s, r.initial_delta_v_m_s)
    assert_deputies_equal(r, read_deputies(out))


def test_drag_and_multiburn_differ_only_by_the_reburns() -> None:
    drag = (EXAMPLES / "drag.toml").read_text()
    multi = (EXAMPLES / "multiburn.toml").read_text()
    assert (
        multi.split("[maneuvers]")[0].split("[chief]")[1].strip()
        == drag.split("[chief]")[1].strip()
    )
    s = swarmrs.Scenario.from_toml(short_multiburn(deputies=5, orbits=0.5))
    # Half an orbit from theta0 = 45 deg reaches no equator crossing: no re-burn yet.
    r = swarmrs.run(s)
    assert r.burn_t_s.shape == (0,)
    assert r.summary["maneuvers"]["burns"] == 0


def test_interval_schedule() -> None:
    text = short_multiburn(
        deputies=5,
        orbits=2.0,
        **{
            'schedule = "argument_of_latitude"': 'schedule = "interval"\ninterval_orbits = 0.5',
            "theta_deg = [0.0]": "",
            "every_orbits = 1": "",
        },
    )
    # Eq. 41's tan(theta) term diverges at theta = 90 deg, where interval burns may fall: the
    # schedule is refused unless the term is capped.
    with pytest.raises(swarmrs.ScenarioError, match="maneuvers.schedule"):
        swarmrs.Scenario.from_toml(text)
    text = text.replace(
        'law = "j2_energy_matching"   # Eq. 41\n',
        'law = "j2_energy_matching"   # Eq. 41\ntan_theta0_limit = 1.0\n',
        1,
    )
    r = swarmrs.run(swarmrs.Scenario.from_toml(text))
    epochs = np.unique(r.burn_t_s)
    np.testing.assert_allclose(epochs / r.summary["period_s"], [0.5, 1.0, 1.5, 2.0][: len(epochs)])
    assert len(epochs) >= 3


def test_heterogeneous_drag_equals_the_cli(cli: str, tmp_path: Path) -> None:
    # Truncated-normal C_d, A and m per deputy: 1/2 C_d A/m differs between deputies.
    text = (
        (EXAMPLES / "heterogeneous.toml")
        .read_text()
        .replace("deputies = 500", "deputies = 30")
        .replace("orbits = 500.0", "orbits = 2.0")
    )
    out = run_cli(cli, tmp_path, text)
    r = swarmrs.run(swarmrs.Scenario.from_toml(text))
    assert without_timing(r.summary) == without_timing(load_summary(out))
    assert_deputies_equal(r, read_deputies(out))
    np.testing.assert_array_equal(read_burns(out)[:, 3:], r.burn_delta_v_m_s)
    assert np.unique(r.half_cd_a_over_m_m2_kg).size == 30
    assert abs(r.half_cd_a_over_m_m2_kg.mean() - 0.11) < 0.01
