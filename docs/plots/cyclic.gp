# (2) cyclic curve with the monotonic curve overlaid. Usage:
#   gnuplot -e "cyc='out/cyclic'; mono='out/monotonic'; png='docs/img/cyclic.png'" docs/plots/cyclic.gp
load 'docs/plots/common.gp'
set output png
set xlabel 'axial strain [10^{-3}]'; set ylabel 'axial stress [MPa]'
set title 'Cyclic compression (prediction) with the monotonic curve'
plot cyc.'/curve.csv' using ($5*1e3):($6/1e6) with lines lw 1.5 lc rgb '#c0504d' title 'bdem cyclic (no re-tuning)', \
     mono.'/curve.csv' using ($5*1e3):($6/1e6) with lines lw 2 lc rgb '#1f4e9c' title 'bdem monotonic (calibration)', \
     popovics(x) with lines lw 1 dt 2 lc rgb '#333333' title 'target curve'
