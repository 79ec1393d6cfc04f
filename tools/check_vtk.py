#!/usr/bin/env python3
"""Load every file of a .pvd series with VTK's own readers and check the arrays and times.

usage: check_vtk.py OUT_DIR/fields.pvd [ARRAY ...]
       check_vtk.py --json OUT_DIR/fields.pvd   (prints per file: time, arrays, ranges)
Exits non-zero when a file is missing, unreadable, lacks an array, or its TimeValue field
data differs from the .pvd's timestep. Needs `pip install vtk`.
"""
import json
import os
import sys
import xml.etree.ElementTree as ET

import vtk  # noqa: E402  (the PyPI wheel; headless)
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402


def read(path):
    reader = {".vtr": vtk.vtkXMLRectilinearGridReader, ".vtp": vtk.vtkXMLPolyDataReader}[
        os.path.splitext(path)[1]
    ]()
    reader.SetFileName(path)
    reader.Update()
    if reader.GetErrorCode() != 0:
        return None
    return reader.GetOutput()


def describe(data):
    """Per array: tuples, components and the component-wise min and max."""
    out = {}
    for kind, attrs in (("cell", data.GetCellData()), ("point", data.GetPointData())):
        for k in range(attrs.GetNumberOfArrays()):
            arr = attrs.GetArray(k)
            values = vtk_to_numpy(arr).reshape(arr.GetNumberOfTuples(), -1)
            out[arr.GetName()] = {
                "where": kind,
                "tuples": arr.GetNumberOfTuples(),
                "components": arr.GetNumberOfComponents(),
                "min": values.min(axis=0).tolist() if len(values) else [],
                "max": values.max(axis=0).tolist() if len(values) else [],
            }
    field = {}
    fd = data.GetFieldData()
    for k in range(fd.GetNumberOfArrays()):
        arr = fd.GetAbstractArray(k)
        field[arr.GetName()] = [arr.GetVariantValue(i).ToString() for i in range(arr.GetNumberOfValues())]
    return out, field


def main() -> int:
    args = sys.argv[1:]
    as_json = bool(args) and args[0] == "--json"
    if as_json:
        args = args[1:]
    pvd = args[0]
    wanted = args[1:] or (["velocity", "pressure", "vorticity"] if not as_json else [])
    root = ET.parse(pvd).getroot()
    entries = root.findall("./Collection/DataSet")
    if not entries:
        print(f"{pvd}: no DataSet entries")
        return 1
    base = os.path.dirname(pvd)
    report = []
    for e in entries:
        path = os.path.join(base, e.get("file"))
        data = read(path)
        if data is None or data.GetNumberOfCells() == 0:
            print(f"{path}: unreadable or empty")
            return 1
        arrays, field = describe(data)
        t = float(e.get("timestep"))
        tv = data.GetFieldData().GetArray("TimeValue")
        if tv is None or abs(tv.GetValue(0) - t) > 1e-9 * max(1.0, abs(t)):
            print(f"{path}: TimeValue {None if tv is None else tv.GetValue(0)} != .pvd timestep {t}")
            return 1
        for name in wanted:
            a = arrays.get(name)
            if a is None:
                print(f"{path}: missing array {name}")
                return 1
            if a["tuples"] not in (data.GetNumberOfCells(), data.GetNumberOfPoints()):
                print(f"{path}: array {name} has {a['tuples']} tuples")
                return 1
        report.append({"file": e.get("file"), "time": t, "cells": data.GetNumberOfCells(),
                       "points": data.GetNumberOfPoints(), "arrays": arrays, "field": field})
    if as_json:
        print(json.dumps(report))
    else:
        print(f"{pvd}: {len(entries)} files, arrays {', '.join(wanted)}: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
