#!/usr/bin/env bash
# Runs the studies of docs/secondary_creep.md (one thread, niced) into RUNS/<name>.
# Usage: scripts/secondary_creep_runs.sh RUNS [name ...]   (from the repository root)
set -euo pipefail
runs=${1:?usage: $0 RUNS [name ...]}; shift
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(creep_auto creep_f1 creep_f0.5 creep_f0.25 velocity_auto velocity_f1 velocity_f0.5 velocity_f0.25 velocity_f0.125 velocity_f0.0625 creep_corrosion velocity_mumin0.05_auto velocity_mumin0.05_f0.25)
mkdir -p "$runs"
for n in "${names[@]}"; do
  start=$(date +%s)
  nice -n 15 build/apps/creep run "studies/secondary/$n.toml" --out "$runs/$n" --threads 1 --force > "$runs/$n.log" 2>&1 \
    && echo "$n: done in $(( $(date +%s) - start )) s" || echo "$n: FAILED (rc $?, see $runs/$n.log)"
done
