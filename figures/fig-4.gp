# Paper Fig. 4: fixed-base depth profiles at θ = 23, 26, 29°: (a) v_x(z), (b) φ(z), (c) Q_x(z).
# Display rule (paper Sec. III): a point is drawn only where its standard error is at most 2 % of
# the value (the `_ok` column), from z = 1.75 d up. Error bars are left out as in the paper: the rule
# keeps them within 2 % of the value. At the smoke tier almost nothing passes the rule, so every bin is
# also traced by a thin dotted line (`guides`, on by default below the paper tier; -e "guides=1" forces it).
load 'figures/style.gp'
W = 1200; H = 540
if (!exists("guides")) { guides = (tier ne 'paper') }
prof(k) = data.sprintf('/fixed-%d.profile.dat', k)
# Columns of <stem>.profile.dat (docs/hdf5-layout.md): value c, its se c+1, its display flag c+2.
c_z = 1; c_phi = 5; c_vx = 11; c_Qx = 35
shown(c) = (column(c+2) == 1 && column(c_z) >= 1.75) ? column(c) : NaN
any_shown(x) = guides || column(c_z) <= 1.75 || column(c_vx+2) == 1 || column(c_phi+2) == 1 || column(c_Qx+2) == 1
# θ of each case, from cases.dat (never assumed from the manifest).
array TH[n_fixed]
do for [k=1:n_fixed] {
  stats data.'/cases.dat' u ((strcol(1) eq 'fixed' && column(2) == k) ? column(3) : NaN) nooutput
  TH[k] = STATS_max
}
# One z range for the three panels: from the lowest flowing bin to the highest bin drawn.
zmax = 3.0
do for [k=1:n_fixed] {
  stats prof(k) u (any_shown(0) ? column(c_z) : NaN) nooutput
  if (STATS_max > zmax) { zmax = STATS_max }
}
zmax = ceil(zmax + 0.5)
set macros
panel = "set yrange [1.5:zmax]; set ylabel 'z / d'; set xrange [0:*]; set mxtics 2"
plot_cmd = "set multiplot layout 1,3 margins 0.065,0.985,0.14,0.93 spacing 0.055,0; \
  set key top left reverse Left samplen 3; \
  @panel; set xlabel 'v_x / (gd)^{1/2}'; set label 1 '(a)' at graph 0,1.03 left font ',12'; \
  plot for [k=1:n_fixed] prof(k) u (shown(c_vx)):(column(c_z)) w lp ls k+1 title sprintf('θ = %g°', TH[k]), \
       for [k=1:n_fixed] prof(k) u (guides ? column(c_vx) : NaN):(column(c_z)) w l ls k+1 lw 1 dt 3 notitle; \
  set key off; set xlabel 'φ'; set xrange [0:0.7]; set label 1 '(b)'; \
  plot for [k=1:n_fixed] prof(k) u (shown(c_phi)):(column(c_z)) w lp ls k+1 notitle, \
       for [k=1:n_fixed] prof(k) u (guides ? column(c_phi) : NaN):(column(c_z)) w l ls k+1 lw 1 dt 3 notitle; \
  set xlabel 'Q_x / (ρd^3(g/d)^{1/2})'; set xrange [0:*]; set label 1 '(c)'; \
  if (guides) { set label 98 'symbols: se ≤ 2 % (paper rule); dotted: every bin' at screen 0.01,0.02 left font ',8' tc rgb '#777777' }; \
  set label 99 corner at screen 0.99,0.02 right font ',8' tc rgb '#777777'; \
  plot for [k=1:n_fixed] prof(k) u (shown(c_Qx)):(column(c_z)) w lp ls k+1 notitle, \
       for [k=1:n_fixed] prof(k) u (guides ? column(c_Qx) : NaN):(column(c_z)) w l ls k+1 lw 1 dt 3 notitle; \
  unset multiplot; unset label"
eval render_png
eval render_pdf
