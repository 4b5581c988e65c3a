# Four phase-resolved snapshots of one vibration cycle (figures/movie.sh): the side view of
# figures/slice.gp at omega t = 0, pi/2, pi, 3 pi/2 of the last whole cycle of the frames.
# gnuplot -e "frames='DIR'; out='STEM'; label='...'" figures/phases.gp  ->  STEM.png, STEM.pdf
load frames.'/frames.gp'
if (!exists("label")) label = ''
if (frames_per_cycle < 4) {
  print sprintf('phases.gp: %d frames per cycle: need at least 4 (a vibrated run, frames.interval dividing the period)', frames_per_cycle)
  exit status 2
}
# The last frame at phase 0 that has a whole cycle after it (frames.dat: column 1 k, 6 phase).
tolerance = 0.5 / frames_per_cycle
stats frames.'/frames.dat' u (($6 < tolerance || $6 > 1 - tolerance) && $1 + frames_per_cycle <= n_frames ? $1 : 1/0) nooutput
k0 = int(STATS_max)
zmax = 0; vmax = 0
do for [j=0:3] {
  stats sprintf('%s/frame-%05d.dat', frames, k0 + int(j * frames_per_cycle / 4.0 + 0.5)) u ($8 == 0 ? $3 + $4 : 1/0):($8 == 0 ? $5 : 1/0) nooutput
  zmax = (STATS_max_x > zmax ? STATS_max_x : zmax)
  vmax = (STATS_mean_y + 2.5 * STATS_stddev_y > vmax ? STATS_mean_y + 2.5 * STATS_stddev_y : vmax)
}
zmax = ceil(zmax + 1.5)
load 'figures/slice.gp'
phase_name(j) = j == 0 ? 'ωt = 0' : j == 1 ? 'ωt = π/2' : j == 2 ? 'ωt = π' : 'ωt = 3π/2'
# Four panels of width 0.19 from 0.06, the colour bar at 0.88; 0.12 to 0.88 of the height.
W = 1600; H = int(W * 0.19 * (zmax + 0.5) / box_length / 0.76)
colour_bar = "set colorbox user origin screen 0.885, 0.2 size screen 0.015, 0.6"
plot_cmd = "set multiplot title sprintf('One vibration cycle: A = %g d, f = %g f_g, θ = %g°, t = %.2f to %.2f', amplitude, frequency, gravity_angle, first_time + k0 * frame_interval, first_time + (k0 + frames_per_cycle) * frame_interval); \
  do for [j=0:3] { \
    k = k0 + int(j * frames_per_cycle / 4.0 + 0.5); \
    frame_file = sprintf('%s/frame-%05d.dat', frames, k); \
    t_now = first_time + k * frame_interval; \
    set title sprintf('%s   z_b = %+.2f d', phase_name(j), z_base(t_now)); \
    eval place(0.06 + 0.205 * j, 0.25 + 0.205 * j, 0.12, 0.88); \
    if (j < 3) { unset colorbox } else { eval colour_bar }; \
    if (j > 0) { unset ylabel; set format y ''; unset label 1; unset arrow 1 } else { set ylabel 'z / d'; set format y '%g'; eval gravity_marks }; \
    eval vibration_marks; \
    eval slice_plot \
  }; \
  unset multiplot"
set label 99 label at screen 0.99, 0.015 right font ',8' tc rgb '#777777'
set terminal pngcairo size W, H font 'DejaVu Sans,12'
set output out.'.png'
eval plot_cmd
unset output
set terminal pdfcairo size W / 100.0, H / 100.0 font 'DejaVu Sans,10'
set output out.'.pdf'
eval plot_cmd
unset output
