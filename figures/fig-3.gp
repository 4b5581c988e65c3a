# Paper Fig. 3: bins of 0.5 d fixed in the lab frame over a real base (side view of the slice
# 4 < y < 6): (a) the fixed base, z = 0 its bottom, the lowest flowing grain in the bin centred at
# 1.75 d; (b) the base at its lowest, z_b = -A with A = 0.5 d.
load 'figures/style.gp'
W = 1100; H = 520
A = 0.5
slab(y) = (y > 4 && y < 6)
stats data.'/snapshot.dat' u (column(5)==0 && slab($2) ? $3 : 1/0) nooutput name 'LOW'
set macros
bins = "do for [b=0:6] { set arrow b+10 from 0, b*0.5 to 10, b*0.5 nohead lc rgb '#d62728' lw 1 dt 2 }; \
  set object 1 rect from 0,1.5 to 10,2.0 fc rgb '#d62728' fs transparent solid 0.12 noborder"
plot_cmd = "set multiplot layout 1,2; set size ratio -1; set xrange [0:10]; set yrange [-0.8:3.6]; set key off; \
  set xlabel 'x / d'; set ylabel 'z / d'; @bins; \
  set label 1 'z = 0' at 10.1,0 left font ',9'; set label 2 'bin at 1.75 d' at 10.1,1.75 left font ',9'; \
  set title '(a) fixed base'; \
  plot data.'/snapshot.dat' u 1:(column(5)==1 && slab($2) ? $3 : 1/0):4 w circles fc rgb '#8c8c8c' fs solid 0.8, \
       '' u 1:(column(5)==0 && slab($2) && $3 < LOW_min + 0.6 ? $3 : 1/0):4 w circles fc rgb '#ff7f0e' fs solid 0.8; \
  set title sprintf('(b) base at its lowest, z_b = -A = -%.1f d', A); unset label 1; unset label 2; \
  set label 99 corner at screen 0.99,0.02 right font ',8' tc rgb '#777777'; \
  plot data.'/snapshot.dat' u 1:(column(5)==1 && slab($2) ? $3 - A : 1/0):4 w circles fc rgb '#8c8c8c' fs solid 0.8; \
  unset multiplot"
eval render_png
eval render_pdf
