"""Morgan et al.'s Fig. 9 (the energy-matched swarm under J2 and drag, one burn) with the
NRLMSISE-00 atmosphere at low and high solar activity, beside the smoothed Vallado table the
paper's reproduction uses (examples/drag.toml; issue 14, item 5).

    python3 examples/fig9_nrlmsise00.py                       # 500 deputies, 500 orbits
    python3 examples/fig9_nrlmsise00.py --orbits 20 --deputies 100 --output /tmp/nrl.md

Every run: examples/drag.toml (500 km circular chief, i = 45 deg, 500 deputies N(0, 0.5 km),
seed 1, Eq. 41 once, the paper's femtosats with C_d = 2.2, continuous collision check, DOP853
rtol 1e-10 / atol 1e-7 for chief and deputies) with the epoch 2025-03-01T12:00:00 UTC. NRLMSISE-00 runs under constant space weather: low
activity F10.7 = F10.7a = 70 sfu, Ap = 4; high activity F10.7 = 230, F10.7a = 200 sfu,
Ap = 30 (swarm_model::atmosphere::nrlmsise00::SpaceWeather::{LOW, HIGH}).

Writes the table, then the hand-written docs/REPRODUCTION.nrlmsise00.discussion.md, to
docs/REPRODUCTION.nrlmsise00.md (or --output; examples/reproduce_tables.py appends it to
docs/REPRODUCTION.md) and, with matplotlib, morgan_fig9_atmospheres.png into
out/fig9_nrlmsise00/ (or --out).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import numpy as np
import swarmrs

ROOT = Path(__file__).resolve().parent.parent
EPOCH = "2025-03-01T12:00:00 UTC"

#: (label, atmosphere, space weather) of each run.
CASES: list[tuple[str, str, dict[str, float] | None]] = [
    ("smoothed Vallado table (exponential_smooth)", "exponential_smooth", None),
    (
        "NRLMSISE-00, low activity (F10.7 70, Ap 4)",
        "nrlmsise00",
        {"f107_sfu": 70.0, "f107a_sfu": 70.0, "ap": 4.0},
    ),
    (
        "NRLMSISE-00, high activity (F10.7 230, Ap 30)",
        "nrlmsise00",
        {"f107_sfu": 230.0, "f107a_sfu": 200.0, "ap": 30.0},
    ),
]


def run(
    atmosphere: str,
    weather: dict[str, float] | None,
    orbits: float,
    deputies: int,
    label: str,
) -> tuple[swarmrs.RunResult, float]:
    s = swarmrs.Scenario.load(ROOT / "examples" / "drag.toml").replace(
        chief__epoch=EPOCH,
        drag__atmosphere=atmosphere,
        output__orbits=orbits,
        swarm__deputies=deputies,
        # DOP853 with error control for the deputies too, as docs/REPRODUCTION.md's Section V
        # runs: at high activity the swarm spreads over kilometres, and the Adams stepper's one
        # step per sample meets its error bound after about 240 orbits.
        integrator__deputy_stepper="method",
    )
    if weather is not None:
        s = s.replace(drag__space_weather=weather)
    start = time.perf_counter()
    try:
        r = swarmrs.run(s)
        ended = ""
    except swarmrs.IntegrationError as e:
        # The femtosats decay; at high activity the swarm comes down before the end (a
        # re-entry, or the step-size underflow of the dense air just before it): its curves up
        # to then.
        assert isinstance(e.partial, swarmrs.RunResult)
        r = e.partial
        how = "re-entered" if isinstance(e, swarmrs.ReentryError) else "ended"
        ended = f", {how} at orbit {e.t_s / r.summary['period_s']:.0f}"
        if how == "ended":
            ended += f" ({type(e).__name__})"
    seconds = time.perf_counter() - start
    print(f"{label}: {seconds:.1f} s{ended}", file=sys.stderr)
    return dataclasses.replace(r, label=label + ended), seconds


def first_collision(cf: np.ndarray, orbits: np.ndarray) -> str:
    hit = np.nonzero(cf > 0.0)[0]
    return f"{orbits[hit[0]]:.0f}" if hit.size else "none"


def at_orbit(r: swarmrs.RunResult, cf: np.ndarray, orbit: float) -> str:
    k = int(np.searchsorted(r.orbits, orbit - 1e-9))
    return f"{cf[k]:.3f}" if k < len(cf) else "-"


def table(runs: list[tuple[swarmrs.RunResult, float]], orbits: float, deputies: int) -> list[str]:
    marks = [m for m in (100.0, 150.0, 200.0, 300.0, 500.0) if m <= orbits] or [orbits]
    lines = [
        "### Fig. 9 under NRLMSISE-00: low and high solar activity (`examples/fig9_nrlmsise00.py`)",
        "",
        (
            f"Regenerate with `python3 examples/fig9_nrlmsise00.py` ({deputies} deputies, "
            f"{orbits:g} orbits, seed 1; about a minute). `examples/drag.toml` with the epoch "
            f'{EPOCH}, DOP853 for the deputies (`integrator.deputy_stepper = "method"`), and '
            "`drag.atmosphere` as in the first column; the NRLMSISE-00 runs hold the "
            'space weather constant (`[drag.space_weather]`). docs/MODELS.md ("NRLMSISE-00 in the '
            'dynamics") has the model and its validation.'
        ),
        "",
        "| atmosphere | drift rate [m/orbit] | first collision, sampled / continuous [orbit] | "
        + " | ".join(f"CF continuous at {m:g}" for m in marks)
        + " | closest approach [m] | run [s] |",
        "|---|---|---|" + "---|" * len(marks) + "---|---|",
    ]
    for r, seconds in runs:
        cont = r.collision_fraction_continuous
        cf = cont if cont is not None else r.collision_fraction_sampled
        first = (
            f"{first_collision(r.collision_fraction_sampled, r.orbits)} / "
            f"{first_collision(cf, r.orbits)}"
        )
        cells = " | ".join(at_orbit(r, cf, m) for m in marks)
        lines.append(
            f"| {r.label} | {r.summary['drift_rate_m_per_orbit']:.4g} | {first} | {cells} | "
            f"{r.summary['min_pair_distance_m']:.3g} | {seconds:.1f} |"
        )
    return lines


def figure(runs: list[tuple[swarmrs.RunResult, float]], out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    results = [r for r, _ in runs]
    # The legend's names: the table's first column without its parenthesis.
    labels = [(r.label or "").replace(" (exponential_smooth)", "") for r in results]
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5))
    swarmrs.plot.drift(results, labels=labels, log=True, ax=a)
    a.set_title("(a) mean drift")
    a.legend(fontsize=7, loc="lower right")
    swarmrs.plot.collision_fraction(results, labels=labels, continuous=True, ax=b)
    b.set_title("(b) collision fraction, continuous check (X = 1 m)")
    b.legend(fontsize=7, loc="upper left")
    s = results[0].summary
    fig.suptitle(
        f"Morgan et al. Fig. 9 (Eq. 41 once, J2 + drag) by atmosphere: {s['n_deputies']} "
        f"deputies, {s['chief_altitude_km']:g} km, i = {s['chief_inclination_deg']:g} deg, "
        f"{s['orbits']:g} orbits from {EPOCH}",
        fontsize=10,
    )
    fig.tight_layout()
    path = out / "morgan_fig9_atmospheres.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(f"wrote {path}", file=sys.stderr)


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--orbits", type=float, default=500.0)
    parser.add_argument("--deputies", type=int, default=500)
    parser.add_argument("--out", default=str(ROOT / "out" / "fig9_nrlmsise00"))
    parser.add_argument("--output", default=str(ROOT / "docs" / "REPRODUCTION.nrlmsise00.md"))
    args = parser.parse_args()
    runs = [
        run(atmosphere, weather, args.orbits, args.deputies, label)
        for label, atmosphere, weather in CASES
    ]
    lines = table(runs, args.orbits, args.deputies)
    discussion = ROOT / "docs" / "REPRODUCTION.nrlmsise00.discussion.md"
    if discussion.exists():
        lines += [""] + discussion.read_text().rstrip().split("\n")
    Path(args.output).write_text("\n".join(lines) + "\n")
    print(f"wrote {args.output}", file=sys.stderr)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    try:
        figure(runs, out)
    except ImportError as e:
        print(f"no figure ({e})", file=sys.stderr)


if __name__ == "__main__":
    main()
