"""How far NRLMSISE-00 at a chief carries to a deputy 5 km away (docs/MODELS.md, "NRLMSISE-00").

For 300-700 km, latitudes -60 to 60 deg, four longitudes and solar minimum and maximum (pymsis,
version 0), prints the largest relative change of the density 5 km north or east of a point,
and the largest error of the local exponential rho_c exp(-dh/H) 5 km up, with H from a 1 km
difference. Usage: python3 tests/reference/nrlmsise00_local_exponential.py (numpy, pymsis).
"""

import numpy as np
import pymsis

DATE = np.datetime64("2003-06-21T03:00")


def rho(lat: float, lon: float, alt: float, act: tuple[float, float, float]) -> float:
    out = pymsis.calculate(
        [DATE], [lon], [lat], [alt], [act[0]], [act[1]], [[act[2]] * 7], version=0
    )
    return float(np.squeeze(out)[0])


def main() -> None:
    horizontal = vertical = 0.0
    step_deg = 5.0 / 111.0
    for alt in [300.0, 400.0, 500.0, 700.0]:
        for lat in [-60.0, 0.0, 30.0, 60.0]:
            for lon in [0.0, 90.0, 180.0, 270.0]:
                for act in [(70.0, 70.0, 4.0), (230.0, 200.0, 30.0)]:
                    r0 = rho(lat, lon, alt, act)
                    north = abs(rho(lat + step_deg, lon, alt, act) / r0 - 1)
                    east = abs(
                        rho(lat, lon + step_deg / np.cos(np.radians(lat)), alt, act) / r0 - 1
                    )
                    horizontal = max(horizontal, north, east)
                    h_km = -1.0 / np.log(rho(lat, lon, alt + 1.0, act) / r0)
                    up = rho(lat, lon, alt + 5.0, act) / (r0 * np.exp(-5.0 / h_km))
                    vertical = max(vertical, abs(up - 1))
    print(f"5 km horizontally: {horizontal:.2e}; local exponential 5 km up: {vertical:.2e}")


if __name__ == "__main__":
    main()
