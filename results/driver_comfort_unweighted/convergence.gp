if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 900,650 font ',11' } else { set terminal png size 900,650 }
set output 'convergence.png'
set datafile separator ','
set datafile missing 'NaN'
set title 'Convergence: driver_comfort_unweighted' noenhanced
set xlabel 'evaluation' noenhanced
set ylabel 'best feasible rms vertical acceleration at driver [m/s²]' noenhanced
set grid
set key top right noenhanced
plot 'convergence.csv' skip 1 using 1:2 with lines lw 2 title 'best so far'
