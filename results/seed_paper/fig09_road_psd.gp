if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 900,650 font ',11' } else { set terminal png size 900,650 }
set output 'fig09_road_psd.png'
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
set title 'Fig. 9: simulated and target PSD of the road profile (front wheel)' noenhanced
set xlabel 'frequency [Hz]' noenhanced
set ylabel 'road displacement PSD [m²/(rad/s)], one-sided' noenhanced
set grid
set key outside below center horizontal height 1 noenhanced
set logscale x
set logscale y
set xrange [0.1:100]
plot 'fig09_road_psd.csv' skip 1 using 1:3 with lines lw 1 lc rgb '#0072B2' title 'simulated (Welch)', \
     'fig09_road_psd.csv' skip 1 using 1:4 with lines lw 2 dt 2 lc rgb '#D55E00' title 'target 2 c V / ω²'
