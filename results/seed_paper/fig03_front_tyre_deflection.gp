if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 900,650 font ',11' } else { set terminal png size 900,650 }
set output 'fig03_front_tyre_deflection.png'
set datafile separator ','
set datafile missing 'NaN'
set title 'Fig. 3: rms front tyre deflection against preview distance' noenhanced
set xlabel 'preview distance P_d [m]' noenhanced
set ylabel 'rms front tyre deflection [mm]' noenhanced
set grid
set key top right noenhanced
plot 'fig03_front_tyre_deflection.csv' skip 1 using 1:2 with linespoints pt 7 ps 0.6 lw 2 title 'V [m/s] = 5', \
     'fig03_front_tyre_deflection.csv' skip 1 using 1:3 with linespoints pt 7 ps 0.6 lw 2 title 'V [m/s] = 10', \
     'fig03_front_tyre_deflection.csv' skip 1 using 1:4 with linespoints pt 7 ps 0.6 lw 2 title 'V [m/s] = 15', \
     'fig03_front_tyre_deflection.csv' skip 1 using 1:5 with linespoints pt 7 ps 0.6 lw 2 title 'V [m/s] = 20', \
     'fig03_front_tyre_deflection.csv' skip 1 using 1:6 with linespoints pt 7 ps 0.6 lw 2 title 'V [m/s] = 25', \
     'fig03_front_tyre_deflection.csv' skip 1 using 1:7 with linespoints pt 7 ps 0.6 lw 2 title 'V [m/s] = 30'
