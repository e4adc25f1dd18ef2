if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 900,650 font ',11' } else { set terminal png size 900,650 }
set output 'fig06_rear_wheel_travel.png'
set datafile separator ','
set datafile missing 'NaN'
set title 'Fig. 6: rms rear wheel travel (suspension stroke) against speed' noenhanced
set xlabel 'speed V [m/s]' noenhanced
set ylabel 'rms rear suspension stroke [mm]' noenhanced
set grid
set key top right noenhanced
plot 'fig06_rear_wheel_travel.csv' skip 1 using 1:2 with linespoints pt 7 ps 0.6 lw 2 title 'P_d [m] = 0', \
     'fig06_rear_wheel_travel.csv' skip 1 using 1:3 with linespoints pt 7 ps 0.6 lw 2 title 'P_d [m] = 0.5', \
     'fig06_rear_wheel_travel.csv' skip 1 using 1:4 with linespoints pt 7 ps 0.6 lw 2 title 'P_d [m] = 1', \
     'fig06_rear_wheel_travel.csv' skip 1 using 1:5 with linespoints pt 7 ps 0.6 lw 2 title 'P_d [m] = 2', \
     'fig06_rear_wheel_travel.csv' skip 1 using 1:6 with linespoints pt 7 ps 0.6 lw 2 title 'P_d [m] = 3', \
     'fig06_rear_wheel_travel.csv' skip 1 using 1:7 with linespoints pt 7 ps 0.6 lw 2 title 'P_d [m] = 5'
