#!/usr/bin/env bash
# Side-by-side peer figure: LAMMPS (Debian package `lammps`) on the same packing, with the
# protocol of ../shared/bench/README.md: 2D, x periodic, gran/hooke/history with kn = E*,
# kt = kn/1.8 (LAMMPS' kt is 2/7 kn by default; set explicitly), mu = 0.577, no damping,
# top and bottom 3 mm of disks as rigid platens moving toward each other at 0.003 m/s,
# dt = 0.2 sqrt(m_min/kn). Prints one JSON line like dem-bench, with the number of touching
# pairs at the end (compute contact/atom, summed and halved; platen-platen pairs included, as in
# dem-bench --platens disks) and the timestep, so dem-bench can run the same conditions
# (dem-bench --lateral periodic --period 0.0621 --platens disks --stiffness constant --timestep DT).
# Usage: scripts/bench_lammps.sh PACKING.csv [STEPS] [RANKS]
# LATERAL=free runs with x non-periodic (creepdem's protocol: lateral sides free).
set -euo pipefail
[ -n "${KEEP:-}" ] && echo "work dir kept" >&2
packing=$1; steps=${2:-5000}; ranks=${3:-1}
command -v lmp >/dev/null || { echo "bench_lammps: needs the Debian package lammps (apt-get install lammps)" >&2; exit 2; }
work=$(mktemp -d); [ -n "${KEEP:-}" ] || trap 'rm -rf "$work"' EXIT; [ -n "${KEEP:-}" ] && echo "$work" >&2
lateral=${LATERAL:-periodic}
awk -F, -v out="$work/data.lmp" -v lat="$lateral" 'NR>1 { n++; x[n]=$1; y[n]=$2; r[n]=$3 }
  END {
    xmin=1e9; xmax=-1e9; ymin=1e9; ymax=-1e9; rmin=1e9
    for (i=1;i<=n;i++) { if (x[i]<xmin) xmin=x[i]; if (x[i]>xmax) xmax=x[i]; if (y[i]-r[i]<ymin) ymin=y[i]-r[i]; if (y[i]+r[i]>ymax) ymax=y[i]+r[i]; if (r[i]<rmin) rmin=r[i] }
    printf "packing\n\n%d atoms\n1 atom types\n\n%s xlo xhi\n%.10g %.10g ylo yhi\n-0.0005 0.0005 zlo zhi\n\nAtoms # sphere\n\n", n, (lat=="free" ? "-0.002 0.0641" : "0 0.0621"), ymin-0.001, ymax+0.001 > out
    for (i=1;i<=n;i++) { xx=x[i]; while (xx<0) xx+=0.0621; while (xx>=0.0621) xx-=0.0621; printf "%d 1 %.12g 2737 %.12g %.12g 0\n", i, 2*r[i], xx, y[i] > out }
    printf "%.10g %.10g %.10g\n", ymin, ymax, rmin > (out ".ext")
  }' "$packing"
read -r ymin ymax rmin < "$work/data.lmp.ext"
# 2D disks of unit thickness: LAMMPS 2D sphere mass = density * pi r^2 (per unit depth).
dt=$(awk -v r="$rmin" 'BEGIN { m=2737*3.14159265*r*r; printf "%.6e", 0.2*sqrt(m/34.15e9) }')
cat > "$work/in.bench" <<IN
units si
dimension 2
boundary $([ "$lateral" = free ] && echo f || echo p) f p
atom_style sphere
comm_modify vel yes
read_data $work/data.lmp
# 2D: mass = rho pi r^2 (unit depth), not the 3D sphere mass read_data assumes
set group all density/disc 2737
pair_style gran/hooke/history 34.15e9 18.97e9 0.0 0.0 0.577 0
pair_coeff * *
neighbor 0.0001 bin
neigh_modify delay 0
region bot block INF INF INF $(awk -v y="$ymin" 'BEGIN{print y+0.003}') INF INF units box
region top block INF INF $(awk -v y="$ymax" 'BEGIN{print y-0.003}') INF INF INF units box
group bot region bot
group top region top
group inner subtract all bot top
velocity bot set 0 0.003 0
velocity top set 0 -0.003 0
fix 1 inner nve/sphere disc
fix 2 bot move linear 0 0.003 0
fix 3 top move linear 0 -0.003 0
fix 4 all enforce2d
compute cn all contact/atom
compute ncs all reduce sum c_cn
thermo_style custom step c_ncs
thermo_modify norm no
timestep $dt
thermo 500
run 500
run $steps
IN
start=$(date +%s.%N)
if [ "$ranks" -gt 1 ]; then mpirun --allow-run-as-root -n "$ranks" lmp -in "$work/in.bench" -log "$work/log" > "$work/out" 2>&1
else lmp -in "$work/in.bench" -log "$work/log" > "$work/out" 2>&1; fi
loop=$(grep "^Loop time" "$work/log" | tail -1 | awk '{print $4}')
contacts=$(awk '/Neighbor list builds/ {nb=$5} END {print nb}' "$work/log")
natoms=$(grep -m1 -E "^ +[0-9]+ atoms" "$work/out" | awk '{print $1}')
# Touching pairs from the thermo lines of the timed run (every 500 steps): the last one and the mean.
read -r touching touching_mean < <(awk '/^ *Step/ { n=0; s=0; next } /^Loop time/ { end=last; mean=s/n }
  n >= 0 && $1 ~ /^[0-9]+$/ && NF == 2 { last=$2/2; s+=$2/2; n++ } END { printf "%d %.1f\n", end, mean }' "$work/log")
awk -v lat="$lateral" -v s="$loop" -v n="$steps" -v r="$ranks" -v nb="$contacts" -v p="$packing" -v a="$natoms" -v c="$touching" -v cm="$touching_mean" -v dt="$dt" 'BEGIN {
  printf "{\"peer\": \"lammps gran/hooke/history\", \"lateral\": \"%s\", \"packing\": \"%s\", \"ranks\": %d, \"particles\": %s, \"steps\": %d, \"timestep_s\": %s, \"seconds\": %.4f, \"us_per_step\": %.1f, \"neighbor_builds\": %s, \"contacts\": %.1f, \"contacts_end\": %d, \"ns_per_contact_step\": %.2f, \"ns_per_particle_step\": %.2f}\n", lat, p, r, a, n, dt, s, 1e6*s/n, nb, cm, c, 1e9*s/(cm*n), 1e9*s/(a*n) }'
