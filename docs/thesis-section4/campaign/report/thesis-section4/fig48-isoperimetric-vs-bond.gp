set terminal pngcairo size 760,520 enhanced font 'Sans,10'
set output 'fig48-isoperimetric-vs-bond.png'
set grid
set key outside bottom center horizontal maxrows 4 font ',9'
set title 'Isoperimetric ratio against Bo (thesis Figure 48)'
set xlabel 'Bo'
set ylabel 'isoperimetric ratio 4 pi A / L^2'
set label 1 'no point of the study has a value here' at graph 0.5, 0.5 center
set yrange [0:1]
plot 0 notitle lc rgb 'white'
