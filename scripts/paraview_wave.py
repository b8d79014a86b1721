"""ParaView (pvbatch) view of the stress wave along the crank P: opens a run's solution.pvd,
warps by the displacement, colours by von Mises on a fixed range (the data's range over all
frames, or --range), and writes PNG frames, an animated GIF and a ParaView state file that
gives the same view interactively (File > Load State).

usage (Debian 12's pvbatch needs an X display, hence xvfb-run):
  xvfb-run -a pvbatch scripts/paraview_wave.py RUN/solution.pvd OUTDIR
      [--range LO,HI] [--warp-scale S] [--until T] [--size W,H]

Writes OUTDIR/frame_NNNN.png (the frames up to --until, default 2.5e-4 s: the front crosses P
in about 0.19 ms), OUTDIR/wave.gif, OUTDIR/wave.pvsm and OUTDIR/render.json (the range, where
it came from, the warp scale, the frames and their times) -- what the report and the tests read.
"""
import argparse
import json
import os

from paraview.simple import (ColorBy, GetColorTransferFunction, GetScalarBar, PVDReader,  # noqa: E402
                             CreateView, SaveScreenshot, SaveState, Show, Text, WarpByVector)

ap = argparse.ArgumentParser()
ap.add_argument('pvd')
ap.add_argument('out')
ap.add_argument('--range', help='LO,HI of the von Mises colours (default: the data\'s, all frames)')
ap.add_argument('--warp-scale', type=float, help='default: the largest displacement shown as 2 mm')
ap.add_argument('--until', type=float, default=2.5e-4, help='last frame time (s)')
ap.add_argument('--size', default='1400,260')
args = ap.parse_args()
os.makedirs(args.out, exist_ok=True)
pvd = os.path.abspath(args.pvd)

reader = PVDReader(FileName=pvd)
times = list(reader.TimestepValues)
# The data's ranges over every frame: von Mises, and the displacement's magnitude (warp scale).
vm_lo, vm_hi, u_max = float('inf'), -float('inf'), 0.0
for t in times:
    reader.UpdatePipeline(t)
    lo, hi = reader.PointData['von_mises'].GetRange()
    vm_lo, vm_hi = min(vm_lo, lo), max(vm_hi, hi)
    u_max = max(u_max, reader.PointData['displacement'].GetRange(-1)[1])
if args.range:
    colour_range, source = [float(x) for x in args.range.split(',')], 'given'
else:
    colour_range, source = [vm_lo, vm_hi], 'the data\'s range over all frames'
# Displacements over the short analysis are a fraction of a millimetre: scaled to show.
scale = args.warp_scale if args.warp_scale else (2.0 / u_max if u_max > 0 else 1.0)

warp = WarpByVector(Input=reader)
warp.Vectors = ['POINTS', 'displacement']
warp.ScaleFactor = scale
width, height = [int(x) for x in args.size.split(',')]
view = CreateView('RenderView')
view.ViewSize = [width, height]
view.OrientationAxesVisibility = 0
view.Background = [1, 1, 1]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
display = Show(warp, view)
ColorBy(display, ('POINTS', 'von_mises'))
lut = GetColorTransferFunction('von_mises')
lut.AutomaticRescaleRangeMode = 'Never'
lut.RescaleTransferFunction(colour_range[0], colour_range[1])
bar = GetScalarBar(lut, view)
bar.Title = 'von Mises (MPa)'
bar.ComponentTitle = ''
bar.TitleColor = bar.LabelColor = [0, 0, 0]
bar.Orientation = 'Vertical'
bar.WindowLocation = 'Any Location'
bar.Position = [0.92, 0.1]
bar.ScalarBarLength = 0.8
display.SetScalarBarVisibility(view, True)
label = Text(Text='')
label_display = Show(label, view)
label_display.Color = [0, 0, 0]
label_display.WindowLocation = 'Upper Left Corner'
label_display.FontSize = 14

# Bar P (x = 0, y = 0 ... 400 mm at t = 0) laid horizontally, A on the left: screen up = -x.
view.CameraParallelProjection = 1
view.CameraFocalPoint = [0, 225, 0]
view.CameraPosition = [0, 225, 1000]
view.CameraViewUp = [-1, 0, 0]
view.CameraParallelScale = 240 * height / width

frames, frame_times = [], []
for t in [t for t in times if t <= args.until + 1e-12]:
    view.ViewTime = t
    label.Text = f'bar P, t = {1e6 * t:.0f} us (displacement x {scale:.3g})'
    name = f'frame_{len(frames):04d}.png'
    SaveScreenshot(os.path.join(args.out, name), view, ImageResolution=[width, height])
    frames.append(name)
    frame_times.append(t)
SaveState(os.path.join(args.out, 'wave.pvsm'))

animation = None
try:
    from PIL import Image
    images = [Image.open(os.path.join(args.out, f)).convert('RGB') for f in frames]
    if images:
        animation = 'wave.gif'
        images[0].save(os.path.join(args.out, animation), save_all=True, append_images=images[1:],
                       duration=200, loop=0)
except ImportError:
    pass

with open(os.path.join(args.out, 'render.json'), 'w') as f:
    json.dump({'pvd': pvd, 'range': colour_range, 'range_source': source, 'data_range': [vm_lo, vm_hi],
               'warp_scale': scale, 'max_displacement': u_max, 'frames': frames, 'times': frame_times,
               'animation': animation, 'size': [width, height]}, f, indent=1)
print(f'paraview_wave: {len(frames)} frames, von Mises range {colour_range[0]:.4g} ... {colour_range[1]:.4g} '
      f'({source}), warp x {scale:.3g}, into {args.out}')
