if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 900,650 font ',11' } else { set terminal png size 900,650 }
set output 'convergence.png'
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
set title 'Convergence: laden_unladen_active' noenhanced
set xlabel 'evaluation' noenhanced
set ylabel 'best feasible ISO 2631-1 total value at driver, max over scenarios [m/s²]' noenhanced
set grid
set key outside below center horizontal height 1 noenhanced
plot 'convergence.csv' skip 1 using 1:2 with lines lw 2 title 'best feasible design so far'
