if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 900,650 font ',11' } else { set terminal png size 900,650 }
set output 'fig11_rear_wheel_travel_mc.png'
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
set title 'Fig. 11: rms rear wheel travel, simulation against equivalent linearization' noenhanced
set xlabel 'speed V [m/s]' noenhanced
set ylabel 'rms rear suspension stroke [mm]' noenhanced
set grid
set key outside below center horizontal height 1 noenhanced
plot 'fig11_rear_wheel_travel_mc.csv' skip 1 using 1:2 with lines lw 2 dt 1 lc rgb '#0072B2' title 'equivalent linearization, P_d = 0 m', \
     'fig11_rear_wheel_travel_mc.csv' skip 1 using 1:3 with lines lw 1 dt 3 lc rgb '#0072B2' title 'band-limited linear (100 Hz), P_d = 0 m', \
     'fig11_rear_wheel_travel_mc_2se.csv' skip 1 using 1:4:5 with yerrorbars pt 7 ps 1.3 lc rgb '#0072B2' title 'Monte Carlo (+-2 s.e.), P_d = 0 m', \
     'fig11_rear_wheel_travel_mc.csv' skip 1 using 1:6 with lines lw 2 dt 2 lc rgb '#D55E00' title 'equivalent linearization, P_d = 2 m', \
     'fig11_rear_wheel_travel_mc.csv' skip 1 using 1:7 with lines lw 1 dt 3 lc rgb '#D55E00' title 'band-limited linear (100 Hz), P_d = 2 m', \
     'fig11_rear_wheel_travel_mc_2se.csv' skip 1 using 1:8:9 with yerrorbars pt 3 ps 1.3 lc rgb '#D55E00' title 'Monte Carlo (+-2 s.e.), P_d = 2 m'
