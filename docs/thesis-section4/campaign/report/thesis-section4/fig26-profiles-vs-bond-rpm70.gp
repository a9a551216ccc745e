set terminal pngcairo size 760,520 enhanced font 'Sans,10'
set output 'fig26-profiles-vs-bond-rpm70.png'
set grid
set key outside bottom center horizontal maxrows 4 font ',9'
set title 'Velocity profiles, 70 rpm (thesis Figure 26)'
set xlabel 'depth d/R'
set ylabel 'velocity in the drum frame (m/s)'
plot 'fig26-profiles-vs-bond-rpm70.dat' index 0 using 1:2 with lines lw 1.5 lc 1 dt 1 title 'Bo 0, coulomb, dt 5e-6', 'fig26-profiles-vs-bond-rpm70.dat' index 1 using 1:2 with lines lw 1.5 lc 2 dt 1 title 'Bo 5, coulomb, dt 5e-6', 'fig26-profiles-vs-bond-rpm70.dat' index 2 using 1:2 with lines lw 1.5 lc 3 dt 1 title 'Bo 10, coulomb, dt 5e-6', 'fig26-profiles-vs-bond-rpm70.dat' index 3 using 1:2 with lines lw 1.5 lc 4 dt 1 title 'Bo 1, coulomb, dt 5e-6'
