"""Scenarios, arrays, errors, sweeps and executors."""

from __future__ import annotations

import multiprocessing
import operator
import pickle
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import swarmrs
from conftest import EXAMPLES, short_nominal


def test_scenario_constructors_agree() -> None:
    text = short_nominal()
    a = swarmrs.Scenario.from_toml(text)
    b = swarmrs.Scenario.from_dict(a.to_dict())
    c = swarmrs.Scenario(**a.to_dict())
    d = swarmrs.Scenario.from_toml(a.to_toml())
    assert a == b == c == d
    assert a.kind == "run"
    assert swarmrs.Scenario.load(EXAMPLES / "propagate_nominal.toml").kind == "propagate"
    r = a.replace(chief__inclination_deg=30.0, swarm__deputies=7)
    assert r.to_dict()["chief"]["inclination_deg"] == 30.0
    assert r.to_dict()["swarm"]["deputies"] == 7


def test_dense_output_choice_reaches_the_summary_and_moves_samples_only_slightly() -> None:
    base = swarmrs.Scenario.from_toml(short_nominal()).replace(
        output__orbits=2.0, swarm__deputies=20, integrator__deputy_stepper="method"
    )
    hermite = swarmrs.run(base, keep_trajectories=True)
    method = swarmrs.run(base.replace(integrator__dense_output="method"), keep_trajectories=True)
    assert hermite.summary["dense_output"] == "second_order_hermite"
    assert method.summary["dense_output"] == "method"
    assert hermite.summary["block_size"] == 64
    assert hermite.states is not None and method.states is not None
    # Same steps, different interpolants: within the Hermite bound (docs/MODELS.md section 6).
    gap = float(np.abs(hermite.states[..., :3] - method.states[..., :3]).max())
    assert 0.0 < gap < 1e-3


def test_scenarios_pickle() -> None:
    a = swarmrs.Scenario.from_toml(short_nominal())
    assert pickle.loads(pickle.dumps(a)) == a


@pytest.mark.parametrize(
    ("old", "new", "key"),
    [
        ("eccentricity = 0.0", "eccentricity = 1.5", "chief.eccentricity"),
        ("sigma_m = 500.0", "sigma_m = -1.0", "swarm.sigma_m"),
        ('law = "j2_energy_matching"', 'law = "eq99"', "guidance.law"),
        ("[swarm]", "[swarmz]", "swarmz"),
        ("atol = 1e-7", 'atol = 1e-7\ndense_output = "cubic"', "integrator.dense_output"),
    ],
)
def test_scenario_errors_are_value_errors_naming_the_key(old: str, new: str, key: str) -> None:
    with pytest.raises(ValueError, match=key.replace(".", r"\.")) as e:
        swarmrs.Scenario.from_toml(short_nominal().replace(old, new))
    assert isinstance(e.value, swarmrs.ScenarioError)
    assert isinstance(e.value, swarmrs.SwarmError)


def test_array_arguments_are_checked_by_name() -> None:
    chief = swarmrs.Scenario.from_toml(short_nominal())
    r = swarmrs.run(chief.replace(output__orbits=0.1, swarm__deputies=5), keep_trajectories=True)
    assert r.chief is not None
    c0 = r.chief[0]
    with pytest.raises(ValueError, match="positions: expected shape"):
        swarmrs.guidance.burn("eq41", c0, np.zeros((4, 2)))
    with pytest.raises(ValueError, match="chief: expected shape"):
        swarmrs.guidance.burn("eq41", c0[:5], np.zeros((4, 3)))
    with pytest.raises(ValueError, match="positions: contains NaN"):
        swarmrs.guidance.burn("eq41", c0, np.full((2, 3), np.nan))
    with pytest.raises(ValueError, match="positions: cannot be read"):
        swarmrs.guidance.burn("eq41", c0, [["a", "b", "c"]])
    with pytest.raises(ValueError, match="law"):
        swarmrs.guidance.burn("eq99", c0, np.zeros((1, 3)))
    with pytest.raises(ValueError, match="states: expected shape"):
        swarmrs.frames.eci_to_hybrid(np.zeros(5))


def test_float32_and_non_contiguous_inputs_are_converted() -> None:
    rng = np.random.default_rng(3)
    s = swarmrs.Scenario.from_toml(short_nominal())
    r = swarmrs.run(s.replace(output__orbits=0.1, swarm__deputies=5), keep_trajectories=True)
    assert r.chief is not None
    c0 = r.chief[0]
    big = rng.normal(0.0, 500.0, size=(40, 3))
    strided = big[::2]
    assert not strided.flags["C_CONTIGUOUS"]
    ref = swarmrs.guidance.j2_energy_matching(c0, np.ascontiguousarray(strided))
    np.testing.assert_array_equal(
        swarmrs.guidance.j2_energy_matching(c0, strided).velocities_m_s, ref.velocities_m_s
    )
    p32 = strided.astype(np.float32)
    ref32 = swarmrs.guidance.j2_energy_matching(c0, p32.astype(np.float64))
    np.testing.assert_array_equal(
        swarmrs.guidance.j2_energy_matching(c0, p32).velocities_m_s, ref32.velocities_m_s
    )
    assert ref.velocities_m_s.dtype == np.float64 and ref.velocities_m_s.flags["C_CONTIGUOUS"]


def test_an_error_deep_in_a_run_arrives_as_a_python_exception() -> None:
    # The femtosat chief at 200 km with drag re-enters part-way: IntegrationError (a
    # RuntimeError) with the results up to the failure.
    s = swarmrs.Scenario.from_toml(
        short_nominal(deputies=20, orbits=200.0)
        .replace('model = "j2"', 'model = "j2_drag"')
        .replace("altitude_km = 500.0", "altitude_km = 200.0")
    )
    with pytest.raises(swarmrs.IntegrationError, match="below the surface") as e:
        swarmrs.run(s)
    assert isinstance(e.value, RuntimeError)
    partial = e.value.partial
    assert isinstance(partial, swarmrs.RunResult)
    assert partial.summary["status"].startswith("failed after")


def test_a_reentry_is_caught_by_its_class() -> None:
    # The same re-entry, told from a step-size underflow by its class, not its text: a
    # ReentryError (an IntegrationError) with the kind, the time and the results so far.
    s = swarmrs.Scenario.from_toml(
        short_nominal(deputies=20, orbits=200.0)
        .replace('model = "j2"', 'model = "j2_drag"')
        .replace("altitude_km = 500.0", "altitude_km = 200.0")
    )
    with pytest.raises(swarmrs.ReentryError) as e:
        swarmrs.run(s)
    err = e.value
    assert isinstance(err, swarmrs.IntegrationError)
    assert not isinstance(err, swarmrs.StepSizeUnderflowError)
    assert err.kind == "below_surface"
    assert err.t_s is not None and 0.0 < err.t_s < 200.0 * s.period_s
    assert err.deputy is None  # the chief re-entered
    assert isinstance(err.partial, swarmrs.RunResult)
    # Input errors carry their kind too.
    with pytest.raises(swarmrs.ScenarioError) as bad:
        swarmrs.Scenario.from_toml(short_nominal().replace("orbits = ", "orbits = -"))
    assert bad.value.kind == "input"
    # Every kind the core names has its class here, a subclass of SwarmError.
    for kind, cls in swarmrs._swarmrs.ERROR_CLASSES:
        assert issubclass(getattr(swarmrs.errors, cls), swarmrs.SwarmError), kind


def test_a_run_that_cannot_fit_in_memory_is_refused_before_it_starts() -> None:
    # Every sample of 10^5 deputies over 1,000 orbits kept in memory: 60,001 x 10^5 x 48 bytes,
    # about 290 GB. Refused at once with the key and the estimate, not by an aborting
    # allocation part-way.
    s = swarmrs.Scenario.from_toml(short_nominal(deputies=100_000, orbits=1000.0))
    with pytest.raises(MemoryError, match=r"output\.samples_per_orbit: .*GB of memory"):
        swarmrs.run(s, keep_trajectories=True)


def test_a_tracking_run_that_cannot_fit_in_memory_is_refused_before_it_starts(
    tmp_path: Path,
) -> None:
    # 10^6 orbits of examples/tracking.toml: the chief of each truth model over the whole run
    # (20 KB an orbit, two models) and the unclosed J2 reference (30 KB an orbit) alone need
    # about 70 GB. Refused at once, naming what makes it large.
    text = (EXAMPLES / "tracking.toml").read_text()
    path = tmp_path / "long.toml"
    long = text.replace("orbits = 20.0", "orbits = 1000000.0", 1)
    path.write_text(long.replace("history = true", "history = false", 1))
    with pytest.raises(MemoryError, match=r"GB of memory"):
        swarmrs.run_tracking(path)


def test_frames_round_trip() -> None:
    rng = np.random.default_rng(1)
    el = np.column_stack(
        [
            rng.uniform(6.7e6, 8e6, 20),
            rng.uniform(0, 0.2, 20),
            rng.uniform(0.1, 3.0, 20),
            rng.uniform(0, 6, 20),
            rng.uniform(0, 6, 20),
            rng.uniform(0, 6, 20),
        ]
    )
    eci = swarmrs.frames.classical_to_eci(el)
    back = swarmrs.frames.eci_to_classical(eci)
    np.testing.assert_allclose(back[:, :3], el[:, :3], rtol=1e-9)
    hyb = swarmrs.frames.eci_to_hybrid(eci)
    np.testing.assert_allclose(swarmrs.frames.hybrid_to_eci(hyb), eci, rtol=1e-9, atol=1e-6)
    deputies = eci[1:] + rng.normal(0, 1.0, (19, 6))
    rel = swarmrs.frames.eci_to_lvlh(eci[0], deputies)
    np.testing.assert_allclose(
        swarmrs.frames.lvlh_to_eci(eci[0], rel), deputies, rtol=1e-12, atol=1e-6
    )


def test_metrics_on_user_arrays_match_brute_force() -> None:
    rng = np.random.default_rng(7)
    nt, n = 6, 150
    p = rng.uniform(-15.0, 15.0, (nt, n, 3))
    t = np.arange(nt, dtype=float)
    c = swarmrs.metrics.collisions(p, t, collision_distance_m=1.0)
    hit = np.zeros(n, dtype=bool)
    for k in range(nt):
        d = np.linalg.norm(p[k, :, None, :] - p[k, None, :, :], axis=-1)
        np.fill_diagonal(d, np.inf)
        hit |= (d <= 1.0).any(axis=1)
        assert c.collision_fraction_sampled[k] == hit.mean()
    y = p[:, :, 1]
    first = np.abs(y[t <= 2.0]).max(axis=0)
    np.testing.assert_array_equal(swarmrs.metrics.drift(p, t, 2.0), np.abs(y).max(axis=0) - first)


def _sweep_spec() -> str:
    text = (EXAMPLES / "inclination.toml").read_text()
    return (
        text.replace("orbits = 500.0", "orbits = 1.0")
        .replace("deputies = 500", "deputies = 15")
        .replace("[0.0, 30.0, 45.0, 60.0, 90.0]", "[0.0, 90.0]")
        .replace("[1, 2, 3, 4, 5]", "[1]")
    )


def test_sweep_runs_every_point_and_executors_agree(tmp_path: Path) -> None:
    spec = _sweep_spec()
    seq = swarmrs.sweep(spec)
    assert list(seq)[:5] == [
        "point",
        "status",
        "chief.inclination_deg",
        "guidance.law",
        "swarm.seed",
    ]
    assert len(seq["drift_rate_m_per_orbit"]) == 4
    assert list(seq["guidance.law"]) == ["energy_concentric_pro", "j2_energy_matching"] * 2
    with ThreadPoolExecutor(2) as ex:
        threaded = swarmrs.sweep(spec, executor=ex)
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as ex:
        processes = swarmrs.sweep(spec, executor=ex)
    for m in swarmrs.SWEEP_METRICS[:-1]:
        np.testing.assert_array_equal(seq[m], threaded[m])
        np.testing.assert_array_equal(seq[m], processes[m])
    path = tmp_path / "s.toml"
    path.write_text(spec)
    np.testing.assert_array_equal(
        swarmrs.sweep(path)["drift_rate_m_per_orbit"], seq["drift_rate_m_per_orbit"]
    )


def test_results_compare_by_identity_and_hash() -> None:
    # Results hold numpy arrays: == is identity (no ambiguous element-wise truth value) and
    # results can be dict keys or set members.
    s = swarmrs.Scenario.from_toml(short_nominal(deputies=5, orbits=0.1))
    a, b = swarmrs.run(s), swarmrs.run(s)
    assert operator.eq(a, a) and a != b
    assert len({a, b}) == 2
    f = swarmrs.run_formation(
        swarmrs.FormationScenario.load(EXAMPLES / "vadali_fig1.toml").replace(output__orbits=0.5)
    )
    assert operator.eq(f, f) and hash(f) == hash(f)


def test_adams_deputy_stepper_reaches_the_summary_and_agrees_with_dop853() -> None:
    base = swarmrs.Scenario.from_toml(short_nominal()).replace(
        output__orbits=2.0, swarm__deputies=20
    )
    adams = swarmrs.run(base, keep_trajectories=True)
    rk = swarmrs.run(base.replace(integrator__deputy_stepper="method"), keep_trajectories=True)
    assert adams.summary["deputy_stepper"] == "adams_pece"
    assert adams.summary["adams_order"] == 10
    assert adams.summary["adams_steps_per_sample"] == 1
    assert rk.summary["deputy_stepper"] == "method"
    assert rk.summary["adams_order"] is None
    assert adams.states is not None and rk.states is not None
    # Both within about 1e-4 m of the truth over 2 orbits (tests/relative_vs_inertial.rs).
    gap = float(np.abs(adams.states[..., :3] - rk.states[..., :3]).max())
    assert 0.0 < gap < 1e-3
    with pytest.raises(swarmrs.ScenarioError, match="integrator.adams_order"):
        swarmrs.run(base.replace(integrator__adams_order=3))


def test_trajectory_every_keeps_every_kth_sample_and_the_last() -> None:
    # 5 orbits x 60 samples and the end (301 samples); every 4th: 0, 4, ..., 300 (76). The
    # metrics use every sample, so they equal the unstrided run's exactly.
    base = swarmrs.Scenario.from_toml(short_nominal(deputies=20))
    full = swarmrs.run(base, keep_trajectories=True)
    strided = swarmrs.run(base.replace(output__trajectory_every=4), keep_trajectories=True)
    assert full.t_s is not None and strided.t_s is not None
    assert full.states is not None and strided.states is not None
    kept = [k for k in range(len(full.t_s)) if k % 4 == 0 or k == len(full.t_s) - 1]
    assert len(full.t_s) == 301 and len(kept) == 76
    np.testing.assert_array_equal(strided.t_s, full.t_s[kept])
    np.testing.assert_array_equal(strided.states, full.states[kept])
    np.testing.assert_array_equal(strided.collision_fraction, full.collision_fraction)
    np.testing.assert_array_equal(strided.mean_drift_curve_m, full.mean_drift_curve_m)
    p = swarmrs.propagate(EXAMPLES / "propagate_nominal.toml")
    q = swarmrs.propagate(
        swarmrs.Scenario.load(EXAMPLES / "propagate_nominal.toml").replace(
            output__trajectory_every=7
        )
    )
    kept = [k for k in range(len(p.t_s)) if k % 7 == 0 or k == len(p.t_s) - 1]
    np.testing.assert_array_equal(q.t_s, p.t_s[kept])
    np.testing.assert_array_equal(q.states, p.states[kept])
    np.testing.assert_array_equal(q.chief, p.chief[kept])


def test_eci_trajectories_equal_the_frames_conversion_of_the_lvlh_ones() -> None:
    # frame="eci" converts each sample in the core with the chief dynamics' frame rate; the
    # public frames functions convert with the J2 model's: the same frame without drag.
    path = EXAMPLES / "propagate_nominal.toml"
    lvlh = swarmrs.propagate(path)
    eci = swarmrs.propagate(path, frame="eci")
    np.testing.assert_array_equal(eci.t_s, lvlh.t_s)
    for k in range(0, len(lvlh.t_s), 37):
        chief = swarmrs.frames.hybrid_to_eci(lvlh.chief[k : k + 1])[0]
        np.testing.assert_allclose(eci.chief[k], chief, rtol=0, atol=1e-6)
        deputies = swarmrs.frames.lvlh_to_eci(chief, lvlh.states[k], model="j2")
        np.testing.assert_allclose(eci.states[k], deputies, rtol=0, atol=1e-6)
    r = swarmrs.run(
        swarmrs.Scenario.from_toml(short_nominal(deputies=5, orbits=0.5)),
        keep_trajectories=True,
        frame="eci",
    )
    assert r.states is not None
    assert np.linalg.norm(r.states[0, 0, :3]) > 6.0e6
    with pytest.raises(swarmrs.ScenarioError, match="frame"):
        swarmrs.propagate(path, frame="gcrf")
