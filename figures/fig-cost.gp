# What accuracy costs in time (issue #8): for each knob varied alone from its scene's reference
# (dt, averaging length, transient cut, neighbour skin), the error of Q, v_s, v_x(z) and φ(z)
# against the case's CPU time on this machine (which other jobs on it do not inflate, where its wall time
# does), log-log. One row per scene. Dashed: the reference's
# own statistical error (the noise floor: an error below it is not resolved). Filled symbols: the
# error exceeds twice the noise of the difference (case and reference together), i.e. resolved;
# open: within the noise. Named points: each fidelity tier's own settings. Dotted vertical: the
# reference's cost. Table: cost.dat (engine/campaign/cost_study.hpp).
load 'figures/style.gp'
W = 1500; H = 800
cost = data.'/cost.dat'
array SCENE[2] = ['fixed', 'vibrated']
array SCENE_TITLE[2] = ['θ = 26°, fixed base', 'θ = 26°, A = 0.3 d, f = 3 f_g']
array KNOB[4] = ['dt', 'snapshots', 'start_time', 'skin']
array KNOB_TITLE[4] = ['time step dt', 'averaging length (snapshots)', 'transient cut (start time)', 'neighbour skin']
array OBS_TITLE[4] = ['Q', 'v_s', 'v_x(z), L2', 'φ(z), L2']
# Columns of cost.dat: 4 wall, 18 cpu; observable o: error 2+3o, noise 3+3o, floor 4+3o. The cost shown
# is the CPU time (a case without one recorded, 0, is left out).
c_wall = 18
err(o) = 2 + 3*o
# Filled point type when resolved (err > 2 noise), the open one (filled - 1) when within the noise.
array PT[4] = [7, 5, 9, 11]
# (NaN noise, too few batches to tell: open.)
ptype(k, o) = !valid(err(o)+1) ? PT[k] - 1 : (column(err(o)) > 2 * column(err(o)+1)) ? PT[k] : PT[k] - 1
# The reference's cost and floors, per scene.
array REF_WALL[2]
array FLOOR[8]
do for [s=1:2] {
  stats cost u ((strcol(1) eq SCENE[s] && strcol(2) eq 'reference') ? column(c_wall) : NaN) nooutput
  REF_WALL[s] = STATS_max
  do for [o=1:4] {
    undefine STATS_*
    stats cost u ((strcol(1) eq SCENE[s] && strcol(2) eq 'reference') ? column(err(o)+2) : NaN) nooutput
    FLOOR[4*(s-1)+o] = exists('STATS_max') ? STATS_max : NaN
  }
}
sel(s, knob, c) = (strcol(1) eq SCENE[s] && strcol(2) eq knob && column(c) > 0) ? column(c) : NaN
plot_cmd = "set multiplot layout 2,4 margins 0.06,0.99,0.1,0.89 spacing 0.05,0.14; \
  set logscale xy; set format x '10^{%T}'; set format y '10^{%T}'; set key off; \
  set xlabel 'CPU time per case (s)'; \
  do for [s=1:2] { do for [o=1:4] { \
    set title sprintf('%s: %s', SCENE_TITLE[s], OBS_TITLE[o]) font ',10'; \
    set ylabel (o == 1 ? 'relative error' : ''); \
    set arrow 1 from REF_WALL[s], graph 0 to REF_WALL[s], graph 1 nohead dt 3 lc rgb '#888888' back; \
    plot for [k=1:4] cost u (sel(s, KNOB[k], c_wall)):(sel(s, KNOB[k], err(o))):(ptype(k, o)) w lp ls k+1 pt variable notitle, \
         cost u (sel(s, 'tier', c_wall)):(sel(s, 'tier', err(o))):3 w labels point pt 3 ps 1.2 lc rgb '#000000' offset 0.6,0.6 left font ',9' notitle, \
         FLOOR[4*(s-1)+o] w l dt 2 lc rgb '#555555' lw 1.5 notitle; \
    unset arrow 1 } }; \
  set lmargin at screen 0.02; set rmargin at screen 0.98; set tmargin at screen 0.995; set bmargin at screen 0.94; unset border; unset tics; unset title; unset xlabel; unset ylabel; unset grid; \
  unset logscale; set xrange [0:1]; set yrange [0:1]; \
  set label 98 'filled: error resolved (above twice the noise of the difference); open: within the noise' at screen 0.01,0.012 left font ',8' tc rgb '#555555'; \
  set label 99 corner at screen 0.99,0.012 right font ',8' tc rgb '#777777'; \
  set key center center horizontal maxcols 7 noreverse Right nobox font ',10' samplen 2.5 width 1; \
  plot for [k=1:4] 2 w lp ls k+1 pt PT[k] title KNOB_TITLE[k], 2 w p pt 3 ps 1.2 lc rgb '#000000' title 'tier (its own settings)', \
       2 w l dt 2 lc rgb '#555555' lw 1.5 title 'reference noise', 2 w l dt 3 lc rgb '#888888' title 'reference cost'; \
  unset multiplot; unset label; unset logscale"
eval render_png
eval render_pdf
