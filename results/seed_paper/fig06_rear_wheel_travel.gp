if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 900,650 font ',11' } else { set terminal png size 900,650 }
set output 'fig06_rear_wheel_travel.png'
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
set title 'Fig. 6: rms rear wheel travel (suspension stroke) against speed' noenhanced
set xlabel 'speed V [m/s]' noenhanced
set ylabel 'rms rear suspension stroke [mm]' noenhanced
set grid
set key outside below center horizontal height 1 noenhanced
plot 'fig06_rear_wheel_travel.csv' skip 1 using 1:2 with linespoints pt 7 ps 0.6 lw 2 title 'P_d = 0 m', \
     'fig06_rear_wheel_travel.csv' skip 1 using 1:3 with linespoints pt 7 ps 0.6 lw 2 title 'P_d = 0.5 m', \
     'fig06_rear_wheel_travel.csv' skip 1 using 1:4 with linespoints pt 7 ps 0.6 lw 2 title 'P_d = 1 m', \
     'fig06_rear_wheel_travel.csv' skip 1 using 1:5 with linespoints pt 7 ps 0.6 lw 2 title 'P_d = 2 m', \
     'fig06_rear_wheel_travel.csv' skip 1 using 1:6 with linespoints pt 7 ps 0.6 lw 2 title 'P_d = 3 m', \
     'fig06_rear_wheel_travel.csv' skip 1 using 1:7 with linespoints pt 7 ps 0.6 lw 2 title 'P_d = 5 m'
