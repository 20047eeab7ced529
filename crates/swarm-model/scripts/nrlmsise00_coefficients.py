"""Writes the NRLMSISE-00 coefficients as Rust constants (atmosphere/nrlmsise00/coefficients.rs).

The coefficients are the model's published parameters (Picone, Hedin, Drob and Aikin, J.
Geophys. Res. 107(A12), 1468, 2002; BLOCK DATA GTD7BK of NRL's Fortran release). This script
reads them from the data file of the C release (nrlmsise-00_data.c, release 20041227, which
transcribes the Fortran block data), zero-fills each row as C initialisation does, and writes
the arrays the thermospheric branch (altitudes of 72.5 km and above) reads.

Usage:
    python3 crates/swarm-model/scripts/nrlmsise00_coefficients.py nrlmsise-00_data.c \
        > crates/swarm-model/src/atmosphere/nrlmsise00/coefficients.rs
"""

from __future__ import annotations

import re
import sys

# Name in the C file -> (Rust name, shape, rows kept (None: all), what it holds).
ARRAYS = {
    "pt": ("PT", (150,), None, "Exospheric temperature T_inf"),
    "pd": (
        "PD",
        (9, 150),
        None,
        "Densities at the lower boundary: He, O, N2, TLB, O2, Ar, H, N, hot O",
    ),
    "ps": ("PS", (150,), None, "Temperature gradient at the lower boundary (S)"),
    "pdl": ("PDL", (2, 25), None, "Turbopause and chemistry corrections"),
    "ptm": ("PTM", (10,), None, "Lower-boundary constants"),
    "pdm": ("PDM", (8, 10), None, "Species constants at the lower boundary"),
    "ptl": ("PTL", (4, 100), None, "Lower-thermosphere node temperatures TN1(2..5)"),
    "pma": ("PMA_TGN1", (10, 100), 8, "Lower-thermosphere gradient TGN1(2) (row 9 of PMA)"),
}


def parse(text: str) -> dict[str, list[object]]:
    """Each array's initialiser as nested lists of floats (brace structure kept)."""
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.DOTALL)
    found: dict[str, list[object]] = {}
    for m in re.finditer(r"double\s+(\w+)\s*((?:\[\d+\])+)\s*=\s*", text):
        name = m.group(1)
        i = m.end()
        assert text[i] == "{"
        stack: list[list[object]] = [[]]
        token = ""
        i += 1
        while stack:
            ch = text[i]
            if ch == "{":
                stack.append([])
            elif ch in ",}" or ch.isspace() or ch == "\\":
                if token:
                    stack[-1].append(float(token))
                    token = ""
                if ch == "}":
                    done = stack.pop()
                    if stack:
                        stack[-1].append(done)
                    else:
                        found[name] = done
            else:
                token += ch
            i += 1
    return found


def filled(values: list[object], shape: tuple[int, ...]) -> list[object]:
    """The initialiser zero-filled to `shape`, as C does for short rows."""
    if len(shape) == 1:
        assert all(isinstance(v, float) for v in values) and len(values) <= shape[0]
        return list(values) + [0.0] * (shape[0] - len(values))
    assert len(values) == shape[0]
    return [filled(row, shape[1:]) for row in values]  # type: ignore[arg-type]


def rust_row(values: list[float]) -> str:
    out = []
    for k in range(0, len(values), 5):
        out.append("    " + " ".join(f"{v!r}," for v in values[k : k + 5]))
    return "\n".join(out)


def main() -> None:
    with open(sys.argv[1]) as f:
        arrays = parse(f.read())
    print("//! NRLMSISE-00 coefficients (Picone et al., 2002; NRL's BLOCK DATA GTD7BK), written by")
    print("//! `crates/swarm-model/scripts/nrlmsise00_coefficients.py`: do not edit by hand.")
    print(
        "//! Indices are those of the C release (0-based), so that `PT[30]` is the Fortran `PT(31)`."
    )
    print()
    for cname, (rname, shape, keep, what) in ARRAYS.items():
        data = filled(arrays[cname], shape)
        print(f"/// {what}.")
        if keep is not None:
            row = data[keep]
            print(f"pub(super) const {rname}: [f64; {shape[1]}] = [")
            print(rust_row(row))  # type: ignore[arg-type]
            print("];")
        elif len(shape) == 1:
            print(f"pub(super) const {rname}: [f64; {shape[0]}] = [")
            print(rust_row(data))  # type: ignore[arg-type]
            print("];")
        else:
            print(f"pub(super) const {rname}: [[f64; {shape[1]}]; {shape[0]}] = [")
            for row in data:
                print("  [")
                print(rust_row(row))  # type: ignore[arg-type]
                print("  ],")
            print("];")
        print()


if __name__ == "__main__":
    main()
