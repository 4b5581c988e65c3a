# Paper Fig. 1: a snapshot of the flow on the vibrated bumpy base, drawn as shaded spheres in depth
# (gnuplot pm3d surfaces, lit, sorted by depth), flowing grains coloured by height, the base grey; the
# gravity and vibration arrows in front of the grains. snapshot.dat: x y z radius kind (0 flowing, 1 base).
load 'figures/style.gp'
W = 1000; H = 1000
stats data.'/snapshot.dat' u 3 nooutput
N = STATS_records; z_top = STATS_max
array X[N]; array Y[N]; array Z[N]; array R[N]; array K[N]
stats data.'/snapshot.dat' u (i = int($0) + 1, X[i] = $1, Y[i] = $2, Z[i] = $3, R[i] = $4, K[i] = $5) nooutput
# Flowing grains from deep blue (bottom) to light orange (top), as the paper's figure.
mix(a, b, s) = int(a + (b - a) * (s < 0 ? 0 : s > 1 ? 1 : s))
colour(z) = (z < 0.5 * z_top) ? \
  mix(0x08, 0x6b, z / (0.5 * z_top)) * 65536 + mix(0x30, 0xae, z / (0.5 * z_top)) * 256 + mix(0x6b, 0xd6, z / (0.5 * z_top)) : \
  mix(0x6b, 0xfd, 2 * z / z_top - 1) * 65536 + mix(0xae, 0xae, 2 * z / z_top - 1) * 256 + mix(0xd6, 0x6b, 2 * z / z_top - 1)
# Shrink a tall layer (a loose start, ballistic grains) to fit the canvas.
view_scale = (z_top + 4 > 16 ? 16.0 / (z_top + 4) : 1.0)
plot_cmd = "set view 68, 28, view_scale, 1.0; set view equal xyz; set xyplane at 0; set parametric; \
  set urange [0:2*pi]; set vrange [-pi/2:pi/2]; set isosamples 10, 7; \
  set pm3d depthorder lighting primary 0.5 specular 0.35 spec2 0.0; set style fill solid 1.0 noborder; \
  set xlabel 'x / d (flow)'; set ylabel 'y / d'; set zlabel 'z / d' rotate parallel; \
  set xrange [-0.6:10.6]; set yrange [-0.6:10.6]; set zrange [-0.6:z_top + 1]; set xtics 0, 2, 10; set ytics 0, 2, 10; \
  set key off; unset colorbox; \
  set arrow 1 from 13,15,z_top to 13+4*sin(26*pi/180),15,z_top-4*cos(26*pi/180) lw 4 lc rgb '#d62728' front; \
  set label 1 'g (θ = 26°)' at 13,15,z_top+1.2 tc rgb '#d62728' front; \
  set arrow 2 from -3,0,-0.6 to -3,0,2.6 heads lw 4 lc rgb '#2ca02c' front; \
  set label 2 'z_b = A sin ωt' at -3,0,3.6 right tc rgb '#2ca02c' front; \
  set label 99 corner at screen 0.99,0.02 right font ',8' tc rgb '#777777'; \
  splot for [i=1:N] X[i] + R[i]*cos(u)*cos(v), Y[i] + R[i]*sin(u)*cos(v), Z[i] + R[i]*sin(v) \
    w pm3d fc rgb (K[i] == 1 ? 0x9a9a9a : colour(Z[i]))"
eval render_png
# The PDF holds the PNG (a vector file of 10^5 lit facets weighs tens of MB and minutes).
set terminal pdfcairo size W/100.0,H/100.0
set output out.'.pdf'
unset border; unset tics; unset xlabel; unset ylabel; unset label; unset arrow; set key off
set margins 0, 0, 0, 0
unset parametric
set size ratio -1
plot out.'.png' binary filetype=png with rgbimage
unset output
