if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 900,650 font ',11' } else { set terminal png size 900,650 }
set output 'convergence.png'
set datafile separator ','
set datafile missing 'NaN'
set title 'Convergence: preview_per_speed' noenhanced
set xlabel 'evaluation' noenhanced
set ylabel 'best feasible rms heave acceleration at the centre of gravity [m/s²]' noenhanced
set grid
set key top right noenhanced
plot 'convergence.csv' skip 1 using 1:2 with lines lw 2 title '/road/speed=5', \
     'convergence.csv' skip 1 using 1:3 with lines lw 2 title '/road/speed=10', \
     'convergence.csv' skip 1 using 1:4 with lines lw 2 title '/road/speed=15', \
     'convergence.csv' skip 1 using 1:5 with lines lw 2 title '/road/speed=20', \
     'convergence.csv' skip 1 using 1:6 with lines lw 2 title '/road/speed=25', \
     'convergence.csv' skip 1 using 1:7 with lines lw 2 title '/road/speed=30'
