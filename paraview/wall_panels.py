"""The walls coloured by a point array at the last frame, range fixed over the last cycle:
    pvbatch paraview/wall_panels.py out/normal_artery
Writes OUT/plots/paraview/wall_wss.png (wall shear stress, dyn/cm², vessel scenes) and
wall_stretch.png (|Y − X| of the penalty springs, cm, massive walls)."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ibv_common as ibv  # noqa: E402
from paraview import simple as pv  # noqa: E402

folder = ibv.run_folder(sys.argv, "pvbatch paraview/wall_panels.py OUT")
walls = ibv.open_series(folder, "walls")
if walls is None:
    sys.stderr.write(f"{folder}: no walls.pvd (a scene without immersed curves)\n")
    sys.exit(2)
times = list(walls.TimestepValues) or [0.0]
instants = ibv.last_cycle_instants(times, ibv.period(folder))
out = ibv.figure_dir(folder)
for array, name, preset, symmetric in [
    ("wss", "wall_wss", "Cool to Warm", True),
    ("stretch", "wall_stretch", "Inferno (matplotlib)", False),
]:
    if array not in walls.PointData.keys():
        print(f"{folder}: the walls have no {array}; {name}.png not drawn")
        continue
    rng = ibv.fixed_range(walls, array, instants, association="POINTS", symmetric=symmetric)
    view = pv.CreateView("RenderView")
    tubes = pv.Tube(registrationName=f"{array}_tube", Input=walls)
    bounds = walls.GetDataInformation().GetBounds()
    tubes.Radius = 0.01 * (bounds[3] - bounds[2])
    display = pv.Show(tubes, view)
    lut = ibv.colour(display, view, array, "POINTS", rng, preset)
    pv.GetScalarBar(lut, view).TitleColor = [0, 0, 0]
    pv.GetScalarBar(lut, view).LabelColor = [0, 0, 0]
    ibv.view_2d(view, walls)
    ibv.save(view, os.path.join(out, f"{name}.png"), times[-1])
