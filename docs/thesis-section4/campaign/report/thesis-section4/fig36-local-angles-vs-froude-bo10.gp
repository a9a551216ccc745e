set terminal pngcairo size 760,520 enhanced font 'Sans,10'
set output 'fig36-local-angles-vs-froude-bo10.png'
set grid
set key outside bottom center horizontal maxrows 4 font ',9'
set title 'Local angles against Fr, Bo 10 (thesis Figure 36)'
set xlabel 'Fr'
set ylabel 'angle (degrees)'
set label 1 'no point of the study has a value here' at graph 0.5, 0.5 center
set yrange [0:1]
plot 0 notitle lc rgb 'white'
