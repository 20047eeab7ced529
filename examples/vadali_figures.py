"""Regenerate Vadali et al.'s figures from the example formation scenarios, through swarmrs.

    python3 examples/vadali_figures.py            # the paper's lengths (1500 orbits per run)
    python3 examples/vadali_figures.py --quick    # 40 controlled orbits: a smoke test
    python3 examples/vadali_figures.py --orbits 300 --out out/vadali

Writes PNGs into out/vadali/ (or --out):

- fig01_02_pco_yz.png: Figs. 1-2, the y-z projection of a free 1 km PCO (alpha(0) = 0) over
  15 orbits at the critical inclination i* = 49.11 deg (a circle) and at i = 90 deg (precesses),
  examples/vadali_fig1.toml and vadali_fig2.toml;
- fig05_cost_i49.png, fig06_cost_i54.png, fig07_cost_i42.png, fig08_cost_i70.png: Figs. 5-8,
  each deputy's cumulative cost int |u|^2 dt against orbits, scaled to a year over the run's
  length (the paper's extrapolation), fuel-balanced phase rate against alpha' = 0 where the
  paper compares them (examples/vadali_i*.toml);
- fig09_10_controls_i70.png: Figs. 9-10, total and feed-forward along-track and cross-track
  control of the deputy with alpha(0) = 0 at i0 = 70 deg (balanced), the first 15 orbits;
- fig11_control_difference_i70.png: Fig. 11, total minus feed-forward control of that deputy.

The free-flight figures always fly the paper's 15 orbits (they take a moment); --quick and
--orbits shorten only the controlled runs (the cost curves then end at the shorter run's yearly
extrapolation). Needs the swarmrs package (`pip install .`) and matplotlib.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import swarmrs

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"

# (figure file, title, [(example, label)], paper's yearly formation costs [m^2/s^3/yr])
COST_FIGURES = [
    (
        "fig05_cost_i49.png",
        "Fig. 5: i0 = 49.11 deg",
        [
            ("vadali_i49_balanced", "alpha' = Eq. 69 (balanced)"),
            ("vadali_i49_unbalanced", "alpha' = 0"),
        ],
        "paper: 8.49e-5 balanced, 1.59e-4 unbalanced",
    ),
    (
        "fig06_cost_i54.png",
        "Fig. 6: i0 = 54.73 deg",
        [("vadali_i54", "alpha' = 0")],
        "paper: 1.08e-4",
    ),
    (
        "fig07_cost_i42.png",
        "Fig. 7: i0 = 42.3 deg",
        [("vadali_i42", "alpha' = Eq. 69 (balanced)")],
        "paper: 7.58e-5",
    ),
    (
        "fig08_cost_i70.png",
        "Fig. 8: i0 = 70 deg",
        [
            ("vadali_i70_balanced", "alpha' = Eq. 69 (balanced)"),
            ("vadali_i70_unbalanced", "alpha' = 0"),
        ],
        "paper: 2.12e-4 balanced, 5.56e-4 unbalanced",
    ),
]

QUICK_ORBITS = 40.0


def scenario(name: str, orbits: float | None) -> swarmrs.FormationScenario:
    s = swarmrs.FormationScenario.load(EXAMPLES / f"{name}.toml")
    if orbits is None:
        return s
    history = min(s.to_dict()["output"]["history_orbits"], orbits)
    return s.replace(output__orbits=orbits, output__history_orbits=history)


def run(name: str, orbits: float | None, label: str = "", **kw: Any) -> swarmrs.FormationResult:
    start = time.perf_counter()
    r = swarmrs.run_formation(scenario(name, orbits), label=label, **kw)
    print(
        f"{name}: {r.summary['orbits']} orbits in {time.perf_counter() - start:.1f} s",
        file=sys.stderr,
    )
    return r


def save(fig: Any, out: Path, name: str) -> None:
    fig.tight_layout()
    fig.savefig(out / name, dpi=120)
    plt.close(fig)
    print(f"wrote {out / name}")


def pco_figures(out: Path) -> None:
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.8))
    for ax, (name, title) in zip(
        axes,
        [
            ("vadali_fig1", "Fig. 1: i* = 49.11 deg, no precession"),
            ("vadali_fig2", "Fig. 2: i = 90 deg, the PCO precesses"),
        ],
    ):
        r = run(name, None, states=True)
        swarmrs.plot.pco_yz(r, ax=ax)
        worst = r.summary["deputies"][0]["max_yz_circle_error_m"]
        ax.set_title(f"{title}\nlargest |rho_yz - 1 km| = {worst:.1f} m over 15 orbits", fontsize=9)
    fig.suptitle("Vadali et al.: free 1 km PCO, alpha(0) = 0, a = 7100 km, J2 truth model")
    save(fig, out, "fig01_02_pco_yz.png")


def cost_figures(out: Path, orbits: float | None) -> dict[str, swarmrs.FormationResult]:
    results: dict[str, swarmrs.FormationResult] = {}
    for filename, title, cases, paper in COST_FIGURES:
        runs = []
        for name, what in cases:
            r = run(name, orbits, label=what)
            results[name] = r
            runs.append(r)
        fig, ax = plt.subplots(figsize=(7, 4.5))
        swarmrs.plot.formation_cost(runs, ax=ax)
        costs = ", ".join(f"{r.summary['formation_cost_per_year_m2_s3']:.3g}" for r in runs)
        ax.set_title(
            f"Vadali et al. {title}: 7 deputies, alpha(0) = 0 to 90 deg, "
            f"{runs[0].summary['orbits']:g} orbits\n"
            f"formation cost per year [m²/s³]: ours {costs}\n({paper})",
            fontsize=9,
        )
        save(fig, out, filename)
    return results


def control_figures(out: Path, r: swarmrs.FormationResult) -> None:
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    swarmrs.plot.formation_controls(r, deputy=0, axis="y", ax=a)
    a.set_title("Fig. 9: along-track")
    swarmrs.plot.formation_controls(r, deputy=0, axis="z", ax=b)
    b.set_title("Fig. 10: cross-track")
    fig.suptitle("Vadali et al.: controls of the deputy with alpha(0) = 0, i0 = 70 deg, balanced")
    save(fig, out, "fig09_10_controls_i70.png")
    fig, ax = plt.subplots(figsize=(8, 4))
    swarmrs.plot.formation_control_difference(r, deputy=0, ax=ax)
    ax.set_title(
        "Vadali et al. Fig. 11: total minus feed-forward control, alpha(0) = 0, i0 = 70 deg",
        fontsize=10,
    )
    save(fig, out, "fig11_control_difference_i70.png")


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument(
        "--quick", action="store_true", help=f"{QUICK_ORBITS:g} controlled orbits per run"
    )
    parser.add_argument(
        "--orbits", type=float, default=None, help="controlled orbits per run (default 1500)"
    )
    parser.add_argument("--out", default=str(ROOT / "out" / "vadali"))
    args = parser.parse_args()
    orbits = args.orbits if args.orbits is not None else (QUICK_ORBITS if args.quick else None)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    pco_figures(out)
    results = cost_figures(out, orbits)
    control_figures(out, results["vadali_i70_balanced"])


if __name__ == "__main__":
    main()
