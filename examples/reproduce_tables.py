#!/usr/bin/env python3
"""Regenerate docs/REPRODUCTION.md: Morgan et al.'s Sections III-IV results and Tables 1-3,
our numbers beside the paper's, over several seeds (mean and standard deviation).

    python3 examples/reproduce_tables.py            # every study (about 10 minutes on 2 cores)
    python3 examples/reproduce_tables.py --quick    # 2 seeds, 100 orbits: a smoke test

Runs `swarm-cli sweep` on examples/{methods,altitude,eccentricity,inclination,cf_sampling}.toml
into out/reproduction/ and writes docs/REPRODUCTION.md, followed by the sections the other
reproduction scripts wrote (docs/REPRODUCTION.{drag,tracking,vadali}.md; `--reuse` reassembles
the file in seconds when every sweep folder exists). Only the Python standard library is used.
The binary is target/release/swarm-cli (built if missing) or $SWARM_CLI.
"""

from __future__ import annotations

import argparse
import csv
import statistics
import subprocess
import sys
from pathlib import Path

from _cli import swarm_cli

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "out" / "reproduction"

# Paper values (Morgan et al.): drift rate [m/orbit], collision fraction [%] after 500 orbits.
TABLE1 = {  # altitude [km]: (Eq.17 drift, Eq.17 CF%, Eq.41 drift, Eq.41 CF%)
    300.0: (21.65, 55.4, 0.00851, 1.2),
    500.0: (20.41, 58.0, 0.00755, 1.6),
    800.0: (18.73, 54.2, 0.00636, 1.2),
    1000.0: (17.73, 56.6, 0.00570, 0.8),
}
TABLE2 = {  # eccentricity
    0.0: (20.41, 58.0, 0.00755, 1.6),
    0.001: (20.45, 51.4, 0.00765, 1.2),
    0.01: (20.82, 41.8, 0.03292, 0.8),
}
TABLE3 = {  # inclination [deg]
    0.0: (10.70, 39.0, 0.02010, 0.4),
    30.0: (18.12, 45.4, 0.00954, 0.8),
    45.0: (20.41, 58.0, 0.00755, 1.6),
    60.0: (19.00, 48.2, 0.00478, 0.8),
    90.0: (11.25, 47.8, 0.00581, 0.4),
}
HEADLINE = {  # law: (equation, paper drift m/orbit, paper collisions, paper dV m/s)
    "hcw_period_matching": ("Eq. 5", "18.4", "CF > 0.5 within the first few orbits", "0.9"),
    "energy_period_matching": ("Eq. 13", "similar to Eq. 5", "similar to Eq. 5", "-"),
    "hcw_concentric_pro": (
        "Eq. 14",
        "20.0",
        "nearly collision-free for 60 orbits; about half collide by orbit 200",
        "1.1",
    ),
    "energy_concentric_pro": ("Eq. 17", "20.41 (Table 1)", "58 % (Table 1)", "-"),
    "hcw_concentric_pro_crosstrack": (
        "Eq. 22",
        "15.5",
        "CF < 0.1 for 80 orbits, < 0.5 for 500",
        "1.55",
    ),
    "j2_gradient_concentric_pro": (
        "Eq. 34",
        "2.6",
        "CF < 0.1 for 100 orbits, then up to 0.75",
        "1.55",
    ),
    "j2_energy_matching": ("Eq. 41", "0.00755", "CF < 2 % for 500 orbits", "1.55"),
}


def run_sweep(name: str, quick: bool, reuse: bool = False) -> list[dict[str, str]]:
    src = (ROOT / "examples" / f"{name}.toml").read_text()
    if quick:
        src = src.replace("orbits = 500.0", "orbits = 100.0").replace("[1, 2, 3, 4, 5]", "[1, 2]")
        src = src.replace("[1, 2, 3]", "[1, 2]")
    OUT.mkdir(parents=True, exist_ok=True)
    spec = OUT / f"{name}.toml"
    spec.write_text(src)
    out = OUT / name
    if reuse and (out / "sweep.csv").exists():
        print(f"sweep {name}: reusing {out}", file=sys.stderr, flush=True)
    else:
        print(f"sweep {name} ...", file=sys.stderr, flush=True)
        subprocess.run(
            [swarm_cli(), "sweep", str(spec), "--out", str(out), "--quiet", "--force"], check=True
        )
    with open(out / "sweep.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    for i, row in enumerate(rows):
        row["_dir"] = str(out / f"point_{i:04d}")
    return rows


def cf_at(row: dict[str, str], orbits: list[float]) -> list[float]:
    """The collision fraction of a sweep point at the given orbits (last sample at or before)."""
    with open(Path(row["_dir"]) / "collision_fraction.csv", newline="") as f:
        curve = [(float(r["orbit"]), float(r["collision_fraction"])) for r in csv.DictReader(f)]
    values = []
    for target in orbits:
        last = 0.0
        for orbit, cf in curve:
            if orbit > target + 1e-9:
                break
            last = cf
        values.append(last)
    return values


def stats(values: list[float]) -> str:
    mean = statistics.mean(values)
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    return f"{mean:.4g} ± {sd:.2g}"


def group(
    rows: list[dict[str, str]], keys: list[str]
) -> dict[tuple[str, ...], list[dict[str, str]]]:
    out: dict[tuple[str, ...], list[dict[str, str]]] = {}
    for r in rows:
        out.setdefault(tuple(r[k] for k in keys), []).append(r)
    return out


def col(rows: list[dict[str, str]], key: str, scale: float = 1.0) -> list[float]:
    return [float(r[key]) * scale for r in rows]


def headline(all_rows: list[dict[str, str]]) -> list[str]:
    rows = [r for r in all_rows if r.get("metrics.collision_check", "sampled") == "sampled"]
    continuous = {
        (r["guidance.law"], r["swarm.seed"]): r
        for r in all_rows
        if r.get("metrics.collision_check") == "continuous"
    }
    seeds = len({r["swarm.seed"] for r in rows})
    lines = [
        "## Sections III-IV: every guidance law at the nominal chief",
        "",
        (
            f"500 deputies N(0, 0.5 km), 500 km circular, i = 45 deg, theta0 = 45 deg, 500 orbits, J2, "
            f"60 samples per orbit, X = 1 m; mean ± standard deviation over {seeds} seeds "
            "(`examples/methods.toml`). Drift rate = mean drift (max |y| convention) / orbits; delta-V = "
            "sum of absolute LVLH components (both conventions in every summary.json). CF is the paper's "
            "sampled definition; the last column is the continuous check (every pass closer than X "
            "between samples, see the sampling section below)."
        ),
        "",
        "| law | paper drift [m/orbit] | ours | paper delta-V [m/s] | ours | ours Euclidean | paper collisions | ours CF (sampled) at orbit 5 / 60 / 200 / 500 | ours CF (continuous) at orbit 5 / 60 / 200 / 500 |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    by_law = group(rows, ["guidance.law"])
    for law, (eq, p_drift, p_cf, p_dv) in HEADLINE.items():
        rs = by_law.get((law,))
        if not rs:
            continue
        summaries = [read_summary(r) for r in rs]
        euclid = [s["mean_delta_v_euclidean_m_s"] for s in summaries]
        cfs = [cf_at(r, [5, 60, 200, 500]) for r in rs]
        cf_text = " / ".join(f"{statistics.mean(c[i] for c in cfs):.3f}" for i in range(4))
        cont = [
            continuous[(law, r["swarm.seed"])] for r in rs if (law, r["swarm.seed"]) in continuous
        ]
        ccfs = [cf_at(r, [5, 60, 200, 500]) for r in cont]
        ccf_text = (
            " / ".join(f"{statistics.mean(c[i] for c in ccfs):.3f}" for i in range(4))
            if ccfs
            else "-"
        )
        lines.append(
            f"| {eq} `{law}` | {p_drift} | {stats(col(rs, 'drift_rate_m_per_orbit'))} | {p_dv} | "
            f"{stats([s['mean_delta_v_m_s'] for s in summaries])} | {stats(euclid)} | {p_cf} | {cf_text} | {ccf_text} |"
        )
    return lines


def read_summary(row: dict[str, str]) -> dict[str, float]:
    import json

    with open(Path(row["_dir"]) / "summary.json") as f:
        return json.load(f)


def table(
    title: str,
    rows: list[dict[str, str]],
    key: str,
    paper: dict[float, tuple[float, float, float, float]],
    label: str,
) -> list[str]:
    seeds = len({r["swarm.seed"] for r in rows})
    lines = [
        f"## {title}",
        "",
        f"Mean ± standard deviation over {seeds} seeds; CF in % after 500 orbits (sampled, 60 per orbit).",
        "",
        f"| {label} | Eq. 17 drift paper | ours | Eq. 17 CF % paper | ours | Eq. 41 drift paper | ours | Eq. 41 CF % paper | ours |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    g = group(rows, [key, "guidance.law"])
    for value, (d17, c17, d41, c41) in paper.items():
        match = [k for k in g if abs(float(k[0]) - value) < 1e-12]
        values = {k[1]: g[k] for k in match}
        r17 = values.get("energy_concentric_pro", [])
        r41 = values.get("j2_energy_matching", [])
        if not r17 or not r41:
            continue
        lines.append(
            f"| {value:g} | {d17} | {stats(col(r17, 'drift_rate_m_per_orbit'))} | {c17} | "
            f"{stats(col(r17, 'collision_fraction_final', 100))} | {d41} | "
            f"{stats(col(r41, 'drift_rate_m_per_orbit'))} | {c41} | {stats(col(r41, 'collision_fraction_final', 100))} |"
        )
    return lines


def sampling(rows: list[dict[str, str]]) -> list[str]:
    lines = [
        "## Why the paper's collision fractions are higher: sampling",
        "",
        (
            "The paper counts a collision when two deputies are within X = 1 m *at an output sample* "
            "(60 per orbit). Deputies on PROs of a few hundred metres move tens of metres between samples, "
            "so most close passes fall between samples. The continuous check finds every pass on the "
            "interpolated motion (cubic Hermite through the sampled positions and velocities, accurate to "
            "about 3e-4 m here). Eq. 17 swarm at the nominal chief, 500 orbits (`examples/cf_sampling.toml`):"
        ),
        "",
        "| samples per orbit | check | CF after 500 orbits (mean ± sd over seeds) | closest approach [m] |",
        "|---|---|---|---|",
    ]
    g = group(rows, ["output.samples_per_orbit", "metrics.collision_check"])
    for k in sorted(g, key=lambda k: (k[1], int(k[0]))):
        rs = g[k]
        lines.append(
            f"| {k[0]} | {k[1]} | {stats(col(rs, 'collision_fraction_final'))} | {stats(col(rs, 'min_pair_distance_m'))} |"
        )
    return lines


# The other papers' sections, each written by its own script, appended in this order.
SECTIONS = [
    ("REPRODUCTION.drag.md", "python3 examples/reproduce_drag.py"),
    ("REPRODUCTION.tracking.md", "swarm-cli track examples/tracking.toml (docs/TRACKING.md)"),
    ("REPRODUCTION.vadali.md", "python3 examples/vadali_reproduce.py"),
    ("REPRODUCTION.nrlmsise00.md", "python3 examples/fig9_nrlmsise00.py"),
]


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--quick", action="store_true", help="2 seeds and 100 orbits (smoke test)")
    parser.add_argument("--output", default=str(ROOT / "docs" / "REPRODUCTION.md"))
    parser.add_argument(
        "--reuse", action="store_true", help="reuse sweep folders already in out/reproduction"
    )
    args = parser.parse_args()
    methods = run_sweep("methods", args.quick, args.reuse)
    altitude = run_sweep("altitude", args.quick, args.reuse)
    eccentricity = run_sweep("eccentricity", args.quick, args.reuse)
    inclination = run_sweep("inclination", args.quick, args.reuse)
    cf = run_sweep("cf_sampling", args.quick, args.reuse)
    header = (ROOT / "docs" / "REPRODUCTION.intro.md").read_text().rstrip().split("\n")
    lines = header + [""]
    lines += headline(methods) + [""]
    lines += table("Table 1: altitude", altitude, "chief.altitude_km", TABLE1, "altitude [km]") + [
        ""
    ]
    lines += table("Table 2: eccentricity", eccentricity, "chief.eccentricity", TABLE2, "e") + [""]
    lines += table(
        "Table 3: inclination", inclination, "chief.inclination_deg", TABLE3, "i [deg]"
    ) + [""]
    lines += sampling(cf) + [""]
    tail = ROOT / "docs" / "REPRODUCTION.discussion.md"
    if tail.exists():
        lines += tail.read_text().rstrip().split("\n") + [""]
    for name, how in SECTIONS:
        part = ROOT / "docs" / name
        if part.exists():
            lines += part.read_text().rstrip().split("\n") + [""]
        else:
            lines += [f"(docs/{name} is missing: regenerate it with `{how}`.)", ""]
    if args.quick:
        lines.insert(0, "> QUICK RUN (2 seeds, 100 orbits): not the published comparison.\n")
    Path(args.output).write_text("\n".join(lines))
    print(f"wrote {args.output}", file=sys.stderr)


if __name__ == "__main__":
    main()
