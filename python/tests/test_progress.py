"""run(progress=) and propagate(progress=): orbits done reported while the run goes on, tqdm-like bars, cancelling."""

from __future__ import annotations

import time

import pytest
import swarmrs
from conftest import EXAMPLES, short_nominal


def test_progress_reports_orbits_done_up_to_the_total() -> None:
    calls: list[tuple[float, float]] = []
    s = swarmrs.Scenario.from_toml(short_nominal(deputies=100, orbits=40.0))
    r = swarmrs.run(s, progress=lambda done, total: calls.append((done, total)))
    assert calls, "no progress reported"
    assert all(total == pytest.approx(40.0, rel=1e-12) for _, total in calls)
    dones = [d for d, _ in calls]
    assert dones == sorted(dones)
    assert dones[-1] == pytest.approx(40.0, rel=1e-12)
    # The same numbers as without a callback.
    assert r.summary["drift_rate_m_per_orbit"] == swarmrs.run(s).summary["drift_rate_m_per_orbit"]


class FakeTqdm:
    """The part of tqdm's interface run() uses."""

    def __init__(self) -> None:
        self.total: float | None = None
        self.n = 0.0
        self.refreshed = 0

    def update(self, n: float = 1) -> None:
        self.n += n

    def refresh(self) -> None:
        self.refreshed += 1


def test_a_tqdm_like_bar_gets_the_total_and_ends_full() -> None:
    bar = FakeTqdm()
    swarmrs.run(swarmrs.Scenario.from_toml(short_nominal(deputies=20, orbits=10.0)), progress=bar)
    assert bar.total == pytest.approx(10.0, rel=1e-12)
    assert bar.n == pytest.approx(10.0, rel=1e-12)
    assert bar.refreshed == 1


def test_an_exception_in_the_callback_cancels_the_run() -> None:
    class Stop(Exception):
        pass

    def stop(done: float, total: float) -> None:
        if done > 0.0:
            raise Stop(f"{done} of {total}")

    s = swarmrs.Scenario.from_toml(short_nominal(deputies=200, orbits=100000.0))
    start = time.perf_counter()
    with pytest.raises(Stop):
        swarmrs.run(s, progress=stop)
    # 100,000 orbits would take minutes; the run stops at its next window.
    assert time.perf_counter() - start < 10.0


def test_a_formation_reports_its_orbits_too() -> None:
    calls: list[tuple[float, float]] = []
    s = swarmrs.FormationScenario.load(EXAMPLES / "vadali_fig1.toml").replace(output__orbits=3.0)
    swarmrs.run_formation(s, progress=lambda done, total: calls.append((done, total)))
    assert calls
    assert calls[-1][0] == pytest.approx(3.0, rel=1e-9)
    assert all(total == pytest.approx(3.0, rel=1e-9) for _, total in calls)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)


def test_propagate_reports_orbits_done_and_keeps_its_numbers() -> None:
    calls: list[tuple[float, float]] = []
    s = swarmrs.Scenario.load(EXAMPLES / "propagate_nominal.toml")
    r = swarmrs.propagate(s, progress=lambda done, total: calls.append((done, total)))
    assert calls, "no progress reported"
    total = calls[-1][1]
    assert total > 0.0 and all(t == total for _, t in calls)
    dones = [d for d, _ in calls]
    assert dones == sorted(dones)
    assert dones[-1] == pytest.approx(total, rel=1e-12)
    plain = swarmrs.propagate(s)
    assert (r.states == plain.states).all()
    bar = FakeTqdm()
    swarmrs.propagate(s, progress=bar)
    assert bar.total is not None and bar.n == pytest.approx(bar.total, rel=1e-12)
