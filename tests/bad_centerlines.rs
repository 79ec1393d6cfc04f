//! Bad centerline input (adversarial round 3, items 11–16): radius keys beside a file with
//! radii and radius tables that do not cover the centerline, formats the reader does not read,
//! broken VTK radius arrays, `[vessel.placement]` errors at their own key, truncated
//! SimVascular XML, and absurd magnitudes. Each refusal exits 2 naming the file and the line or
//! key; the one accepted override warns.

mod common;
use common::*;

use std::path::Path;
use std::process::Output;

/// An open 32×128 scene on `centerline`, with `extra` lines appended to `[vessel]`.
fn scene(centerline: &str, extra: &str) -> String {
    format!(
        "[domain]\nx = [-2.0, 2.0]\ny = [0.0, 16.0]\ncells = [32, 128]\n[time]\ndt = 1e-4\nend = 0.002\n\
         [vessel]\nlayout = \"open\"\ncenterline = \"{centerline}\"\n{extra}\n\
         [boundary.west]\nkind = \"wall\"\n[boundary.east]\nkind = \"wall\"\n[inlet]\n\
         [[outlets]]\nname = \"d\"\nkind = \"pressure\"\n[output]\nfields = false\nplots = false\n"
    )
}

/// The three-point vertical centerline in mm (radius 8 mm) as a VMTK `.vtp`, with `radii` as
/// its radius array's text.
fn vtp(radii: &str) -> String {
    format!(
        r#"<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian">
  <PolyData><Piece NumberOfPoints="3" NumberOfLines="1">
    <PointData><DataArray type="Float64" Name="MaximumInscribedSphereRadius" format="ascii">{radii}</DataArray></PointData>
    <Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">0 130 0 0 80 0 0 30 0</DataArray></Points>
    <Lines><DataArray type="Int64" Name="connectivity" format="ascii">0 1 2</DataArray>
           <DataArray type="Int64" Name="offsets" format="ascii">3</DataArray></Lines>
  </Piece></PolyData>
</VTKFile>
"#
    )
}

const CSV: &str = "x,y,radius\n0,13,0.8\n0,8,0.8\n0,3,0.8\n";

const PTH: &str = r#"<path id="1"><timestep id="0"><path_element><path_points>
  <path_point id="0"><pos x="0" y="130" z="0" /></path_point>
  <path_point id="1"><pos x="0" y="80" z="0" /></path_point>
  <path_point id="2"><pos x="0" y="30" z="0" /></path_point>
</path_points></path_element></timestep></path>
"#;

/// Writes `files` (name, text) into `dir` and runs `check` on `dir/scene`.
fn check(dir: &Path, files: &[(&str, &str)], scene: &str, sets: &[&str]) -> Output {
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
    }
    let mut args = vec!["check", scene];
    for s in sets {
        args.extend(["--set", s]);
    }
    ibvessel_in(dir, &args)
}

fn assert_refused(what: &str, out: &Output, parts: &[&str]) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(2), "{what}: {err}");
    assert!(!err.contains("panicked"), "{what}: {err}");
    for part in parts {
        assert!(err.contains(part), "{what}: wanted {part:?} in {err}");
    }
}

#[test]
fn a_radius_key_beside_a_file_with_radii_warns_and_tables_must_cover_the_centerline() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let files = [
        ("good.vtp", vtp("8 8 8")),
        ("good.pth", PTH.to_string()),
        (
            "radius.toml",
            scene("good.vtp", "units = \"mm\"\ncenterline_radius = 0.5"),
        ),
        ("table.toml", scene("good.pth", "units = \"mm\"")),
    ];
    let files: Vec<(&str, &str)> = files.iter().map(|(n, t)| (*n, t.as_str())).collect();
    let out = check(d, &files, "radius.toml", &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    // `check` reports on stdout, its warnings included.
    assert!(
        stdout(&out).contains(
            "warning: good.vtp: the file has its own radii; vessel.centerline_radius replaces them"
        ),
        "{}",
        stdout(&out)
    );
    for (table, wanted) in [
        ("[[0,0.8],[2,0.7]]", "fractions run from 0 to 2"),
        ("[[0.2,0.8],[0.5,0.7]]", "fractions run from 0.2 to 0.5"),
        (
            "[[0,0.8],[0,0.7],[1,0.7]]",
            "fractions must increase (0 after 0)",
        ),
        ("[[0,0.8]]", "has 1 entries"),
        ("[[0,0.8],[1,0]]", "entry [1, 0]"),
    ] {
        let set = format!("vessel.centerline_radius_table={table}");
        let out = check(d, &[], "table.toml", &[&set]);
        assert_refused(
            table,
            &out,
            &[
                "--set vessel.centerline_radius_table",
                "good.pth: vessel.centerline_radius_table",
                wanted,
            ],
        );
    }
    // A table over [0, 1] is read as before.
    let set = "vessel.centerline_radius_table=[[0,0.8],[1,0.7]]";
    let out = check(d, &[], "table.toml", &[set]);
    assert!(out.status.success(), "{}", stderr(&out));
}

#[test]
fn unsupported_formats_are_refused_naming_the_supported_ones() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (name, text, wanted) in [
        (
            "vessel.vertex",
            "2\n0 1\n0 0.5\n",
            "IB2d .vertex file holds a structure",
        ),
        (
            "m.fcsv",
            "# Markups fiducial file version = 4.11\n1,0,130,0\n",
            "save the markups as .mrk.json",
        ),
        ("c.txt", CSV, "format `.txt`"),
        ("noext", CSV, "(no extension)"),
    ] {
        let out = check(
            d,
            &[(name, text), ("s.toml", &scene(name, ""))],
            "s.toml",
            &[],
        );
        assert_refused(
            name,
            &out,
            &[
                name,
                "unsupported centerline format",
                wanted,
                ".mrk.json (3D Slicer curve)",
                ".pth (SimVascular)",
            ],
        );
    }
}

#[test]
fn slicer_markups_curves_are_read_with_their_radius_measurement() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let curve = |radius: &str| {
        format!(
            r#"{{"@schema": "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/markups-schema-v1.0.3.json#",
 "markups": [{{"type": "Curve", "coordinateSystem": "LPS", "coordinateUnits": "mm",
   "controlPoints": [{{"id":"1","position":[0,130,0]}},{{"id":"2","position":[0,80,0]}},{{"id":"3","position":[0,30,0]}}],
   "measurements": [{radius}]}}]}}"#
        )
    };
    let with = curve(
        r#"{"name": "Radius", "enabled": true, "units": "mm", "controlPointValues": [8, 8, 8]}"#,
    );
    let out = check(
        d,
        &[("c.mrk.json", &with), ("s.toml", &scene("c.mrk.json", ""))],
        "s.toml",
        &[],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    // The same walls as the CSV in cm (the file's mm convert on their own).
    let walls = |name: &str| {
        let c = ibvessel::vessel::centerline::load(d.join(name), &Default::default()).unwrap();
        (c.points, c.radius)
    };
    std::fs::write(d.join("c.csv"), CSV).unwrap();
    let (pm, rm) = walls("c.mrk.json");
    let (pc, rc) = walls("c.csv");
    assert_eq!(rm, rc);
    for (a, b) in pm.iter().zip(&pc) {
        assert!(
            (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12,
            "{a:?} {b:?}"
        );
    }
    let none = curve("");
    let out = check(
        d,
        &[("n.mrk.json", &none), ("s.toml", &scene("n.mrk.json", ""))],
        "s.toml",
        &[],
    );
    assert_refused("no radius", &out, &["n.mrk.json", "the file has no radii"]);
    let short = curve(r#"{"name": "Radius", "controlPointValues": [8, 8]}"#);
    let out = check(
        d,
        &[("r.mrk.json", &short), ("s.toml", &scene("r.mrk.json", ""))],
        "s.toml",
        &[],
    );
    assert_refused(
        "short radius",
        &out,
        &["r.mrk.json", "Radius", "2 values for 3 control points"],
    );
    let out = check(
        d,
        &[
            ("b.mrk.json", "{\"markups\": [\n{]}"),
            ("s.toml", &scene("b.mrk.json", "")),
        ],
        "s.toml",
        &[],
    );
    assert_refused(
        "bad json",
        &out,
        &["b.mrk.json:2", "not a 3D Slicer markups file"],
    );
}

#[test]
fn a_broken_vtp_radius_array_is_an_error_whatever_the_radius_keys() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (name, radii) in [("short.vtp", "8 8"), ("text.vtp", "8 abc 8")] {
        for extra in ["units = \"mm\"", "units = \"mm\"\ncenterline_radius = 0.5"] {
            let text = vtp(radii);
            let out = check(
                d,
                &[(name, &text), ("s.toml", &scene(name, extra))],
                "s.toml",
                &[],
            );
            assert_refused(
                name,
                &out,
                &[
                    &format!("{name}:3"),
                    "the point array `MaximumInscribedSphereRadius` could not be read",
                ],
            );
        }
    }
}

#[test]
fn a_short_legacy_vtk_radius_array_says_what_to_check() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let vtk = "# vtk DataFile Version 3.0\ncenterline\nASCII\nDATASET POLYDATA\nPOINTS 3 double\n\
               0 130 0 0 80 0 0 30 0\nLINES 1 4\n3 0 1 2\nPOINT_DATA 3\n\
               SCALARS MaximumInscribedSphereRadius double 1\nLOOKUP_TABLE default\n8 8\n";
    let extra = "units = \"mm\"\ncenterline_radius = 0.5";
    let out = check(
        d,
        &[("k.vtk", vtk), ("s.toml", &scene("k.vtk", extra))],
        "s.toml",
        &[],
    );
    assert_refused(
        "short legacy",
        &out,
        &["k.vtk: not a readable legacy VTK file", "POINT_DATA"],
    );
}

#[test]
fn placement_and_layout_errors_point_at_their_own_key() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let text = scene("good.csv", "\n[vessel.placement]\nscale = 0");
    let line = text.lines().position(|l| l == "scale = 0").unwrap() + 1;
    let out = check(d, &[("good.csv", CSV), ("s.toml", &text)], "s.toml", &[]);
    assert_refused(
        "scale = 0",
        &out,
        &[&format!(
            "s.toml:{line}:1: good.csv: vessel.placement.scale = 0: must be finite, > 0"
        )],
    );
    assert!(!stderr(&out).contains("column"), "{}", stderr(&out));
    let out = check(
        d,
        &[("s2.toml", &scene("good.csv", ""))],
        "s2.toml",
        &["vessel.placement.rotate=inf"],
    );
    assert_refused(
        "--set rotate",
        &out,
        &[
            "--set vessel.placement.rotate",
            "good.csv: vessel.placement.rotate = inf",
        ],
    );
    let out = check(d, &[], "s2.toml", &["vessel.placement.translate=[0,1e300]"]);
    assert_refused(
        "--set translate",
        &out,
        &[
            "--set vessel.placement.translate",
            "has 1e300: must be finite and within ±1000000 cm",
        ],
    );
    let cm = "x_cm,y_cm,radius_cm\n0,13,0.8\n0,8,0.8\n0,3,0.8\n";
    let out = check(
        d,
        &[("cm.csv", cm), ("s3.toml", &scene("cm.csv", ""))],
        "s3.toml",
        &["vessel.units=\"mm\""],
    );
    assert_refused(
        "units",
        &out,
        &[
            "--set vessel.units",
            "cm.csv: vessel.units: the file's columns are in cm",
        ],
    );
    assert!(!stderr(&out).contains("(column"), "{}", stderr(&out));
}

#[test]
fn a_truncated_simvascular_path_is_refused_naming_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cut = &PTH[..PTH.find("<path_point id=\"2\"").unwrap()];
    let extra = "units = \"mm\"\ncenterline_radius = 0.8";
    let out = check(
        d,
        &[("cut.pth", cut), ("s.toml", &scene("cut.pth", extra))],
        "s.toml",
        &[],
    );
    assert_refused(
        "truncated",
        &out,
        &["cut.pth:4: malformed XML: the file ends inside <path_points> (opened at line 1)"],
    );
    let out = check(
        d,
        &[("whole.pth", PTH), ("w.toml", &scene("whole.pth", extra))],
        "w.toml",
        &[],
    );
    assert!(out.status.success(), "{}", stderr(&out));
}

#[test]
fn absurd_magnitudes_are_refused_in_short_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let huge = "x,y,radius\n0,13,0.8\n0,1.3e300,0.8\n0,3,0.8\n";
    let out = check(
        d,
        &[("huge.csv", huge), ("s.toml", &scene("huge.csv", ""))],
        "s.toml",
        &[],
    );
    assert_refused(
        "huge y",
        &out,
        &["huge.csv:3: point 1 at (0, 1.3e300, 0) cm: coordinates must lie within ±1000000 cm"],
    );
    let big_r = "x,y,radius\n0,13,0.8\n0,8,1e300\n0,3,0.8\n";
    let out = check(
        d,
        &[("r.csv", big_r), ("r.toml", &scene("r.csv", ""))],
        "r.toml",
        &[],
    );
    assert_refused("huge r", &out, &["r.csv:3", "radius 1e300 cm at point 1"]);
    std::fs::write(d.join("good.csv"), CSV).unwrap();
    std::fs::write(d.join("g.toml"), scene("good.csv", "")).unwrap();
    for (set, wanted) in [
        (
            "vessel.extend_ends=1e300",
            "vessel.extend_ends = 1e300: must be finite, ≥ 0 and ≤ 1000000 (cm)",
        ),
        ("vessel.radius_scale=1e300", "vessel.radius_scale = 1e300"),
        (
            "vessel.placement.scale=1e300",
            "vessel.placement.scale = 1e300",
        ),
    ] {
        let out = check(d, &[], "g.toml", &[set]);
        assert_refused(set, &out, &[&format!("--set {set}"), wanted]);
        assert!(stderr(&out).len() < 400, "{}", stderr(&out));
    }
    std::fs::write(d.join("good.pth"), PTH).unwrap();
    std::fs::write(d.join("p.toml"), scene("good.pth", "units = \"mm\"")).unwrap();
    let out = check(d, &[], "p.toml", &["vessel.centerline_radius=1e300"]);
    assert_refused(
        "huge radius",
        &out,
        &["vessel.centerline_radius = 1e300: must be finite, > 0 and ≤ 1000000 cm"],
    );
}

/// A vessel scaled far beyond the domain is refused at once: its walls, thousands of domains
/// long, took minutes and gigabytes to resample and check for crossings before.
#[test]
fn a_centerline_placed_outside_the_domain_is_refused_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("good.csv"), CSV).unwrap();
    std::fs::write(d.join("g.toml"), scene("good.csv", "")).unwrap();
    let start = std::time::Instant::now();
    let out = check(d, &[], "g.toml", &["vessel.placement.scale=1000"]);
    assert!(start.elapsed().as_secs() < 10, "{:?}", start.elapsed());
    assert_refused(
        "scale 1000",
        &out,
        &["good.csv:2: point 0 lies at (0, 13000) cm after units and placement, far outside the domain [-2, 2] × [0, 16] cm"],
    );
}
