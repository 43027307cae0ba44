#!/usr/bin/env bash
# Collects the runs of scripts/secondary_creep_runs.sh into docs/secondary_creep/: each run's
# per-hold log-log rate (the report's fig3b CSV, seed Fig. 12b) and one row per hold of the
# report's stage table (creep strain, mid and late exponents, cracks), then draws the figures.
# Usage: scripts/secondary_creep_collect.sh RUNS [TABLE]   (from the repository root; TABLE is
# the file name of the hold table in docs/secondary_creep/, exponents.csv unless given)
set -euo pipefail
runs=${1:?usage: $0 RUNS [TABLE]}
out=docs/secondary_creep
mkdir -p "$out"
table=$out/${2:-exponents.csv}
echo "run,law,mu_min,timestep_factor,test_local_damping,stress_corrosion,mean_dt_s,steps,stage,stress_MPa,creep_strain,mid_exponent,late_exponent,tension_cracks,shear_cracks" > "$table"
for d in "$runs"/*/; do
  n=$(basename "$d")
  rep=$d/report/report.md
  [ -f "$rep" ] || { echo "skip $n: no report" >&2; continue; }
  study=studies/secondary/$n.toml
  law=$(sed -n 's/^law = "\([a-z_]*\)".*/\1/p' "$study")
  factor=$(sed -n 's/^timestep_factor = \([0-9.]*\).*/\1/p' "$study"); factor=${factor:-auto}
  mumin=$(sed -n 's/^mu_min = \([0-9.]*\).*/\1/p' "$study"); mumin=${mumin:--}
  damp=$(sed -n 's/^local_damping = \([0-9.]*\) .*# the test.*/\1/p' "$study"); damp=${damp:-engine}
  corr=$(grep -q '^\[contacts.stress_corrosion\]' "$study" && echo on || echo off)
  steps=$(sed -n 's/^| steps | \([0-9]*\) |$/\1/p' "$rep")
  t_end=$(tail -n 1 "$d/report/figures/fig1_stress_strain_vs_time.csv" | cut -d, -f2)
  dt=$(awk -v t="$t_end" -v s="$steps" 'BEGIN { printf "%.4g", t / s }')
  # Stage table columns: stage, kind, sigma, lab duration, DEM duration, d_eps1, min rate,
  # mid exponent, late exponent, tension cracks, shear cracks, samples, completed.
  grep '^| [0-9]* | creep |' "$rep" | awk -F' *\\| *' -v OFS=, -v r="$n" -v l="$law" -v m="$mumin" -v f="$factor" -v dm="$damp" \
    -v c="$corr" -v dt="$dt" -v s="$steps" '{ print r, l, m, f, dm, c, dt, s, $2, $4, $7, $9, $10, $11, $12 }' >> "$table"
  cp "$d/report/figures/fig3b_rate_loglog.csv" "$out/${n}_rate_loglog.csv"
done
sed -i 's/—/nan/g' "$table"
(cd "$out" && gnuplot secondary_creep.gp)
echo "wrote $table and the figures in $out"
