"""Reruns Vadali et al.'s formation cases and prints our numbers beside the paper's.

Runs `swarm-cli formation` on every examples/vadali_*.toml (the release binary, built if
missing), reads each summary.json and prints two Markdown tables: the free-flight PCOs
(Figs. 1-2) and the controlled formations (Figs. 5-8: phase rate and yearly formation cost).
docs/FORMATION.md holds the tables this script printed. Standard library only.

Usage: python3 examples/vadali_reproduce.py [--out DIR] [--skip-run]
"""

import argparse
import json
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
BINARY = ROOT / "target" / "release" / "swarm-cli"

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


def run(example, out):
    target = out / example
    cmd = [str(BINARY), "formation", str(ROOT / "examples" / f"{example}.toml")]
    subprocess.run(cmd + ["--out", str(target), "--quiet"], check=True)
    return target


def summary(out, example):
    return json.loads((out / example / "summary.json").read_text())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "out"), help="output root (default out/)")
    parser.add_argument("--skip-run", action="store_true", help="only read existing summaries")
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    if not args.skip_run:
        if not BINARY.exists():
            subprocess.run(["cargo", "build", "--release", "-p", "swarm-cli"], cwd=ROOT, check=True)
        for example, *_ in FREE + CONTROLLED:
            print(f"running {example} ...", file=sys.stderr)
            run(example, out)

    print("| case | largest abs(sqrt(y^2 + z^2) - rho) over 15 orbits [m] |")
    print("|---|---|")
    for example, what in FREE:
        s = summary(out, example)
        print(f"| {what} | {s['deputies'][0]['max_yz_circle_error_m']:.2f} |")
    print()
    print(
        "| case | i0 [deg] | alpha' paper [deg/day] | alpha' ours | cost paper [m^2/s^3/yr] "
        "| cost ours | ours / paper | Eq. 66 | balance max/min | wall [s] |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for example, inc, rate, cost, what in CONTROLLED:
        s = summary(out, example)
        ours = s["formation_cost_per_year_m2_s3"]
        rate_ours = s["deputies"][0]["alpha_dot_deg_day"]
        print(
            f"| {what} | {inc} | {rate} | {rate_ours:.4f} | {cost:.2e} | {ours:.3e} "
            f"| {ours / cost - 1:+.1%} | {s['predicted_formation_cost_per_year_m2_s3']:.3e} "
            f"| {s['cost_balance_ratio']:.2f} | {s['wall_time_s']:.2f} |"
        )


if __name__ == "__main__":
    main()
