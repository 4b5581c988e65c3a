# Paper Fig. 7: Q_x(z) on the vibrated base. (a) A = 0.1 d at [θ, f] = [23°, 5 f_g], [26°, 3 f_g],
# [29°, 1 f_g] (series "a"); (b) f = 3 f_g: of the series "b" cases (θ = 23, 26, 29° x A = 0.1 ... 0.5 d)
# the two at different θ whose depth-averaged Q agree best (smallest |Q_i - Q_j| / mean), chosen here
# from cases.dat. The paper does not name its pair; the key says which [θ, A] were chosen and their Q.
# Display rule (paper Sec. III): a point is drawn only where se <= 2 % of the value (`Qx_ok`), from
# z = 1.75 d up. At the smoke tier almost nothing passes, so every bin is also traced by a thin dotted
# line (`guides`; -e "guides=1" forces it at any tier).
load 'figures/style.gp'
set style line 6 lc rgb '#ff7f0e' lw 2 pt 15 ps 0.9
W = 1100; H = 640
if (!exists("guides")) { guides = (tier ne 'paper') }
c_z = 1; c_Qx = 35
c_theta = 3; c_A = 4; c_f = 5; c_Q = 8; c_Q_se = 9
prof(s, k) = data.sprintf('/%s-%d.profile.dat', s, k)
shown(c) = (column(c+2) == 1 && column(c_z) >= 1.75) ? column(c) : NaN
every_bin(c) = guides ? column(c) : NaN
any_shown(x) = guides || column(c_z) <= 1.75 || column(c_Qx+2) == 1
is(s, k) = strcol(1) eq s && column(2) == k
# get: V_ = column C_ of case (S_, K_) in cases.dat, NaN when missing or not finite.
get = "undefine STATS_*; stats data.'/cases.dat' u (is(S_, K_) ? column(C_) : NaN) nooutput; \
  V_ = exists('STATS_max') ? STATS_max : NaN"
array AT[n_a]; array AF[n_a]; array AQ[n_a]; array AQse[n_a]
do for [k=1:n_a] {
  S_ = 'a'; K_ = k
  C_ = c_theta; eval get; AT[k] = V_
  C_ = c_f; eval get; AF[k] = V_
  C_ = c_Q; eval get; AQ[k] = V_
  C_ = c_Q_se; eval get; AQse[k] = V_
}
S_ = 'a'; K_ = 1; C_ = c_A; eval get; amp_a = V_
array BT[n_b]; array BA[n_b]; array BQ[n_b]; array BQse[n_b]
do for [k=1:n_b] {
  S_ = 'b'; K_ = k
  C_ = c_theta; eval get; BT[k] = V_
  C_ = c_A; eval get; BA[k] = V_
  C_ = c_Q; eval get; BQ[k] = V_
  C_ = c_Q_se; eval get; BQse[k] = V_
}
S_ = 'b'; K_ = 1; C_ = c_f; eval get; freq_b = V_
# The pair of series-b cases at different θ with the smallest relative difference in Q
# (a NaN Q never wins: comparisons with NaN are false).
best = 1e300; bi = 0; bj = 0
do for [i=1:n_b-1] {
  do for [j=i+1:n_b] {
    if (BT[i] != BT[j]) {
      r = abs(BQ[i] - BQ[j]) / (0.5 * (BQ[i] + BQ[j]))
      if (r < best) { best = r; bi = i; bj = j }
    }
  }
}
have_pair = (bi > 0)
if (have_pair) {
  nsig = abs(BQ[bi] - BQ[bj]) / sqrt(BQse[bi]**2 + BQse[bj]**2)
  pair_title = sprintf("(b) f = %g f_g: the two θ of closest Q\nΔQ/Q = %.2g %%, |ΔQ| = %.2g σ", freq_b, 100*best, nsig)
  print sprintf('fig-7 (b): b-%d [%g, %g] Q = %g and b-%d [%g, %g] Q = %g', bi, BT[bi], BA[bi], BQ[bi], bj, BT[bj], BA[bj], BQ[bj])
} else {
  pair_title = sprintf("(b) f = %g f_g: no two cases at\ndifferent θ with a finite Q", freq_b)
}
PB(n) = n == 1 ? bi : bj
# One z range for both panels.
zmax = 3.0
do for [k=1:n_a] {
  stats prof('a', k) u (any_shown(0) ? column(c_z) : NaN) nooutput
  if (STATS_max > zmax) { zmax = STATS_max }
}
if (have_pair) {
  do for [n=1:2] {
    stats prof('b', PB(n)) u (any_shown(0) ? column(c_z) : NaN) nooutput
    if (STATS_max > zmax) { zmax = STATS_max }
  }
}
zmax = ceil(zmax + 0.5)
title_a = sprintf("(a) A = %g d\n[θ, f] as in the paper", amp_a)
qkey(q, se) = sprintf('Q = %.4g ± %.2g', q, se)
plot_cmd = "set multiplot layout 1,2 margins 0.07,0.98,0.12,0.78 spacing 0.08,0; \
  set yrange [1.5:zmax]; set ylabel 'z / d'; set xrange [0:*]; set xlabel 'Q_x / (ρd^3(g/d)^{1/2})'; \
  set key at graph 0.5,1.02 center bottom reverse Left samplen 3 \
    title title_a; \
  plot for [k=1:n_a] prof('a', k) u (shown(c_Qx)):(column(c_z)) w lp ls k+1 \
         title sprintf('[%g°, %g f_g]:  %s', AT[k], AF[k], qkey(AQ[k], AQse[k])), \
       for [k=1:n_a] prof('a', k) u (every_bin(c_Qx)):(column(c_z)) w l ls k+1 lw 1 dt 3 notitle; \
  set key title pair_title; \
  if (guides) { set label 98 'symbols: se ≤ 2 % (paper rule); dotted: every bin' at screen 0.01,0.02 left font ',8' tc rgb '#777777' }; \
  set label 99 corner at screen 0.99,0.02 right font ',8' tc rgb '#777777'; \
  if (have_pair) { \
    plot for [n=1:2] prof('b', PB(n)) u (shown(c_Qx)):(column(c_z)) w lp ls n+4 \
           title sprintf('[%g°, %g d]:  %s', BT[PB(n)], BA[PB(n)], qkey(BQ[PB(n)], BQse[PB(n)])), \
         for [n=1:2] prof('b', PB(n)) u (every_bin(c_Qx)):(column(c_z)) w l ls n+4 lw 1 dt 3 notitle \
  } else { \
    set xrange [0:1]; plot NaN notitle \
  }; \
  unset multiplot; unset label"
eval render_png
eval render_pdf
