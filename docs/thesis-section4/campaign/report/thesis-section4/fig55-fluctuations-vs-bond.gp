set terminal pngcairo size 760,520 enhanced font 'Sans,10'
set output 'fig55-fluctuations-vs-bond.png'
set grid
set key outside bottom center horizontal maxrows 4 font ',9'
set title 'Spatio-temporal fluctuations against Bo (thesis Figure 55)'
set xlabel 'Bo'
set ylabel '<sigma>/d'
plot 'fig55-fluctuations-vs-bond.dat' index 0 using 1:2:3 with yerrorlines dt 1 lc 1 pt 6 title '<sigma>/d, 30 rpm, coulomb, dt 5e-6', 'fig55-fluctuations-vs-bond.dat' index 1 using 1:2:3 with yerrorlines dt 1 lc 2 pt 6 title '<sigma>/d, 70 rpm, coulomb, dt 5e-6', 'fig55-fluctuations-vs-bond.dat' index 2 using 1:2:3 with yerrorlines dt 2 lc 1 pt 8 title '<sigma>/d, 30 rpm, cundall-strack + rolling 0.1, dt 2e-5', 'fig55-fluctuations-vs-bond.dat' index 3 using 1:2:3 with yerrorlines dt 2 lc 2 pt 8 title '<sigma>/d, 70 rpm, cundall-strack + rolling 0.1, dt 2e-5'
