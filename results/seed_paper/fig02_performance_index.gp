if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 900,650 font ',11' } else { set terminal png size 900,650 }
set output 'fig02_performance_index.png'
set datafile separator ','
set datafile missing 'NaN'
set title 'Fig. 2: performance index against preview distance' noenhanced
set xlabel 'preview distance P_d [m]' noenhanced
set ylabel 'performance index E[z''Qz + u''Ru]' noenhanced
set grid
set key top right noenhanced
plot 'fig02_performance_index.csv' skip 1 using 1:2 with linespoints pt 7 ps 0.6 lw 2 title 'V [m/s] = 5', \
     'fig02_performance_index.csv' skip 1 using 1:3 with linespoints pt 7 ps 0.6 lw 2 title 'V [m/s] = 10', \
     'fig02_performance_index.csv' skip 1 using 1:4 with linespoints pt 7 ps 0.6 lw 2 title 'V [m/s] = 15', \
     'fig02_performance_index.csv' skip 1 using 1:5 with linespoints pt 7 ps 0.6 lw 2 title 'V [m/s] = 20', \
     'fig02_performance_index.csv' skip 1 using 1:6 with linespoints pt 7 ps 0.6 lw 2 title 'V [m/s] = 25', \
     'fig02_performance_index.csv' skip 1 using 1:7 with linespoints pt 7 ps 0.6 lw 2 title 'V [m/s] = 30'
