"""Sweeps (issue 12): the table round-trips through pandas, Parquet equals CSV in pyarrow,
pandas and polars, failed points are rows, Python and the CLI write the same table, result
folders refuse reuse and resume, forked process pools do not hang, and a Dask LocalCluster
gives the CLI's table even when a worker is killed mid-sweep."""

from __future__ import annotations

import json
import multiprocessing
import os
import signal
import subprocess
import sys
import textwrap
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import polars as pl
import pyarrow.parquet as pq
import pytest
import swarmrs
from conftest import short_nominal

# A multi-burn sweep with a list value, keys in a non-alphabetical file order, and one point
# that re-enters (chief at 90 km): 4 points of 20 deputies over 3 orbits.
MULTIBURN = textwrap.dedent(
    """
    [chief]
    altitude_km = 500.0
    inclination_deg = 45.0
    true_anomaly_deg = 45.0
    [dynamics]
    model = "j2_drag"
    [output]
    orbits = 3.0
    samples_per_orbit = 20
    [swarm]
    deputies = 20
    seed = 1
    [guidance]
    law = "j2_energy_matching"
    [maneuvers]
    theta_deg = [0.0]
    [sweep]
    "maneuvers.theta_deg" = [[0.0], [0.0, 180.0]]
    "chief.altitude_km" = [500.0, 90.0]
    """
)


# The CSVs' shortest decimals read back as the very same f64 with the round-trip parser, the
# default from pandas 3 (which deprecates the argument).
EXACT: dict[str, Any] = (
    {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}
)


def read_csv(path: Path) -> pd.DataFrame:
    return pd.read_csv(path, **EXACT)


def read_table(out: Path) -> pd.DataFrame:
    return read_csv(out / "sweep.csv")


def cli_sweep(cli: str, tmp: Path, text: str, *extra: str) -> tuple[Path, int]:
    spec = tmp / "sweep.toml"
    spec.write_text(text)
    out = tmp / "cli"
    p = subprocess.run([cli, "sweep", str(spec), "--out", str(out), "-q", *extra], check=False)
    return out, p.returncode


def as_frame(table: dict[str, Any]) -> pd.DataFrame:
    return pd.DataFrame(table)


def same_table(a: pd.DataFrame, b: pd.DataFrame) -> None:
    """Equal tables, wall times aside; NaN equals NaN, None equals NaN for text."""
    a, b = a.drop(columns="wall_time_s"), b.drop(columns="wall_time_s")
    assert list(a.columns) == list(b.columns)
    for c in a.columns:
        x, y = a[c].tolist(), b[c].tolist()
        norm = [
            [None if (v is None or (isinstance(v, float) and np.isnan(v))) else v for v in col]
            for col in (x, y)
        ]
        assert norm[0] == norm[1], c


def test_list_values_round_trip_through_pandas_and_python_matches_the_cli(
    cli: str, tmp_path: Path
) -> None:
    out, code = cli_sweep(cli, tmp_path, MULTIBURN)
    assert code == 5  # the grid ran; some points failed
    df = read_table(out)
    assert list(df.columns[:4]) == ["point", "status", "maneuvers.theta_deg", "chief.altitude_km"]
    assert df["point"].tolist() == [0, 1, 2, 3]
    # The list value is one field, and parses back to the list.
    thetas = [json.loads(v) for v in df["maneuvers.theta_deg"]]
    assert thetas == [[0.0], [0.0], [0.0, 180.0], [0.0, 180.0]]  # the first key slowest
    failed = df[df["chief.altitude_km"] == 90.0]
    assert (failed["status"] == "failed: below_surface").all()
    assert failed["error"].str.contains("below the surface").all()
    ok = df[df["status"] == "completed"]
    assert len(ok) == 2
    # Two burns per orbit: the re-burns double and cost more (not the same delta-V).
    one, two = ok.iloc[0], ok.iloc[1]
    assert two["reburns"] == 2 * one["reburns"] == 120
    assert two["total_delta_v_m_s"] > one["total_delta_v_m_s"] > one["initial_delta_v_m_s"]

    # Python writes the same table (same code): same columns, same numbers.
    py_out = tmp_path / "py"
    seen: list[tuple[int, int, int]] = []
    table = swarmrs.sweep(MULTIBURN, out=py_out, progress=lambda *p: seen.append(p))
    assert seen[-1] == (4, 4, 2) and len(seen) == 4
    same_table(as_frame(table), df)
    same_table(read_table(py_out), df)
    manifest = json.loads((py_out / "manifest.json").read_text())
    assert manifest["command"] == "python.sweep"
    assert manifest["status"] == "completed_with_failures"
    assert (py_out / "input.toml").read_text() == MULTIBURN
    # as_dataframe and the temporary folder
    frame = swarmrs.sweep(MULTIBURN, as_dataframe=True)
    same_table(frame, df)


def test_grid_argument_and_dict_scenarios_give_the_file_sweep(tmp_path: Path) -> None:
    text = short_nominal(deputies=15, orbits=1.0)
    grid = {"chief.inclination_deg": [30.0, 60.0], "swarm.seed": [1, 2], "mode": "zip"}
    a = swarmrs.sweep(text, grid)
    lines = "".join(f'"{k}" = {json.dumps(v)}\n' for k, v in grid.items() if k != "mode")
    b = swarmrs.sweep(text + '[sweep]\nmode = "zip"\n' + lines)
    same_table(as_frame(a), as_frame(b))
    assert a["swarm.seed"].tolist() == [1, 2]
    with pytest.raises(swarmrs.ScenarioError, match="sweep"):
        swarmrs.sweep(text, {"chief.inclination_deg": [30.0], "swarm.seed": [1, 2], "mode": "zip"})


def test_parquet_equals_csv_in_pyarrow_pandas_and_polars(cli: str, tmp_path: Path) -> None:
    csv_out, _ = cli_sweep(cli, tmp_path, MULTIBURN)
    pq_out = tmp_path / "pq"
    spec = tmp_path / "sweep.toml"
    # Exit 5: the 90 km points fail (and are rows of the table).
    assert (
        subprocess.run(
            check=False,
            args=[
                cli,
                "sweep",
                str(spec),
                "--out",
                str(pq_out),
                "-q",
                "--format",
                "parquet",
                "--keep-trajectories",
            ],
        ).returncode
        == 5
    )
    want = read_table(csv_out).drop(columns="wall_time_s")
    for got in (
        pq.read_table(csv_out / "sweep.parquet").to_pandas(),
        pd.read_parquet(csv_out / "sweep.parquet"),
        pl.read_parquet(csv_out / "sweep.parquet").to_pandas(),
    ):
        same_table(got, read_table(csv_out))
        assert got.drop(columns="wall_time_s").shape == want.shape
    # The per-sample series of a point: Parquet (one run) equals CSV (the other run), bit for
    # bit: same seeds, same code.
    csv_point, pq_point = csv_out / "point_0000", pq_out / "point_0000"
    assert not (pq_point / "drift.csv").exists()

    def same_series(parquet: Path, csv: Path) -> None:
        want_s = read_csv(csv)
        for got in (
            pq.read_table(parquet).to_pandas(),
            pd.read_parquet(parquet),
            pl.read_parquet(parquet).to_pandas(),
        ):
            assert list(got.columns) == list(want_s.columns)
            np.testing.assert_array_equal(got.to_numpy(dtype=float), want_s.to_numpy(dtype=float))

    for name in ("collision_fraction", "drift"):
        same_series(pq_point / f"{name}.parquet", csv_point / f"{name}.csv")
    # states with --keep-trajectories: the CSV run did not keep them, so compare with a CSV
    # run of the same point.
    csv_traj = tmp_path / "csvtraj"
    args = [cli, "sweep", str(spec), "--out", str(csv_traj), "-q", "--keep-trajectories"]
    assert subprocess.run(args, check=False).returncode == 5
    for name in ("states", "chief"):
        same_series(pq_point / f"{name}.parquet", csv_traj / "point_0000" / f"{name}.csv")


def test_result_folders_refuse_reuse_and_resume(tmp_path: Path) -> None:
    text = short_nominal(deputies=15, orbits=1.0) + '[sweep]\n"swarm.seed" = [1, 2, 3]\n'
    out = tmp_path / "o"
    first = as_frame(swarmrs.sweep(text, out=out))
    with pytest.raises(swarmrs.ScenarioError, match="--force"):
        swarmrs.sweep(text, out=out)
    kept = (out / "point_0000" / "point.json").read_bytes()
    for p in (out / "point_0002").iterdir():
        p.unlink()
    (out / "point_0002").rmdir()
    seen: list[tuple[int, int, int]] = []
    resumed = as_frame(
        swarmrs.sweep(text, out=out, resume=True, progress=lambda *p: seen.append(p))
    )
    assert seen == [(3, 3, 0)]  # only the missing point ran
    assert (out / "point_0000" / "point.json").read_bytes() == kept
    same_table(resumed, first)
    forced = as_frame(swarmrs.sweep(text, out=out, force=True))
    same_table(forced, first)
    with pytest.raises(ValueError, match="choose one"):
        swarmrs.sweep(text, out=out, force=True, resume=True)


FORKED = textwrap.dedent(
    """
    import multiprocessing, sys
    from concurrent.futures import ProcessPoolExecutor
    import swarmrs
    text = open(sys.argv[1]).read()
    base = text[: text.index("[sweep]")]
    swarmrs.run(swarmrs.Scenario.from_toml(base))  # the parent's thread pool is now running
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("fork")) as ex:
        t = swarmrs.sweep(text, executor=ex)
    print("ok", list(t["status"]))
    """
)


def test_a_forked_process_pool_does_not_hang(tmp_path: Path) -> None:
    spec = tmp_path / "s.toml"
    spec.write_text(short_nominal(deputies=300, orbits=2.0) + '[sweep]\n"swarm.seed" = [1, 2, 3]\n')
    # 300 deputies: several blocks, so the engine runs in parallel. Bounded: a hang fails the
    # test after 60 s instead of stalling CI.
    p = subprocess.run(
        [sys.executable, "-c", FORKED, str(spec)],
        check=False,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "ok ['completed', 'completed', 'completed']"


def test_a_spawned_process_pool_gives_the_same_table(tmp_path: Path) -> None:
    text = short_nominal(deputies=15, orbits=1.0) + '[sweep]\n"swarm.seed" = [1, 2]\n'
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as ex:
        spawned = as_frame(swarmrs.sweep(text, executor=ex))
    same_table(spawned, as_frame(swarmrs.sweep(text)))


# 6 nominal points (500 deputies, 500 orbits: about 0.3-0.5 s each on this machine): long
# enough to kill a worker mid-point.
DASK_SWEEP = short_nominal(deputies=500, orbits=500.0) + textwrap.dedent(
    """
    [sweep]
    "chief.inclination_deg" = [30.0, 60.0, 90.0]
    "swarm.seed" = [1, 2]
    """
)


@pytest.fixture(scope="module")
def dask_client() -> Any:
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )
    client = distributed.Client(cluster)
    yield client
    client.close()
    cluster.close()


def test_dask_local_cluster_gives_the_cli_table(cli: str, tmp_path: Path, dask_client: Any) -> None:
    cli_out, code = cli_sweep(cli, tmp_path, DASK_SWEEP)
    assert code == 0
    out = tmp_path / "dask"
    table = swarmrs.sweep(DASK_SWEEP, out=out, client=dask_client, threads=1)
    same_table(as_frame(table), read_table(cli_out))
    same_table(read_table(out), read_table(cli_out))
    for i in range(6):
        a = json.loads((out / f"point_{i:04}" / "point.json").read_text())
        b = json.loads((cli_out / f"point_{i:04}" / "point.json").read_text())
        a["metrics"].pop("wall_time_s"), b["metrics"].pop("wall_time_s")
        assert a == b
        assert (out / f"point_{i:04}" / "deputies.csv").read_bytes() == (
            cli_out / f"point_{i:04}" / "deputies.csv"
        ).read_bytes()


def test_killing_a_dask_worker_mid_sweep_still_completes_it(
    cli: str, tmp_path: Path, dask_client: Any
) -> None:
    cli_out, _ = cli_sweep(cli, tmp_path, DASK_SWEEP)
    pids = dask_client.run(os.getpid)
    killed: list[int] = []

    def kill_one(done: int, total: int, failed: int) -> None:
        # After the first point is in, kill a worker that is running one.
        if killed:
            return
        busy = [w for w, tasks in dask_client.processing().items() if tasks]
        if busy:
            killed.append(pids[busy[0]])
            os.kill(pids[busy[0]], signal.SIGKILL)

    out = tmp_path / "dask_killed"
    table = swarmrs.sweep(DASK_SWEEP, out=out, client=dask_client, threads=1, progress=kill_one)
    assert killed, "no worker was busy to kill"
    same_table(as_frame(table), read_table(cli_out))
    assert json.loads((out / "manifest.json").read_text())["status"] == "completed"
    # It resumes like the CLI: a point removed is the only one run again, on the cluster.
    kept = (out / "point_0000" / "point.json").read_bytes()
    for p in (out / "point_0004").iterdir():
        p.unlink()
    (out / "point_0004").rmdir()
    seen: list[tuple[int, int, int]] = []
    resumed = swarmrs.sweep(
        DASK_SWEEP,
        out=out,
        client=dask_client,
        threads=1,
        resume=True,
        progress=lambda *p: seen.append(p),
    )
    assert seen == [(6, 6, 0)]
    assert (out / "point_0000" / "point.json").read_bytes() == kept
    same_table(as_frame(resumed), read_table(cli_out))


def test_a_sweep_writes_its_points_trajectories_in_the_frame_asked(tmp_path: Path) -> None:
    # Locally and through an executor (the path Dask takes): states in ECI, as
    # swarm-cli sweep --frame eci writes them, in CSV and in Parquet.
    text = short_nominal(deputies=4, orbits=0.2)
    grid = {"chief.inclination_deg": [40.0, 50.0]}
    eci = ["x_eci_m", "y_eci_m", "z_eci_m", "vx_eci_m_s", "vy_eci_m_s", "vz_eci_m_s"]
    spawn = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(1, mp_context=spawn) as pool:
        for name, executor in [("local", None), ("executor", pool)]:
            out = tmp_path / name
            swarmrs.sweep(
                text, grid, out=out, keep_trajectories=True, frame="eci", executor=executor
            )
            header = (out / "point_0001" / "states.csv").read_text().splitlines()[0]
            assert header == ",".join(["t_s", "deputy", *eci])
    out = tmp_path / "parquet"
    swarmrs.sweep(text, grid, out=out, keep_trajectories=True, frame="eci", format="parquet")
    states = pq.read_table(out / "point_0000" / "states.parquet")
    assert states.column_names[2:] == eci
    r = np.linalg.norm([states[c].to_numpy() for c in eci[:3]], axis=0)
    assert r.min() > 6.0e6, "ECI positions are about the orbit's radius"
