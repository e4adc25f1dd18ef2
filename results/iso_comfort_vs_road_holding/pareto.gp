if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 900,650 font ',11' } else { set terminal png size 900,650 }
set output 'pareto.png'
set datafile separator ','
set datafile missing 'NaN'
set title 'Pareto front: iso_comfort_vs_road_holding' noenhanced
set xlabel 'ISO 2631-1 total value at driver [m/s²]' noenhanced
set ylabel 'front dynamic load coefficient [-]' noenhanced
set grid
set key top right noenhanced
plot 'evaluations.csv' skip 1 using 7:55 with points pt 7 ps 0.3 lc rgb '#b0b0b0' title 'all evaluations', \
     'pareto.csv' skip 1 using 5:6 with linespoints pt 7 ps 0.8 lw 2 lc rgb '#1f77b4' title 'non-dominated', \
     'pareto_knee.csv' skip 1 using 5:6 with points pt 9 ps 2.5 lc rgb '#d62728' title 'knee'
