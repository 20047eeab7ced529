#!/usr/bin/env python3
"""Prove that a refactor moved no number: run every example scenario (examples/*.toml, shortened)
with the swarm-cli of a "before" revision and of an "after" tree, and compare every output file
byte for byte, wall-clock timings excepted.

    python3 examples/compare_outputs.py                      # HEAD against the working tree
    python3 examples/compare_outputs.py --before main~3 --after main
    python3 examples/compare_outputs.py --after-tree ../other --only nominal multiburn
    python3 examples/compare_outputs.py --keep out/compare   # keep both sides' outputs

Exit status: 0 when every example gives the same outputs on both sides, 1 on any difference, a
missing file, a run that fails on one side only or a shortened scenario that is refused (exit
code 2), 3 when a side cannot be prepared or built. Python >= 3.11 (tomllib), standard library
only.

Sides. A revision is checked out with `git worktree add --detach` into SCRATCH/worktree-before
(or -after) and kept there, so that a second invocation at the same commit reuses it and its
build; a worktree at another commit (or with changes) is replaced. The default "after" side is
the repository's working tree, uncommitted changes included. Each side is built with
`cargo build --release --locked -p swarm-cli` into its own CARGO_TARGET_DIR, SCRATCH/target-before
and SCRATCH/target-after (an inherited CARGO_TARGET_DIR is overridden: the repository's target/
and yours are never written). SCRATCH is --scratch, by default $TMPDIR/swarmrs-compare.

Scenarios. The examples are those of the "after" source tree. The command follows the content:
a [sweep] table -> `sweep`; [[deputy]] tables -> `propagate`; a [formation] table (Vadali) ->
`formation`; [reference], [controller] or [cases] (tracking) -> `track`; otherwise
`run --keep-trajectories` (states.csv is compared too). `--quiet` is passed when the
subcommand's --help lists it. A copy of each file (same name) is written to SCRATCH/scenarios
with only these length keys lowered, and only where they are longer (absent keys count at
their schema default):

    run        output.orbits -> 5 (2 with more than 2000 deputies; at least 3 with [maneuvers],
               so that several re-burns happen)
    sweep      output.orbits -> 5; every point is kept; a swept "output.orbits" list is scaled
               so that its largest value is 5
    formation  output.orbits -> 150, output.history_orbits -> 150 (the shipped 15 is kept)
    track      output.orbits -> 20 (the shipped examples/tracking.toml is not changed)
    propagate  output.orbits -> 10 (the shipped examples/propagate_nominal.toml is not changed)

The rewrite is line-based inside the right [table]; the result is read back with tomllib and
must equal the original with just those values changed.

Comparison. The two output folders must hold the same files (recursively: sweeps write
point_NNNN/ folders) with identical bytes, except: in *.json files, object keys ending in
"_time_s" (wall_time_s, metrics_time_s) are dropped at any depth and the rest is compared
value by value, keys in order, numbers as their text (the bare key "time_s" of the tracking
summary is a simulated time and is compared); in CSV files, columns whose header ends in
"_time_s" (sweep.csv's wall_time_s) are ignored; a *.parquet file beside a *.csv of the same
name (sweep.parquet) is compared through that CSV; manifest.json (what produced the folder: times,
host, command line) is run metadata and never compared; files the after side adds are allowed
with --allow-added-files (by name, at any depth). A run that fails on both sides with the same
exit code and the same stderr counts as the same. Per example the script prints "same" or the
first differing file, line and column/key, and the wall time of each side (informational).
"""

from __future__ import annotations

import argparse
import copy
import csv
import filecmp
import itertools
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import tomllib

REPO = Path(__file__).resolve().parent.parent
TIMING_SUFFIX = "_time_s"
EXIT_DIFFERENT = 1
EXIT_SETUP = 3
REFUSED_EXIT_CODE = 2

RUN_ORBITS = 5.0
LARGE_RUN_ORBITS = 2.0
LARGE_RUN_DEPUTIES = 2000
MULTIBURN_MIN_ORBITS = 3.0
SWEEP_ORBITS = 5.0
FORMATION_ORBITS = 150.0
TRACK_ORBITS = 20.0
PROPAGATE_ORBITS = 10.0
# Schema defaults of the shortened keys (crates/swarm-core/src/scenario/config.rs,
# control/scenario.rs, tracking/scenario.rs), used when a key is absent.
DEFAULT_ORBITS = {"run": 10.0, "sweep": 10.0, "propagate": 10.0, "formation": 15.0, "track": 20.0}
DEFAULT_HISTORY_ORBITS = 15.0


class SetupError(Exception):
    """A side could not be prepared or built, or a scenario could not be shortened."""


# --- sides: worktrees and builds -------------------------------------------------------------


@dataclass
class Side:
    """One side of the comparison: a source tree and the swarm-cli built from it."""

    name: str
    label: str
    source: Path
    target_dir: Path

    @property
    def binary(self) -> Path:
        return self.target_dir / "release" / "swarm-cli"


def git(*args: str, cwd: Path = REPO) -> str:
    """Run git and return its stripped stdout (SetupError on failure)."""
    proc = subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        raise SetupError(f"git {' '.join(args)}: {proc.stderr.strip()}")
    return proc.stdout.strip()


def resolve_commit(rev: str) -> str:
    return git("rev-parse", "--verify", f"{rev}^{{commit}}")


def worktree_is_reusable(path: Path, commit: str) -> bool:
    """True if `path` is a registered, clean worktree of this repository at `commit`."""
    if not path.is_dir():
        return False
    listed = git("worktree", "list", "--porcelain").splitlines()
    if f"worktree {path}" not in listed:
        return False
    try:
        head = git("rev-parse", "HEAD", cwd=path)
        dirty = git("status", "--porcelain", "--untracked-files=no", cwd=path)
    except SetupError:
        return False
    return head == commit and not dirty


def checkout_worktree(path: Path, commit: str) -> None:
    """A detached worktree of `commit` at `path`, reused if it is already there."""
    git("worktree", "prune")
    if worktree_is_reusable(path, commit):
        print(f"  reusing worktree {path}")
        return
    if path.exists():
        subprocess.run(["git", "worktree", "remove", "--force", str(path)], cwd=REPO, check=False)
        shutil.rmtree(path, ignore_errors=True)
        git("worktree", "prune")
    path.parent.mkdir(parents=True, exist_ok=True)
    git("worktree", "add", "--detach", str(path), commit)
    print(f"  worktree {path} at {commit[:12]}")


def revision_side(name: str, rev: str, scratch: Path) -> Side:
    commit = resolve_commit(rev)
    path = scratch / f"worktree-{name}"
    checkout_worktree(path, commit)
    return Side(name, f"{rev} ({commit[:12]})", path, scratch / f"target-{name}")


def tree_side(name: str, tree: Path, scratch: Path) -> Side:
    tree = tree.resolve()
    if not (tree / "Cargo.toml").is_file():
        raise SetupError(f"{tree} has no Cargo.toml")
    return Side(name, f"tree {tree}", tree, scratch / f"target-{name}")


def build(side: Side) -> None:
    """cargo build --release --locked -p swarm-cli into the side's own target directory."""
    env = dict(os.environ, CARGO_TARGET_DIR=str(side.target_dir))
    command = ["cargo", "build", "--release", "--locked", "-p", "swarm-cli"]
    print(f"  building {side.name} ({side.label}) in {side.target_dir} ...", flush=True)
    start = time.perf_counter()
    proc = subprocess.run(
        command, cwd=side.source, env=env, capture_output=True, text=True, check=False
    )
    seconds = time.perf_counter() - start
    if proc.returncode != 0 or not side.binary.is_file():
        tail = "\n".join(proc.stderr.splitlines()[-25:])
        raise SetupError(f"building the {side.name} side ({side.label}) failed:\n{tail}")
    print(f"  built {side.name} in {seconds:.1f} s: {side.binary}")


# --- scenarios: the command and the shortened copy ------------------------------------------


def command_of(doc: dict[str, Any]) -> str:
    """The swarm-cli subcommand of a scenario, from its tables."""
    if "sweep" in doc:
        return "sweep"
    if "deputy" in doc:
        return "propagate"
    if "formation" in doc:
        return "formation"
    if {"reference", "controller", "cases"} & doc.keys():
        return "track"
    return "run"


@dataclass(frozen=True)
class Cut:
    """Lower `[table] key` to `cap` where it is longer (`default` when the key is absent)."""

    table: str
    key: str
    cap: float
    default: float


def run_orbits_cap(doc: dict[str, Any]) -> float:
    deputies = doc.get("swarm", {}).get("deputies", 0)
    cap = LARGE_RUN_ORBITS if deputies > LARGE_RUN_DEPUTIES else RUN_ORBITS
    if "maneuvers" in doc:
        cap = max(cap, MULTIBURN_MIN_ORBITS)
    return cap


def cuts_for(command: str, doc: dict[str, Any]) -> list[Cut]:
    orbits = DEFAULT_ORBITS[command]
    if command == "run":
        return [Cut("output", "orbits", run_orbits_cap(doc), orbits)]
    if command == "sweep":
        return [Cut("output", "orbits", SWEEP_ORBITS, orbits)]
    if command == "formation":
        return [
            Cut("output", "orbits", FORMATION_ORBITS, orbits),
            Cut("output", "history_orbits", FORMATION_ORBITS, DEFAULT_HISTORY_ORBITS),
        ]
    if command == "track":
        return [Cut("output", "orbits", TRACK_ORBITS, orbits)]
    return [Cut("output", "orbits", PROPAGATE_ORBITS, orbits)]


HEADER = re.compile(r"^\s*\[\[?\s*([A-Za-z_\"'][^\]]*?)\s*\]\]?\s*(#.*)?$")


def table_span(lines: list[str], table: str) -> tuple[int, int] | None:
    """(header line, end line) of `[table]`, or None if the file has no such header."""
    start = None
    for i, line in enumerate(lines):
        match = HEADER.match(line)
        if not match:
            continue
        if start is not None:
            return start, i
        if match.group(1) == table and not line.lstrip().startswith("[["):
            start = i
    return None if start is None else (start, len(lines))


def toml_float(value: float) -> str:
    return repr(float(value))


def set_scalar(lines: list[str], table: str, key: str, value: float, old: float) -> list[str]:
    """Set `key = value` in `[table]`: replace its line, or add it (and the table)."""
    line = f"{key} = {toml_float(value)}  # shortened from {old} by compare_outputs.py\n"
    span = table_span(lines, table)
    if span is None:
        return [*lines, f"\n[{table}]\n", line]
    head, end = span
    pattern = re.compile(rf"^\s*{re.escape(key)}\s*=")
    for i in range(head + 1, end):
        if pattern.match(lines[i]):
            return [*lines[:i], line, *lines[i + 1 :]]
    return [*lines[: head + 1], line, *lines[head + 1 :]]


def array_end(lines: list[str], first: int) -> int:
    """The index of the line that closes the array opened on line `first`."""
    depth = 0
    for i in range(first, len(lines)):
        text = lines[i].split("#", 1)[0]
        depth += text.count("[") - text.count("]")
        if depth <= 0:
            return i
    raise SetupError(f"unterminated array from line {first + 1}")


def set_sweep_values(lines: list[str], key: str, values: list[float]) -> list[str]:
    """Replace the (possibly multi-line) `"key" = [...]` of the [sweep] table."""
    span = table_span(lines, "sweep")
    pattern = re.compile(rf"^\s*([\"']){re.escape(key)}\1\s*=")
    if span is not None:
        for i in range(span[0] + 1, span[1]):
            if pattern.match(lines[i]):
                end = array_end(lines, i)
                items = ", ".join(toml_float(v) for v in values)
                new = f'"{key}" = [{items}]  # shortened by compare_outputs.py\n'
                return [*lines[:i], new, *lines[end + 1 :]]
    raise SetupError(f'cannot find "{key}" in the [sweep] table')


def apply_cuts(
    lines: list[str], doc: dict[str, Any], cuts: list[Cut]
) -> tuple[list[str], dict[str, Any], list[str]]:
    """The shortened lines, the document they should parse to, and the changes made."""
    expected = copy.deepcopy(doc)
    changes: list[str] = []
    for cut in cuts:
        old = doc.get(cut.table, {}).get(cut.key, cut.default)
        if old > cut.cap:
            lines = set_scalar(lines, cut.table, cut.key, cut.cap, old)
            expected.setdefault(cut.table, {})[cut.key] = cut.cap
            changes.append(f"{cut.table}.{cut.key} {old} -> {cut.cap}")
    return lines, expected, changes


def shorten_swept_orbits(
    lines: list[str], expected: dict[str, Any], changes: list[str]
) -> list[str]:
    """Scale a swept "output.orbits" list so that its largest value is SWEEP_ORBITS."""
    values = expected.get("sweep", {}).get("output.orbits")
    if not values or max(values) <= SWEEP_ORBITS:
        return lines
    scale = SWEEP_ORBITS / max(values)
    new = [float(v) * scale for v in values]
    expected["sweep"]["output.orbits"] = new
    changes.append(f"sweep.output.orbits {values} -> {new}")
    return set_sweep_values(lines, "output.orbits", new)


def shorten(source: Path, dest: Path) -> tuple[str, list[str]]:
    """Write the shortened copy of `source` to `dest`; return its command and the changes."""
    text = source.read_text()
    doc = tomllib.loads(text)
    command = command_of(doc)
    lines, expected, changes = apply_cuts(
        text.splitlines(keepends=True), doc, cuts_for(command, doc)
    )
    if command == "sweep":
        lines = shorten_swept_orbits(lines, expected, changes)
    new_text = "".join(lines)
    if tomllib.loads(new_text) != expected:
        raise SetupError(f"{source.name}: the shortened copy does not parse to the intended values")
    dest.write_text(new_text)
    return command, changes


# --- running ----------------------------------------------------------------------------------


@dataclass
class RunResult:
    returncode: int
    stderr: str
    seconds: float


_QUIET: dict[tuple[Path, str], bool] = {}


def accepts_quiet(binary: Path, command: str) -> bool:
    key = (binary, command)
    if key not in _QUIET:
        proc = subprocess.run(
            [str(binary), command, "--help"], capture_output=True, text=True, check=False
        )
        _QUIET[key] = "--quiet" in proc.stdout
    return _QUIET[key]


def run_side(side: Side, command: str, scenario: Path, out: Path) -> RunResult:
    shutil.rmtree(out, ignore_errors=True)
    out.parent.mkdir(parents=True, exist_ok=True)
    argv = [str(side.binary), command, str(scenario), "--out", str(out)]
    if command == "run":
        argv.append("--keep-trajectories")
    if accepts_quiet(side.binary, command):
        argv.append("--quiet")
    start = time.perf_counter()
    proc = subprocess.run(argv, capture_output=True, text=True, check=False)
    seconds = time.perf_counter() - start
    stderr = proc.stderr.replace(str(out), "<OUT>")
    return RunResult(proc.returncode, stderr, seconds)


# --- comparing --------------------------------------------------------------------------------


class JsonObject(list[tuple[str, Any]]):
    """A JSON object as its (key, value) pairs in file order, timing keys dropped."""


def without_timings(pairs: list[tuple[str, Any]]) -> JsonObject:
    return JsonObject((k, v) for k, v in pairs if not k.endswith(TIMING_SUFFIX))


def load_json(path: Path) -> Any:
    with path.open() as f:
        return json.load(
            f,
            parse_float=str,
            parse_int=str,
            parse_constant=str,
            object_pairs_hook=without_timings,
        )


#: JSON keys that the after side may add (``--allow-added-keys``): an additive API change of a
#: summary, not a moved number. Every other key and value must match.
ADDED_KEYS: set[str] = set()


def json_difference(a: Any, b: Any, where: str) -> str | None:
    """The first difference between two parsed JSON values, or None."""
    if isinstance(a, JsonObject) and isinstance(b, JsonObject):
        keys_a = [k for k, _ in a]
        b = JsonObject((k, v) for k, v in b if k in keys_a or k not in ADDED_KEYS)
        keys_b = [k for k, _ in b]
        if keys_a != keys_b:
            return f"{where or '/'}: {key_difference(keys_a, keys_b)}"
        for (key, va), (_, vb) in zip(a, b):
            diff = json_difference(va, vb, f"{where}/{key}")
            if diff:
                return diff
        return None
    if isinstance(a, list) and isinstance(b, list) and type(a) is type(b):
        if len(a) != len(b):
            return f"{where or '/'}: {len(a)} != {len(b)} elements"
        for i, (va, vb) in enumerate(zip(a, b)):
            diff = json_difference(va, vb, f"{where}[{i}]")
            if diff:
                return diff
        return None
    if type(a) is not type(b) or a != b:
        return f"{where or '/'}: {short(a)} != {short(b)}"
    return None


def key_difference(keys_a: list[str], keys_b: list[str]) -> str:
    """Where two key lists first part: an extra or missing key, or another order."""
    for i, (ka, kb) in enumerate(itertools.zip_longest(keys_a, keys_b)):
        if ka != kb:
            return f"key #{i + 1} is {short(ka)} before, {short(kb)} after"
    return "same keys"


def short(value: Any, limit: int = 80) -> str:
    if isinstance(value, bytes):
        value = value.decode(errors="replace").rstrip("\r\n")
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def compare_json(a: Path, b: Path) -> str | None:
    try:
        ja, jb = load_json(a), load_json(b)
    except (ValueError, UnicodeDecodeError):
        return compare_bytes(a, b)
    diff = json_difference(ja, jb, "")
    return None if diff is None else f"key {diff}"


def csv_rows(path: Path) -> Iterator[list[str]]:
    with path.open(newline="") as f:
        yield from csv.reader(f)


def timing_columns(path: Path) -> list[int]:
    header = next(csv_rows(path), [])
    return [i for i, name in enumerate(header) if name.strip().endswith(TIMING_SUFFIX)]


def compare_csv_masked(a: Path, b: Path, skip: list[int]) -> str | None:
    """Compare two CSV files cell by cell, the columns `skip` ignored."""
    header: list[str] = []
    pairs = itertools.zip_longest(csv_rows(a), csv_rows(b))
    for line, (ra, rb) in enumerate(pairs, start=1):
        if line == 1:
            header = ra or []
        if ra is None or rb is None:
            return f"line {line}: {'before' if ra is None else 'after'} ends first"
        if len(ra) != len(rb):
            return f"line {line}: {len(ra)} != {len(rb)} columns"
        for col, (ca, cb) in enumerate(zip(ra, rb)):
            if col not in skip and ca != cb:
                name = header[col] if col < len(header) else f"#{col + 1}"
                return f"line {line}, column {name}: {short(ca)} != {short(cb)}"
    return None


def first_line_difference(a: Path, b: Path) -> str:
    """The first differing line of two files known to differ (with the CSV column)."""
    with a.open("rb") as fa, b.open("rb") as fb:
        header = b""
        for line, (la, lb) in enumerate(itertools.zip_longest(fa, fb), start=1):
            if line == 1:
                header = la or b""
            if la == lb:
                continue
            if la is None or lb is None:
                return f"line {line}: {'before' if la is None else 'after'} ends first"
            return f"line {line}{column_note(a, header, la, lb)}: {short(la)} != {short(lb)}"
    return "same lines, different bytes"


def column_note(path: Path, header: bytes, la: bytes, lb: bytes) -> str:
    if path.suffix != ".csv":
        return ""
    names, cells_a, cells_b = (x.rstrip(b"\r\n").split(b",") for x in (header, la, lb))
    for col, (ca, cb) in enumerate(itertools.zip_longest(cells_a, cells_b)):
        if ca != cb:
            name = names[col].strip().decode(errors="replace") if col < len(names) else "?"
            return f", column {name}"
    return ""


def compare_bytes(a: Path, b: Path) -> str | None:
    if filecmp.cmp(a, b, shallow=False):
        return None
    return first_line_difference(a, b)


def compare_file(a: Path, b: Path) -> str | None:
    if a.suffix == ".parquet" and a.with_suffix(".csv").exists() and b.with_suffix(".csv").exists():
        # Compared through its CSV twin (same table; the Python tests check Parquet == CSV):
        # its bytes hold the wall times, which this standard-library script cannot mask.
        return None
    if a.suffix == ".json":
        return compare_json(a, b)
    if a.suffix == ".csv":
        skip = timing_columns(a)
        if skip and timing_columns(b) == skip:
            return compare_csv_masked(a, b, skip)
    return compare_bytes(a, b)


#: Run metadata (times, host, command line) and the folder's lock file (empty, written since
#: issue 16): never compared.
METADATA_FILES = {"manifest.json", ".swarmrs.lock"}

#: File names the after side may add (``--allow-added-files``): an additive change of a folder.
ADDED_FILES: set[str] = set()


def files_under(root: Path) -> set[str]:
    return {
        p.relative_to(root).as_posix()
        for p in root.rglob("*")
        if p.is_file() and p.name not in METADATA_FILES
    }


def compare_dirs(a: Path, b: Path) -> str | None:
    """The first difference between two output folders, or None."""
    files_a, files_b = files_under(a), files_under(b)
    files_b = {f for f in files_b if f in files_a or Path(f).name not in ADDED_FILES}
    if files_a != files_b:
        only_a = ", ".join(sorted(files_a - files_b)[:5]) or "-"
        only_b = ", ".join(sorted(files_b - files_a)[:5]) or "-"
        return f"file sets differ: only before: {only_a}; only after: {only_b}"
    for rel in sorted(files_a, key=lambda r: (r.count("/"), r)):
        diff = compare_file(a / rel, b / rel)
        if diff:
            return f"{rel} {diff}"
    return None


# --- one example ------------------------------------------------------------------------------


@dataclass
class Outcome:
    name: str
    status: str  # "same", "differ", "failed" or "refused"
    detail: str = ""
    times: list[float] = field(default_factory=list)
    command: str = "?"
    changes: list[str] = field(default_factory=list)


def failure_text(result: RunResult) -> str:
    lines = result.stderr.strip().splitlines()
    return f"exit {result.returncode}: {lines[-1] if lines else '(no stderr)'}"


def judge(before: RunResult, after: RunResult, out_before: Path, out_after: Path) -> Outcome:
    times = [before.seconds, after.seconds]
    if after.returncode == REFUSED_EXIT_CODE:
        return Outcome("", "refused", f"after side refused it, {failure_text(after)}", times)
    if before.returncode != 0 or after.returncode != 0:
        same = (before.returncode, before.stderr) == (after.returncode, after.stderr)
        if same:
            return Outcome("", "same", f"(both failed alike, {failure_text(after)})", times)
        detail = f"before {failure_text(before)}; after {failure_text(after)}"
        return Outcome("", "failed", detail, times)
    diff = compare_dirs(out_before, out_after)
    return Outcome("", "same" if diff is None else "differ", diff or "", times)


def compare_example(toml: Path, sides: list[Side], scratch: Path, outputs: Path) -> Outcome:
    scenario = scratch / "scenarios" / toml.name
    scenario.parent.mkdir(parents=True, exist_ok=True)
    try:
        command, changes = shorten(toml, scenario)
    except (SetupError, tomllib.TOMLDecodeError) as error:
        return Outcome(toml.stem, "failed", f"cannot shorten: {error}", [0.0, 0.0])
    outs = [outputs / side.name / toml.stem for side in sides]
    results = [run_side(side, command, scenario, out) for side, out in zip(sides, outs)]
    outcome = judge(results[0], results[1], outs[0], outs[1])
    outcome.name, outcome.command, outcome.changes = toml.stem, command, changes
    return outcome


def report(outcome: Outcome) -> None:
    before, after = outcome.times
    status = outcome.status if outcome.status == "same" else outcome.status.upper()
    print(
        f"{outcome.name:24} {outcome.command:9} "
        f"before {before:7.2f} s  after {after:7.2f} s  {status}",
        flush=True,
    )
    if outcome.changes:
        print(f"{'':24} shortened: {'; '.join(outcome.changes)}")
    if outcome.detail:
        print(f"{'':24} {outcome.detail}", flush=True)


# --- main -------------------------------------------------------------------------------------


def parse_args(argv: list[str]) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--before", metavar="REV", default="HEAD", help="git revision of the old side (HEAD)"
    )
    after = parser.add_mutually_exclusive_group()
    after.add_argument("--after", metavar="REV", help="git revision of the new side")
    after.add_argument(
        "--after-tree",
        metavar="PATH",
        type=Path,
        help="source tree of the new side (default: "
        "this repository's working tree, uncommitted changes included)",
    )
    parser.add_argument(
        "--keep", metavar="DIR", type=Path, help="keep the outputs in DIR/{before,after}/"
    )
    parser.add_argument(
        "--only", metavar="NAME", nargs="+", help="only these examples (stem or file name)"
    )
    parser.add_argument(
        "--allow-added-keys",
        metavar="KEY",
        nargs="+",
        default=[],
        help="JSON keys the after side may add (an additive change of a summary)",
    )
    parser.add_argument(
        "--allow-added-files",
        metavar="NAME",
        nargs="+",
        default=[],
        help="file names the after side may add (an additive change of a result folder)",
    )
    parser.add_argument(
        "--scratch",
        metavar="DIR",
        type=Path,
        default=Path(tempfile.gettempdir()) / "swarmrs-compare",
        help="worktrees, builds, scenarios and outputs (default: %(default)s)",
    )
    return parser.parse_args(argv)


def prepare_sides(args: argparse.Namespace, scratch: Path) -> list[Side]:
    print("preparing the two sides")
    before = revision_side("before", args.before, scratch)
    if args.after:
        after = revision_side("after", args.after, scratch)
    else:
        after = tree_side(
            "after", args.after_tree or Path(git("rev-parse", "--show-toplevel")), scratch
        )
    for side in (before, after):
        build(side)
    return [before, after]


def select_examples(source: Path, only: list[str] | None) -> list[Path]:
    examples = sorted((source / "examples").glob("*.toml"))
    if not only:
        return examples
    wanted = {Path(n).stem for n in only}
    unknown = wanted - {p.stem for p in examples}
    if unknown:
        raise SetupError(f"no such example: {', '.join(sorted(unknown))}")
    return [p for p in examples if p.stem in wanted]


def run_all(args: argparse.Namespace) -> int:
    ADDED_KEYS.update(args.allow_added_keys)
    ADDED_FILES.update(args.allow_added_files)
    scratch = args.scratch.resolve()
    sides = prepare_sides(args, scratch)
    examples = select_examples(sides[1].source, args.only)
    outputs = args.keep.resolve() if args.keep else scratch / "out"
    print(
        f"comparing {len(examples)} examples: before = {sides[0].label}, after = {sides[1].label}"
    )
    outcomes: list[Outcome] = []
    for toml in examples:
        outcome = compare_example(toml, sides, scratch, outputs)
        report(outcome)
        outcomes.append(outcome)
    if not args.keep:
        shutil.rmtree(outputs, ignore_errors=True)
    return summarize(outcomes)


def summarize(outcomes: list[Outcome]) -> int:
    counts = {
        s: sum(o.status == s for o in outcomes) for s in ("same", "differ", "failed", "refused")
    }
    seconds = [sum(o.times[i] for o in outcomes) for i in (0, 1)]
    text = ", ".join(f"{n} {s}" for s, n in counts.items() if n)
    ok = counts["same"] == len(outcomes)
    print(
        f"{'SAME' if ok else 'DIFFERENT'}: {len(outcomes)} examples, {text} "
        f"(runs: before {seconds[0]:.1f} s, after {seconds[1]:.1f} s)"
    )
    return 0 if ok else EXIT_DIFFERENT


def main(argv: list[str]) -> int:
    args = parse_args(argv)
    start = time.perf_counter()
    try:
        status = run_all(args)
    except SetupError as error:
        print(f"error: {error}", file=sys.stderr)
        return EXIT_SETUP
    print(f"total {time.perf_counter() - start:.1f} s")
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
