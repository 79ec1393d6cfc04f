"""Writes centerline fixtures with VTK's own writers, as VMTK and 3D Slicer save them.

Usage: python write_centerline_fixtures.py DIR  (needs the `vtk` package; tests/centerline_import.rs
runs it when IBVESSEL_PYTHON is set). The arc is the committed fixtures' one, in mm:
x = 3 sin(pi (130 - y) / 100), y = 130 ... 30 in steps of 20, z = 5, radius 9.25 - 0.29 k.
"""
import math
import sys

import vtk

out = sys.argv[1]
points = vtk.vtkPoints()
points.SetDataTypeToDouble()
radius = vtk.vtkDoubleArray()
abscissa = vtk.vtkDoubleArray()
abscissa.SetName("Abscissas")
line = vtk.vtkPolyLine()
previous = None
length = 0.0
for k in range(6):
    y = 130.0 - 20.0 * k
    p = (3.0 * math.sin(math.pi * (130.0 - y) / 100.0), y, 5.0)
    if previous is not None:
        length += math.dist(p, previous)
    previous = p
    points.InsertNextPoint(p)
    radius.InsertNextValue(9.25 - 0.29 * k)
    abscissa.InsertNextValue(length)
    line.GetPointIds().InsertNextId(k)
cells = vtk.vtkCellArray()
cells.InsertNextCell(line)


def polydata(radius_name):
    poly = vtk.vtkPolyData()
    poly.SetPoints(points)
    poly.SetLines(cells)
    radius.SetName(radius_name)
    poly.GetPointData().AddArray(radius)
    poly.GetPointData().AddArray(abscissa)
    ids = vtk.vtkIntArray()
    ids.SetName("CenterlineIds")
    ids.InsertNextValue(0)
    poly.GetCellData().AddArray(ids)
    return poly


vmtk = polydata("MaximumInscribedSphereRadius")
modes = [("ascii", "ascii"), ("base64", "base64"), ("raw", "raw"), ("zlib", "zlib")]
for name, mode in [(f"vmtk_{m}.vtp", mode) for m, mode in modes]:
    w = vtk.vtkXMLPolyDataWriter()
    w.SetFileName(f"{out}/{name}")
    w.SetInputData(vmtk)
    if mode == "ascii":
        w.SetDataModeToAscii()
    elif mode == "base64":
        w.SetDataModeToBinary()
    else:
        w.SetDataModeToAppended()
        w.EncodeAppendedDataOff()
    if mode != "zlib":
        w.SetCompressorTypeToNone()
    assert w.Write() == 1
slicer = polydata("Radius")
w = vtk.vtkPolyDataWriter()
w.SetFileName(f"{out}/slicer.vtk")
w.SetInputData(slicer)
w.SetFileTypeToASCII()
assert w.Write() == 1
