# Paper Fig. A2: v_x(z) at θ = 26° with the generalised Bagnold profile (paper Eq. B2, solid line)
# v_x = v_x0 + A_b H^{3/2} [1 - ((H - z')/H)^{3/2}], z' = z - 1.75 d, H the measured thickness above
# z = 1.75 d (dashed line: the free surface). (a-c) A = 0.1 d, f = 1, 3, 5 f_g (series "f");
# (d-f) f = 3 f_g, A = 0.1, 0.3, 0.5 d (series "A"). Symbols follow the display rule (se <= 2 % of
# v_x, from z = 1.75 d up); filled: the points the fit used, open: shown but not fitted (above H).
# The fitted parameters are read from the header of <stem>.bagnold.dat. At the smoke tier every bin
# is also traced by a thin dotted line (`guides`; -e "guides=1" forces it at any tier).
load 'figures/style.gp'
W = 1200; H = 820
if (!exists("guides")) { guides = (tier ne 'paper') }
c_z = 1; c_vx = 11
c_theta = 3; c_A = 4; c_f = 5
is(s, k) = strcol(1) eq s && column(2) == k
shown(c) = (column(c+2) == 1 && column(c_z) >= 1.75) ? column(c) : NaN
every_bin(c) = guides ? column(c) : NaN
any_shown(x) = guides || column(c_z) <= 1.75 || column(c_vx+2) == 1
# Panel p = 1..6: series and index.
np = n_f + n_A
ser(p) = p <= n_f ? 'f' : 'A'
idx(p) = p <= n_f ? p : p - n_f
stem(p) = data.sprintf('/%s-%d', ser(p), idx(p))
array TH[np]; array AMP[np]; array FRQ[np]; array V0[np]; array AB[np]; array HB[np]; array FITOK[np]
do for [p=1:np] {
  stats data.'/cases.dat' u (is(ser(p), idx(p)) ? column(c_theta) : NaN) nooutput; TH[p] = STATS_max
  stats data.'/cases.dat' u (is(ser(p), idx(p)) ? column(c_A) : NaN) nooutput; AMP[p] = STATS_max
  stats data.'/cases.dat' u (is(ser(p), idx(p)) ? column(c_f) : NaN) nooutput; FRQ[p] = STATS_max
  # '# generalised, H measured: v_x0 = V +- E, A_b = V +- E, H = V +- E, rms residual R over N points'
  line = system(sprintf("sed -n 's/^# generalised, H measured: //p' '%s.bagnold.dat'", stem(p)))
  V0[p] = NaN; AB[p] = NaN; HB[p] = NaN
  FITOK[p] = strlen(line) > 0 && strstrt(line, 'FAILED') == 0
  do for [w=1:words(line)-2] {
    if (word(line, w+1) eq '=') {
      if (FITOK[p] && word(line, w) eq 'v_x0') { V0[p] = real(word(line, w+2)) }
      if (FITOK[p] && word(line, w) eq 'A_b') { AB[p] = real(word(line, w+2)) }
      if (FITOK[p] && word(line, w) eq 'H') { HB[p] = real(word(line, w+2)) }
    }
  }
}
# Common axes for the six panels.
zmax = 3.0; vmax = 0.5
do for [p=1:np] {
  stats stem(p).'.profile.dat' u (any_shown(0) ? column(c_z) : NaN):(any_shown(0) ? column(c_vx) : NaN) nooutput
  if (STATS_max_x > zmax) { zmax = STATS_max_x }
  if (STATS_max_y > vmax) { vmax = STATS_max_y }
}
zmax = ceil(zmax + 0.5); vmax = 1.1 * vmax
letter(p) = '(' . 'abcdefgh'[p:p] . ')'
what(p) = ser(p) eq 'f' ? sprintf('%s f = %g f_g (A = %g d)', letter(p), FRQ[p], AMP[p]) \
                         : sprintf('%s A = %g d (f = %g f_g)', letter(p), AMP[p], FRQ[p])
fit_label(p) = FITOK[p] ? sprintf("Eq. (B2): v_{x0} = %.3g\nA_b = %.3g, H = %.3g d", V0[p], AB[p], HB[p]) \
                        : "Eq. (B2): fit failed\n(too few points shown)"
plot_cmd = "set multiplot layout 2,3 margins 0.06,0.985,0.08,0.95 spacing 0.05,0.1; \
  set xrange [0:vmax]; set yrange [1.5:zmax]; \
  do for [p=1:np] { \
    set xlabel (p > 3 ? 'v_x / (gd)^{1/2}' : ''); set ylabel ((p == 1 || p == 4) ? 'z / d' : ''); \
    set label 1 what(p) at graph 0,1.04 left font ',11'; \
    set label 2 fit_label(p) at graph 0.04,(p == 1 ? 0.72 : 0.95) left font ',9'; \
    if (HB[p] == HB[p]) { set arrow 1 from graph 0, first HB[p]+1.75 to graph 1, first HB[p]+1.75 nohead dt 2 lc rgb '#888888' lw 1 back } \
    else { unset arrow 1 }; \
    if (p == 1) { set key top left reverse Left samplen 2.5 } else { set key off }; \
    if (p == np) { set label 99 corner at screen 0.99,0.015 right font ',8' tc rgb '#777777'; \
      if (guides) { set label 98 'dotted: every bin' at screen 0.01,0.015 left font ',8' tc rgb '#777777' } }; \
    plot stem(p).'.profile.dat' u (shown(c_vx)):(column(c_z)) w p ls idx(p)+1 pt PTO[idx(p)+1] lw 1 ps 1.1 title 'v_x, shown', \
         stem(p).'.bagnold.dat' u ((FITOK[p] && column(8) == 1) ? column(2) : NaN):(column(1)) w p ls idx(p)+1 ps 1.1 title 'v_x, fitted', \
         stem(p).'.bagnold.dat' u 5:1 w l lc rgb '#000000' lw 1.5 title 'Eq. (B2)', \
         stem(p).'.profile.dat' u (every_bin(c_vx)):(column(c_z)) w l ls idx(p)+1 lw 1 dt 3 notitle \
  }; \
  unset multiplot; unset label; unset arrow"
# Open point types of the line styles' filled ones (7 -> 6, 5 -> 4, 9 -> 8, 11 -> 10).
array PTO[7] = [6, 4, 8, 10, 12, 4, 6]
eval render_png
eval render_pdf
