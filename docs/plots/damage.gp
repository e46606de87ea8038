# (4) damage progress: broken bonds per phase pair and mode vs strain.
#   gnuplot -e "run='out/cyclic'; png='docs/img/damage.png'" docs/plots/damage.gp
load 'docs/plots/common.gp'
set output png
set xlabel 'axial strain [10^{-3}]'; set ylabel 'broken bonds'
set key top left
set title 'Damage progress: broken bonds by phase pair and failure mode'
# curve.csv columns: 12-14 aggregate-mortar (ITZ) tension/shear/mixed, 15-17 mortar-mortar.
plot run.'/curve.csv' using ($5*1e3):12 with lines lw 2 lc rgb '#c0504d' title 'ITZ, tension', \
     run.'/curve.csv' using ($5*1e3):13 with lines lw 2 dt 2 lc rgb '#c0504d' title 'ITZ, shear', \
     run.'/curve.csv' using ($5*1e3):15 with lines lw 2 lc rgb '#1f4e9c' title 'MM, tension', \
     run.'/curve.csv' using ($5*1e3):16 with lines lw 2 dt 2 lc rgb '#1f4e9c' title 'MM, shear'
