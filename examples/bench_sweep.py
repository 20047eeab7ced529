#!/usr/bin/env python3
"""Benchmark of a 24-point sweep of 100-orbit nominal runs (docs/BENCHMARKS.md, section 12):
``swarm-cli sweep --jobs 1`` against ``--jobs 2``, Python's local ``sweep(jobs=2)``, and a Dask
``LocalCluster`` with two single-threaded worker processes (``client=``), on this machine.

    python3 examples/bench_sweep.py [--repeat 5] [--points 24] [--orbits 100]

Prints, per way, the best wall time of ``--repeat`` rounds (the ways taken in turn, so that a
slow spell of the machine falls on all of them), the sum of the points' own run times
(sweep.csv's wall_time_s) and the overhead per point: (wall time x jobs - the points' run
times) / points, the time a point costs beyond its run (planning, writing, committing,
scheduling, and the contention of two jobs on two cores). The cluster's start-up is not
timed. Needs swarm-cli built (target/release, or $SWARM_CLI), swarmrs installed, and dask.
"""

from __future__ import annotations

import argparse
import csv
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from _cli import swarm_cli

ROOT = Path(__file__).resolve().parents[1]


def spec(points: int, orbits: float) -> str:
    text = (ROOT / "examples" / "nominal.toml").read_text()
    text = text.replace("orbits = 500.0", f"orbits = {orbits}")
    seeds = ", ".join(str(s) for s in range(1, points + 1))
    return text + f'\n[sweep]\n"swarm.seed" = [{seeds}]\n'


def point_seconds(out: Path) -> float:
    with open(out / "sweep.csv", newline="") as f:
        return sum(float(r["wall_time_s"]) for r in csv.DictReader(f))


def timed(work: Callable[[Path], None], out: Path) -> tuple[float, float]:
    """The wall time of one run into a fresh folder, and its points' run times."""
    shutil.rmtree(out, ignore_errors=True)
    start = time.perf_counter()
    work(out)
    return time.perf_counter() - start, point_seconds(out)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--points", type=int, default=24)
    parser.add_argument("--orbits", type=float, default=100.0)
    args = parser.parse_args()

    import swarmrs
    from distributed import Client, LocalCluster

    with tempfile.TemporaryDirectory(prefix="swarmrs-bench-sweep-") as tmp:
        scratch = Path(tmp)
        text = spec(args.points, args.orbits)
        path = scratch / "sweep.toml"
        path.write_text(text)
        cli = swarm_cli()

        def cli_jobs(jobs: int) -> Callable[[Path], None]:
            def work(out: Path) -> None:
                cmd = [cli, "sweep", str(path), "--out", str(out), "-q", "--jobs", str(jobs)]
                subprocess.run(cmd, check=True)

            return work

        cluster = LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        )
        client = Client(cluster)
        ways: list[tuple[str, int, Callable[[Path], None]]] = [
            ("swarm-cli sweep --jobs 1", 1, cli_jobs(1)),
            ("swarm-cli sweep --jobs 2", 2, cli_jobs(2)),
            ("swarmrs.sweep(jobs=2)", 2, lambda out: swarmrs.sweep(text, out=out, jobs=2)),
            (
                "swarmrs.sweep(client=LocalCluster(2 workers), threads=1)",
                2,
                lambda out: swarmrs.sweep(text, out=out, client=client, threads=1),
            ),
        ]
        try:
            # Warm the workers (import swarmrs) before timing.
            swarmrs.sweep(spec(2, 1.0), client=client, threads=1)
            # Round-robin over the ways, so that a slow spell of the machine falls on all.
            times: list[list[tuple[float, float]]] = [[] for _ in ways]
            for _ in range(args.repeat):
                for k, (_, _, work) in enumerate(ways):
                    times[k].append(timed(work, scratch / f"way{k}"))
        finally:
            client.close()
            cluster.close()
        rows = [(name, jobs, *min(t)) for (name, jobs, _), t in zip(ways, times)]

    print(
        f"{args.points} points, nominal scenario at {args.orbits:g} orbits, best of {args.repeat}"
    )
    print("| way | wall time [s] | points' run time [s] | overhead per point [ms] |")
    print("|---|---|---|---|")
    for name, jobs, wall, runs in rows:
        overhead_ms = 1e3 * (wall * jobs - runs) / args.points
        print(f"| `{name}` | {wall:.3f} | {runs:.3f} | {overhead_ms:.1f} |")
    cli2 = rows[1][2]
    dask = rows[3][2]
    print(f"Dask / CLI --jobs 2: {dask / cli2:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
