# Unloading secant modulus (E_un / E0) against the cumulative damage at each
# unloading point: broken bonds and bonds with any crack event, as fractions
# of the bonds at the start.
#   scripts/unloading_damage.py RUN      (writes RUN/unloading_damage.csv)
#   gnuplot -e "run='RUN'; png='unloading_damage.png'" docs/plots/unloading_damage.gp
load 'docs/plots/common.gp'
set output png
data = run.'/unloading_damage.csv'
set xlabel 'bonds [% of the bonds at the start]'; set ylabel 'E_{un} / E_0'
set yrange [0:1.05]; set key top right
set title 'Stiffness degradation against damage, per cycle'
plot data skip 1 using ($8*100):6 with linespoints lw 2 pt 7 lc rgb '#1f4e9c' title 'against broken bonds', \
     data skip 1 using ($9*100):6 with linespoints lw 2 pt 5 dt 2 lc rgb '#c0504d' title 'against damaged bonds (any crack event)'
