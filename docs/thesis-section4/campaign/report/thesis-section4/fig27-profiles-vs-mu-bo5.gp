set terminal pngcairo size 760,520 enhanced font 'Sans,10'
set output 'fig27-profiles-vs-mu-bo5.png'
set grid
set key outside bottom center horizontal maxrows 4 font ',9'
set title 'Velocity profiles against mu, Bo 5 (thesis Figure 27)'
set xlabel 'depth d/R'
set ylabel 'velocity in the drum frame (m/s)'
plot 'fig27-profiles-vs-mu-bo5.dat' index 0 using 1:2 with lines lw 1.5 lc 1 dt 1 title 'mu 0.6, coulomb, dt 5e-6'
