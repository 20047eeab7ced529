"""Formation scenarios (Vadali et al.) from Python: the numbers of ``swarm-cli formation``."""

from __future__ import annotations

import csv
import pickle
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
import swarmrs
from conftest import EXAMPLES, TICK_COUNTER, interrupt_child, load_summary, without_timing


def short_formation(name: str = "vadali_i49_balanced", orbits: float = 3.0) -> str:
    """An example formation scenario shortened to `orbits` (history and states included)."""
    s = swarmrs.FormationScenario.load(EXAMPLES / f"{name}.toml")
    return s.replace(
        output__orbits=orbits, output__history_orbits=orbits, output__states=True
    ).to_toml()


def run_formation_cli(cli: str, tmp: Path, text: str) -> Path:
    """Runs `swarm-cli formation` on scenario text; returns the output folder."""
    scenario = tmp / "formation.toml"
    scenario.write_text(text)
    out = tmp / "out"
    subprocess.run([cli, "formation", str(scenario), "--out", str(out), "--quiet"], check=True)
    return out


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(v) for v in row] for row in rows[1:]])


def test_run_formation_equals_the_cli(cli: str, tmp_path: Path) -> None:
    text = short_formation()
    out = run_formation_cli(cli, tmp_path, text)
    r = swarmrs.run_formation(swarmrs.FormationScenario.from_toml(text))
    cli_summary = load_summary(out)
    # Every key but the wall time, to the last digit (JSON numbers print round-trip exact).
    assert set(r.summary) == set(cli_summary)
    assert without_timing(r.summary) == without_timing(cli_summary)
    assert r.summary["mode"] != "free"
    n = len(r.summary["deputies"])
    assert n == 7

    header, cost = read_csv(out / "cost.csv")
    assert header == ["orbit", "t_s", "deputy", "cost_m2_s3", "cost_per_year_m2_s3"]
    nt = r.t_s.shape[0]
    assert r.cost_m2_s3.shape == r.cost_per_year_m2_s3.shape == (nt, n)
    assert cost.shape[0] == nt * n
    np.testing.assert_array_equal(cost[::n, 1], r.t_s)
    np.testing.assert_array_equal(cost[::n, 0], r.orbits)
    np.testing.assert_array_equal(cost[:, 2].reshape(nt, n), np.tile(np.arange(n), (nt, 1)))
    np.testing.assert_array_equal(cost[:, 3].reshape(nt, n), r.cost_m2_s3)
    np.testing.assert_array_equal(cost[:, 4].reshape(nt, n), r.cost_per_year_m2_s3)

    header, controls = read_csv(out / "controls.csv")
    assert header[:3] == ["orbit", "t_s", "deputy"]
    nh = r.control_t_s.shape[0]
    assert nh > 0
    assert r.control_m_s2.shape == r.feedforward_m_s2.shape == (nh, n, 3)
    assert controls.shape[0] == nh * n
    np.testing.assert_array_equal(controls[::n, 1], r.control_t_s)
    np.testing.assert_array_equal(controls[::n, 0], r.control_orbits)
    np.testing.assert_array_equal(controls[:, 2].reshape(nh, n), np.tile(np.arange(n), (nh, 1)))
    np.testing.assert_array_equal(controls[:, 3:6].reshape(nh, n, 3), r.control_m_s2)
    np.testing.assert_array_equal(controls[:, 6:9].reshape(nh, n, 3), r.feedforward_m_s2)
    np.testing.assert_array_equal(r.feedback_m_s2, r.control_m_s2 - r.feedforward_m_s2)

    _, states = read_csv(out / "states.csv")
    assert r.states is not None and r.filtered_states is not None
    assert r.reference_states is not None
    assert r.states.shape == (nt, n, 6)
    np.testing.assert_array_equal(states[:, 3:9].reshape(nt, n, 6), r.states)
    np.testing.assert_array_equal(states[:, 9:12].reshape(nt, n, 3), r.filtered_states[..., :3])
    np.testing.assert_array_equal(states[:, 12:15].reshape(nt, n, 3), r.reference_states[..., :3])

    # The per-deputy phases and the yearly scaling follow from the summary.
    np.testing.assert_array_equal(r.alpha0_deg, [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0])
    np.testing.assert_allclose(
        r.cost_scaled_to_year_m2_s3[-1],
        r.cost_m2_s3[-1] * swarmrs.formation.YEAR_S / r.summary["duration_s"],
    )


def test_states_are_kept_only_on_request() -> None:
    s = swarmrs.FormationScenario.from_toml(short_formation(orbits=1.0))
    assert swarmrs.run_formation(s).states is not None  # output.states = true
    r = swarmrs.run_formation(s, states=False)
    assert r.states is None and r.filtered_states is None and r.reference_states is None
    # The states do not change the numbers.
    np.testing.assert_array_equal(r.cost_m2_s3, swarmrs.run_formation(s).cost_m2_s3)


def test_free_flight_equals_the_cli(cli: str, tmp_path: Path) -> None:
    text = (EXAMPLES / "vadali_fig1.toml").read_text().replace("orbits = 15.0", "orbits = 2.0")
    s = swarmrs.FormationScenario.from_toml(text)
    assert s.mode == "free"
    out = run_formation_cli(cli, tmp_path, text)
    r = swarmrs.run_formation(s)
    assert r.summary["mode"] == "free"
    assert without_timing(r.summary) == without_timing(load_summary(out))
    # No controller: no control history, zero cost (and the CLI writes neither file).
    assert r.control_t_s.shape == (0,) and r.control_m_s2.shape == (0, 1, 3)
    assert not (out / "cost.csv").exists() and not (out / "controls.csv").exists()
    np.testing.assert_array_equal(r.cost_m2_s3, np.zeros_like(r.cost_m2_s3))
    assert r.states is not None and r.states.shape == (2 * 100 + 1, 1, 6)
    _, states = read_csv(out / "states.csv")
    np.testing.assert_array_equal(states[:, 3:9].reshape(r.states.shape), r.states)
    # Fig. 1: at the critical inclination the PCO stays a 1 km circle in y-z to about a metre.
    rho = np.hypot(r.states[:, 0, 1], r.states[:, 0, 2])
    assert np.abs(rho - 1000.0).max() < 10.0
    assert r.summary["deputies"][0]["max_yz_circle_error_m"] == pytest.approx(
        np.abs(rho - 1000.0).max(), rel=1e-9
    )


def test_formation_scenario_round_trips_and_pickles() -> None:
    a = swarmrs.FormationScenario.load(EXAMPLES / "vadali_i49_balanced.toml")
    b = swarmrs.FormationScenario.from_dict(a.to_dict())
    c = swarmrs.FormationScenario(**a.to_dict())
    d = swarmrs.FormationScenario.from_toml(a.to_toml())
    assert a == b == c == d
    assert hash(a) == hash(d)
    assert pickle.loads(pickle.dumps(a)) == a
    assert a.mode == "controlled"
    assert a.period_s == pytest.approx(2 * np.pi * np.sqrt(7.1e6**3 / 3.986004418e14), rel=1e-3)
    r = a.replace(chief__inclination_deg=70.0, control__phase_rate="zero")
    assert r != a
    assert r.to_dict()["chief"]["inclination_deg"] == 70.0
    assert r.to_dict()["control"]["phase_rate"] == "zero"
    # Leaving out [control] gives free flight.
    tables = a.to_dict()
    del tables["control"]
    assert swarmrs.FormationScenario.from_dict(tables).mode == "free"
    # A formation scenario is not a swarm scenario.
    assert a != swarmrs.Scenario.load(EXAMPLES / "nominal.toml")


def test_formation_results_pickle() -> None:
    r = swarmrs.run_formation(swarmrs.FormationScenario.from_toml(short_formation(orbits=0.5)))
    back = pickle.loads(pickle.dumps(r))
    assert back.summary == r.summary and back.label == r.label
    np.testing.assert_array_equal(back.cost_m2_s3, r.cost_m2_s3)
    np.testing.assert_array_equal(back.control_m_s2, r.control_m_s2)


@pytest.mark.parametrize(
    ("old", "new", "key"),
    [
        ("radius_m = 1000.0", "radius_m = -5.0", "formation.radius_m"),
        ("eccentricity = 0.0", "eccentricity = 1.5", "chief.eccentricity"),
        ('phase_rate = "formation_optimum"', 'phase_rate = "fastest"', "control.phase_rate"),
        ("updates_per_orbit = 100", "updates_per_orbitz = 100", "updates_per_orbitz"),
        ("[formation]", "[formations]", "formations"),
    ],
)
def test_bad_keys_raise_scenario_error_naming_the_key(old: str, new: str, key: str) -> None:
    text = (EXAMPLES / "vadali_i49_balanced.toml").read_text()
    assert old in text
    with pytest.raises(ValueError, match=key.replace(".", r"\.")) as e:
        swarmrs.FormationScenario.from_toml(text.replace(old, new))
    assert isinstance(e.value, swarmrs.ScenarioError)


def test_bad_dict_keys_raise_scenario_error() -> None:
    tables = swarmrs.FormationScenario.load(EXAMPLES / "vadali_i49_balanced.toml").to_dict()
    tables["output"]["orbitz"] = 3.0
    with pytest.raises(swarmrs.ScenarioError, match="orbitz"):
        swarmrs.FormationScenario.from_dict(tables)
    with pytest.raises(swarmrs.ScenarioError, match=r"output\.orbits"):
        swarmrs.FormationScenario.load(EXAMPLES / "vadali_i49_balanced.toml").replace(
            output__orbits=-1.0
        )


# As in test_threads.py: a Python thread keeps ticking while run_formation computes only if the
# GIL is released. Ticks are counted, not timed.
TICKS = TICK_COUNTER + textwrap.dedent(
    """
    import swarmrs
    s = swarmrs.FormationScenario.from_toml(open(0).read())
    print(count_ticks(lambda: swarmrs.run_formation(s)))
    """
)


def test_gil_is_released_while_a_formation_runs() -> None:
    text = short_formation(orbits=300.0)
    out = subprocess.run(
        [sys.executable, "-c", TICKS], input=text, capture_output=True, text=True, check=True
    )
    ticks = int(out.stdout.split()[-1])
    # A held GIL allows at most a tick or two; 300 controlled orbits of seven deputies take well
    # over 100 ms on any machine.
    assert ticks >= 20, f"only {ticks} ticks while Rust was computing"


def test_ctrl_c_interrupts_a_long_formation_run(tmp_path: Path) -> None:
    path = tmp_path / "long.toml"
    path.write_text(short_formation(orbits=20000.0))
    code = (
        "import sys, swarmrs\n"
        "s = swarmrs.FormationScenario.load(sys.argv[1])\n"
        "print('started', flush=True)\n"
        "try:\n"
        "    swarmrs.run_formation(s)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted')\n"
    )
    out, elapsed = interrupt_child(code, str(path), after_s=1.0, timeout_s=20.0)
    assert "interrupted" in out
    assert elapsed < 1.0, f"took {elapsed:.2f} s to stop"
