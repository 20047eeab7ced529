"""CZML export for Cesium (issue 14, item 4), checked by independent code: the PyPI ``czml3``
models (pydantic, CZML's schema) load every document we write and give back the run's clock,
one packet per spacecraft, their sampled ECI positions to 1 mm and the colour change of each
collided deputy at its first collision."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import swarmrs
from conftest import short_nominal

czml3 = pytest.importorskip("czml3")

EPOCH = "2025-03-01T12:00:00 UTC"


def _scenario(**replace: str) -> swarmrs.Scenario:
    text = short_nominal(deputies=10, orbits=1.0, **replace)
    text = text.replace("[chief]\n", f'[chief]\nepoch = "{EPOCH}"\n', 1)
    text = text.replace("collision_distance_m = 1.0", "collision_distance_m = 200.0")
    assert "collision_distance_m = 200.0" in text
    return swarmrs.Scenario.from_toml(text)


def _load(path: Path) -> list[dict[str, Any]]:
    """The document through czml3's models and back to plain JSON."""
    doc = czml3.Document.model_validate(json.loads(path.read_text()))
    return list(json.loads(doc.dumps()))


def _positions(packet: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    c = np.asarray(packet["position"]["cartesian"], dtype=float).reshape(-1, 4)
    return c[:, 0], c[:, 1:]


def test_czml_documents_load_in_czml3_with_every_position_and_colour(tmp_path: Path) -> None:
    r = swarmrs.run(_scenario(), keep_trajectories=True, frame="eci")
    assert r.t_s is not None and r.chief is not None and r.states is not None
    packets = _load(swarmrs.export.write_czml(tmp_path / "swarm.czml", r))
    assert [p["id"] for p in packets] == ["document", "chief"] + [f"deputy_{j}" for j in range(10)]
    clock = packets[0]["clock"]
    assert clock["interval"].startswith("2025-03-01T12:00:00")
    for packet, eci in [(packets[1], r.chief), *zip(packets[2:], np.moveaxis(r.states, 1, 0))]:
        assert packet["position"]["referenceFrame"] == "INERTIAL"
        assert packet["position"]["epoch"].startswith("2025-03-01T12:00:00")
        t, xyz = _positions(packet)
        np.testing.assert_array_equal(t, r.t_s)
        assert np.max(np.abs(xyz - eci[:, :3])) < 1e-3
    collided = np.isfinite(r.first_collision_s)
    assert collided.any() and not collided.all(), r.first_collision_s
    for j, packet in enumerate(packets[2:]):
        colour = packet["point"]["color"]
        if not collided[j]:
            assert colour["rgba"][0] == 0
        elif r.first_collision_s[j] > 0:
            # Two intervals: cyan up to the first collision, red from it.
            before, after = colour
            assert before["interval"].split("/")[1] == after["interval"].split("/")[0]


def test_the_cli_writes_the_same_document_as_python(cli: str, tmp_path: Path) -> None:
    s = _scenario()
    scenario = tmp_path / "s.toml"
    scenario.write_text(s.to_toml())
    out = tmp_path / "cli"
    subprocess.run([cli, "run", str(scenario), "--out", str(out), "--czml", "-q"], check=True)
    r = swarmrs.run(s, keep_trajectories=True, frame="eci")
    mine = swarmrs.export.write_czml(tmp_path / "py.czml", r)
    assert (out / "swarm.czml").read_text() == mine.read_text()
    p = swarmrs.propagate(
        swarmrs.Scenario.from_toml(
            f'[chief]\nepoch = "{EPOCH}"\n[[deputy]]\nposition_m = [100.0, 0.0, 0.0]\n'
            "velocity_m_s = [0.0, 0.0, 0.0]\n[output]\norbits = 0.2\nsamples_per_orbit = 20\n"
        ),
        frame="eci",
    )
    packets = _load(swarmrs.export.write_czml(tmp_path / "p.czml", p))
    assert [q["id"] for q in packets] == ["document", "chief", "deputy_0"]


def test_czml_needs_eci_trajectories_and_an_epoch(tmp_path: Path) -> None:
    with pytest.raises(swarmrs.ScenarioError, match='frame="eci"'):
        swarmrs.export.write_czml(tmp_path / "x.czml", swarmrs.run(_scenario()))
    plain = swarmrs.Scenario.from_toml(short_nominal(deputies=4, orbits=1.0))
    r = swarmrs.run(plain, keep_trajectories=True, frame="eci")
    with pytest.raises(swarmrs.ScenarioError, match=r"^chief\.epoch"):
        swarmrs.export.write_czml(tmp_path / "x.czml", r)
    assert not (tmp_path / "x.czml").exists()
