set terminal pngcairo size 760,520 enhanced font 'Sans,10'
set output 'fig55-fluctuations-vs-bond.png'
set grid
set key outside bottom center horizontal maxrows 4 font ',9'
set title 'Spatio-temporal fluctuations against Bo (thesis Figure 55)'
set xlabel 'Bo'
set ylabel '<sigma>/d'
set label 1 'no point of the study has a value here' at graph 0.5, 0.5 center
set yrange [0:1]
plot 0 notitle lc rgb 'white'
