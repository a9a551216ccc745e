# The dynamic angle against dt for the three friction laws at 30 and 70 rpm (friction-laws-dt.dat,
# from studies/friction-models-dt.toml and studies/friction-rolling-dt.toml): gnuplot friction-laws-dt.gp
set terminal pngcairo size 900,560 enhanced font 'Sans,11'
set output 'friction-laws-dt.png'
set logscale x
set xrange [2e-6:5e-5]
set xtics ('2.5e-6' 2.5e-6, '5e-6' 5e-6, '1e-5' 1e-5, '2e-5' 2e-5, '4e-5' 4e-5)
set xlabel 'dt (s)'
set ylabel 'dynamic angle (deg)'
set key outside right
set grid
set title 'thesis drum, 5-s runs, mean +- standard error over three seeds'
plot 'friction-laws-dt.dat' index 0 using 1:2:3 with yerrorlines lw 2 lc rgb '#d7301f' title 'slip-only Coulomb, 30 rpm', \
     '' index 1 using 1:2:3 with yerrorlines lw 2 dt 2 lc rgb '#d7301f' title 'slip-only Coulomb, 70 rpm', \
     '' index 2 using 1:2:3 with yerrorlines lw 2 lc rgb '#2c3e91' title 'static friction, 30 rpm', \
     '' index 3 using 1:2:3 with yerrorlines lw 2 dt 2 lc rgb '#2c3e91' title 'static friction, 70 rpm', \
     '' index 4 using 1:2:3 with yerrorlines lw 2 lc rgb '#1fa187' title '+ rolling resistance, 30 rpm', \
     '' index 5 using 1:2:3 with yerrorlines lw 2 dt 2 lc rgb '#1fa187' title '+ rolling resistance, 70 rpm'
