if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 900,650 font ',11' } else { set terminal png size 900,650 }
set output 'fig09_road_psd.png'
set datafile separator ','
set datafile missing 'NaN'
set title 'Fig. 9: simulated and target PSD of the road profile (front wheel)' noenhanced
set xlabel 'frequency [Hz]' noenhanced
set ylabel 'road displacement PSD [m^2/(rad/s)], one-sided' noenhanced
set grid
set key top right noenhanced
set logscale x
set logscale y
set xrange [0.1:100]
plot 'fig09_road_psd.csv' skip 1 using 1:3 with lines lw 1 lc rgb '#1f77b4' title 'simulated (Welch)', \
     'fig09_road_psd.csv' skip 1 using 1:4 with lines lw 2 dt 2 lc rgb '#d62728' title 'target 2 c V / omega^2'
