if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 900,650 font ',11' } else { set terminal png size 900,650 }
set output 'pareto.png'
set datafile separator ','
set datafile missing 'NaN'
set title 'Pareto front: comfort_vs_road_holding' noenhanced
set xlabel 'rms heave acceleration at the centre of gravity [m/s²]' noenhanced
set ylabel 'rms front tyre deflection [m]' noenhanced
set grid
set key top right noenhanced
plot 'evaluations.csv' skip 1 using 28:36 with points pt 7 ps 0.3 lc rgb '#b0b0b0' title 'all evaluations', \
     'pareto.csv' skip 1 using 5:6 with linespoints pt 7 ps 0.8 lw 2 lc rgb '#1f77b4' title 'non-dominated', \
     'pareto_knee.csv' skip 1 using 5:6 with points pt 9 ps 2.5 lc rgb '#d62728' title 'knee'
