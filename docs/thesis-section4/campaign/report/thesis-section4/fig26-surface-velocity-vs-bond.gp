set terminal pngcairo size 760,520 enhanced font 'Sans,10'
set output 'fig26-surface-velocity-vs-bond.png'
set grid
set key outside bottom center horizontal maxrows 4 font ',9'
set title 'Surface velocity against Bo (thesis Figures 24(b,c), 26)'
set xlabel 'Bo'
set ylabel '|surface velocity| (m/s)'
plot 'fig26-surface-velocity-vs-bond.dat' index 0 using 1:2:3 with yerrorlines dt 1 lc 1 pt 6 title 'v_s, 30 rpm, coulomb, dt 5e-6', 'fig26-surface-velocity-vs-bond.dat' index 1 using 1:2:3 with yerrorlines dt 1 lc 2 pt 6 title 'v_s, 70 rpm, coulomb, dt 5e-6', 'fig26-surface-velocity-vs-bond.dat' index 2 using 1:2:3 with yerrorlines dt 2 lc 1 pt 8 title 'v_s, 30 rpm, cundall-strack + rolling 0.1, dt 2e-5', 'fig26-surface-velocity-vs-bond.dat' index 3 using 1:2:3 with yerrorlines dt 2 lc 2 pt 8 title 'v_s, 70 rpm, cundall-strack + rolling 0.1, dt 2e-5'
