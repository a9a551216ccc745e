set terminal pngcairo size 760,520 enhanced font 'Sans,10'
set output 'fig36-local-angles-vs-froude-bo10.png'
set grid
set key outside bottom center horizontal maxrows 4 font ',9'
set title 'Local angles against Fr, Bo 10 (thesis Figure 36)'
set xlabel 'Fr'
set ylabel 'angle (degrees)'
plot 'fig36-local-angles-vs-froude-bo10.dat' index 0 using 1:2:3 with yerrorlines dt 1 lc 1 pt 6 title 'theta_{bottom}, coulomb, dt 5e-6', 'fig36-local-angles-vs-froude-bo10.dat' index 1 using 1:2:3 with yerrorlines dt 1 lc 2 pt 6 title 'theta_{mid}, coulomb, dt 5e-6', 'fig36-local-angles-vs-froude-bo10.dat' index 2 using 1:2:3 with yerrorlines dt 1 lc 3 pt 6 title 'theta_{top}, coulomb, dt 5e-6', 'fig36-local-angles-vs-froude-bo10.dat' index 3 using 1:2:3 with yerrorlines dt 2 lc 1 pt 8 title 'theta_{bottom}, cundall-strack + rolling 0.1, dt 2e-5', 'fig36-local-angles-vs-froude-bo10.dat' index 4 using 1:2:3 with yerrorlines dt 2 lc 2 pt 8 title 'theta_{mid}, cundall-strack + rolling 0.1, dt 2e-5', 'fig36-local-angles-vs-froude-bo10.dat' index 5 using 1:2:3 with yerrorlines dt 2 lc 3 pt 8 title 'theta_{top}, cundall-strack + rolling 0.1, dt 2e-5'
