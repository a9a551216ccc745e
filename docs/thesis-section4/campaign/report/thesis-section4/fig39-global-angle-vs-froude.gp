set terminal pngcairo size 760,520 enhanced font 'Sans,10'
set output 'fig39-global-angle-vs-froude.png'
set grid
set key outside bottom center horizontal maxrows 4 font ',9'
set title 'Global angle against Fr (thesis Figures 39, 41)'
set xlabel 'Fr'
set ylabel 'global angle (degrees)'
plot 'fig39-global-angle-vs-froude.dat' index 0 using 1:2:3 with yerrorlines dt 1 lc 1 pt 6 title 'Theta, Bo 0, coulomb, dt 5e-6', 'fig39-global-angle-vs-froude.dat' index 1 using 1:2:3 with yerrorlines dt 1 lc 2 pt 6 title 'Theta, Bo 5, coulomb, dt 5e-6', 'fig39-global-angle-vs-froude.dat' index 2 using 1:2:3 with yerrorlines dt 1 lc 3 pt 6 title 'Theta, Bo 10, coulomb, dt 5e-6', 'fig39-global-angle-vs-froude.dat' index 3 using 1:2:3 with yerrorlines dt 2 lc 1 pt 8 title 'Theta, Bo 0, cundall-strack + rolling 0.1, dt 2e-5', 'fig39-global-angle-vs-froude.dat' index 4 using 1:2:3 with yerrorlines dt 2 lc 2 pt 8 title 'Theta, Bo 5, cundall-strack + rolling 0.1, dt 2e-5', 'fig39-global-angle-vs-froude.dat' index 5 using 1:2:3 with yerrorlines dt 2 lc 3 pt 8 title 'Theta, Bo 10, cundall-strack + rolling 0.1, dt 2e-5', 'fig39-global-angle-vs-froude.dat' index 6 using 1:2 with lines lw 0.8 dt 3 lc 1 title 'Dury model, Bo 0, coulomb, dt 5e-6 (c = -3.94 s/m^2)', 'fig39-global-angle-vs-froude.dat' index 7 using 1:2 with lines lw 0.8 dt 3 lc 2 title 'Dury model, Bo 5, coulomb, dt 5e-6 (c = -3.94 s/m^2)', 'fig39-global-angle-vs-froude.dat' index 8 using 1:2 with lines lw 0.8 dt 3 lc 3 title 'Dury model, Bo 10, coulomb, dt 5e-6 (c = -3.94 s/m^2)'
