# Lateral and volumetric strain against axial strain, the volumetric
# reversal point marked with its sigma/f_c (compression positive: the
# lateral strain is negative when the sample expands; eps_v = eps_a + 2 eps_lat).
#   scripts/volumetric_strain.py RUN     (writes RUN/volumetric.csv, RUN/volumetric_reversal.csv)
#   gnuplot -e "run='RUN'; png='volumetric.png'" docs/plots/volumetric.gp
load 'docs/plots/common.gp'
set output png
data = run.'/volumetric.csv'; rev = run.'/volumetric_reversal.csv'
stats rev skip 1 using 1 nooutput name 'RA'
stats rev skip 1 using 3 nooutput name 'RS'
stats rev skip 1 using 4 nooutput name 'RV'
set xlabel 'axial strain [10^{-3}]'; set ylabel 'strain [10^{-3}]'
set y2label 'stress / f_c'; set y2tics; set ytics nomirror; set y2range [0:1.05]
set key bottom left opaque box
set title 'Lateral and volumetric strain (virgin loading, mid-height mantle)'
set label 1 sprintf('reversal: {/Symbol s}/f_c = %.2f', RS_max) at RA_max*1e3, RV_max*1e3 offset 1,1
plot data skip 1 using ($1*1e3):($2*1e3) with lines lw 2 lc rgb '#c0504d' title 'lateral {/Symbol e}_{lat}', \
     data skip 1 using ($1*1e3):($4*1e3) with lines lw 2 lc rgb '#1f4e9c' title 'volumetric {/Symbol e}_v (running mean)', \
     data skip 1 using ($1*1e3):6 axes x1y2 with lines lw 1 lc rgb '#808080' title 'stress / f_c', \
     rev skip 1 using ($1*1e3):($4*1e3) with points pt 7 ps 1.8 lc rgb '#000000' title 'volumetric reversal'
