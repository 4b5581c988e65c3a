# A run's frames as ParaView draws them: pvbatch figures/paraview_still.py RUN.xdmf OUT.png [FRAME]
# (no display: xvfb-run -a -s "-screen 0 1280x1024x24" pvbatch ...; xvfb-run's default 8-bit screen gives
# VTK no OpenGL visual about half the time). Opens the XDMF sidecar as a user does (OpenDataFile: the Xdmf3
# reader), shows every grain as a lit sphere of its radius (Point Gaussian, the Sphere shader)
# coloured by v_x, at the last frame (or FRAME), and saves OUT.png.
# The same settings in the GUI: paraview RUN.xdmf, then Representation "Point Gaussian", Shader Preset
# "Sphere", Scale By Array on with radius (Gaussian Radius 1, Use Scale Function off), Coloring velocity X.
import sys

from paraview.simple import *

xdmf, out = sys.argv[1], sys.argv[2]
reader = OpenDataFile(xdmf)
reader.UpdatePipelineInformation()
times = reader.TimestepValues
frame = int(sys.argv[3]) if len(sys.argv) > 3 else len(times) - 1
view = CreateView("RenderView")
view.ViewSize = [1000, 1000]
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = [1, 1, 1]
view.ViewTime = times[frame]
shown = Show(reader, view)
shown.SetRepresentationType("Point Gaussian")
shown.ShaderPreset = "Sphere"
shown.ScaleByArray = 1
shown.SetScaleArray = ["POINTS", "radius"]
shown.UseScaleFunction = 0
shown.GaussianRadius = 1.0
# Flowing and base grains alike by v_x: the base (v_x = 0) at the dark end.
ColorBy(shown, ("POINTS", "velocity", "X"))
lut = GetColorTransferFunction("velocity")
lut.ApplyPreset("Viridis (matplotlib)", True)
shown.RescaleTransferFunctionToDataRange(False, True)
bar = GetScalarBar(lut, view)
bar.Title = "v_x / (gd)^1/2"
bar.ComponentTitle = ""
bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]
shown.SetScalarBarVisibility(view, True)
view.CameraPosition = [32.0, -28.0, 22.0]
view.CameraFocalPoint = [5.0, 5.0, 6.0]
view.CameraViewUp = [0.0, 0.0, 1.0]
view.ResetCamera(False)
Render(view)
SaveScreenshot(out, view, ImageResolution=[1000, 1000])
print(f"{out}: frame {frame} (t = {times[frame]:.3f}) of {xdmf}")
