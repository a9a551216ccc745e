set terminal pngcairo size 760,520 enhanced font 'Sans,10'
set output 'fig45-global-angle-vs-mu.png'
set grid
set key outside bottom center horizontal maxrows 4 font ',9'
set title 'Global angle against mu, 30 rpm (thesis Figure 45)'
set xlabel 'mu'
set ylabel 'global angle (degrees)'
plot 'fig45-global-angle-vs-mu.dat' index 0 using 1:2:3 with yerrorlines dt 1 lc 1 pt 6 title 'Theta, Bo 0, coulomb, dt 5e-6', 'fig45-global-angle-vs-mu.dat' index 1 using 1:2:3 with yerrorlines dt 1 lc 2 pt 6 title 'Theta, Bo 5, coulomb, dt 5e-6', 'fig45-global-angle-vs-mu.dat' index 2 using 1:2:3 with yerrorlines dt 2 lc 1 pt 8 title 'Theta, Bo 0, cundall-strack + rolling 0.1, dt 2e-5', 'fig45-global-angle-vs-mu.dat' index 3 using 1:2:3 with yerrorlines dt 2 lc 2 pt 8 title 'Theta, Bo 5, cundall-strack + rolling 0.1, dt 2e-5'
