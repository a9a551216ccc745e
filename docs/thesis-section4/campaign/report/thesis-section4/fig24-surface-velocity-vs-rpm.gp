set terminal pngcairo size 760,520 enhanced font 'Sans,10'
set output 'fig24-surface-velocity-vs-rpm.png'
set grid
set key outside bottom center horizontal maxrows 4 font ',9'
set title 'Surface velocity against rpm (the profiles'' d/R = 0, thesis Figure 24)'
set xlabel 'rpm'
set ylabel '|surface velocity| (m/s)'
plot 'fig24-surface-velocity-vs-rpm.dat' index 0 using 1:2:3 with yerrorlines dt 1 lc 1 pt 6 title 'v_s, Bo 0, coulomb, dt 5e-6', 'fig24-surface-velocity-vs-rpm.dat' index 1 using 1:2:3 with yerrorlines dt 1 lc 2 pt 6 title 'v_s, Bo 5, coulomb, dt 5e-6', 'fig24-surface-velocity-vs-rpm.dat' index 2 using 1:2:3 with yerrorlines dt 1 lc 3 pt 6 title 'v_s, Bo 10, coulomb, dt 5e-6', 'fig24-surface-velocity-vs-rpm.dat' index 3 using 1:2:3 with yerrorlines dt 2 lc 1 pt 8 title 'v_s, Bo 0, cundall-strack + rolling 0.1, dt 2e-5', 'fig24-surface-velocity-vs-rpm.dat' index 4 using 1:2:3 with yerrorlines dt 2 lc 2 pt 8 title 'v_s, Bo 5, cundall-strack + rolling 0.1, dt 2e-5', 'fig24-surface-velocity-vs-rpm.dat' index 5 using 1:2:3 with yerrorlines dt 2 lc 3 pt 8 title 'v_s, Bo 10, cundall-strack + rolling 0.1, dt 2e-5'
