if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 900,650 font ',11' } else { set terminal png size 900,650 }
set output 'optimum_rms_body_heave_acceleration.png'
set datafile separator ','
set datafile missing 'NaN'
set title 'Optimum /rms/body/heave_acceleration against /road/speed' noenhanced
set xlabel 'road speed [m/s]' noenhanced
set ylabel 'rms heave acceleration at the centre of gravity [m/s²]' noenhanced
set grid
set key top left noenhanced
plot 'optimum.csv' skip 1 using 1:5 with linespoints pt 7 lw 2 title '/rms/body/heave_acceleration'
