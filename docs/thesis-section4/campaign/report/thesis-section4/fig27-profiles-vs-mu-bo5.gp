set terminal pngcairo size 760,520 enhanced font 'Sans,10'
set output 'fig27-profiles-vs-mu-bo5.png'
set grid
set key outside bottom center horizontal maxrows 4 font ',9'
set title 'Velocity profiles against mu, Bo 5 (thesis Figure 27)'
set xlabel 'depth d/R'
set ylabel 'velocity in the drum frame (m/s)'
set label 1 'no profile' at graph 0.5, 0.5 center
set yrange [0:1]
plot 0 notitle lc rgb 'white'
