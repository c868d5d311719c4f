# Work-precision diagram of one apex-to-apex return (docs/performance.md):
# CPU time per return against the largest apex-height error over 16 start heights, for
# rel_tol 1e-6 ... 1e-13, every odeint stepper, both a_S systems.
# Data: results/bench/work_precision.csv (scripts/bench/bench_report.py from results/bench/core.json).
# Run from the repository root: gnuplot scripts/bench/plot_work_precision.gp
set terminal pngcairo size 1100,480 font ",10"
set output "docs/work_precision.png"
set datafile separator ","
set logscale xy
set format x "10^{%T}"
set xlabel "apex error |P(y) - P_{ref}(y)| (m)"
set ylabel "CPU time per return (µs)"
set grid
set key top right
set multiplot layout 1,2
steppers = "dopri5 fehlberg78 bulirsch_stoer"
file = "results/bench/work_precision.csv"
do for [system in "hill-hill constant-linear"] {
  set title system." a_S"
  set arrow 1 from 1e-10, graph 0 to 1e-10, graph 1 nohead dt 2 lc rgb "gray40"
  plot for [s in steppers] file using \
       ((strcol(1) eq system && strcol(2) eq s) ? $4 : NaN):5 \
       with linespoints pt 7 ps 0.8 title s noenhanced
}
unset multiplot
