"""Velocity arrows over the speed at six instants of the last cycle (the paper's Fig. 12),
arrow scale and colour range fixed across the panels:
    pvbatch paraview/velocity_glyphs.py out/normal_artery
Writes OUT/plots/paraview/velocity_0.png ... velocity_5.png."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ibv_common as ibv  # noqa: E402
from paraview import simple as pv  # noqa: E402

folder = ibv.run_folder(sys.argv, "pvbatch paraview/velocity_glyphs.py OUT")
fields = ibv.open_series(folder, "fields")
times = list(fields.TimestepValues) or [0.0]
instants = ibv.last_cycle_instants(times, ibv.period(folder))
speed_range = ibv.fixed_range(fields, "velocity", instants)
centres = pv.CellCenters(registrationName="centres", Input=fields)
# Every cell would be an unreadable carpet; keep about 1500 arrows.
mask = pv.MaskPoints(registrationName="every_nth", Input=centres)
mask.OnRatio = max(1, int(fields.GetDataInformation().GetNumberOfCells() // 1500))
mask.MaximumNumberofPoints = 10**7
mask.GenerateVertices = 0
glyphs = pv.Glyph(registrationName="arrows", Input=mask, GlyphType="Arrow")
glyphs.OrientationArray = ["POINTS", "velocity"]
glyphs.ScaleArray = ["POINTS", "velocity"]
bounds = fields.GetDataInformation().GetBounds()
# The fastest arrow spans about 4 % of the domain's width, in every panel.
glyphs.ScaleFactor = 0.04 * (bounds[1] - bounds[0]) / max(speed_range[1], 1e-12) * 10
view = pv.CreateView("RenderView")
background = pv.Show(fields, view)
ibv.colour(background, view, "velocity", "CELLS", speed_range, "Blues")
arrows = pv.Show(glyphs, view)
pv.ColorBy(arrows, None)
arrows.DiffuseColor = arrows.AmbientColor = [0.8, 0.1, 0.1]
ibv.add_walls(folder, view)
ibv.view_2d(view, fields)
out = ibv.figure_dir(folder)
for k, t in enumerate(instants):
    ibv.save(view, os.path.join(out, f"velocity_{k}.png"), t)
