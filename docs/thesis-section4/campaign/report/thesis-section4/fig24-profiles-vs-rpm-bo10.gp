set terminal pngcairo size 760,520 enhanced font 'Sans,10'
set output 'fig24-profiles-vs-rpm-bo10.png'
set grid
set key outside bottom center horizontal maxrows 4 font ',9'
set title 'Velocity profiles, Bo 10 (thesis Figure 24)'
set xlabel 'depth d/R'
set ylabel 'velocity in the drum frame (m/s)'
plot 'fig24-profiles-vs-rpm-bo10.dat' index 0 using 1:2 with lines lw 1.5 lc 1 dt 1 title '10 rpm, coulomb, dt 5e-6', 'fig24-profiles-vs-rpm-bo10.dat' index 1 using 1:2 with lines lw 1.5 lc 2 dt 1 title '20 rpm, coulomb, dt 5e-6', 'fig24-profiles-vs-rpm-bo10.dat' index 2 using 1:2 with lines lw 1.5 lc 3 dt 1 title '30 rpm, coulomb, dt 5e-6', 'fig24-profiles-vs-rpm-bo10.dat' index 3 using 1:2 with lines lw 1.5 lc 4 dt 1 title '40 rpm, coulomb, dt 5e-6', 'fig24-profiles-vs-rpm-bo10.dat' index 4 using 1:2 with lines lw 1.5 lc 5 dt 1 title '50 rpm, coulomb, dt 5e-6', 'fig24-profiles-vs-rpm-bo10.dat' index 5 using 1:2 with lines lw 1.5 lc 6 dt 1 title '60 rpm, coulomb, dt 5e-6', 'fig24-profiles-vs-rpm-bo10.dat' index 6 using 1:2 with lines lw 1.5 lc 7 dt 1 title '70 rpm, coulomb, dt 5e-6', 'fig24-profiles-vs-rpm-bo10.dat' index 7 using 1:2 with lines lw 1.5 lc 8 dt 1 title '80 rpm, coulomb, dt 5e-6', 'fig24-profiles-vs-rpm-bo10.dat' index 8 using 1:2 with lines lw 1.5 lc 1 dt 1 title '90 rpm, coulomb, dt 5e-6', 'fig24-profiles-vs-rpm-bo10.dat' index 9 using 1:2 with lines lw 1.5 lc 2 dt 1 title '100 rpm, coulomb, dt 5e-6'
