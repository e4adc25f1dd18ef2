if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 900,650 font ',11' } else { set terminal png size 900,650 }
set output 'optimum_control_preview_distance.png'
set datafile separator ','
set datafile missing 'NaN'
set title 'Optimum /control/preview_distance against /road/speed' noenhanced
set xlabel 'road speed [m/s]' noenhanced
set ylabel 'preview distance [m]' noenhanced
set grid
set key top left noenhanced
plot 'optimum.csv' skip 1 using 1:2 with linespoints pt 7 lw 2 title '/control/preview_distance'
