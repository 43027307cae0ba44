#!/usr/bin/env bash
# Convergence study of test.hold_acceleration (quasi-static holds, docs/performance.md): the
# calibrated creep test of a study (sample1, sample2, ...) at hold accelerations K, each
# compared with the same study at K = 1 (the reference settings) on the same specimen.
#
# Usage (from the repository root, after `scripts/calibrate.sh studies/sample1.toml`):
#   scripts/hold_acceleration_study.sh CALIBRATION_DIR CACHE_DIR OUT_DIR K [K ...]
# CALIBRATION_DIR holds calibration.json; CACHE_DIR is a genesis cache (specimens/ inside it).
# The study written here has the calibrated parameters to the last bit, on the calibration's
# specimen seed. Writes OUT_DIR/k1/ and OUT_DIR/k<K>/ (a `creep run` result each, one thread;
# existing results are kept, so a rerun only adds what is missing) and prints one CSV row per
# hold and run on stdout: K, stage, stress, creep strain and its change against K = 1, late
# exponent, tension and shear cracks; then per run the failure, steps and wall time.
# SEEDS="2 3" (with SEED_K, default the last K) also runs the study at SEED_K on those specimen
# seeds (OUT_DIR/seed<s>_k<K>/) and prints their holds: the seed-to-seed scatter.
set -euo pipefail
cal=${1:?usage: $0 CALIBRATION_DIR CACHE_DIR OUT_DIR K [K ...]}
cache=${2:?usage: $0 CALIBRATION_DIR CACHE_DIR OUT_DIR K [K ...]}
out=${3:?usage: $0 CALIBRATION_DIR CACHE_DIR OUT_DIR K [K ...]}
shift 3
[ $# -ge 1 ] || { echo "$0: give at least one hold acceleration K" >&2; exit 2; }
creep=${CREEP:-build/apps/creep}
[ -x "$creep" ] || { echo "$0: $creep not built (set CREEP=...)" >&2; exit 2; }
[ -f "$cal/calibration.json" ] || { echo "$0: $cal lacks calibration.json" >&2; exit 2; }
mkdir -p "$out/studies"
ref=$out/k1/report/report.md
set -- 1 "$@"

# The calibrated study: calibrate applies E* to LM and FJ contacts with the packing at the
# study's own E* (study/ucmct.cpp with_overrides), c and sigma_t, on calibration.specimen_seed.
# Each value is written so that the study reader's value * 1e6 or 1e9 is the calibrated double.
for k in "$@"; do
  python3 - "$cal/calibration.json" "$k" "$out/studies/k$k.toml" "$PWD" <<'EOF'
import json, math, os, re, sys
cal, k, dest, root = sys.argv[1], float(sys.argv[2]), sys.argv[3], sys.argv[4]
d = json.load(open(cal))
text, p = d["study_text"], d["parameters"]

def exact(v, factor):
    # A decimal whose parse times factor is v exactly (the reader scales after parsing).
    x = v / factor
    for c in [x, math.nextafter(x, math.inf), math.nextafter(x, -math.inf)]:
        if float(repr(c)) * factor == v:
            return repr(c)
    raise SystemExit(f"no exact decimal for {v} / {factor}")

seed = int(re.search(r"^specimen_seed\s*=\s*(\d+)", text, re.M).group(1))
lm_e = re.search(r"^\[contacts\.linear\][^\[]*?effective_modulus_GPa\s*=\s*([0-9.eE+-]+)", text, re.M | re.S).group(1)
def section_set(t, section, key, value):
    pat = re.compile(r"(^\[" + re.escape(section) + r"\][^\[]*?^" + key + r"\s*=\s*)[^\n]*", re.M | re.S)
    t, n = pat.subn(lambda m: m.group(1) + value + "  # calibrated (calibration.json)", t, count=1)
    if n != 1: raise SystemExit(f"{section}.{key} not found")
    return t
text = re.sub(r"^seed = \d+", f"seed = {seed}", text, count=1, flags=re.M)
e = exact(p["effective_modulus"], 1e9)
text = section_set(text, "contacts.linear", "effective_modulus_GPa", e)
text = section_set(text, "contacts.flat_joint", "effective_modulus_GPa", e)
text = section_set(text, "contacts.flat_joint", "cohesion_MPa", exact(p["cohesion"], 1e6))
text = section_set(text, "contacts.flat_joint", "tensile_strength_MPa", exact(p["tensile_strength"], 1e6))
text = re.sub(r"^\[genesis\][^\n]*", f"[genesis]\npacking_modulus_GPa = {lm_e}  # the calibration's packing", text, count=1, flags=re.M)
# The schedule file, relative to the calibrated study, from this study's new place.
m = re.search(r'^schedule_file = "([^"]*)"', text, re.M)
if m:
    schedule = os.path.normpath(os.path.join(root, os.path.dirname(d["study"]), m.group(1)))
    text = text[:m.start()] + f'schedule_file = "{schedule}"' + text[m.end():]
text = re.sub(r"^\[test\][^\n]*", f"[test]\nhold_acceleration = {k:g}", text, count=1, flags=re.M)
text = text.split("\n[calibration]")[0]
open(dest, "w").write(text)
EOF
done

seeds=${SEEDS:-}
seed_k=${SEED_K:-${!#}}
for sd in $seeds; do
  sed "s/^seed = [0-9]*/seed = $sd/" "$out/studies/k$seed_k.toml" > "$out/studies/seed${sd}_k$seed_k.toml"
  [ -f "$out/seed${sd}_k$seed_k/results.h5" ] && continue
  "$creep" run "$out/studies/seed${sd}_k$seed_k.toml" --out "$out/seed${sd}_k$seed_k" --cache "$cache/specimens" --threads 1 \
    --force 2> "$out/seed${sd}_k$seed_k.log" || { echo "$0: seed $sd failed, see $out/seed${sd}_k$seed_k.log" >&2; exit 1; }
done
for k in "$@"; do
  [ -f "$out/k$k/results.h5" ] && continue
  "$creep" run "$out/studies/k$k.toml" --out "$out/k$k" --cache "$cache/specimens" --threads 1 --force \
    2> "$out/k$k.log" || { echo "$0: K = $k failed, see $out/k$k.log" >&2; exit 1; }
done

# Stage table columns: stage, kind, sigma, lab duration, DEM duration, d_eps1, min rate,
# mid exponent, late exponent, tension cracks, shear cracks, samples, completed.
holds() { grep '^| [0-9]* | creep |' "$1" | awk -F' *\\| *' -v OFS=, '{ print $2, $4, $7, $10, $11, $12 }'; }
echo "K,stage,stress_MPa,creep_strain,creep_vs_reference_pct,late_exponent,tension_cracks,shear_cracks"
shift  # K = 1 is the reference
holds "$ref" | awk -F, -v OFS=, '{ print 1, $1, $2, $3, 0, $4, $5, $6 }'
for k in "$@"; do
  join -t, <(holds "$ref" | sort -t, -k1,1) <(holds "$out/k$k/report/report.md" | sort -t, -k1,1) | sort -t, -k1,1n |
    awk -F, -v k="$k" '{ printf "%s,%s,%s,%s,%.2f,%s,%s,%s\n", k, $1, $2, $8, 100 * ($8 - $3) / $3, $9, $10, $11 }'
done
for sd in $seeds; do
  holds "$out/seed${sd}_k$seed_k/report/report.md" | awk -F, -v OFS=, -v k="$seed_k (seed $sd)" '{ print k, $1, $2, $3, "", $4, $5, $6 }'
done
echo
echo "K,failure,steps,wall_s"
summary() {
  local rep=$1 k=$2
  local f steps wall
  f=$(grep -o 'failed in stage [0-9]* during [a-z ]* at t_DEM = [^,]*, peak stress [0-9.]* MPa' "$rep" | head -1)
  steps=$(sed -n 's/^| steps | \([0-9]*\) |$/\1/p' "$rep")
  wall=$(sed -n 's/^| wall time | \([0-9.]*\) s.*/\1/p' "$rep")
  echo "$k,\"$f\",$steps,$wall"
}
summary "$ref" 1
for k in "$@"; do summary "$out/k$k/report/report.md" "$k"; done
for sd in $seeds; do summary "$out/seed${sd}_k$seed_k/report/report.md" "$seed_k (seed $sd)"; done
