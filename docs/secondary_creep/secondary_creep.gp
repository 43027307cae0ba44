# Seed Fig. 12b for the runs of docs/secondary_creep.md: log strain rate against log time since
# the hold start, one panel per hold, one curve per run. Data: <run>_rate_loglog.csv (columns
# stage, t_since_stage_start_s, eps1_rate_per_s in DEM time), converted to lab time with
# S = 1e8 (t_lab = S t_DEM, rate_lab = rate_DEM / S). Rerun: cd docs/secondary_creep && gnuplot secondary_creep.gp
S = 1e8
set terminal pngcairo size 1500,500 font ",11"
set datafile separator ","
set logscale xy
set format y "10^{%L}"
set format x "10^{%L}"
set xlabel "time since hold start t [s, lab]"
set key bottom left
set grid
stress(k) = k == 1 ? "3.3" : (k == 2 ? "6.6" : "9.9")
# Guides through the end of each panel: slope -1 (logarithmic creep) and 0 (a steady rate).
guide(t, p, t1, r1) = r1 * (t / t1)**p
T = 3.6e5
do for [law in "creep velocity"] {
  set output law . ".png"
  set multiplot layout 1,3 title (law eq "creep" ? "rpt\\_creep" : "rpt\\_velocity (mu\\_min 0)") . ": strain rate in each hold (seed Fig. 12b)"
  do for [k = 1:3] {
    set title "hold " . k . ": " . stress(k) . " MPa"
    set ylabel (k == 1 ? "d{/Symbol e}_1/dt [1/s, lab]" : "")
    if (law eq "creep") {
      plot "creep_auto_rate_loglog.csv" u ($1 == k && $2 > 0 ? S * $2 : NaN):($3 / S) w l lw 2 t "automatic step", \
           "creep_f0.5_rate_loglog.csv" u ($1 == k && $2 > 0 ? S * $2 : NaN):($3 / S) w l lw 2 dt 2 t "0.5 x step", \
           "creep_f0.25_rate_loglog.csv" u ($1 == k && $2 > 0 ? S * $2 : NaN):($3 / S) w l lw 2 dt 3 t "0.25 x step", \
           "creep_corrosion_rate_loglog.csv" u ($1 == k && $2 > 0 ? S * $2 : NaN):($3 / S) w l lw 2 lc rgb "red" t "+ stress corrosion", \
           "creep_damping0.9_rate_loglog.csv" u ($1 == k && $2 > 0 ? S * $2 : NaN):($3 / S) w l lw 1 lc rgb "orange" t "test damping 0.9", \
           [T/100:T] guide(x, -1, T, 1e-11) w l lc rgb "gray" dt 4 t "slope -1", \
           [T/100:T] guide(x, 0, T, 1e-11) w l lc rgb "black" dt 4 t "slope 0"
    } else {
      plot "velocity_auto_rate_loglog.csv" u ($1 == k && $2 > 0 ? S * $2 : NaN):($3 / S) w l lw 2 t "automatic step", \
           "velocity_f0.5_rate_loglog.csv" u ($1 == k && $2 > 0 ? S * $2 : NaN):($3 / S) w l lw 2 dt 2 t "0.5 x step", \
           "velocity_f0.25_rate_loglog.csv" u ($1 == k && $2 > 0 ? S * $2 : NaN):($3 / S) w l lw 2 dt 3 t "0.25 x step", \
           "velocity_f0.125_rate_loglog.csv" u ($1 == k && $2 > 0 ? S * $2 : NaN):($3 / S) w l lw 2 t "0.125 x step", \
           "velocity_f0.0625_rate_loglog.csv" u ($1 == k && $2 > 0 ? S * $2 : NaN):($3 / S) w l lw 2 t "0.0625 x step", \
           "velocity_hold1_f0.01_rate_loglog.csv" u ($1 == k && $2 > 0 ? S * $2 : NaN):($3 / S) w l lw 3 lc rgb "black" t (k == 1 ? "0.01 x step" : ""), \
           "velocity_damping0.9_rate_loglog.csv" u ($1 == k && $2 > 0 ? S * $2 : NaN):($3 / S) w l lw 1 lc rgb "red" t "test damping 0.9", \
           "velocity_mumin0.05_auto_rate_loglog.csv" u ($1 == k && $2 > 0 ? S * $2 : NaN):($3 / S) w l lw 1 lc rgb "brown" t "mu\\_min 0.05", \
           [T/100:T] guide(x, -1, T, 1e-11) w l lc rgb "gray" dt 4 t "slope -1", \
           [T/100:T] guide(x, 0, T, 1e-11) w l lc rgb "black" dt 4 t "slope 0"
    }
  }
  unset multiplot
}
# The viscous bond (studies/secondary/vbond_*.toml): bond creep rate A = 0 (elastic parallel
# bond), 4.4e-5 and 4.4e-4 m/s (DEM time), the latter also at half the test step; 4.4e-5 with
# Norton exponents 3.
set output "vbond.png"
set key top right
set multiplot layout 1,3 title "viscous bond (rpt\\_creep friction): strain rate in each hold (seed Fig. 12b)"
do for [k = 1:3] {
  set title "hold " . k . ": " . stress(k) . " MPa"
  set ylabel (k == 1 ? "d{/Symbol e}_1/dt [1/s, lab]" : "")
  plot "vbond_A0_rate_loglog.csv" u ($1 == k && $2 > 0 ? S * $2 : NaN):($3 / S) w l lw 2 lc rgb "black" t "A = 0 (parallel bond)", \
       "vbond_A4.4e-5_rate_loglog.csv" u ($1 == k && $2 > 0 ? S * $2 : NaN):($3 / S) w l lw 2 lc rgb "blue" t "A = 4.4e-5 m/s", \
       "vbond_A4.4e-4_rate_loglog.csv" u ($1 == k && $2 > 0 ? S * $2 : NaN):($3 / S) w l lw 2 lc rgb "red" t "A = 4.4e-4 m/s", \
       "vbond_A4.4e-4_f0.5_rate_loglog.csv" u ($1 == k && $2 > 0 ? S * $2 : NaN):($3 / S) w l lw 1 dt 2 lc rgb "orange" t "A = 4.4e-4, 0.5 x step", \
       "vbond_A4.4e-5_n3_rate_loglog.csv" u ($1 == k && $2 > 0 ? S * $2 : NaN):($3 / S) w l lw 2 lc rgb "dark-green" t "A = 4.4e-5, n = 3", \
       [T/100:T] guide(x, -1, T, 1e-11) w l lc rgb "gray" dt 4 t "slope -1", \
       [T/100:T] guide(x, 0, T, 1e-11) w l lc rgb "black" dt 4 t "slope 0"
}
unset multiplot
