"""Reference NRLMSISE-00 densities for tests/nrlmsise00.rs, from the PyPI package pymsis.

Writes tests/reference/nrlmsise00_pymsis.csv: pymsis.calculate(..., version=0), which runs
NRL's Fortran NRLMSISE-00 (GTD7D, every switch on, daily Ap), on a grid of
- altitudes 100-1000 km (the issue's 200-1000 km, and 100-150 km for the lower thermosphere),
- geodetic latitudes -80 to 85 deg and longitudes 0, 120 and 240 deg, at two universal times
  (so the local solar time, UT/3600 + lon/15, takes six values around the day),
- days 1, 172 and 264 (a solstice each side and an equinox),
- four activity levels (F10.7, its 81-day mean, daily Ap): quiet solar minimum (70, 70, 4),
  moderate (150, 150, 15), high (230, 200, 30) and a storm at high flux (250, 220, 150).

pymsis computes in single precision (Fortran REAL): its values carry about 7 digits.

Usage: python3 tests/reference/nrlmsise00_pymsis.py  (numpy and pymsis only).
"""

import itertools
import pathlib

import numpy as np
import pymsis

ALTITUDES_KM = [100, 120, 150, 200, 250, 300, 400, 500, 600, 800, 1000]
LATITUDES_DEG = [-80, -30, 0, 45, 85]
LONGITUDES_DEG = [0, 120, 240]
UT_S = [0.0, 43200.0 + 1800.0]
DAYS = [1, 172, 264]
ACTIVITY = [(70.0, 70.0, 4.0), (150.0, 150.0, 15.0), (230.0, 200.0, 30.0), (250.0, 220.0, 150.0)]

# pymsis's output columns (its MSIS 2 order).
MASS, N2, O2, O, HE, H, AR, N, HOT_O, _NO, TEMPERATURE = range(11)


def main() -> None:
    rows = list(
        itertools.product(DAYS, UT_S, ALTITUDES_KM, LATITUDES_DEG, LONGITUDES_DEG, ACTIVITY)
    )
    day = np.array([r[0] for r in rows])
    ut = np.array([r[1] for r in rows])
    dates = (
        np.datetime64("2003-01-01T00:00:00")
        + (day - 1).astype("timedelta64[D]")
        + ut.astype("timedelta64[s]")
    )
    alt = np.array([r[2] for r in rows], dtype=float)
    lat = np.array([r[3] for r in rows], dtype=float)
    lon = np.array([r[4] for r in rows], dtype=float)
    f107 = np.array([r[5][0] for r in rows])
    f107a = np.array([r[5][1] for r in rows])
    ap = np.repeat(np.array([[r[5][2]] for r in rows]), 7, axis=1)
    out = pymsis.calculate(dates, lon, lat, alt, f107, f107a, ap, version=0)
    path = pathlib.Path(__file__).with_name("nrlmsise00_pymsis.csv")
    with path.open("w") as f:
        f.write(
            f"# pymsis {pymsis.__version__}, numpy {np.__version__}; {path.name} by {pathlib.Path(__file__).name}\n"
        )
        f.write(
            "day_of_year,ut_s,alt_km,lat_deg,lon_deg,f107_sfu,f107a_sfu,ap,"
            "mass_density_kg_m3,temperature_k,he_m3,o_m3,n2_m3,o2_m3,ar_m3,h_m3,n_m3,anomalous_o_m3\n"
        )
        for k in range(len(rows)):
            o = out[k]
            values = [o[i] for i in (MASS, TEMPERATURE, HE, O, N2, O2, AR, H, N, HOT_O)]
            f.write(
                f"{day[k]},{ut[k]:.0f},{alt[k]:.0f},{lat[k]:.0f},{lon[k]:.0f},"
                f"{f107[k]:.0f},{f107a[k]:.0f},{ap[k, 0]:.0f},"
                + ",".join(f"{v:.7e}" for v in values)
                + "\n"
            )
    print(f"wrote {len(rows)} rows to {path}")


if __name__ == "__main__":
    main()
