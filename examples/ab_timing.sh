#!/usr/bin/env bash
# A/B timing of experiment_timing binaries on a noisy machine: runs them alternately
# (A, B, A, B, ...) and prints each binary's best end-to-end and propagation-alone times.
#
#   examples/ab_timing.sh SCENARIO.toml THREADS REPS BINARY...
#
# Build a binary with `cargo build --release -p swarm-core --example experiment_timing` and copy
# target/release/examples/experiment_timing aside before changing the code (docs/BENCHMARKS.md).
set -euo pipefail
toml=$1 threads=$2 reps=$3
shift 3
declare -A best_e best_p
for _ in $(seq "$reps"); do
  for b in "$@"; do
    row=$(RAYON_NUM_THREADS=$threads "$b" "$toml" | tail -1)
    e=$(echo "$row" | awk -F'|' '{print $2}')
    p=$(echo "$row" | awk -F'|' '{print $4}')
    best_e[$b]=$(awk -v a="${best_e[$b]:-1e9}" -v b="$e" 'BEGIN {print (b < a) ? b : a}')
    best_p[$b]=$(awk -v a="${best_p[$b]:-1e9}" -v b="$p" 'BEGIN {print (b < a) ? b : a}')
  done
done
for b in "$@"; do
  echo "$b: end to end ${best_e[$b]} s, propagation alone ${best_p[$b]} s (best of $reps)"
done
