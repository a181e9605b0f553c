# The learning curve in README (docs/images/train_hover.png), from the curves of
#   python3 examples/train_hover.py --action ctbr --curve ctbr.csv
#   python3 examples/train_hover.py --action rotors --curve rotors.csv
# run beside them: gnuplot -e out=\"docs/images/train_hover.png\" docs/images/train_hover.gp
set terminal pngcairo size 900,420 font "DejaVu Sans,10"
if (!exists("out")) out = "train_hover.png"
set output out
set datafile separator ","
set key bottom right
set xlabel "generation (32 episodes of 250 steps each)"
set ylabel "mean return of the generation's candidates"
set yrange [0:255]
set grid
set title "examples/train_hover.py: ARS over a linear policy, HoverEnv, spread starts" noenhanced
plot "ctbr.csv" skip 1 using 1:3 with lines lw 2 lc rgb "#1f77b4" title "ctbr action (40 s)", \
     "rotors.csv" skip 1 using 1:3 with lines lw 2 lc rgb "#d62728" title "rotors action (53 s)", \
     245.45 with lines dt 2 lc rgb "black" title "built-in PID, held-out (245.4)", \
     32.19 with lines dt 3 lc rgb "gray40" title "zero action, held-out (rotors 32.2, ctbr 38.5)"
