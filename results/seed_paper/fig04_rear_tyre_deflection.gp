if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 900,650 font ',11' } else { set terminal png size 900,650 }
set output 'fig04_rear_tyre_deflection.png'
set datafile separator ','
set datafile missing 'NaN'
set title 'Fig. 4: rms rear tyre deflection against speed' noenhanced
set xlabel 'speed V [m/s]' noenhanced
set ylabel 'rms rear tyre deflection [mm]' noenhanced
set grid
set key top right noenhanced
plot 'fig04_rear_tyre_deflection.csv' skip 1 using 1:2 with linespoints pt 7 ps 0.6 lw 2 title 'P_d [m] = 0', \
     'fig04_rear_tyre_deflection.csv' skip 1 using 1:3 with linespoints pt 7 ps 0.6 lw 2 title 'P_d [m] = 0.5', \
     'fig04_rear_tyre_deflection.csv' skip 1 using 1:4 with linespoints pt 7 ps 0.6 lw 2 title 'P_d [m] = 1', \
     'fig04_rear_tyre_deflection.csv' skip 1 using 1:5 with linespoints pt 7 ps 0.6 lw 2 title 'P_d [m] = 2', \
     'fig04_rear_tyre_deflection.csv' skip 1 using 1:6 with linespoints pt 7 ps 0.6 lw 2 title 'P_d [m] = 3', \
     'fig04_rear_tyre_deflection.csv' skip 1 using 1:7 with linespoints pt 7 ps 0.6 lw 2 title 'P_d [m] = 5'
