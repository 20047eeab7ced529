"""Tracking scenarios (Morgan et al., Section V.C) from Python: the numbers of ``swarm-cli track``."""

from __future__ import annotations

import csv
import math
import operator
import pickle
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
import swarmrs
from conftest import EXAMPLES, TICK_COUNTER, interrupt_child, load_summary, without_timing
from swarmrs.tracking import CASES_COLUMNS, HISTORY_COLUMNS

# Three deputies (the positions of the core's tests/tracking.rs), so that the deputy order of
# the history and the per-deputy metrics are checked too.
POSITIONS_M = [[200.0, -400.0, 200.0], [-300.0, 100.0, 250.0], [50.0, 600.0, -100.0]]


def short_tracking(orbits: float = 3.0, history: bool = True, **replace: object) -> str:
    """examples/tracking.toml with three deputies and `orbits` orbits, as TOML text."""
    s = swarmrs.TrackingScenario.load(EXAMPLES / "tracking.toml")
    return s.replace(
        output__orbits=orbits,
        output__history=history,
        reference__positions_m=POSITIONS_M,
        **replace,
    ).to_toml()


def run_track_cli(cli: str, tmp: Path, text: str) -> Path:
    """Runs `swarm-cli track` on scenario text; returns the output folder."""
    scenario = tmp / "tracking.toml"
    scenario.write_text(text)
    out = tmp / "out"
    subprocess.run([cli, "track", str(scenario), "--out", str(out), "--quiet"], check=True)
    return out


def read_rows(path: Path) -> tuple[list[str], list[list[str]]]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def number(cell: str) -> float:
    """A CSV cell as a float (an empty cell, a free flight not flown, is NaN)."""
    return math.nan if cell == "" else float(cell)


def test_run_tracking_equals_the_cli(cli: str, tmp_path: Path) -> None:
    text = short_tracking()
    out = run_track_cli(cli, tmp_path, text)
    r = swarmrs.run_tracking(swarmrs.TrackingScenario.from_toml(text))
    cli_summary = load_summary(out)
    # Every key but the wall time, to the last digit (JSON numbers print round-trip exact).
    assert set(r.summary) == set(cli_summary)
    assert without_timing(r.summary) == without_timing(cli_summary)
    assert r.status == "ok" and r.summary["failures"] == []
    assert r.n_deputies == 3
    n_cases = len(r.summary["cases"])
    assert n_cases == 18  # 3 references x 2 drag settings x (free + without/with errors)

    # cases.csv: the same columns in the same order, every cell equal (Rust prints floats
    # round-trip exact, so the floats are compared exactly).
    header, rows = read_rows(out / "cases.csv")
    assert tuple(header) == CASES_COLUMNS
    assert list(r.cases) == header
    assert len(rows) == n_cases
    for k, name in enumerate(header):
        column = [row[k] for row in rows]
        got = r.cases[name]
        assert got.shape == (n_cases,), name
        if name == "reference":
            assert got.dtype.kind == "U"
            assert list(got) == column
        elif name in ("drag", "controlled", "errors"):
            assert got.dtype == np.bool_
            assert [str(v).lower() for v in got] == column
        elif name in ("case", "flights_ok", "impulses_fired"):
            assert got.dtype == np.int64
            assert [int(v) for v in column] == got.tolist()
        else:
            assert got.dtype == np.float64
            np.testing.assert_array_equal(got, [number(v) for v in column], err_msg=name)
    # The free-drift columns are filled (the scenario flies the free drift) and agree with
    # summary["free_drift"]; the free flights fire nothing.
    assert not np.isnan(r.cases["free_deviation_rate_m_per_orbit"]).any()
    free = ~r.cases["controlled"]
    assert (r.cases["impulses_fired"][free] == 0).all()
    for d in r.summary["free_drift"]:
        assert r.cases["deviation_rate_m_per_orbit"][d["case"]] == d["deviation_rate_m_per_orbit"]
    # The per-deputy metrics of the summary, and their means in the table.
    dv = r.deputy_metric("delta_v_per_orbit_m_s")
    assert dv.shape == (n_cases, 3)
    np.testing.assert_allclose(dv.mean(axis=1), r.cases["delta_v_per_orbit_m_s"], rtol=1e-12)
    i = r.case_index("j2_invariant", drag=True)
    assert r.cases["reference"][i] == "j2_invariant" and r.cases["controlled"][i]

    # history.csv: every row, in case then deputy order, every cell exact.
    header, rows = read_rows(out / "history.csv")
    assert tuple(header) == HISTORY_COLUMNS
    h = np.array([[float(v) for v in row] for row in rows])
    assert r.history_t_s is not None and r.history_case is not None
    assert r.history_deputy is not None and r.history_argl_rad is not None
    assert r.history_reference_states is not None and r.history_states is not None
    assert r.history_delta_v_m_s is not None and r.history_cumulative_delta_v_m_s is not None
    n_rows = h.shape[0]
    assert n_rows > 0 and r.history_t_s.shape == (n_rows,)
    assert r.history_case.dtype == r.history_deputy.dtype == np.int64
    np.testing.assert_array_equal(h[:, 0], r.history_case)
    np.testing.assert_array_equal(h[:, 1], r.history_deputy)
    np.testing.assert_array_equal(h[:, 2], r.history_t_s)
    np.testing.assert_array_equal(h[:, 3], r.history_orbits)
    np.testing.assert_array_equal(h[:, 4], r.history_argl_rad)
    assert r.history_reference_states.shape == r.history_states.shape == (n_rows, 6)
    np.testing.assert_array_equal(h[:, 5:11], r.history_reference_states)
    np.testing.assert_array_equal(h[:, 11:17], r.history_states)
    assert r.history_delta_v_m_s.shape == (n_rows, 3)
    np.testing.assert_array_equal(h[:, 17:20], r.history_delta_v_m_s)
    np.testing.assert_array_equal(h[:, 20], r.history_cumulative_delta_v_m_s)
    assert set(r.history_case.tolist()) == set(range(n_cases))
    assert set(r.history_deputy.tolist()) == {0, 1, 2}
    # The running delta-V sum ends at each flight's delta_v_total_m_s.
    total = r.deputy_metric("delta_v_total_m_s")
    last = np.r_[np.nonzero(np.diff(r.history_case * 3 + r.history_deputy))[0], n_rows - 1]
    np.testing.assert_array_equal(
        r.history_cumulative_delta_v_m_s[last],
        total[r.history_case[last], r.history_deputy[last]],
    )


def test_without_history_equals_the_cli(cli: str, tmp_path: Path) -> None:
    text = short_tracking(orbits=2.0, history=False)
    out = run_track_cli(cli, tmp_path, text)
    assert not (out / "history.csv").exists()
    r = swarmrs.run_tracking(swarmrs.TrackingScenario.from_toml(text))
    assert without_timing(r.summary) == without_timing(load_summary(out))
    assert r.history_t_s is None and r.history_states is None and r.history_orbits is None
    # Asking for the history does not change the numbers.
    with_history = swarmrs.run_tracking(swarmrs.TrackingScenario.from_toml(text), history=True)
    assert with_history.history_t_s is not None and with_history.history_t_s.size > 0
    assert without_timing(with_history.summary) == without_timing(r.summary)
    for name in CASES_COLUMNS:
        np.testing.assert_array_equal(with_history.cases[name], r.cases[name], err_msg=name)


def test_one_reference_without_free_flight_equals_the_cli(cli: str, tmp_path: Path) -> None:
    # Without the free flights, the free-drift cells of cases.csv are empty: NaN here.
    text = short_tracking(
        orbits=2.0,
        history=False,
        dynamics__model="j2",
        cases__references=["hcw_pro"],
        cases__drag=[False],
        cases__free=False,
    )
    s = swarmrs.TrackingScenario.from_toml(text)
    assert s.cases == [("hcw_pro", False, True, False), ("hcw_pro", False, True, True)]
    out = run_track_cli(cli, tmp_path, text)
    r = swarmrs.run_tracking(s)
    assert without_timing(r.summary) == without_timing(load_summary(out))
    _, rows = read_rows(out / "cases.csv")
    assert [row[-2:] for row in rows] == [["", ""], ["", ""]]
    assert np.isnan(r.cases["free_deviation_rate_m_per_orbit"]).all()
    assert np.isnan(r.cases["free_eq1_drift_m_per_orbit"]).all()
    assert r.summary["free_drift"] == []


def test_tracking_scenario_round_trips_and_pickles() -> None:
    a = swarmrs.TrackingScenario.load(EXAMPLES / "tracking.toml")
    b = swarmrs.TrackingScenario.from_dict(a.to_dict())
    c = swarmrs.TrackingScenario(**a.to_dict())
    d = swarmrs.TrackingScenario.from_toml(a.to_toml())
    assert a == b == c == d
    assert hash(a) == hash(d)
    assert pickle.loads(pickle.dumps(a)) == a
    assert a.n_deputies == 1 and a.positions_m == [(200.0, -400.0, 200.0)]
    assert len(a.cases) == 18 and a.cases[0] == ("j2_invariant", True, False, False)
    assert a.period_s == pytest.approx(2 * np.pi * np.sqrt(6878.137e3**3 / 3.986004418e14))
    r = a.replace(output__orbits=5.0, controller__impulses_per_orbit=20)
    assert r != a
    assert r.to_dict()["output"]["orbits"] == 5.0
    assert r.to_dict()["controller"]["impulses_per_orbit"] == 20
    # A seeded swarm instead of given positions.
    tables = a.to_dict()
    del tables["reference"]["positions_m"]
    tables["reference"]["swarm"] = {"deputies": 4, "sigma_m": 300.0, "seed": 2}
    s = swarmrs.TrackingScenario.from_dict(tables)
    assert (
        s.n_deputies == 4
        and s.positions_m == swarmrs.TrackingScenario.from_dict(tables).positions_m
    )
    assert pickle.loads(pickle.dumps(s)) == s
    # A tracking scenario is neither a swarm nor a formation scenario.
    assert a != swarmrs.Scenario.load(EXAMPLES / "nominal.toml")
    assert "18 cases" in repr(a) and "1 deputies" in repr(a)


def test_tracking_results_pickle() -> None:
    r = swarmrs.run_tracking(swarmrs.TrackingScenario.from_toml(short_tracking(orbits=1.0)))
    back = pickle.loads(pickle.dumps(r))
    assert back.summary == r.summary
    assert list(back.cases) == list(CASES_COLUMNS)
    for name in CASES_COLUMNS:
        np.testing.assert_array_equal(back.cases[name], r.cases[name])
    assert back.history_states is not None and r.history_states is not None
    np.testing.assert_array_equal(back.history_states, r.history_states)


def test_run_tracking_takes_a_path_and_results_compare_by_identity(tmp_path: Path) -> None:
    path = tmp_path / "tracking.toml"
    path.write_text(short_tracking(orbits=1.0))  # output.history = true
    a = swarmrs.run_tracking(path)
    b = swarmrs.run_tracking(str(path), history=False)
    assert a.history_t_s is not None and b.history_t_s is None and b.history_case is None
    assert without_timing(a.summary) == without_timing(b.summary)
    # Results hold numpy arrays: == is identity, and they can be dict keys or set members.
    assert operator.eq(a, a) and a != b
    assert len({a, b}) == 2


@pytest.mark.parametrize(
    ("old", "new", "key"),
    [
        ("impulses_per_orbit = 10", "impulses_per_orbit = 2", "controller.impulses_per_orbit"),
        (
            "actuator_direction_sigma_deg = 1.0",
            "actuator_direction_sigma_deg = 120.0",
            "errors.actuator_direction_sigma_deg",
        ),
        ("harmonics = 8", "harmonics = 0", "reference.harmonics"),
        ("eccentricity = 0.0", "eccentricity = 1.5", "chief.eccentricity"),
        ('model = "j2_drag"', 'model = "hcw"', "dynamics.model"),
        ("deadband_m_s = 0.0", "dead_band_m_s = 0.0", "dead_band_m_s"),
        ("[cases]", "[case]", "case"),
    ],
)
def test_bad_keys_raise_scenario_error_naming_the_key(old: str, new: str, key: str) -> None:
    text = (EXAMPLES / "tracking.toml").read_text()
    assert old in text
    with pytest.raises(ValueError, match=key.replace(".", r"\.")) as e:
        swarmrs.TrackingScenario.from_toml(text.replace(old, new))
    assert isinstance(e.value, swarmrs.ScenarioError)


def test_bad_dict_keys_raise_scenario_error() -> None:
    s = swarmrs.TrackingScenario.load(EXAMPLES / "tracking.toml")
    tables = s.to_dict()
    tables["output"]["orbitz"] = 3.0
    with pytest.raises(swarmrs.ScenarioError, match="orbitz"):
        swarmrs.TrackingScenario.from_dict(tables)
    with pytest.raises(swarmrs.ScenarioError, match=r"output\.orbits"):
        s.replace(output__orbits=-1.0)
    with pytest.raises(swarmrs.ScenarioError, match=r"cases\.references"):
        s.replace(cases__references=["j2_invariant", "j2_invariant"])
    with pytest.raises(swarmrs.ScenarioError, match=r"reference\.positions_m"):
        s.replace(reference__positions_m=[[0.0, 0.0, 2e6]])


# As in test_threads.py: a Python thread keeps ticking while run_tracking computes only if the
# GIL is released. Ticks are counted, not timed.
TICKS = TICK_COUNTER + textwrap.dedent(
    """
    import swarmrs
    s = swarmrs.TrackingScenario.from_toml(open(0).read())
    print(count_ticks(lambda: swarmrs.run_tracking(s)))
    """
)


def long_tracking(orbits: float, deputies: int) -> str:
    s = swarmrs.TrackingScenario.load(EXAMPLES / "tracking.toml")
    tables = s.to_dict()
    del tables["reference"]["positions_m"]
    tables["reference"]["swarm"] = {"deputies": deputies, "sigma_m": 300.0, "seed": 1}
    tables["output"].update(orbits=orbits, history=False)
    return swarmrs.TrackingScenario.from_dict(tables).to_toml()


def test_gil_is_released_while_a_campaign_runs() -> None:
    out = subprocess.run(
        [sys.executable, "-c", TICKS],
        input=long_tracking(orbits=20.0, deputies=8),
        capture_output=True,
        text=True,
        check=True,
    )
    ticks = int(out.stdout.split()[-1])
    # A held GIL allows at most a tick or two; 144 flights of 20 orbits (with three chiefs'
    # and eight deputies' references built first) take well over 100 ms on any machine.
    assert ticks >= 20, f"only {ticks} ticks while Rust was computing"


def test_ctrl_c_during_a_campaign_is_not_lost(tmp_path: Path) -> None:
    # The core campaign cannot be stopped part way; Ctrl-C takes effect when it returns.
    path = tmp_path / "long.toml"
    # About four times the GIL test's campaign: it outlasts the 0.3 s wait on any machine.
    path.write_text(long_tracking(orbits=40.0, deputies=16))
    code = (
        "import sys, swarmrs\n"
        "s = swarmrs.TrackingScenario.load(sys.argv[1])\n"
        "print('started', flush=True)\n"
        "try:\n"
        "    swarmrs.run_tracking(s)\n"
        "    print('finished')\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted')\n"
    )
    out, _ = interrupt_child(code, str(path), after_s=0.3, timeout_s=120.0)
    assert "interrupted" in out and "finished" not in out
