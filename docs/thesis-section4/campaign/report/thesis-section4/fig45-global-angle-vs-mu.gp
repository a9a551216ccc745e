set terminal pngcairo size 760,520 enhanced font 'Sans,10'
set output 'fig45-global-angle-vs-mu.png'
set grid
set key outside bottom center horizontal maxrows 4 font ',9'
set title 'Global angle against mu, 30 rpm (thesis Figure 45)'
set xlabel 'mu'
set ylabel 'global angle (degrees)'
set label 1 'no point of the study has a value here' at graph 0.5, 0.5 center
set yrange [0:1]
plot 0 notitle lc rgb 'white'
