# Paper Fig. 8: the scaled flow rate Q_n = Q_υ / Q_f against (a) S = A²ω²/(gd) and (b) Γ = Aω²/g at
# θ = 23, 26, 29°, with standard errors. The 5 x 7 sweep (A = 0.1 ... 0.5 d, f = 1 ... 5 f_g) and,
# larger, the extra cases chosen at S ≈ 77 and S ≈ 200 (the paper's dashed circles), whose S values
# are shaded in (a). Filled symbols: sampled after a steady verdict; open symbols: sampled without
# one (cases.dat's column `steady` = 0), whose values are not the steady flow's. Log x axes; the y axis is logarithmic when Q_n spans
# more than a decade (the paper tier: Q_n up to ~100), linear otherwise (the smoke tier).
load 'figures/style.gp'
W = 1150; H = 540
c_theta = 3; c_S = 6; c_Gamma = 7; c_Qn = 10; c_Qn_se = 11; c_steady = 22
# A case of series s at angle th, steady (st = 1) or not (st = 0).
sel(s, th, st) = strcol(1) eq s && column(c_theta) == th && column(c_steady) == st
is(s, k) = strcol(1) eq s && column(2) == k
cases = data.'/cases.dat'
# θ of the fixed-base cases (one per angle), from cases.dat; NaN for an angle a part (WHERE) has not run yet.
array TH[n_fixed]
do for [k=1:n_fixed] {
  undefine STATS_*
  stats cases u (is('fixed', k) ? column(c_theta) : NaN) nooutput
  TH[k] = exists('STATS_max') ? STATS_max : NaN
}
# Point types: filled as the line styles of style.gp, open = filled - 1 (7 -> 6, 5 -> 4, 9 -> 8, ...).
array PT[7] = [7, 5, 9, 11, 13, 4, 6]
vibrated(x) = strcol(1) eq 'sweep' || strcol(1) eq 'extra'
# An undefined standard error draws no bar (a NaN field would drop the whole point).
se_or_0(x) = valid(c_Qn_se) ? column(c_Qn_se) : 0
# The y axis: log when the finite, positive Q_n span more than a decade.
undefine STATS_*
stats cases u ((vibrated(0) && column(c_Qn) > 0) ? column(c_Qn) : NaN) nooutput
logy = exists('STATS_max') && STATS_min > 0 && STATS_max / STATS_min > 10
if (logy) { qlo = (STATS_min < 1 ? STATS_min : 1) / 1.4; qhi = 1.6 * STATS_max }
# The S clusters of the extra cases: their distinct S (within 10 %), shaded in panel (a).
nclu = 0
array CL[20]
do for [k=1:n_extra] {
  undefine STATS_*
  stats cases u (is('extra', k) ? column(c_S) : NaN) nooutput
  if (exists('STATS_max')) {
    s = STATS_max; new = 1
    do for [c=1:nclu] { if (abs(log(s / CL[c])) < 0.1) { new = 0 } }
    if (new && nclu < 20) { nclu = nclu + 1; CL[nclu] = s }
  }
}
plot_cmd = "set multiplot layout 1,2 margins 0.075,0.985,0.13,0.95 spacing 0.075,0; \
  set logscale x; set format x '10^{%T}'; if (logy) { set logscale y; set yrange [qlo:qhi] } else { unset logscale y; set yrange [*:*] }; \
  set ylabel 'Q_n = Q_{υ} / Q_f'; set key top left reverse Left samplen 1.5 spacing 1.1; \
  do for [c=1:nclu] { \
    set object c+10 rect from first CL[c]/1.15, graph 0 to first CL[c]*1.15, graph 1 behind \
      fc rgb '#ececec' fs solid 1.0 noborder; \
    set label c+10 sprintf('S ≈ %.0f', CL[c]) at first CL[c], graph 0.03 left rotate by 90 font ',9' tc rgb '#777777' front offset 0.35,0 }; \
  set arrow 1 from graph 0, first 1 to graph 1, first 1 nohead dt 2 lc rgb '#888888' lw 1 back; \
  set xlabel 'S = A^2ω^2/(gd)'; set label 1 '(a)' at graph 0,1.03 left font ',12'; \
  plot for [t=1:n_fixed] cases u (sel('sweep', TH[t], 1) ? column(c_S) : NaN):(column(c_Qn)):(se_or_0(0)) \
         w yerrorbars ls t+1 title (TH[t] == TH[t] ? sprintf('θ = %g°', TH[t]) : ''), \
       for [t=1:n_fixed] '' u (sel('sweep', TH[t], 0) ? column(c_S) : NaN):(column(c_Qn)):(se_or_0(0)) \
         w yerrorbars ls t+1 pt PT[t+1]-1 lw 1 notitle, \
       for [t=1:n_fixed] '' u (sel('extra', TH[t], 1) ? column(c_S) : NaN):(column(c_Qn)):(se_or_0(0)) \
         w yerrorbars ls t+1 lw 1 ps 1.5 notitle, \
       for [t=1:n_fixed] '' u (sel('extra', TH[t], 0) ? column(c_S) : NaN):(column(c_Qn)):(se_or_0(0)) \
         w yerrorbars ls t+1 pt PT[t+1]-1 lw 1 ps 1.5 notitle, \
       NaN w p ls 1 lw 1 ps 1.5 title 'extra cases (larger)', NaN w p ls 1 pt 6 lw 1 title 'open: not steady', \
       NaN w l dt 2 lc rgb '#888888' lw 1 title 'fixed base'; \
  do for [c=1:nclu] { unset object c+10; unset label c+10 }; set key off; \
  set xlabel 'Γ = Aω^2/g'; set label 1 '(b)'; \
  set label 99 corner at screen 0.99,0.02 right font ',8' tc rgb '#777777'; \
  plot for [t=1:n_fixed] cases u (sel('sweep', TH[t], 1) ? column(c_Gamma) : NaN):(column(c_Qn)):(se_or_0(0)) \
         w yerrorbars ls t+1 notitle, \
       for [t=1:n_fixed] '' u (sel('sweep', TH[t], 0) ? column(c_Gamma) : NaN):(column(c_Qn)):(se_or_0(0)) \
         w yerrorbars ls t+1 pt PT[t+1]-1 lw 1 notitle, \
       for [t=1:n_fixed] '' u (sel('extra', TH[t], 1) ? column(c_Gamma) : NaN):(column(c_Qn)):(se_or_0(0)) \
         w yerrorbars ls t+1 lw 1 ps 1.5 notitle, \
       for [t=1:n_fixed] '' u (sel('extra', TH[t], 0) ? column(c_Gamma) : NaN):(column(c_Qn)):(se_or_0(0)) \
         w yerrorbars ls t+1 pt PT[t+1]-1 lw 1 ps 1.5 notitle; \
  unset multiplot; unset label; unset arrow; unset logscale"
eval render_png
eval render_pdf
