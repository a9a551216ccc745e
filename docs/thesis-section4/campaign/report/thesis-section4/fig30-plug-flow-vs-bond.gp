set terminal pngcairo size 760,520 enhanced font 'Sans,10'
set output 'fig30-plug-flow-vs-bond.png'
set grid
set key outside bottom center horizontal maxrows 4 font ',9'
set title 'Plug-flow depth against Bo (thesis Figure 30)'
set xlabel 'Bo'
set ylabel 'plug-flow depth d/R'
set label 1 'no point of the study has a value here' at graph 0.5, 0.5 center
set yrange [0:1]
plot 0 notitle lc rgb 'white'
