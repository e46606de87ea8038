# (3) plastic strain and unloading modulus vs unloading strain, normalised by
# eps_c and E of the monotonic response, against Karsan & Jirsa (1969).
#   gnuplot -e "cyc='out/cyclic'; ec=2.2e-3; E=30e9; png='docs/img/cycles.png'" docs/plots/cycles.gp
ec_run = ec; E_run = E
load 'docs/plots/common.gp'
set output png
set multiplot layout 1,2
set xlabel '{/Symbol e}_{un} / {/Symbol e}_c'
set ylabel '{/Symbol e}_p / {/Symbol e}_c'
set title 'Plastic strain'
set xrange [0:3.5]; set yrange [0:*]
set key top left
plot cyc.'/cycles.csv' using ($2/ec_run):($4/ec_run) with linespoints pt 7 ps 1.5 lw 2 lc rgb '#c0504d' title 'bdem', \
     kj(x) with lines lw 2 dt 2 lc rgb '#333333' title 'Karsan & Jirsa (1969)'
set ylabel 'E_{un} / E'
set title 'Unloading secant modulus'
set yrange [0:1.2]
set key top right
# Implied by Karsan & Jirsa's plastic strain on the target envelope (sigma_min ~ 0).
eun(x) = popovics(x * ec) / (30000.0 * (x - kj(x)) * ec * 1e-3)
plot cyc.'/cycles.csv' using ($2/ec_run):($6/E_run) with linespoints pt 7 ps 1.5 lw 2 lc rgb '#c0504d' title 'bdem', \
     eun(x) with lines lw 2 dt 2 lc rgb '#333333' title 'Karsan & Jirsa + target envelope'
unset multiplot
