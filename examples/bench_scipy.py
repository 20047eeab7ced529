"""swarmrs against scipy.integrate.solve_ivp(method="DOP853") on the same relative J2 dynamics
(Morgan et al. Eqs. 45-50 for the chief, Eq. 62 with the corrected Eq. 63 for the deputies),
500 deputies of the nominal swarm (Eq. 41 burn) over 50 orbits with 60 samples per orbit, at
equal accuracy; and the Python package's overhead against the CLI on the nominal run.

    python3 examples/bench_scipy.py        # a few minutes; prints markdown for docs/BENCHMARKS.md

SciPy integrates chief and deputies in one state with a vectorised numpy right-hand side.
Accuracy is the largest deputy position error at the samples against swarmrs at rtol 1e-13 with
DOP853's own dense output. swarmrs is timed with that dense output (as SciPy's) and with the
scenarios' default, the second-order Hermite samples.
"""

from __future__ import annotations

import subprocess
import time
from pathlib import Path

import numpy as np
import swarmrs
from _cli import swarm_cli
from scipy.integrate import solve_ivp

ROOT = Path(__file__).resolve().parent.parent
MU = 3.986004418e14
RE = 6378137.0
J2 = 1.08262668e-3
K = 1.5 * J2 * MU * RE * RE


def rhs(_t: float, y: np.ndarray) -> np.ndarray:
    r, vx, h, _om, inc, th = y[:6]
    si, ci, st, ct = np.sin(inc), np.cos(inc), np.sin(th), np.cos(th)
    s2i, c2i, s2t = 2 * si * ci, ci * ci - si * si, 2 * st * ct
    rdot = vx
    vxdot = -MU / r**2 + h * h / r**3 - K / r**4 * (1 - 3 * si * si * st * st)
    hdot = -K * si * si * s2t / r**3
    omdot = -2 * K * ci * st * st / (h * r**3)
    idot = -K * s2i * s2t / (2 * h * r**3)
    thdot = h / r**2 + 2 * K * ci * ci * st * st / (h * r**3)
    wz, wx = h / r**2, -K * s2i * st / (h * r**3)
    az = hdot / r**2 - 2 * h * vx / r**3
    ax = -K / (h * r**3) * (2 * c2i * idot * st + s2i * ct * thdot) - wx * (hdot / h + 3 * vx / r)
    eta2 = MU / r**3 + K / r**5 * (1 - 5 * si * si * st * st)
    zeta = 2 * K * si * st / r**4
    d = y[6:].reshape(-1, 6)
    x, yy, z, xd, yd, zd = d.T
    rj = np.sqrt((r + x) ** 2 + yy**2 + z**2)
    rjz = (r + x) * si * st + yy * si * ct + z * ci
    eta2j = MU / rj**3 + K / rj**5 - 5 * K * rjz**2 / rj**7
    dz = 2 * K * rjz / rj**5 - zeta
    out = np.empty_like(y)
    out[:6] = (rdot, vxdot, hdot, omdot, idot, thdot)
    dd = out[6:].reshape(-1, 6)
    dd[:, 0], dd[:, 1], dd[:, 2] = xd, yd, zd
    dd[:, 3] = (
        2 * yd * wz
        - x * (eta2j - wz**2)
        + yy * az
        - z * wx * wz
        - dz * si * st
        - r * (eta2j - eta2)
    )
    dd[:, 4] = (
        -2 * xd * wz + 2 * zd * wx - x * az - yy * (eta2j - wz**2 - wx**2) + z * ax - dz * si * ct
    )
    dd[:, 5] = -2 * yd * wx - x * wx * wz - yy * ax - z * (eta2j - wx**2) - dz * ci
    return out


def propagate_scenario(
    states: np.ndarray, rtol: float, atol: float, orbits: float, dense: str = "method"
) -> swarmrs.Scenario:
    base = swarmrs.Scenario.load(ROOT / "examples" / "nominal.toml").to_dict()
    for key in ("swarm", "guidance", "metrics"):
        base.pop(key)
    base["integrator"].update(
        rtol=rtol,
        atol=atol,
        chief_tol=min(rtol, 1e-13),
        dense_output=dense,
        deputy_stepper="method",
    )
    base["output"]["orbits"] = orbits
    base["deputy"] = [{"position_m": list(s[:3]), "velocity_m_s": list(s[3:])} for s in states]
    return swarmrs.Scenario.from_dict(base)


def best_of(n: int, f) -> tuple[float, object]:
    best, value = float("inf"), None
    for _ in range(n):
        t0 = time.perf_counter()
        value = f()
        best = min(best, time.perf_counter() - t0)
    return best, value


def main() -> None:
    orbits = 50.0
    nominal = swarmrs.Scenario.load(ROOT / "examples" / "nominal.toml")
    init = swarmrs.run(nominal.replace(output__orbits=0.01), keep_trajectories=True)
    assert init.chief is not None
    chief0, states = init.chief[0], init.initial_states
    reference = swarmrs.propagate(propagate_scenario(states, 1e-13, 1e-10, orbits))
    t_eval = reference.t_s

    def err(positions: np.ndarray) -> float:
        return float(np.abs(positions - reference.states[:, :, :3]).max())

    print("| solver | rtol | wall time [s] | max position error [m] |")
    print("|---|---|---|---|")
    rows = []
    # DOP853's own dense output (as SciPy's), then the scenarios' default samples.
    for dense in ("method", "second_order_hermite"):
        for rtol in (1e-10, 1e-11):
            s = propagate_scenario(states, rtol, rtol * 1e3, orbits, dense)
            t, p = best_of(3, lambda s=s: swarmrs.propagate(s))
            e = err(p.states[:, :, :3])
            rows.append(("swarmrs", rtol, t, e))
            print(f"| swarmrs (DOP853, Rust, dense {dense}) | {rtol:.0e} | {t:.3f} | {e:.2e} |")
    y0 = np.concatenate([chief0, states.ravel()])
    for rtol in (1e-10, 1e-11, 1e-12):
        t0 = time.perf_counter()
        sol = solve_ivp(
            rhs, (0.0, t_eval[-1]), y0, method="DOP853", t_eval=t_eval, rtol=rtol, atol=rtol * 1e3
        )
        t = time.perf_counter() - t0
        e = err(sol.y[6:].T.reshape(len(t_eval), -1, 6)[:, :, :3])
        rows.append(("scipy", rtol, t, e))
        print(f"| scipy solve_ivp DOP853 (numpy RHS) | {rtol:.0e} | {t:.3f} | {e:.2e} |")
    # Equal accuracy: the fastest scipy run at least as accurate as swarmrs at rtol 1e-10.
    ours = rows[0]
    matched = [r for r in rows if r[0] == "scipy" and r[3] <= ours[3]]
    if matched:
        theirs = min(matched, key=lambda r: r[2])
        print(
            f"\nAt equal accuracy (error <= {ours[3]:.1e} m): scipy {theirs[2]:.2f} s vs swarmrs "
            f"{ours[2]:.3f} s, ratio {theirs[2] / ours[2]:.0f}x"
        )
    else:
        print("\nNo scipy run reached swarmrs's accuracy at rtol 1e-10.")

    cli = swarm_cli()
    t_py, _ = best_of(3, lambda: swarmrs.run(nominal))
    t_cli, _ = best_of(
        3,
        lambda: subprocess.run(
            [
                cli,
                "run",
                str(ROOT / "examples" / "nominal.toml"),
                "--out",
                "/tmp/bench-cli",
                "--quiet",
                "--force",
            ],
            check=True,
        ),
    )
    print(
        f"\nNominal run (500 deputies, 500 orbits): Python swarmrs.run {t_py:.3f} s, CLI process "
        f"{t_cli:.3f} s (best of 3); Python overhead {100 * (t_py / t_cli - 1):+.1f} %"
    )


if __name__ == "__main__":
    main()
