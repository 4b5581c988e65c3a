# Paper Fig. A1: v̄_x(t) on the fixed base for the loose (φ_i ≈ 0.22, solid) and dense (φ_i ≈ 0.55,
# dashed) initial packings at θ = 23, 26, 29° (colour). The steady state should not depend on φ_i.
# Each curve's verdict time is marked: filled circle steady, open circle sampled without a steady verdict.
load 'figures/style.gp'
W = 1000; H = 560
c_theta = 3
is(s, k) = strcol(1) eq s && column(2) == k
array TL[n_loose]; array TD[n_dense]
do for [k=1:n_loose] {
  stats data.'/cases.dat' u (is('loose', k) ? column(c_theta) : NaN) nooutput
  TL[k] = STATS_max
}
do for [k=1:n_dense] {
  stats data.'/cases.dat' u (is('dense', k) ? column(c_theta) : NaN) nooutput
  TD[k] = STATS_max
}
# A dense case takes the colour of the loose case at its θ (ls 1, black, if none matches).
colour_of(t) = sum [j=1:n_loose] (TL[j] == t ? j + 1 : 0)
dense_ls(k) = colour_of(TD[k]) > 0 ? colour_of(TD[k]) : 1
plot_cmd = "set xlabel 't / (d/g)^{1/2}'; set ylabel 'v̄_x / (gd)^{1/2}'; set yrange [*<0:*]; \
  set key outside right top reverse Left samplen 3 spacing 1.1; \
  set label 99 corner at screen 0.99,0.02 right font ',8' tc rgb '#777777'; \
  plot for [k=1:n_loose] data.sprintf('/loose-%d.ts.dat', k) u 1:2 w l ls k+1 title sprintf('θ = %g°', TL[k]), \
       for [k=1:n_dense] data.sprintf('/dense-%d.ts.dat', k) u 1:2 w l ls dense_ls(k) dt 2 notitle, \
       for [k=1:n_loose] data.sprintf('/loose-%d.verdict.dat', k) u 1:($3 == 1 ? $2 : NaN) w p pt 7 ps 1.4 lc rgb '#000000' notitle, \
       for [k=1:n_loose] data.sprintf('/loose-%d.verdict.dat', k) u 1:($3 == 0 ? $2 : NaN) w p pt 6 ps 1.4 lw 2 lc rgb '#000000' notitle, \
       for [k=1:n_dense] data.sprintf('/dense-%d.verdict.dat', k) u 1:($3 == 1 ? $2 : NaN) w p pt 7 ps 1.4 lc rgb '#000000' notitle, \
       for [k=1:n_dense] data.sprintf('/dense-%d.verdict.dat', k) u 1:($3 == 0 ? $2 : NaN) w p pt 6 ps 1.4 lw 2 lc rgb '#000000' notitle, \
       NaN w l ls 1 lw 1.5 title 'loose, φ_i ≈ 0.22', NaN w l ls 1 lw 1.5 dt 2 title 'dense, φ_i ≈ 0.55', \
       NaN w p pt 7 ps 1.4 lc rgb '#000000' title 'verdict: steady', NaN w p pt 6 ps 1.4 lw 2 lc rgb '#000000' title 'not steady'; \
  unset label"
eval render_png
eval render_pdf
