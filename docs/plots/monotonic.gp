# (1) calibrated monotonic curve against its target. Usage:
#   gnuplot -e "run='out/monotonic'; png='docs/img/monotonic.png'" docs/plots/monotonic.gp
load 'docs/plots/common.gp'
set output png
set xlabel 'axial strain [10^{-3}]'; set ylabel 'axial stress [MPa]'
set title 'Monotonic compression: bdem (calibrated) vs target curve'
set xrange [0:6]
plot run.'/curve.csv' using ($5*1e3):($6/1e6) with lines lw 2 lc rgb '#1f4e9c' title 'bdem', \
     popovics(x) with lines lw 2 dt 2 lc rgb '#333333' title 'target: Popovics / Thorenfeldt (f_c 40 MPa, {/Symbol e}_c 2.2e-3)'
