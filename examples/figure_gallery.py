"""Regenerate the figure gallery of docs/figures/ with the package's own plotting functions
(swarmrs.plot): Morgan et al.'s laws compared at the nominal chief (drift on a log scale and
collision fraction, Figs. 6-8), the PROs of Eq. 41 (Fig. 5), the deployment (Fig. 1b), and
Vadali et al.'s formation cost, controls and PCOs (Figs. 1, 5, 9-11). Every label and title
comes from the runs (laws by equation, N, X, sampling), none is written here.

    python3 examples/figure_gallery.py [--orbits 100] [--deputies 500] [--out docs/figures]

The gallery in docs/figures/ was made with the defaults (about 11 s). Needs the swarmrs
package (`pip install .`) and matplotlib.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import swarmrs

ROOT = Path(__file__).resolve().parent.parent

#: The laws compared, in the paper's order (Eqs. 5, 13, 14, 17, 34, 41).
LAWS = [
    "hcw_period_matching",
    "energy_period_matching",
    "hcw_concentric_pro",
    "energy_concentric_pro",
    "j2_gradient_concentric_pro",
    "j2_energy_matching",
]


def save(fig: plt.Figure, out: Path, name: str) -> None:
    fig.tight_layout()
    fig.savefig(out / name, dpi=110)
    plt.close(fig)
    print(f"wrote {out / name}")


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--orbits", type=float, default=100.0)
    parser.add_argument("--deputies", type=int, default=500)
    parser.add_argument("--out", default=str(ROOT / "docs" / "figures"))
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    base = swarmrs.Scenario.load(ROOT / "examples" / "nominal.toml").replace(
        output__orbits=args.orbits, swarm__deputies=args.deputies
    )
    runs = [swarmrs.run(base.replace(guidance__law=law)) for law in LAWS]
    save(swarmrs.plot.drift(runs, log=True), out, "morgan_laws_drift.png")
    save(swarmrs.plot.collision_fraction(runs), out, "morgan_laws_collision_fraction.png")

    short = base.replace(output__orbits=1.0)
    pros = swarmrs.run(short, keep_trajectories=True)
    save(swarmrs.plot.pro_xy(pros, deputies=10), out, "morgan_fig5_pro_xy.png")
    save(swarmrs.plot.snapshot_3d(pros.deployment_m), out, "morgan_fig1b_deployment.png")

    formation_orbits = min(args.orbits, 15.0)

    def formation(name: str) -> swarmrs.FormationResult:
        s = swarmrs.FormationScenario.load(ROOT / "examples" / f"{name}.toml").replace(
            output__orbits=formation_orbits, output__history_orbits=formation_orbits
        )
        return swarmrs.run_formation(s, states=True, label=name)

    balanced, unbalanced = formation("vadali_i49_balanced"), formation("vadali_i49_unbalanced")
    save(swarmrs.plot.formation_cost([balanced, unbalanced]), out, "vadali_cost_i49.png")
    save(swarmrs.plot.formation_controls(balanced, axis="y"), out, "vadali_controls_y.png")
    save(swarmrs.plot.formation_control_difference(balanced), out, "vadali_control_difference.png")
    save(swarmrs.plot.pco_yz(balanced), out, "vadali_pco_yz.png")


if __name__ == "__main__":
    main()
