"""Six instants of the last cycle of one cell array, colour range fixed across the panels
(the paper's Figs. 9-11 and 13). Run with ParaView's Python:

    pvbatch paraview/field_instants.py OUT ARRAY PRESET SYMMETRIC

Used by vorticity_panels.py and pressure_panels.py; writes OUT/plots/paraview/ARRAY_k.png.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ibv_common as ibv  # noqa: E402
from paraview import simple as pv  # noqa: E402


def panels(folder, array, preset, symmetric):
    fields = ibv.open_series(folder, "fields")
    times = list(fields.TimestepValues) or [0.0]
    if array not in fields.CellData.keys():
        sys.stderr.write(f"{folder}/fields.pvd has no array {array} (set output.fields)\n")
        sys.exit(2)
    instants = ibv.last_cycle_instants(times, ibv.period(folder))
    rng = ibv.fixed_range(fields, array, instants, symmetric=symmetric)
    view = pv.CreateView("RenderView")
    display = pv.Show(fields, view)
    lut = ibv.colour(display, view, array, "CELLS", rng, preset)
    bar = pv.GetScalarBar(lut, view)
    bar.Title = array
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    ibv.add_walls(folder, view)
    ibv.view_2d(view, fields)
    text = pv.Text(registrationName="time")
    label = pv.Show(text, view)
    label.Color = [0, 0, 0]
    label.WindowLocation = "Upper Left Corner"
    out = ibv.figure_dir(folder)
    for k, t in enumerate(instants):
        text.Text = f"{array}, t = {t:.3f} s"
        ibv.save(view, os.path.join(out, f"{array}_{k}.png"), t)


if __name__ == "__main__":
    folder = ibv.run_folder(sys.argv, "pvbatch paraview/field_instants.py OUT ARRAY PRESET SYMMETRIC")
    panels(folder, sys.argv[2], sys.argv[3], sys.argv[4] == "1")
