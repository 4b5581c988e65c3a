# The side view of a slice shared by figures/movie.gp and figures/phases.gp: the grains whose centre
# lies within slice/2 of the cell's mid-plane y = W/2, seen along y (flow x to the right, z up),
# flowing grains coloured by v_x, base grains grey, drawn with their periodic images across x = 0
# and x = L. Callers load the frames' frames.gp (export-frames --format table) and set
# `frame_file`, `t_now` before `eval slice_plot`. Optional: slice (d), zmax (d), vmax (sqrt(gd)).
if (!exists("slice")) slice = 2.0
in_slice(y) = abs(y - box_width / 2.0) < slice / 2.0
# The base offset at time t (0, not -0.00, at the turning points' neighbours).
z_base(t) = abs(amplitude * sin(2 * pi * frequency * t)) < 5e-3 ? 0.0 : amplitude * sin(2 * pi * frequency * t)
# A viridis-like palette: slow grains dark blue, fast ones yellow.
set palette defined (0 '#440154', 0.25 '#3b528b', 0.5 '#21918c', 0.75 '#5ec962', 1 '#fde725')
set style fill solid 1.0 border lc rgb '#202020'
set size ratio -1
set xrange [0:box_length]
set yrange [-0.5:zmax]
set cbrange [0:vmax]
set xlabel 'x / d (flow)'
set ylabel 'z / d'
set cblabel 'v_x / (gd)^{1/2}'
set key off
set grid lc rgb '#eeeeee'
theta = gravity_angle * pi / 180.0
# Gravity drawn at the top left, the vibration's stroke beside the base (both in front of the grains).
g_x = 0.8; g_z = zmax - 0.9
gravity_marks = "set arrow 1 from g_x, g_z to g_x + 2.2 * sin(theta), g_z - 2.2 * cos(theta) lw 3 lc rgb '#d62728' front; \
  set label 1 sprintf('g (θ = %g°)', gravity_angle) at g_x + 2.2 * sin(theta) + 0.3, g_z - 1.1 tc rgb '#d62728' front"
eval gravity_marks
slice_plot = "plot for [dx in '-1 0 1'] frame_file \
    u (in_slice($2) && $8 == 1 ? $1 + dx * box_length : 1/0):3:4 w circles fc rgb '#9a9a9a', \
  for [dx in '-1 0 1'] frame_file \
    u (in_slice($2) && $8 == 0 ? $1 + dx * box_length : 1/0):3:4:5 w circles lc palette"
# The vibration: z_b = A sin(omega t), a double arrow of height 2A over the base at x = 0.4 d,
# the base's stroke, with a dot at the current z_b (the base grains move with it).
vibration_marks = "if (amplitude > 0) { \
    set arrow 2 from 0.4, 1.0 - amplitude to 0.4, 1.0 + amplitude heads size 0.2,25 filled \
      lw 4 lc rgb '#2ca02c' front; \
    set object 3 circle at 0.4, 1.0 + amplitude * sin(2 * pi * frequency * t_now) size 0.16 \
      fc rgb '#1a7f1a' fs solid front noclip; \
    set label 3 'z_b' at 0.75, 1.0 + amplitude + 0.35 left tc rgb '#2ca02c' front; \
  } else { unset arrow 2; unset object 3; unset label 3 }"
# Panel placement in screen fractions (left, right, bottom, top), so that every frame, and every
# panel of a figure, has the same geometry: set size ratio -1 then shrinks it only to keep 1 d = 1 d.
place(l, r, b, t) = sprintf("set lmargin at screen %g; set rmargin at screen %g; set bmargin at screen %g; set tmargin at screen %g", l, r, b, t)
