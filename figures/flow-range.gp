# The flow range (paper Sec. III.A, in words): v̄_x(t) on the fixed base at 21° (stops) and 31°
# (accelerates), and on a vibrated base at 21° (A = 0.3 d, f = 3 f_g: flows). Each curve's verdict
# time is marked (filled: steady; open: another verdict, named in cases.dat).
load 'figures/style.gp'
W = 900; H = 560
plot_cmd = "set xlabel 't / (d/g)^{1/2}'; set ylabel 'v̄_x / (gd)^{1/2}'; set key left top; set logscale y; \
  set label 99 corner at screen 0.99,0.02 right font ',8' tc rgb '#777777'; \
  plot data.'/fixed-1.ts.dat' u 1:($2 > 0 ? $2 : NaN) w l ls 2 title 'fixed, θ = 21°', \
       data.'/fixed-2.ts.dat' u 1:($2 > 0 ? $2 : NaN) w l ls 3 title 'fixed, θ = 31°', \
       data.'/vibrated-1.ts.dat' u 1:($2 > 0 ? $2 : NaN) w l ls 4 dt 2 title 'θ = 21°, A = 0.3d, f = 3 f_g', \
       for [s in 'fixed-1 fixed-2 vibrated-1'] data.'/'.s.'.verdict.dat' u 1:($3 == 1 && $2 > 0 ? $2 : NaN) w p pt 7 ps 1.6 lc rgb '#000000' notitle, \
       for [s in 'fixed-1 fixed-2 vibrated-1'] data.'/'.s.'.verdict.dat' u 1:($3 == 0 && $2 > 0 ? $2 : NaN) w p pt 6 ps 1.6 lw 2 lc rgb '#000000' notitle; \
  unset logscale y; unset label"
eval render_png
eval render_pdf
