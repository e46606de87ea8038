# Crack orientations: the broken bonds by their angle to the loading axis
# (0 deg: a crack across the axis, 90 deg: a crack along it), against the
# fraction an isotropic set of bond directions puts in each bin.
#   scripts/crack_orientation.py RUN     (writes RUN/crack_orientation.csv)
#   gnuplot -e "run='RUN'; png='cracks.png'" docs/plots/crack_orientation.gp
load 'docs/plots/common.gp'
set output png
data = run.'/crack_orientation.csv'
set xlabel 'angle between the broken bond and the loading axis [deg]'; set ylabel 'fraction of the broken bonds'
set xrange [0:90]; set xtics 10; set yrange [0:*]
set style fill solid 0.6 border -1
set boxwidth 0.9 relative
set title 'Crack orientations (broken bonds)'
plot data skip 1 using 3:5 with boxes lc rgb '#1f4e9c' title 'broken bonds', \
     data skip 1 using 3:6 with linespoints lw 2 pt 7 lc rgb '#c0504d' title 'isotropic directions'
