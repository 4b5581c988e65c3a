# Shared look of every figure: cairo terminals, the paper's symbols, the tier in a corner.
# Callers set `data` (folder of the figure's tables) and `out` (output stem, no extension).
load data.'/figure.gp'
set encoding utf8
set termoption enhanced
set style line 1 lc rgb '#000000' lw 2 pt 7 ps 0.8
set style line 2 lc rgb '#d62728' lw 2 pt 5 ps 0.8
set style line 3 lc rgb '#1f77b4' lw 2 pt 9 ps 0.9
set style line 4 lc rgb '#2ca02c' lw 2 pt 11 ps 0.9
set style line 5 lc rgb '#9467bd' lw 2 pt 13 ps 0.9
set style line 6 lc rgb '#ff7f0e' lw 2 pt 4 ps 0.8
set style line 7 lc rgb '#8c564b' lw 2 pt 6 ps 0.8
set key box opaque samplen 2
set grid lc rgb '#dddddd'
corner = sprintf('tier: %s   vibrochute %s', tier, version)
# Render the plot commands in `plot_cmd` to PNG and PDF.
render_png = "set terminal pngcairo size W,H font 'DejaVu Sans,11'; set output out.'.png'; eval plot_cmd; unset output"
render_pdf = "set terminal pdfcairo size W/100.0,H/100.0 font 'DejaVu Sans,9'; set output out.'.pdf'; eval plot_cmd; unset output"
