set terminal pngcairo size 760,520 enhanced font 'Sans,10'
set output 'fig47-isoperimetric-vs-froude.png'
set grid
set key outside bottom center horizontal maxrows 4 font ',9'
set title 'Isoperimetric ratio against Fr (thesis Figure 47)'
set xlabel 'Fr'
set ylabel 'isoperimetric ratio 4 pi A / L^2'
plot 'fig47-isoperimetric-vs-froude.dat' index 0 using 1:2:3 with yerrorlines dt 1 lc 1 pt 6 title 'ratio, Bo 0, coulomb, dt 5e-6', 'fig47-isoperimetric-vs-froude.dat' index 1 using 1:2:3 with yerrorlines dt 1 lc 2 pt 6 title 'ratio, Bo 5, coulomb, dt 5e-6', 'fig47-isoperimetric-vs-froude.dat' index 2 using 1:2:3 with yerrorlines dt 1 lc 3 pt 6 title 'ratio, Bo 10, coulomb, dt 5e-6', 'fig47-isoperimetric-vs-froude.dat' index 3 using 1:2:3 with yerrorlines dt 2 lc 1 pt 8 title 'ratio, Bo 0, cundall-strack + rolling 0.1, dt 2e-5', 'fig47-isoperimetric-vs-froude.dat' index 4 using 1:2:3 with yerrorlines dt 2 lc 2 pt 8 title 'ratio, Bo 5, cundall-strack + rolling 0.1, dt 2e-5', 'fig47-isoperimetric-vs-froude.dat' index 5 using 1:2:3 with yerrorlines dt 2 lc 3 pt 8 title 'ratio, Bo 10, cundall-strack + rolling 0.1, dt 2e-5'
