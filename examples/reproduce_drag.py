#!/usr/bin/env python3
"""Regenerate docs/REPRODUCTION.drag.md: Morgan et al., Section V (Figs. 9 and 11) over several
seeds, the cost of the re-burns with and without drag, ablations of the drag model, and a
heterogeneous swarm.

    python3 examples/reproduce_drag.py            # 5 seeds, 500 orbits (about 3 minutes on 2 cores)
    python3 examples/reproduce_drag.py --quick    # 2 seeds, 100 orbits: a smoke test
    python3 examples/reproduce_drag.py --reuse    # reuse finished runs in out/section5

Runs `swarm-cli run` on variants of examples/{drag,multiburn,heterogeneous}.toml into
out/section5/, writes docs/REPRODUCTION.drag.md (the tables, then the hand-written discussion of
docs/REPRODUCTION.drag.discussion.md), and, if matplotlib is installed, Fig. 9- and Fig. 11-like
plots into out/section5/. The binary is target/release/swarm-cli (built if missing) or
$SWARM_CLI.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import statistics
import subprocess
import sys
from pathlib import Path

from _cli import swarm_cli

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "out" / "section5"
CHECKPOINTS = [100.0, 150.0, 200.0, 300.0, 500.0]


def variant(example: str, orbits: float, seed: int, replace: dict[str, str]) -> str:
    text = (ROOT / "examples" / f"{example}.toml").read_text()
    text = text.replace("orbits = 500.0", f"orbits = {orbits}").replace(
        "seed = 1\n", f"seed = {seed}\n"
    )
    for old, new in replace.items():
        if old not in text:
            raise SystemExit(f"{example}.toml has no '{old}' to replace")
        text = text.replace(old, new)
    return text


def run(name: str, text: str, reuse: bool) -> Path:
    """Runs one scenario into out/section5/NAME (reused if finished and --reuse)."""
    out = OUT / name
    if reuse and (out / "summary.json").exists():
        return out
    OUT.mkdir(parents=True, exist_ok=True)
    spec = OUT / f"{name}.toml"
    spec.write_text(text)
    print(f"run {name} ...", file=sys.stderr, flush=True)
    subprocess.run(
        [swarm_cli(), "run", str(spec), "--out", str(out), "--quiet", "--force"], check=True
    )
    return out


def summary(out: Path) -> dict:
    return json.loads((out / "summary.json").read_text())


def cf_curve(out: Path) -> tuple[list[float], list[float], list[float]]:
    """(orbit, CF continuous, CF sampled) after each sample."""
    with open(out / "collision_fraction.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    orbit = [float(r["orbit"]) for r in rows]
    cont = [float(r["collision_fraction"]) for r in rows]
    sampled = [float(r.get("collision_fraction_sampled", r["collision_fraction"])) for r in rows]
    return orbit, cont, sampled


def at(orbit: list[float], values: list[float], target: float) -> float:
    last = 0.0
    for o, v in zip(orbit, values):
        if o > target + 1e-9:
            break
        last = v
    return last


def first_positive(orbit: list[float], values: list[float], level: float = 0.0) -> float | None:
    """The first sample orbit at which `values` exceeds `level`."""
    for o, v in zip(orbit, values):
        if v > level:
            return o
    return None


# The bulk onset: the orbit at which the continuous CF first exceeds this fraction.
BULK = 0.05


def burns_after_first(out: Path) -> tuple[float, int]:
    """Mean |dx'| + |dy'| + |dz'| of the re-burns after the first one, and their count."""
    with open(out / "burns.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return float("nan"), 0
    first = float(rows[0]["t_s"])
    later = [
        abs(float(r["dvx_m_s"])) + abs(float(r["dvy_m_s"])) + abs(float(r["dvz_m_s"]))
        for r in rows
        if float(r["t_s"]) > first
    ]
    return (sum(later) / len(later) if later else float("nan")), len(later)


def ms(values: list[float], digits: int = 3) -> str:
    vals = [v for v in values if not math.isnan(v)]
    if not vals:
        return "-"
    if len(vals) == 1:
        return f"{vals[0]:.{digits}g}"
    return f"{statistics.mean(vals):.{digits}g} ± {statistics.stdev(vals):.2g}"


def orbit_text(v: float | None) -> str:
    return "none" if v is None else f"{v:.0f}"


def seed_table(title: str, runs: dict[int, Path], paper: str) -> list[str]:
    lines = [
        f"### {title}",
        "",
        f"Paper: {paper}",
        "",
        "| seed | first collision, sampled [orbit] | first collision, continuous [orbit] | "
        f"continuous CF > {BULK:.0%} [orbit] | "
        + " | ".join(f"CF sampled / continuous at {c:.0f}" for c in CHECKPOINTS)
        + " | drift rate [m/orbit] | closest approach [m] |",
        "|---" * (6 + len(CHECKPOINTS)) + "|",
    ]
    for seed, out in runs.items():
        s = summary(out)
        orbit, cont, sampled = cf_curve(out)
        cells = [
            f"{at(orbit, sampled, c):.3f} / {at(orbit, cont, c):.3f}"
            for c in CHECKPOINTS
            if c <= s["orbits"] + 1e-9
        ]
        cells += ["-"] * (len(CHECKPOINTS) - len(cells))
        lines.append(
            f"| {seed} | {orbit_text(first_positive(orbit, sampled))} | "
            f"{orbit_text(first_positive(orbit, cont))} | "
            f"{orbit_text(first_positive(orbit, cont, BULK))} | "
            + " | ".join(cells)
            + f" | {s['drift_rate_m_per_orbit']:.4g} | {s['min_pair_distance_m']:.3f} |"
        )
    return lines


def delta_v_table(groups: dict[str, dict[int, Path]]) -> list[str]:
    lines = [
        (
            "| run | initial burn [m/s] (paper 1.55) | re-burns per deputy | mean re-burn [m/s] | "
            "mean re-burn after the first [m/s] | re-burns per deputy, total [m/s] | "
            "mission total per deputy [m/s] |"
        ),
        "|---|---|---|---|---|---|---|",
    ]
    for name, runs in groups.items():
        ss = [summary(o) for o in runs.values()]
        m = [s.get("maneuvers") or {} for s in ss]
        after = [burns_after_first(o)[0] for o in runs.values() if (o / "burns.csv").exists()]
        lines.append(
            f"| {name} | {ms([s['mean_delta_v_sum_abs_m_s'] for s in ss], 4)} | "
            f"{ms([x.get('burns_per_deputy_mean', 0.0) for x in m])} | "
            f"{ms([x.get('delta_v_per_burn_mean_m_s', float('nan')) for x in m])} | "
            f"{ms(after)} | "
            f"{ms([x.get('reburn_delta_v_per_deputy_mean_m_s', 0.0) for x in m])} | "
            f"{ms([x.get('total_delta_v_per_deputy_mean_m_s', s['mean_delta_v_m_s']) for x, s in zip(m, ss)], 4)} |"
        )
    return lines


def ablation_table(rows: list[tuple[str, Path]]) -> list[str]:
    lines = [
        (
            "| variant (seed 1) | first collision, sampled | first collision, continuous | "
            "CF sampled / continuous at 500 | drift rate [m/orbit] | mean re-burn [m/s] |"
        ),
        "|---|---|---|---|---|---|",
    ]
    for label, out in rows:
        s = summary(out)
        orbit, cont, sampled = cf_curve(out)
        m = s.get("maneuvers") or {}
        lines.append(
            f"| {label} | {orbit_text(first_positive(orbit, sampled))} | "
            f"{orbit_text(first_positive(orbit, cont))} | "
            f"{sampled[-1]:.3f} / {cont[-1]:.3f} | {s['drift_rate_m_per_orbit']:.4g} | "
            f"{m.get('delta_v_per_burn_mean_m_s', float('nan')):.3g} |"
        )
    return lines


def plot(name: str, runs: dict[int, Path], title: str) -> None:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    for seed, out in runs.items():
        with open(out / "drift.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        a.plot([float(r["orbit"]) for r in rows], [float(r["mean_drift_m"]) for r in rows], lw=1)
        orbit, cont, sampled = cf_curve(out)
        (line,) = b.plot(orbit, cont, lw=1, label=f"seed {seed}, continuous")
        b.plot(orbit, sampled, lw=1, ls="--", color=line.get_color(), label=f"seed {seed}, sampled")
    a.set(xlabel="orbit", ylabel="mean drift [m]", title="(a) drift")
    b.set(xlabel="orbit", ylabel="collision fraction", title="(b) collision fraction")
    b.legend(fontsize=6, ncol=2)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(OUT / f"{name}.png", dpi=120)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--quick", action="store_true", help="2 seeds and 100 orbits (smoke test)")
    parser.add_argument("--reuse", action="store_true", help="reuse finished runs in out/section5")
    parser.add_argument("--output", default=str(ROOT / "docs" / "REPRODUCTION.drag.md"))
    args = parser.parse_args()
    orbits = 100.0 if args.quick else 500.0
    seeds = [1, 2] if args.quick else [1, 2, 3, 4, 5]
    tag = "quick_" if args.quick else ""

    def group(example: str, label: str, replace: dict[str, str]) -> dict[int, Path]:
        return {
            s: run(f"{tag}{label}_seed{s}", variant(example, orbits, s, replace), args.reuse)
            for s in seeds
        }

    drag = group("drag", "drag", {})
    multi = group("multiburn", "multiburn", {})
    multi_j2 = group("multiburn", "multiburn_j2", {'model = "j2_drag"': 'model = "j2"'})
    hetero = group("heterogeneous", "heterogeneous", {})

    def one(example: str, label: str, replace: dict[str, str]) -> Path:
        return run(f"{tag}{label}", variant(example, orbits, 1, replace), args.reuse)

    ablations = [
        ("drag only: as examples/drag.toml", drag[1]),
        (
            'drag only: sharp table (`atmosphere = "exponential"`)',
            one(
                "drag",
                "drag_sharp",
                {'atmosphere = "exponential_smooth"': 'atmosphere = "exponential"'},
            ),
        ),
        ("drag only: C_d = 1.0", one("drag", "drag_cd1", {"cd = 2.2 ": "cd = 1.0 "})),
        (
            "drag only: the paper's Eq. 70 deputy velocity",
            one(
                "drag",
                "drag_eq70",
                {
                    'atmosphere = "exponential_smooth"\n': 'atmosphere = "exponential_smooth"\ndeputy_velocity = "paper_eq70"\n'
                },
            ),
        ),
        ("multi-burn: as examples/multiburn.toml", multi[1]),
        (
            "multi-burn: sharp table",
            one(
                "multiburn",
                "multiburn_sharp",
                {'atmosphere = "exponential_smooth"': 'atmosphere = "exponential"'},
            ),
        ),
        ("multi-burn: C_d = 1.0", one("multiburn", "multiburn_cd1", {"cd = 2.2 ": "cd = 1.0 "})),
        (
            "multi-burn: twice per orbit (theta = 0 and 180 deg)",
            one(
                "multiburn", "multiburn_twice", {"theta_deg = [0.0] ": "theta_deg = [0.0, 180.0] "}
            ),
        ),
        (
            "multi-burn: 120 samples per orbit",
            one(
                "multiburn",
                "multiburn_spo120",
                {"samples_per_orbit = 60": "samples_per_orbit = 120"},
            ),
        ),
    ]

    lines = [
        "## Section V: drag, multi-burn guidance, heterogeneous swarms",
        "",
        (
            f"Regenerate with `python3 examples/reproduce_drag.py` ({len(seeds)} seeds, {orbits:.0f} "
            "orbits; runs in `out/section5/`, plots `out/section5/fig9.png`, `fig11.png`). "
            "Every run: the nominal chief (500 km, e = 0, i = 45 deg, theta0 = 45 deg), 500 deputies "
            "N(0, 0.5 km) with the seeds shown (ChaCha20), Eq. 41 at t = 0, J2 + drag "
            '(`model = "j2_drag"`), the paper\'s femtosats (A = 0.01 m^2, m = 0.1 kg) with C_d = 2.2 '
            "(assumed: the paper does not state it), the smoothed Vallado atmosphere, the chief at the "
            "deputies' mean 1/2 C_d A/m, DOP853 rtol 1e-10 / atol 1e-7 (chief 1e-13), 60 samples per "
            "orbit, X = 1 m, CF both at the samples (the paper's definition) and between them "
            "(continuous check)."
        ),
        "",
    ]
    lines += seed_table(
        "Fig. 9: the energy-matched swarm under J2 + drag, one burn (`examples/drag.toml`)",
        drag,
        "collisions from about orbit 150 (Fig. 9).",
    ) + [""]
    lines += seed_table(
        "Fig. 11: multi-burn guidance, Eq. 41 re-applied once per orbit at theta = 0 (`examples/multiburn.toml`)",
        multi,
        "collision-free for 500 orbits (Fig. 11).",
    ) + [""]
    lines += seed_table(
        'Multi-burn without drag (`model = "j2"`): what the re-burns cost when there is no drag to fight',
        multi_j2,
        "no figure (the acceptance test of issue 4).",
    ) + [""]
    lines += seed_table(
        "Heterogeneous swarm with multi-burn (`examples/heterogeneous.toml`: C_d, A, m drawn with "
        "sigma 0.1, 5e-4 m^2, 5e-3 kg)",
        hetero,
        "not studied (the paper's swarm is homogeneous).",
    ) + [""]
    lines += [
        "### Delta-V",
        "",
        (
            "Mean over seeds ± standard deviation; |dx'| + |dy'| + |dz'| per burn (the paper's "
            "convention). The first re-burn moves each deputy from the geometry of the burn at "
            "theta0 = 45 deg to that of theta = 0; the column after it is the steady cost."
        ),
        "",
    ]
    lines += delta_v_table(
        {
            "J2 + drag, one burn (Fig. 9)": drag,
            "J2 + drag, multi-burn (Fig. 11)": multi,
            "J2 only, multi-burn": multi_j2,
            "heterogeneous, multi-burn": hetero,
        }
    ) + [""]
    lines += ["### Ablations", ""] + ablation_table(ablations) + [""]
    tail = ROOT / "docs" / "REPRODUCTION.drag.discussion.md"
    if tail.exists():
        lines += tail.read_text().rstrip().split("\n") + [""]
    if args.quick:
        lines.insert(
            0,
            f"> QUICK RUN ({len(seeds)} seeds, {orbits:.0f} orbits): not the published comparison.\n",
        )
    Path(args.output).write_text("\n".join(lines))
    plot(f"{tag}fig9", drag, "J2 + drag, Eq. 41 once (cf. Morgan et al. Fig. 9)")
    plot(f"{tag}fig11", multi, "J2 + drag, Eq. 41 once per orbit at theta = 0 (cf. Fig. 11)")
    print(f"wrote {args.output}", file=sys.stderr)


if __name__ == "__main__":
    main()
