"""Pressure (mmHg) at six instants of the last cycle, one fixed colour range:
    pvbatch paraview/pressure_panels.py out/normal_artery
Writes OUT/plots/paraview/pressure_mmHg_0.png ... pressure_mmHg_5.png."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import field_instants  # noqa: E402
import ibv_common as ibv  # noqa: E402

folder = ibv.run_folder(sys.argv, "pvbatch paraview/pressure_panels.py OUT")
field_instants.panels(folder, "pressure_mmHg", "Viridis (matplotlib)", False)
