#!/usr/bin/env python3
"""Six-instant panels of vorticity or pressure from a run folder (the paper's Figs. 9-13).

Reads the run's `fields.pvd` series and `walls.pvd` with VTK's own XML readers (the same
files ParaView opens), picks the snapshots nearest the requested times, and draws one panel per
instant with the wall curves on top. Pressure is shown in mmHg, vorticity in 1/s.

Needs `pip install vtk matplotlib` (not part of CI).

    python paraview/field_panels.py out/stenosis_symmetric --field vorticity \
        --times 1.05 1.1 1.15 1.2 1.3 1.4 --out docs/figures/stenosis_vorticity.png
"""

import argparse
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

MMHG = 1333.22


def series(pvd: Path):
    """(time, file) pairs of a .pvd collection."""
    root = ET.parse(pvd).getroot()
    return [
        (float(d.get("timestep")), pvd.parent / d.get("file"))
        for d in root.iter("DataSet")
    ]


def read_field(path: Path, name: str):
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    reader = vtk.vtkXMLRectilinearGridReader()
    reader.SetFileName(str(path))
    reader.Update()
    grid = reader.GetOutput()
    nx, ny, _ = grid.GetDimensions()
    xs = vtk_to_numpy(grid.GetXCoordinates())
    ys = vtk_to_numpy(grid.GetYCoordinates())
    data = grid.GetCellData().GetArray(name)
    if data is None:
        sys.exit(f"error: {path}: no cell array '{name}'")
    values = vtk_to_numpy(data).reshape(ny - 1, nx - 1, -1)[:, :, 0]
    return xs, ys, values


def read_walls(path: Path):
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    poly = reader.GetOutput()
    points = vtk_to_numpy(poly.GetPoints().GetData())
    lines = []
    cells = poly.GetLines()
    cells.InitTraversal()
    ids = vtk.vtkIdList()
    while cells.GetNextCell(ids):
        lines.append(points[[ids.GetId(k) for k in range(ids.GetNumberOfIds())], :2])
    return lines


def nearest(entries, t):
    return min(entries, key=lambda e: abs(e[0] - t))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path, help="run folder with fields.pvd (and walls.pvd)")
    ap.add_argument("--field", choices=["vorticity", "pressure"], default="vorticity")
    ap.add_argument("--times", type=float, nargs="+", default=[1.05, 1.1, 1.15, 1.2, 1.3, 1.4])
    ap.add_argument("--out", type=Path, required=True, help="PNG to write")
    ap.add_argument("--limit", type=float, help="colour range ±limit (vorticity) or max (pressure)")
    args = ap.parse_args()

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fields = series(args.run / "fields.pvd")
    if not fields:
        sys.exit(f"error: {args.run / 'fields.pvd'}: no snapshots")
    walls_pvd = args.run / "walls.pvd"
    walls = series(walls_pvd) if walls_pvd.exists() else []

    fig, axes = plt.subplots(1, len(args.times), figsize=(2.0 * len(args.times), 6.5), sharey=True)
    axes = np.atleast_1d(axes)
    image = None
    for ax, t in zip(axes, args.times):
        t_snap, file = nearest(fields, t)
        xs, ys, values = read_field(file, args.field)
        if args.field == "pressure":
            values = values / MMHG
            vmax = args.limit or np.percentile(np.abs(values), 99)
            cmap, vmin = "viridis", values.min()
        else:
            vmax = args.limit or np.percentile(np.abs(values), 99)
            cmap, vmin = "RdBu_r", -vmax
        image = ax.pcolormesh(xs, ys, values, cmap=cmap, vmin=vmin, vmax=vmax, shading="flat")
        if walls:
            for line in read_walls(nearest(walls, t)[1]):
                ax.plot(line[:, 0], line[:, 1], "k-", lw=0.6)
        ax.set_title(f"t = {t_snap:.2f} s", fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlabel("x (cm)")
    axes[0].set_ylabel("y (cm)")
    unit = "mmHg" if args.field == "pressure" else "1/s"
    fig.colorbar(image, ax=list(axes), shrink=0.6, label=f"{args.field} ({unit})")
    fig.suptitle(f"{args.run.name}: {args.field}")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
