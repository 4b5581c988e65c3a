# Paper Fig. 2: v̄_x(t) on the fixed base (θ = 23, 26, 29°) and three vibrated bases. Each curve's
# verdict time (when sampling began) is marked: a filled circle after a steady verdict, an open one
# (with the verdict in the key) when the case was sampled without one.
load 'figures/style.gp'
W = 1150; H = 560
theta(k) = k == 1 ? 23 : k == 2 ? 26 : 29
freq(k) = k == 1 ? 5 : k == 2 ? 3 : 1
plot_cmd = "set xlabel 't / (d/g)^{1/2}'; set ylabel 'v̄_x / (gd)^{1/2}'; set key outside right top Left reverse; \
  set label 99 corner at screen 0.99,0.02 right font ',8' tc rgb '#777777'; \
  plot for [k=1:n_fixed] data.sprintf('/fixed-%d.ts.dat', k) u 1:2 w l ls k title sprintf('fixed, θ = %d°', theta(k)), \
       for [k=1:n_vibrated] data.sprintf('/vibrated-%d.ts.dat', k) u 1:2 w l ls k+3 dt 2 \
         title sprintf('θ = %d°, A = 0.1d, f = %d f_g', theta(k), freq(k)), \
       for [k=1:n_fixed] data.sprintf('/fixed-%d.verdict.dat', k) u 1:($3 == 1 ? $2 : NaN) w p pt 7 ps 1.6 lc rgb '#000000' notitle, \
       for [k=1:n_fixed] data.sprintf('/fixed-%d.verdict.dat', k) u 1:($3 == 0 ? $2 : NaN) w p pt 6 ps 1.6 lw 2 lc rgb '#000000' notitle, \
       for [k=1:n_vibrated] data.sprintf('/vibrated-%d.verdict.dat', k) u 1:($3 == 1 ? $2 : NaN) w p pt 7 ps 1.6 lc rgb '#000000' notitle, \
       for [k=1:n_vibrated] data.sprintf('/vibrated-%d.verdict.dat', k) u 1:($3 == 0 ? $2 : NaN) w p pt 6 ps 1.6 lw 2 lc rgb '#000000' notitle, \
       NaN w p pt 7 ps 1.6 lc rgb '#000000' title 'verdict: steady', NaN w p pt 6 ps 1.6 lw 2 lc rgb '#000000' title 'sampled without a steady verdict'"
eval render_png
eval render_pdf
