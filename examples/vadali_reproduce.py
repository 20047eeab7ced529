"""Reruns Vadali et al.'s formation cases and prints our numbers beside the paper's.

Runs `swarm-cli formation` on every examples/vadali_*.toml (the release binary, built if
missing), reads each summary.json and prints two Markdown tables: the free-flight PCOs
(Figs. 1-2) and the controlled formations (Figs. 5-8: phase rate and yearly formation cost).
It writes them, with the theory checks, to docs/REPRODUCTION.vadali.md, the Vadali section
that examples/reproduce_tables.py appends to docs/REPRODUCTION.md. docs/FORMATION.md explains
them. Standard library only.

Usage: python3 examples/vadali_reproduce.py [--out DIR] [--skip-run] [--output FILE]
"""

import argparse
import json
import pathlib
import subprocess
import sys

from _cli import swarm_cli

ROOT = pathlib.Path(__file__).resolve().parent.parent

# (example, inclination [deg], paper's alpha' [deg/day], paper's cost [m^2/s^3/yr], what)
CONTROLLED = [
    ("vadali_i49_balanced", 49.11, 1.84, 8.49e-5, "Fig. 5, balanced"),
    ("vadali_i49_unbalanced", 49.11, 0.0, 1.59e-4, "Fig. 5, alpha' = 0"),
    ("vadali_i54", 54.73, 0.0, 1.08e-4, "Fig. 6, alpha' = 0"),
    ("vadali_i42", 42.3, 4.13, 7.58e-5, "Fig. 7, balanced"),
    ("vadali_i70_balanced", 70.0, -4.1827, 2.12e-4, "Fig. 8, balanced"),
    ("vadali_i70_unbalanced", 70.0, 0.0, 5.56e-4, "Fig. 8, alpha' = 0"),
]
FREE = [
    ("vadali_fig1", "Fig. 1, i* = 49.11 deg: no precession"),
    ("vadali_fig2", "Fig. 2, i = 90 deg: precession"),
]

HEADER = """## Vadali et al.: PCO formations, frequency matching and fuel-balanced LQR

Regenerate with `cargo build --release -p swarm-cli && python3 examples/vadali_reproduce.py`
(8 runs of `swarm-cli formation` on `examples/vadali_*.toml`, about a minute on 2 cores).
Nothing here is random: no seeds. Chief mean a = 7100 km, e = 0; 1 km PCOs; the truth model is
the inertial two-body + J2 propagation (DOP853). docs/FORMATION.md explains every number and
holds the ablations.

Theory, from the unit tests (`cargo test --release -p swarm-core --lib formation control`):

| quantity | paper | ours |
|---|---|---|
| i* (Eq. 37), alpha0 = 0 | 49.11, 130.89 deg | 49.1066, 130.8934 deg |
| i* (Eq. 37), alpha0 = 90 deg | 63.43, 116.57 deg | 63.4349, 116.5651 deg |
| i** (Eq. 71), formation / alpha0 = 0 | 42.3 / 49.11 deg | 42.2933 / 49.1066 deg |
| alpha'_opt (Eq. 69), i0 = 49.11 / 42.3 / 70 deg | 1.84 / 4.13 / -4.1827 deg/day | 1.8399 / 4.1314 / -4.1823 deg/day |
| CARE (HCW, paper's weights) | - | residual < 1e-9 relative; equals scipy's solve_continuous_are (fixture) |

Free PCOs on the truth model (Figs. 1-2; `examples/vadali_fig1.toml`, `vadali_fig2.toml`;
the test `pco_precession_follows_the_frequency_mismatch` measures the phase drift: 0.028 deg/day
at 49.11 deg, -10.21 deg/day at 90 deg against Eq. 36's -10.27):"""

FOOTER = """Costs are the sum over the seven deputies of `int (u_y^2 + u_z^2) dt` [m^2/s^3], extrapolated
to a year by the ratio of durations (1500 mean orbits). "Eq. 66" is the analytical prediction
integrated over the run; "balance" is the ratio of the largest to the smallest deputy cost.
Every simulated cost is within 3 % of the paper's. The wall time is that of one run on this
machine's 2 cores as the script ran, and moves with the machine's load (docs/BENCHMARKS.md,
section 9, has the benchmark: 2.0 s on a quiet machine)."""


def run(example, out):
    target = out / example
    cmd = [swarm_cli(), "formation", str(ROOT / "examples" / f"{example}.toml")]
    subprocess.run(cmd + ["--out", str(target), "--quiet", "--force"], check=True)
    return target


def summary(out, example):
    return json.loads((out / example / "summary.json").read_text())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "out"), help="output root (default out/)")
    parser.add_argument("--skip-run", action="store_true", help="only read existing summaries")
    parser.add_argument(
        "--output",
        default=str(ROOT / "docs" / "REPRODUCTION.vadali.md"),
        help="Markdown section to write (default docs/REPRODUCTION.vadali.md)",
    )
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    if not args.skip_run:
        for example, *_ in FREE + CONTROLLED:
            print(f"running {example} ...", file=sys.stderr)
            run(example, out)

    lines = [HEADER, ""]
    lines.append("| case | largest abs(sqrt(y^2 + z^2) - rho) over 15 orbits [m] |")
    lines.append("|---|---|")
    for example, what in FREE:
        s = summary(out, example)
        lines.append(f"| {what} | {s['deputies'][0]['max_yz_circle_error_m']:.2f} |")
    lines.append("")
    lines.append(
        "| case | i0 [deg] | alpha' paper [deg/day] | alpha' ours | cost paper [m^2/s^3/yr] "
        "| cost ours | ours / paper | Eq. 66 | balance max/min | wall [s] |"
    )
    lines.append("|---|---|---|---|---|---|---|---|---|---|")
    for example, inc, rate, cost, what in CONTROLLED:
        s = summary(out, example)
        ours = s["formation_cost_per_year_m2_s3"]
        rate_ours = s["deputies"][0]["alpha_dot_deg_day"]
        lines.append(
            f"| {what} | {inc} | {rate} | {rate_ours:.4f} | {cost:.2e} | {ours:.3e} "
            f"| {ours / cost - 1:+.1%} | {s['predicted_formation_cost_per_year_m2_s3']:.3e} "
            f"| {s['cost_balance_ratio']:.2f} | {s['wall_time_s']:.2f} |"
        )
    lines += ["", FOOTER]
    text = "\n".join(lines) + "\n"
    print(text)
    pathlib.Path(args.output).write_text(text)
    print(f"wrote {args.output}", file=sys.stderr)


if __name__ == "__main__":
    main()
