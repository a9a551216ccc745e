set terminal pngcairo size 760,520 enhanced font 'Sans,10'
set output 'fig37-local-angles-vs-bond-rpm30.png'
set grid
set key outside bottom center horizontal maxrows 4 font ',9'
set title 'Local angles against Bo, 30 rpm (thesis Figure 37)'
set xlabel 'Bo'
set ylabel 'angle (degrees)'
set label 1 'no point of the study has a value here' at graph 0.5, 0.5 center
set yrange [0:1]
plot 0 notitle lc rgb 'white'
