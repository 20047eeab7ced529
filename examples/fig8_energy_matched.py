"""Regenerate Morgan et al.'s Fig. 8: the J2 energy-matched swarm (Eq. 41) at the nominal chief,
mean drift and collision fraction over 500 orbits, with the concentric PRO swarm (Eq. 17) for
comparison and the continuous collision check beside the sampled one.

    python3 examples/fig8_energy_matched.py [--orbits 500] [--out out/fig8.png]

Needs the swarmrs package (`pip install .`) and matplotlib.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import swarmrs

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--orbits", type=float, default=500.0)
    parser.add_argument("--out", default=str(ROOT / "out" / "fig8.png"))
    args = parser.parse_args()
    base = swarmrs.Scenario.load(ROOT / "examples" / "nominal.toml").replace(
        output__orbits=args.orbits, metrics__collision_check="continuous"
    )
    eq41 = swarmrs.run(base)
    eq17 = swarmrs.run(base.replace(guidance__law="energy_concentric_pro"))
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    swarmrs.plot.drift([eq41], labels=["Eq. 41 (J2 energy matching)"], ax=a)
    # The paper's 7.55 mm/orbit is over 500 orbits (Table 3); a shorter run says so.
    paper = "paper: 7.55" if args.orbits == 500.0 else "paper, over 500 orbits: 7.55"
    a.set_title(f"drift rate {eq41.summary['drift_rate_m_per_orbit'] * 1e3:.2f} mm/orbit ({paper})")
    for r, name in [(eq41, "Eq. 41"), (eq17, "Eq. 17")]:
        per_orbit = r.summary["samples_per_orbit"]
        b.plot(
            r.orbits,
            r.collision_fraction_sampled,
            label=f"{name}, sampled at {per_orbit} per orbit",
        )
        assert r.collision_fraction_continuous is not None
        b.plot(r.orbits, r.collision_fraction_continuous, "--", label=f"{name}, continuous")
    b.set_xlabel("orbits")
    b.set_ylabel("collision fraction")
    b.legend(fontsize=8)
    s = eq41.summary
    b.set_title(f"collision fraction (X = {s['collision_distance_m']:g} m)")
    chief = base.to_dict()["chief"]
    fig.suptitle(
        f"Morgan et al. Fig. 8: {s['n_deputies']} deputies, {chief['altitude_km']:g} km, "
        f"i = {chief['inclination_deg']:g} deg, J2, {args.orbits:g} orbits"
    )
    fig.tight_layout()
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
