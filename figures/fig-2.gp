# Paper Fig. 2: v̄_x(t) on the fixed base (θ = 23, 26, 29°) and three vibrated bases.
load 'figures/style.gp'
W = 900; H = 560
theta(k) = k == 1 ? 23 : k == 2 ? 26 : 29
freq(k) = k == 1 ? 5 : k == 2 ? 3 : 1
plot_cmd = "set xlabel 't / (d/g)^{1/2}'; set ylabel 'v̄_x / (gd)^{1/2}'; set key left top; \
  set label 99 corner at screen 0.99,0.02 right font ',8' tc rgb '#777777'; \
  plot for [k=1:n_fixed] data.sprintf('/fixed-%d.ts.dat', k) u 1:2 w l ls k title sprintf('fixed, θ = %d°', theta(k)), \
       for [k=1:n_vibrated] data.sprintf('/vibrated-%d.ts.dat', k) u 1:2 w l ls k+3 dt 2 \
         title sprintf('θ = %d°, A = 0.1d, f = %d f_g', theta(k), freq(k))"
eval render_png
eval render_pdf
