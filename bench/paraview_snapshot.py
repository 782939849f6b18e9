"""A run's last field snapshot with the bodies inside it, rendered headless by ParaView.

  xvfb-run -a pvbatch bench/paraview_snapshot.py RUN_DIR OUT.png

Reads RUN_DIR/fields/fields.xmf twice (the volume grid, and the body_* grids), slices the
volume through the bodies' mean position normal to z, colours it by the speed (translucent), and
draws the bodies' surfaces with it, the camera along -z on a window about twice the bodies' extent.
(Debian 12: apt-get install paraview python3-paraview xvfb; run pvbatch with the system Python
first on PATH.)
"""
import glob
import sys

import h5py
import numpy as np

from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetAnimationScene, Render,
                             SaveScreenshot, Show, Slice, XDMFReader, UpdatePipeline,
                             GetColorTransferFunction)

run, out = sys.argv[1], sys.argv[2]
index = run + "/fields/fields.xmf"
# The reader names a grid by its collection, or by the snapshot's own grid where it holds one.
fluid = XDMFReader(FileNames=[index])
names = list(fluid.GetProperty("GridInfo"))[::2]
fluid.GridStatus = [g for g in names if g.startswith("volume")]
bodies = XDMFReader(FileNames=[index])
bodies.GridStatus = [g for g in names if g.startswith("body_")]
if not fluid.GridStatus or not bodies.GridStatus:
    sys.exit(f"{index}: needs a volume snapshot and bodies (grids: {names})")
scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
last = fluid.TimestepValues[-1] if fluid.TimestepValues else 0
scene.AnimationTime = last
# Where the bodies are: their points in the last snapshot's file (ParaView's merged bounds of
# the multiblock count empty blocks at the origin).
with h5py.File(glob.glob(f"{run}/fields/fields_{int(last):09d}.h5")[0], "r") as f:
    points = np.concatenate([f[f"bodies/{b}/points"][()] for b in f["bodies"]])
low, high = points.min(axis=0), points.max(axis=0)
centre = list((low + high) / 2)
size = float(max(high - low))

cut = Slice(Input=fluid)
cut.SliceType = "Plane"
cut.SliceType.Origin = centre
cut.SliceType.Normal = [0, 0, 1]
view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [900, 1200]
view.OrientationAxesVisibility = 1
shown = Show(cut, view)
ColorBy(shown, ("POINTS", "velocity", "Magnitude"))
shown.SetScalarBarVisibility(view, True)
shown.Opacity = 0.6  # bodies on either side of the plane stay visible
GetColorTransferFunction("velocity").ApplyPreset("Viridis (matplotlib)", True)
disks = Show(bodies, view)
disks.DiffuseColor = [0.95, 0.35, 0.2]
ColorBy(disks, None)
Render(view)  # the first render resets the camera; place it after
view.CameraPosition = [centre[0], centre[1], centre[2] + 20 * size]
view.CameraFocalPoint = centre
view.CameraViewUp = [0, 1, 0]
view.CameraParallelProjection = 1
view.CameraParallelScale = 1.5 * size
Render(view)
SaveScreenshot(out, view, ImageResolution=[900, 1200])
print(f"wrote {out}: bodies around {[round(c, 1) for c in centre]}, size {size:.1f} cells")
