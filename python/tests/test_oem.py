"""CCSDS OEM export and epochs (issue 14, items 1 and 3), checked by independent code: the PyPI
``oem`` package (its own KVN parser, astropy for the epochs) reads every file we write, and its
states equal the run's ECI states to 1 mm and 1 mm/s at the epoch plus each sample time;
astropy's IAU 1982 sidereal time checks the GMST of the summary."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest
import swarmrs
from conftest import short_nominal

oem = pytest.importorskip("oem")
astropy_time = pytest.importorskip("astropy.time")

EPOCH = "2016-12-31T23:15:00.5 UTC"


def _scenario(epoch: str = EPOCH, **replace: str) -> swarmrs.Scenario:
    text = short_nominal(deputies=8, orbits=1.0, **replace)
    text = text.replace("[chief]\n", f'[chief]\nepoch = "{epoch}"\n', 1)
    assert f'epoch = "{epoch}"' in text
    return swarmrs.Scenario.from_toml(text)


def _segments(path: Path) -> list[object]:
    return list(oem.OrbitEphemerisMessage.open(str(path)))


def _check(path: Path, object_name: str, t_s: np.ndarray, eci: np.ndarray, epoch: str) -> None:
    (segment,) = _segments(path)
    meta = segment.metadata
    assert meta["OBJECT_NAME"] == object_name
    assert meta["CENTER_NAME"] == "EARTH"
    assert meta["REF_FRAME"] == "EME2000"
    assert meta["TIME_SYSTEM"] == epoch.split()[-1]
    states = list(segment.states)
    assert len(states) == len(t_s)
    t0 = astropy_time.Time(epoch.split()[0], scale=epoch.split()[-1].lower())
    for state, t, want in zip(states, t_s, eci):
        # astropy's difference counts the leap second of 2016-12-31 (SI seconds).
        assert abs((state.epoch - t0).sec - t) < 1e-6
        assert np.max(np.abs(np.asarray(state.position) * 1e3 - want[:3])) < 1e-3
        assert np.max(np.abs(np.asarray(state.velocity) * 1e3 - want[3:])) < 1e-3


def test_oem_files_read_by_the_oem_package_equal_our_eci_states(tmp_path: Path) -> None:
    r = swarmrs.run(_scenario(), keep_trajectories=True, frame="eci")
    assert r.epoch == "2016-12-31T23:15:00.500000000 UTC"
    paths = swarmrs.export.write_oem(tmp_path, r, deputies=[5, 2, 5])
    assert [p.name for p in paths] == ["chief.oem", "deputy_2.oem", "deputy_5.oem"]
    assert r.t_s is not None and r.chief is not None and r.states is not None
    assert r.t_s[-1] > 45 * 60  # the run spans the leap second 2016-12-31T23:59:60
    _check(paths[0], "CHIEF", r.t_s, r.chief, EPOCH)
    _check(paths[1], "DEPUTY_2", r.t_s, r.states[:, 2], EPOCH)
    _check(paths[2], "DEPUTY_5", r.t_s, r.states[:, 5], EPOCH)


def test_the_cli_writes_the_same_state_lines(cli: str, tmp_path: Path) -> None:
    s = _scenario("2025-03-01T12:00:00 TT")
    scenario = tmp_path / "s.toml"
    scenario.write_text(s.to_toml())
    out = tmp_path / "cli"
    subprocess.run([cli, "run", str(scenario), "--out", str(out), "--oem", "3", "-q"], check=True)
    r = swarmrs.run(s, keep_trajectories=True, frame="eci")
    mine = swarmrs.export.write_oem(tmp_path / "py", r, deputies=[3])

    def data(p: Path) -> list[str]:
        lines = p.read_text().splitlines()
        return lines[lines.index("META_STOP") :]

    for p in mine:
        assert data(out / p.name) == data(p)
    assert r.t_s is not None and r.states is not None
    _check(out / "deputy_3.oem", "DEPUTY_3", r.t_s, r.states[:, 3], "2025-03-01T12:00:00 TT")


def test_propagation_results_export_too(tmp_path: Path) -> None:
    text = (
        '[chief]\nepoch = "2024-06-01T00:00:00 TAI"\n[[deputy]]\nposition_m = [100.0, 0.0, 0.0]\nvelocity_m_s = [0.0, 0.0, 0.0]\n'
        "[output]\norbits = 0.5\nsamples_per_orbit = 12\n"
    )
    p = swarmrs.propagate(swarmrs.Scenario.from_toml(text), frame="eci")
    assert p.epoch == "2024-06-01T00:00:00.000000000 TAI"
    (chief, deputy) = swarmrs.export.write_oem(tmp_path, p, deputies=[0])
    _check(chief, "CHIEF", p.t_s, p.chief, "2024-06-01T00:00:00 TAI")
    _check(deputy, "DEPUTY_0", p.t_s, p.states[:, 0], "2024-06-01T00:00:00 TAI")


def test_gmst_at_the_epoch_matches_astropys_iau1982_sidereal_time() -> None:
    for epoch in ["2025-03-01T12:00:00", "1999-12-31T18:30:00", "2026-07-04T03:00:00"]:
        r = swarmrs.run(_scenario(epoch + " UTC"))
        t = astropy_time.Time(epoch, scale="utc")
        t.delta_ut1_utc = 0.0  # the summary takes UT1 = UTC
        want = t.sidereal_time("mean", "greenwich", model="IAU1982").deg
        assert abs(r.summary["gmst_at_epoch_deg"] - want) < 1e-6, epoch


def test_exports_that_cannot_be_made_raise_scenario_errors(tmp_path: Path) -> None:
    lvlh = swarmrs.run(_scenario(), keep_trajectories=True)
    with pytest.raises(swarmrs.ScenarioError, match='frame="eci"'):
        swarmrs.export.write_oem(tmp_path, lvlh)
    no_epoch = swarmrs.run(
        swarmrs.Scenario.from_toml(short_nominal(deputies=4, orbits=0.1)),
        keep_trajectories=True,
        frame="eci",
    )
    assert no_epoch.epoch is None
    with pytest.raises(swarmrs.ScenarioError, match=r"^chief\.epoch"):
        swarmrs.export.write_oem(tmp_path, no_epoch)
    r = swarmrs.run(_scenario(), keep_trajectories=True, frame="eci")
    with pytest.raises(swarmrs.ScenarioError, match="deputy 8 does not exist"):
        swarmrs.export.write_oem(tmp_path, r, deputies=[8])
    with pytest.raises(swarmrs.ScenarioError, match=r"^chief\.epoch"):
        _scenario("2025-03-01T12:00:00 TCB")
    t = np.array([0.0, 10.0, 5.0])
    states = np.tile([7e6, 0.0, 0.0, 0.0, 7.5e3, 0.0], (3, 1))
    with pytest.raises(swarmrs.ScenarioError, match=r"^t_s"):
        swarmrs.export.write_oem_states(tmp_path / "x.oem", EPOCH, "X", t, states)
    with pytest.raises(swarmrs.ScenarioError, match=r"^epoch"):
        swarmrs.export.write_oem_states(tmp_path / "x.oem", "soon", "X", t[:2], states[:2])
    with pytest.raises(swarmrs.ScenarioError, match=r"^object_name"):
        swarmrs.export.write_oem_states(tmp_path / "x.oem", EPOCH, "a\nb", t[:2], states[:2])
    assert not (tmp_path / "x.oem").exists()
    written = swarmrs.export.write_oem_states(tmp_path / "x.oem", EPOCH, "X", t[:2], states[:2])
    (segment,) = _segments(written)
    assert segment.metadata["OBJECT_NAME"] == "X"


def test_the_time_utc_column_is_astropys_utc(cli: str, tmp_path: Path) -> None:
    """``output.time_utc = true`` adds ``time_utc`` after ``t_s`` to states and chief (CSV
    and Parquet), the UTC instants ``epoch + t_s``: astropy's, to the microsecond, across the leap second of 2016-12-31T23:59:60 (issue 14, item 1). Python's ``time_utc`` is the same
    column."""
    pq = pytest.importorskip("pyarrow.parquet")
    s = _scenario().replace(output__time_utc=True)
    path = tmp_path / "s.toml"
    path.write_text(s.to_toml())
    for fmt in ["csv", "parquet"]:
        out = tmp_path / fmt
        subprocess.run(
            [cli, "run", str(path), "--out", str(out), "--keep-trajectories", "--format", fmt],
            check=True,
            capture_output=True,
        )
        for name in ["states", "chief"]:
            if fmt == "csv":
                lines = (out / f"{name}.csv").read_text().splitlines()
                assert lines[0].startswith("t_s,time_utc,")
                rows = [line.split(",")[:2] for line in lines[1:]]
                t_s = np.array([float(r[0]) for r in rows])
                labels = [r[1] for r in rows]
            else:
                table = pq.read_table(out / f"{name}.parquet")
                assert table.column_names[:2] == ["t_s", "time_utc"]
                t_s = table.column("t_s").to_numpy()
                labels = table.column("time_utc").to_pylist()
            # The run spans the leap second: the labels after it are one second earlier than
            # a count without it.
            assert labels[0].startswith("2016-12-31") and labels[-1].startswith("2017-01-01")
            t0 = astropy_time.Time(EPOCH.split()[0], scale="utc")
            want = t0 + astropy_time.TimeDelta(t_s, format="sec")
            assert all(label.endswith("Z") for label in labels)
            got = astropy_time.Time([label[:-1] for label in labels], scale="utc")
            assert np.max(np.abs((got - want).sec)) < 1e-6
    r = swarmrs.run(s, keep_trajectories=True)
    assert r.time_utc is not None and r.t_s is not None
    chief = (tmp_path / "csv" / "chief.csv").read_text().splitlines()[1:]
    assert list(r.time_utc) == [line.split(",")[1] for line in chief]
    assert swarmrs.run(_scenario()).time_utc is None  # no trajectories kept
    with pytest.raises(swarmrs.ScenarioError, match=r"^output\.time_utc.*chief\.epoch"):
        swarmrs.Scenario.from_toml(short_nominal(deputies=4, orbits=0.1)).replace(
            output__time_utc=True
        )
