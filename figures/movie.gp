# The movie's frames (figures/movie.sh): one PNG per frame table of `export-frames --format table`.
# gnuplot -e "frames='DIR'; png='DIR'; label='...'" figures/movie.gp
load frames.'/frames.gp'
if (!exists("label")) label = ''
if (!exists("W")) W = 960
# Fixed ranges over the whole movie, from its first, middle and last frames: the top of the flow (the
# highest grain, ballistic ones included) and the fast end of v_x.
zmax = 0; vmax = 0
do for [n in sprintf('0 %d %d', n_frames / 2, n_frames - 1)] {
  stats sprintf('%s/frame-%05d.dat', frames, int(n)) u ($8 == 0 ? $3 + $4 : 1/0):($8 == 0 ? $5 : 1/0) nooutput
  zmax = (STATS_max_x > zmax ? STATS_max_x : zmax)
  vmax = (STATS_mean_y + 2.5 * STATS_stddev_y > vmax ? STATS_mean_y + 2.5 * STATS_stddev_y : vmax)
}
zmax = ceil(zmax + 1.5)
load 'figures/slice.gp'
# The plot spans 0.12 to 0.84 of the width and 0.07 to 0.93 of the height: H keeps 1 d = 1 d.
H = int(W * 0.72 * (zmax + 0.5) / box_length / 0.86)
H = H + H % 2
eval place(0.12, 0.84, 0.07, 0.93)
set colorbox user origin screen 0.87, 0.15 size screen 0.025, 0.7
set terminal pngcairo size W, H font 'DejaVu Sans,13'
set label 99 label at screen 0.99, 0.015 right font ',9' tc rgb '#777777'
do for [n=0:n_frames-1] {
  frame_file = sprintf('%s/frame-%05d.dat', frames, n)
  t_now = first_time + n * frame_interval
  set output sprintf('%s/frame-%05d.png', png, n)
  set title sprintf('t = %.2f (d/g)^{1/2}%s', t_now, amplitude > 0 ? sprintf('    z_b = %+.2f d', z_base(t_now)) : '') font ',14'
  eval vibration_marks
  eval slice_plot
  unset output
}
