"""Writes the centerline files in geometry/ (python3 tools/make_geometry.py; no packages needed).

Each is a CSV `x_cm,y_cm,radius_cm` from the upstream end (first row, the inlet) down.
* The paper's five shapes (docs/model.md, src/vessel/shape.rs): taper r_up = 0.925 cm at
  y = 13 to r_dw = 0.78 cm at y = 3, plus or minus 0.35 cm times the C2 bump
  (1 - (2(y - 8)/4)^2)^3. An asymmetric shape moves one wall only: its centreline shifts by
  half the bump and its radius grows by half.
* s_bend.csv: the centreline x = -0.3 cos(pi (11 - y) / 10) from y = 11 to 1 (ends vertical, so
  they meet the north and south sides squarely), radius 0.4 cm.
* fusiform_aneurysm.csv: a fusiform dilatation of realistic proportions: a 0.4 cm artery
  widening to 1.0 cm (2.5 times, the ratio of a 5 cm abdominal aneurysm to a 2 cm aorta) over
  6 cm, the same C2 bump, straight centreline from y = 11 to 1.
"""
import math
import os

here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "geometry")


def bump(y, centre=8.0, length=4.0):
    z = 2.0 * (y - centre) / length
    return 0.0 if abs(z) >= 1.0 else (1.0 - z * z) ** 3


def write(name, comment, rows):
    with open(os.path.join(here, name), "w") as f:
        for line in comment.strip().splitlines():
            f.write(f"# {line}\n")
        f.write("x_cm,y_cm,radius_cm\n")
        for x, y, r in rows:
            f.write(f"{x:.9f},{y:.9f},{r:.9f}\n")


ys = [13.0 - 0.25 * k for k in range(41)]
taper = lambda y: 0.78 + (0.925 - 0.78) * (y - 3.0) / 10.0
shapes = {
    "normal": (0.0, False),
    "aneurysm_symmetric": (0.35, False),
    "aneurysm_asymmetric": (0.35, True),
    "stenosis_symmetric": (-0.35, False),
    "stenosis_asymmetric": (-0.35, True),
}
for name, (height, one_side) in shapes.items():
    rows = []
    for y in ys:
        d = height * bump(y)
        # The left wall (x < 0) carries an asymmetric bump, as bulge_side's default.
        rows.append((-0.5 * d, y, taper(y) + 0.5 * d) if one_side else (0.0, y, taper(y) + d))
    write(
        f"paper_{name}.csv",
        f"The paper's {name.replace('_', ' ')} artery (src/vessel/shape.rs) as a centreline;\n"
        "written by tools/make_geometry.py. Flow runs from the first row (y = 13) down.",
        rows,
    )
write(
    "s_bend.csv",
    "An S-bend: x = -0.3 cos(pi (11 - y) / 10), y = 11 ... 1, radius 0.4 cm;\n"
    "written by tools/make_geometry.py. Ends vertical: they meet north and south squarely.",
    [(-0.3 * math.cos(math.pi * (11.0 - y) / 10.0), y, 0.4) for y in [11.0 - 0.25 * k for k in range(41)]],
)
write(
    "fusiform_aneurysm.csv",
    "A fusiform aneurysm: radius 0.4 cm widening to 1.0 cm (x 2.5, as a 5 cm abdominal\n"
    "aneurysm on a 2 cm aorta) over 6 cm about y = 6; written by tools/make_geometry.py.",
    [(0.0, y, 0.4 + 0.6 * bump(y, 6.0, 6.0)) for y in [11.0 - 0.25 * k for k in range(41)]],
)
