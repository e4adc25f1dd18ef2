if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 900,650 font ',11' } else { set terminal png size 900,650 }
set output 'pareto.png'
set datafile separator ','
set datafile missing 'NaN'
set linetype 1 lc rgb '#0072B2'
set linetype 2 lc rgb '#D55E00'
set linetype 3 lc rgb '#009E73'
set linetype 4 lc rgb '#CC79A7'
set linetype 5 lc rgb '#E69F00'
set linetype 6 lc rgb '#56B4E9'
set linetype 7 lc rgb '#000000'
set linetype cycle 7
set title 'Pareto front: comfort_vs_road_holding' noenhanced
set xlabel 'rms heave acceleration at the centre of gravity [m/s²]' noenhanced
set ylabel 'rms front tyre deflection [m]' noenhanced
set grid
set key outside below center horizontal height 1 noenhanced
set xrange [0.743901563526918:1.118833896484108]
set yrange [0.0018206937376256894:0.004642401867674263]
plot 'evaluations.csv' skip 1 using ((strcol(57) eq 'false') ? column(28) : NaN):36 with points pt 6 ps 0.4 lc rgb '#c0c0c0' title 'infeasible evaluations', \
     'evaluations.csv' skip 1 using ((strcol(57) eq 'true') ? column(28) : NaN):36 with points pt 7 ps 0.3 lc rgb '#909090' title 'feasible evaluations', \
     'pareto.csv' skip 1 using 5:6 with linespoints pt 7 ps 0.8 lw 2 lc rgb '#0072B2' title 'non-dominated', \
     'pareto_knee.csv' skip 1 using 5:6 with points pt 9 ps 2.5 lc rgb '#D55E00' title 'knee'
