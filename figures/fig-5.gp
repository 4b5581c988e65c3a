# Paper Fig. 5: θ = 26°, A = 0.1 d, f = 1, 3, 5 f_g, the fixed base in black: (a) v_x(z), (b) the slip
# velocity v_s = v_x(z = 1.75 d) against f, (c) φ(z), (d) Q_x(z).
# Profiles follow the display rule (paper Sec. III): a point is drawn only where its standard error
# is at most 2 % of the value (`_ok` column), from z = 1.75 d up; no error bars (the rule keeps them
# within 2 %). v_s carries its standard error (open symbol where that is undefined). At the smoke
# tier almost nothing passes the rule, so every bin is also traced by a thin dotted line (`guides`;
# -e "guides=1" forces it at any tier).
load 'figures/style.gp'
# A filled pentagon for the sixth curve (style.gp's open square is kept for "open" meanings here).
set style line 6 lc rgb '#ff7f0e' lw 2 pt 15 ps 0.9
W = 1000; H = 880
if (!exists("guides")) { guides = (tier ne 'paper') }
# Columns of <stem>.profile.dat (docs/hdf5-layout.md): value c, its se c+1, its display flag c+2.
c_z = 1; c_phi = 5; c_vx = 11; c_Qx = 35
# Columns of cases.dat.
c_theta = 3; c_A = 4; c_f = 5; c_vs = 12; c_vs_se = 13
# What varies across the vibrated cases (panel b's abscissa) and how the key names it.
c_var = c_f; var_label = 'f / f_g'; var_key(x) = sprintf('f = %g f_g', x)
fixed = data.'/fixed-1.profile.dat'
prof(k) = data.sprintf('/vibrated-%d.profile.dat', k)
shown(c) = (column(c+2) == 1 && column(c_z) >= 1.75) ? column(c) : NaN
every_bin(c) = guides ? column(c) : NaN
any_shown(x) = guides || column(c_z) <= 1.75 || column(c_vx+2) == 1 || column(c_phi+2) == 1 || column(c_Qx+2) == 1
is(s, k) = strcol(1) eq s && column(2) == k
# The parameters of each vibrated case, from cases.dat.
array VAR[n_vibrated]
do for [k=1:n_vibrated] {
  stats data.'/cases.dat' u (is('vibrated', k) ? column(c_var) : NaN) nooutput
  VAR[k] = STATS_max
}
var_max = VAR[1]
do for [k=2:n_vibrated] { if (VAR[k] > var_max) { var_max = VAR[k] } }
stats data.'/cases.dat' u (is('vibrated', 1) ? column(c_theta) : NaN) nooutput; theta = STATS_max
stats data.'/cases.dat' u (is('vibrated', 1) ? column(c_A) : NaN) nooutput; amp = STATS_max
stats data.'/cases.dat' u (is('vibrated', 1) ? column(c_f) : NaN) nooutput; freq = STATS_max
same = (c_var == c_f) ? sprintf('θ = %g°, A = %g d', theta, amp) : sprintf('θ = %g°, f = %g f_g', theta, freq)
# v_s whose standard error is undefined (some batches found no grain at z = 1.75 d): open symbols.
# (valid(c): a NaN field makes any expression that reads it undefined, so test it with valid().)
array PTO[7] = [6, 4, 8, 10, 12, 14, 6]
stats data.'/cases.dat' u (strcol(1) eq 'vibrated' ? !valid(c_vs_se) : NaN) nooutput
n_vs_nan = STATS_sum
# One z range for the three profile panels.
zmax = 3.0
stats fixed u (any_shown(0) ? column(c_z) : NaN) nooutput
if (STATS_max > zmax) { zmax = STATS_max }
do for [k=1:n_vibrated] {
  stats prof(k) u (any_shown(0) ? column(c_z) : NaN) nooutput
  if (STATS_max > zmax) { zmax = STATS_max }
}
zmax = ceil(zmax + 0.5)
set macros
profile = "set yrange [1.5:zmax]; set ylabel 'z / d'; set xrange [0:*]"
# Panel (x) of quantity column c: fixed base in black, then the vibrated cases.
curves(c) = sprintf("fixed u (shown(%d)):(column(c_z)) w lp ls 1 notitle, \
  for [k=1:n_vibrated] prof(k) u (shown(%d)):(column(c_z)) w lp ls k+1 notitle, \
  fixed u (every_bin(%d)):(column(c_z)) w l ls 1 lw 1 dt 3 notitle, \
  for [k=1:n_vibrated] prof(k) u (every_bin(%d)):(column(c_z)) w l ls k+1 lw 1 dt 3 notitle", c, c, c, c)
plot_cmd = "set multiplot layout 2,2 margins 0.08,0.98,0.085,0.96 spacing 0.09,0.09; \
  @profile; set xlabel 'v_x / (gd)^{1/2}'; set label 1 '(a)' at graph 0,1.03 left font ',12'; \
  set key top left reverse Left samplen 3 title same; \
  plot NaN w lp ls 1 title 'fixed base', for [k=1:n_vibrated] NaN w lp ls k+1 title var_key(VAR[k]), ".curves(c_vx)."; \
  set key off; set yrange [*<0:*]; set xrange [-0.05*var_max:1.1*var_max]; \
  set xlabel var_label; set ylabel 'v_s / (gd)^{1/2}'; set label 1 '(b)'; \
  if (n_vs_nan > 0) { set label 97 'open: se undefined (the bin at z = 1.75 d is nearly empty)' at graph 1,1.03 right font ',8' tc rgb '#555555' }; \
  plot data.'/cases.dat' u ((strcol(1) eq 'vibrated' || strcol(1) eq 'fixed') ? column(c_var) : NaN):(column(c_vs)) \
         w l lc rgb '#aaaaaa' lw 1 notitle, \
       '' u (is('fixed', 1) ? column(c_var) : NaN):(column(c_vs)):(column(c_vs_se)) w yerrorbars ls 1 notitle, \
       for [k=1:n_vibrated] '' u ((is('vibrated', k) && valid(c_vs_se)) ? column(c_var) : NaN):(column(c_vs)):(column(c_vs_se)) \
         w yerrorbars ls k+1 notitle, \
       for [k=1:n_vibrated] '' u ((is('vibrated', k) && !valid(c_vs_se)) ? column(c_var) : NaN):(column(c_vs)) \
         w p ls k+1 pt PTO[k+1] lw 1 ps 1.1 notitle; \
  unset label 97; \
  @profile; set xrange [0:0.7]; set xlabel 'φ'; set label 1 '(c)'; \
  plot ".curves(c_phi)."; \
  set xrange [0:*]; set xlabel 'Q_x / (ρd^3(g/d)^{1/2})'; set label 1 '(d)'; \
  if (guides) { set label 98 'symbols: se ≤ 2 % (paper rule); dotted: every bin' at screen 0.01,0.012 left font ',8' tc rgb '#777777' }; \
  set label 99 corner at screen 0.99,0.012 right font ',8' tc rgb '#777777'; \
  plot ".curves(c_Qx)."; \
  unset multiplot; unset label"
eval render_png
eval render_pdf
