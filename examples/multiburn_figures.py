"""Regenerate Morgan et al.'s Figs. 9 and 11 through swarmrs: the energy-matched swarm (Eq. 41)
under J2 and drag with one burn (examples/drag.toml, Fig. 9) and with the multi-burn guidance of
Section V.B, Eq. 41 re-applied once per orbit at the northward equator crossing
(examples/multiburn.toml, Fig. 11).

    python3 examples/multiburn_figures.py              # the paper's 500 orbits, 500 deputies
    python3 examples/multiburn_figures.py --orbits 50  # shorter runs
    python3 examples/multiburn_figures.py --orbits 20 --deputies 100 --out out/multiburn

Writes PNGs into out/multiburn/ (or --out):

- fig09_drag.png: Fig. 9, mean drift [m] and collision fraction against orbits, one burn;
- fig11_multiburn.png: Fig. 11, the same with the re-burns;
- drag_vs_multiburn.png: both runs on the same axes (drift, CF under the sampled and the
  continuous check);
- reburn_delta_v.png: the delta-V of the re-burns, mean over deputies at each burn and the
  cumulative per-deputy cost, from the burns of the run (burns.csv).

Needs the swarmrs package (`pip install .`) and matplotlib.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import swarmrs

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"


def run(name: str, orbits: float | None, deputies: int | None, label: str) -> swarmrs.RunResult:
    s = swarmrs.Scenario.load(EXAMPLES / f"{name}.toml")
    if orbits is not None:
        s = s.replace(output__orbits=orbits)
    if deputies is not None:
        s = s.replace(swarm__deputies=deputies)
    start = time.perf_counter()
    r = swarmrs.run(s)
    print(
        f"{name}: {r.summary['n_deputies']} deputies, {r.summary['orbits']} orbits in "
        f"{time.perf_counter() - start:.1f} s",
        file=sys.stderr,
    )
    return dataclasses.replace(r, label=label)


def save(fig: Any, out: Path, name: str) -> None:
    fig.tight_layout()
    fig.savefig(out / name, dpi=120)
    plt.close(fig)
    print(f"wrote {out / name}")


def first_collision_orbit(r: swarmrs.RunResult) -> str:
    hit = np.nonzero(r.collision_fraction > 0.0)[0]
    return f"first collision at orbit {r.orbits[hit[0]]:.1f}" if hit.size else "no collision"


def figure(r: swarmrs.RunResult, title: str) -> Any:
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    swarmrs.plot.drift(r, ax=a)
    a.set_title(f"(a) mean drift, {r.summary['drift_rate_m_per_orbit'] * 1e3:.2f} mm/orbit")
    per_orbit = r.summary["samples_per_orbit"]
    b.plot(
        r.orbits,
        r.collision_fraction_sampled,
        label=f"sampled ({per_orbit} per orbit, the paper's)",
    )
    if r.collision_fraction_continuous is not None:
        b.plot(r.orbits, r.collision_fraction_continuous, "--", label="continuous")
    b.set_xlabel("orbits")
    b.set_ylabel("collision fraction")
    b.set_ylim(-0.02, 1.02)
    b.legend(fontsize=8)
    b.set_title(f"(b) collision fraction (X = 1 m), {first_collision_orbit(r)}")
    fig.suptitle(
        f"{title}: {r.summary['n_deputies']} deputies, "
        f"{r.summary['chief_altitude_km']:g} km, i = {r.summary['chief_inclination_deg']:g} deg, "
        f"model {r.summary['model']}, {r.summary['orbits']:g} orbits",
        fontsize=10,
    )
    return fig


def comparison(drag: swarmrs.RunResult, multi: swarmrs.RunResult) -> Any:
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    swarmrs.plot.drift([drag, multi], ax=a)
    a.set_yscale("symlog", linthresh=1.0)
    a.set_title("mean drift")
    swarmrs.plot.collision_fraction([drag, multi], ax=b)
    b.set_title("collision fraction (the scenario's continuous check)")
    fig.suptitle("Morgan et al. Figs. 9 and 11: one burn against a burn every orbit", fontsize=10)
    return fig


def reburn_costs(multi: swarmrs.RunResult) -> Any:
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    if multi.burn_t_s.size:
        epochs, index = np.unique(multi.burn_t_s, return_inverse=True)
        size = np.abs(multi.burn_delta_v_m_s).sum(axis=1)  # |dx'| + |dy'| + |dz'|
        mean = np.bincount(index, weights=size) / np.bincount(index)
        a.plot(epochs / multi.summary["period_s"], mean * 1e3, ".-", ms=3)
    a.set_xlabel("orbits")
    a.set_ylabel("mean re-burn delta-V [mm/s]")
    a.set_title("each re-burn, mean over deputies")
    order = np.argsort(multi.total_delta_v_m_s)
    b.plot(multi.initial_delta_v_m_s[order], label="initial burn")
    b.plot(multi.total_delta_v_m_s[order], label="initial + re-burns")
    b.set_xlabel("deputy (sorted by total)")
    b.set_ylabel("delta-V [m/s]")
    b.set_yscale("log")
    b.legend(fontsize=8)
    m = multi.summary["maneuvers"]
    b.set_title(
        f"{m['burn_epochs']} burn epochs, re-burns "
        f"{m['reburn_delta_v_per_deputy_mean_m_s'] * 1e3:.2f} mm/s per deputy on average",
        fontsize=10,
    )
    fig.suptitle("The cost of the multi-burn guidance (sum |dv_i| per burn)", fontsize=10)
    return fig


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--orbits", type=float, default=None, help="orbits (default 500)")
    parser.add_argument("--deputies", type=int, default=None, help="deputies (default 500)")
    parser.add_argument("--out", default=str(ROOT / "out" / "multiburn"))
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    drag = run("drag", args.orbits, args.deputies, "one burn (drag.toml)")
    multi = run("multiburn", args.orbits, args.deputies, "burn every orbit (multiburn.toml)")
    save(figure(drag, "Morgan et al. Fig. 9, one burn"), out, "fig09_drag.png")
    save(figure(multi, "Morgan et al. Fig. 11, multi-burn"), out, "fig11_multiburn.png")
    save(comparison(drag, multi), out, "drag_vs_multiburn.png")
    save(reburn_costs(multi), out, "reburn_delta_v.png")


if __name__ == "__main__":
    main()
