if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 900,650 font ',11' } else { set terminal png size 900,650 }
set output 'optimum_control_weights_front_tyre_deflection.png'
set datafile separator ','
set datafile missing 'NaN'
set title 'Optimum /control/weights/front/tyre_deflection against /road/speed' noenhanced
set xlabel 'road speed [m/s]' noenhanced
set ylabel 'front tyre deflection weight [1/m²]' noenhanced
set grid
set key top left noenhanced
set logscale y
plot 'optimum.csv' skip 1 using 1:3 with linespoints pt 7 lw 2 title '/control/weights/front/tyre_deflection'
