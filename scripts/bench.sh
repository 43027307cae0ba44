#!/usr/bin/env bash
# Every speed figure of the engine in one run, printed as one JSON object on stdout
# (docs/performance.md, "One benchmark command"): the machine and its load at the start,
# dem-bench LM and hybrid (FJ + LM, RPT creep slip) on the 4k packing (and 64k with --full) with
# 1 and 2 threads, the LAMMPS peer (scripts/bench_lammps.sh) when `lmp` is installed, each run
# paired with dem-bench under the same x-periodic conditions (contact counts compared), whole-run
# wall times of `creep ucs` and `creep run` on the quick study, and the load case: the hybrid
# bench on 2 threads beside two busy `nice` single-threaded spinners, with the OpenMP default,
# with OMP_WAIT_POLICY=passive, with the driver's thread fallback, and on 1 thread.
# Usage: scripts/bench.sh [--full] [--repeat N]   (build first: scripts/setup.sh or cmake)
# Progress goes to stderr; every measurement is repeated N times (default 3) and reported
# one by one, so the spread on a shared machine is visible.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${BUILD:-$here/build}
shared=${SHARED:-$here/../shared/bench}
full=0; repeat=3
while [ $# -gt 0 ]; do
  case $1 in
    --full) full=1 ;;
    --repeat) repeat=$2; shift ;;
    *) echo "bench: unknown option '$1' (--full, --repeat N)" >&2; exit 2 ;;
  esac
  shift
done
for exe in "$bin/bench/dem-bench" "$bin/apps/creep"; do
  [ -x "$exe" ] || { echo "bench: $exe missing: build first (cmake --build build --target dem-bench creep)" >&2; exit 2; }
done
[ -f "$shared/packing_4k.csv" ] || { echo "bench: $shared/packing_4k.csv missing (set SHARED=dir)" >&2; exit 2; }
work=$(mktemp -d)
spinners=()
cleanup() { for p in "${spinners[@]}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$work"; }
trap cleanup EXIT
log() { echo "bench: $*" >&2; }
join() { local IFS=,; echo "[$*]"; }

# --- machine -------------------------------------------------------------------------------
model=$(lscpu | awk -F: '/^Model name/ { sub(/^ +/, "", $2); print $2; exit }')
cores=$(nproc)
read -r l1 l5 l15 _ < /proc/loadavg
machine=$(printf '{"cpu": "%s", "cores": %d, "loadavg_start": [%s, %s, %s], "date_utc": "%s", "git": "%s"}' \
  "$model" "$cores" "$l1" "$l5" "$l15" "$(date -u +%Y-%m-%dT%H:%M:%SZ)" "$(git -C "$here" describe --always --dirty 2>/dev/null || echo unknown)")
log "machine $machine"

# --- dem-bench -----------------------------------------------------------------------------
# LM: the issue-2 protocol (free sides, 20 steps while the x-periodic packing is intact);
# hybrid: side walls servo-held at the packing's 3.7 MPa, damping 0.7, so the network stays.
lm_args=(--steps 20 --warmup 2)
hy_args=(--model hybrid --steps "${HYBRID_STEPS:-1000}" --warmup 200 --lateral servo --damping 0.7)
packings=(4k); [ "$full" = 1 ] && packings+=(64k)
dem=()
for p in "${packings[@]}"; do
  for t in 1 2; do
    for r in $(seq "$repeat"); do
      log "dem-bench lm $p threads $t ($r/$repeat)"
      dem+=("$("$bin/bench/dem-bench" --packing "$shared/packing_$p.csv" "${lm_args[@]}" --threads "$t")")
      log "dem-bench hybrid $p threads $t ($r/$repeat)"
      dem+=("$("$bin/bench/dem-bench" --packing "$shared/packing_$p.csv" "${hy_args[@]}" --threads "$t")")
    done
  done
done

# --- LAMMPS peer ---------------------------------------------------------------------------
# Same conditions in both codes: x periodic, the top and bottom 3 mm of disks as rigid platens,
# kn = 34.15e9 N/m for every pair, LAMMPS' timestep; each LAMMPS run is followed by dem-bench LM
# (one thread) on the same network, so each pair is measured at the same machine load.
lammps=null
if command -v lmp >/dev/null; then
  runs=()
  lammps_steps=${LAMMPS_STEPS:-5000}
  for r in $(seq "$repeat"); do
    log "lammps 4k, x periodic, $lammps_steps steps ($r/$repeat)"
    peer=$("$here/scripts/bench_lammps.sh" "$shared/packing_4k.csv" "$lammps_steps")
    dt=$(echo "$peer" | sed -n 's/.*"timestep_s": \([^,]*\),.*/\1/p')
    log "dem-bench lm 4k, x periodic, $lammps_steps steps, dt $dt ($r/$repeat)"
    ours=$("$bin/bench/dem-bench" --packing "$shared/packing_4k.csv" --lateral periodic --period 0.0621 --platens disks \
      --stiffness constant --timestep "$dt" --warmup 500 --steps "$lammps_steps" --threads 1)
    ce() { echo "$1" | sed -n 's/.*"contacts_end": \([0-9]*\).*/\1/p'; }
    ns() { echo "$1" | sed -n 's/.*"ns_per_contact_step": \([0-9.]*\).*/\1/p'; }
    cmp=$(awk -v a="$(ce "$ours")" -v b="$(ce "$peer")" -v x="$(ns "$ours")" -v y="$(ns "$peer")" \
      'BEGIN { printf "{\"contacts_end_creepdem\": %d, \"contacts_end_lammps\": %d, \"contacts_end_diff_pct\": %.2f, \"ns_per_contact_step_ratio\": %.3f}", a, b, 100 * (a - b) / b, x / y }')
    runs+=("$(printf '{"lammps": %s, "creepdem": %s, "comparison": %s}' "$peer" "$ours" "$cmp")")
  done
  lammps=$(join "${runs[@]}")
else
  log "lmp not installed (Debian package lammps): no peer figure"
fi

# --- whole runs on the quick study ---------------------------------------------------------
# The specimen (genesis) is cached in $BENCH_CACHE (default build/bench-cache) and kept between
# invocations; "genesis_cached" says whether the run found it there.
whole=()
cache=${BENCH_CACHE:-$bin/bench-cache}
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", b - a }'; }
cached() { [ -n "$(ls -A "$cache" 2>/dev/null)" ] && echo true || echo false; }
for r in $(seq "$repeat"); do
  log "creep ucs studies/quick.toml ($r/$repeat)"
  c=$(cached); t0=$(now); ucs=$("$bin/apps/creep" ucs "$here/studies/quick.toml" --cache "$cache" 2>/dev/null); t1=$(now)
  whole+=("$(printf '{"command": "creep ucs studies/quick.toml", "genesis_cached": %s, "wall_s": %s, "result": %s}' "$c" "$(elapsed "$t0" "$t1")" "$ucs")")
  log "creep run studies/quick.toml ($r/$repeat)"
  c=$(cached); t0=$(now); "$bin/apps/creep" run "$here/studies/quick.toml" --out "$work/run" --cache "$cache" >/dev/null 2>"$work/run.log"; t1=$(now)
  steps=$(sed -n 's/.*creep: done in [^(]*(\([0-9]*\) steps).*/\1/p' "$work/run.log")
  whole+=("$(printf '{"command": "creep run studies/quick.toml", "genesis_cached": %s, "wall_s": %s, "steps": %s}' "$c" "$(elapsed "$t0" "$t1")" "${steps:-null}")")
done

# --- under load ----------------------------------------------------------------------------
# Two single-threaded busy loops at nice 10, as a user's compile or second job would be. The
# default-policy case on 2 threads runs $LOAD_SLOW_STEPS cycles (it is 10-50x slower), the
# others $LOAD_STEPS, long enough for the fallback's first probes to be amortised as in a run.
load=()
load_steps=${LOAD_STEPS:-5000}; slow_steps=${LOAD_SLOW_STEPS:-1000}
hybrid() {
  local n=$1; shift
  "$bin/bench/dem-bench" --packing "$shared/packing_4k.csv" --model hybrid --steps "$n" --warmup 200 --lateral servo --damping 0.7 "$@"
}
case_json() { printf '{"case": "%s", "spinners": %d, "bench": %s}' "$1" "$2" "$3"; }
load_cases() {  # $1 = spinners running
  load+=("$(case_json "2 threads, default wait policy" "$1" "$(hybrid "$slow_steps" --threads 2)")")
  load+=("$(case_json "2 threads, OMP_WAIT_POLICY=passive" "$1" "$(OMP_WAIT_POLICY=passive hybrid "$load_steps" --threads 2)")")
  load+=("$(case_json "2 threads, thread fallback (--adapt-threads)" "$1" "$(hybrid "$load_steps" --threads 2 --adapt-threads)")")
  load+=("$(case_json "1 thread" "$1" "$(hybrid "$load_steps" --threads 1)")")
}
for r in $(seq "$repeat"); do
  log "load: no spinners ($r/$repeat)"
  load_cases 0
done
for k in 1 2; do nice -n 10 sh -c 'while :; do :; done' & spinners+=($!); done
sleep 1
for r in $(seq "$repeat"); do
  log "load: beside 2 spinners ($r/$repeat)"
  load_cases 2
done
for p in "${spinners[@]}"; do kill "$p" 2>/dev/null || true; done
spinners=()

read -r e1 e5 e15 _ < /proc/loadavg
printf '{\n"machine": %s,\n"loadavg_end": [%s, %s, %s],\n"dem_bench": %s,\n"lammps": %s,\n"whole_runs": %s,\n"load": %s\n}\n' \
  "$machine" "$e1" "$e5" "$e15" "$(join "${dem[@]}")" "$lammps" "$(join "${whole[@]}")" "$(join "${load[@]}")"
