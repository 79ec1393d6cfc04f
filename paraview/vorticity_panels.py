"""Vorticity (1/s) at six instants of the last cycle, one fixed symmetric colour range
(the paper's Figs. 9-11, 13):  pvbatch paraview/vorticity_panels.py out/normal_artery
Writes OUT/plots/paraview/vorticity_0.png ... vorticity_5.png."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import field_instants  # noqa: E402
import ibv_common as ibv  # noqa: E402

folder = ibv.run_folder(sys.argv, "pvbatch paraview/vorticity_panels.py OUT")
field_instants.panels(folder, "vorticity", "Cool to Warm", True)
