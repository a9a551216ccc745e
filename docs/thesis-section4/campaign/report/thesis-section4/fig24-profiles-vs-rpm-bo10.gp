set terminal pngcairo size 760,520 enhanced font 'Sans,10'
set output 'fig24-profiles-vs-rpm-bo10.png'
set grid
set key outside bottom center horizontal maxrows 4 font ',9'
set title 'Velocity profiles, Bo 10 (thesis Figure 24)'
set xlabel 'depth d/R'
set ylabel 'velocity in the drum frame (m/s)'
set label 1 'no profile' at graph 0.5, 0.5 center
set yrange [0:1]
plot 0 notitle lc rgb 'white'
