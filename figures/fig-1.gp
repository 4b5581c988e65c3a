# Paper Fig. 1: a snapshot of the flow on the vibrated bumpy base (base grains grey).
load 'figures/style.gp'
W = 800; H = 800
# Colour: flowing grains by height, base grains grey; point size from the radius.
plot_cmd = "set view 68, 28, 1.0, 1.0; set view equal xyz; set xyplane at 0; \
  set xlabel 'x / d (flow)'; set ylabel 'y / d'; set zlabel 'z / d' rotate parallel; \
  set xrange [0:10]; set yrange [0:10]; set zrange [-0.6:*]; set key off; unset colorbox; \
  set palette defined (0 '#08306b', 1 '#2171b5', 2 '#6baed6', 3 '#fdae6b'); \
  set arrow 1 from 11.5,0,14 to 11.5+3*sin(26*pi/180),0,14-3*cos(26*pi/180) lw 3 lc rgb '#d62728'; \
  set label 1 'g (θ = 26°)' at 12.2,0,14.8 tc rgb '#d62728'; \
  set arrow 2 from -1.5,10,-0.5 to -1.5,10,2.5 heads lw 3 lc rgb '#2ca02c'; \
  set label 2 'z_b = A sin ωt' at -1.5,10,3.2 tc rgb '#2ca02c'; \
  set label 99 corner at screen 0.99,0.02 right font ',8' tc rgb '#777777'; \
  splot data.'/snapshot.dat' u 1:2:(column(5)==1 ? $3 : 1/0):(7*$4) w p pt 7 ps var lc rgb '#8c8c8c', \
        '' u 1:2:(column(5)==0 ? $3 : 1/0):(7*$4):3 w p pt 7 ps var lc palette"
eval render_png
eval render_pdf
