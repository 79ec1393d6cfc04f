//! Centerline import: each reader on a fixture in its tool's conventions (committed
//! hand-written files; with `IBVESSEL_PYTHON` pointing at a Python with `vtk`, also files
//! written by VTK's own writers), and the wall builder's exactness and checks.

use ibvessel::vessel::centerline::{
    build_walls, ib2d, load, prepare, read, BuildOptions, Format, LoadOptions, Placement,
    PlanarCenterline, Units,
};
use ibvessel::vessel::{build_walls as builtin_walls, SegmentKind, VesselLayout, VesselSpec};
use std::path::{Path, PathBuf};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/centerlines")
        .join(name)
}

const MM: LoadOptions = LoadOptions {
    units: Some(Units::Mm),
    radius: None,
    radius_table: None,
};

/// The fixtures' arc in cm: x = 0.3 sin(π(13 − y)/10), y = 13 … 3 in steps of 2, z = 0.5.
fn check_arc(c: &PlanarCenterline) {
    assert_eq!(c.points.len(), 6, "{}", c.source);
    for (k, p) in c.points.iter().enumerate() {
        let y = 13.0 - 2.0 * k as f64;
        let x = 0.3 * (std::f64::consts::PI * (13.0 - y) / 10.0).sin();
        assert!(
            (p[0] - x).abs() < 1e-6 && (p[1] - y).abs() < 1e-6,
            "{} {k}: {p:?}",
            c.source
        );
        assert!(
            (c.radius[k] - (0.925 - 0.029 * k as f64)).abs() < 1e-6,
            "{}",
            c.source
        );
    }
    assert!(c.warnings.is_empty(), "{:?}", c.warnings);
}

#[test]
fn every_reader_reads_its_tools_fixture() {
    for name in [
        "vmtk_centerline.vtp",
        "slicer_centerline.vtk",
        "vmtk_centerline.dat",
    ] {
        let c = load(fixture(name), &MM).unwrap_or_else(|e| panic!("{name}: {e}"));
        check_arc(&c);
    }
    let raw = read(fixture("vmtk_centerline.vtp")).unwrap();
    assert_eq!(raw.format, Format::Vtk);
    assert!(raw.columns.iter().any(|c| c.name == "Abscissas"));
    // SimVascular paths carry no radius: the scene gives it.
    let pth = fixture("simvascular.pth");
    let e = load(&pth, &LoadOptions::default()).unwrap_err().to_string();
    assert!(e.contains("simvascular.pth") && e.contains("radius"), "{e}");
    let table = LoadOptions {
        radius_table: Some(vec![[0.0, 0.925], [1.0, 0.78]]),
        ..LoadOptions::default()
    };
    let c = load(&pth, &table).unwrap();
    assert_eq!(c.lines[0], 13, "the first path_point's pos line");
    assert!((c.radius[0] - 0.925).abs() < 1e-12 && (c.radius[5] - 0.78).abs() < 1e-12);
    // CSV with bare headers and per-point columns; the units come from the scene.
    let c = load(fixture("with_columns.csv"), &MM).unwrap();
    check_arc(&c);
    let names: Vec<&str> = c.columns.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["stiffness", "damping"]);
    assert_eq!(c.columns[1].values[5], 15.0);
}

#[test]
fn vtk_written_fixtures_load_when_python_vtk_is_available() {
    let Ok(python) = std::env::var("IBVESSEL_PYTHON") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = std::process::Command::new(python)
        .arg(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tools/write_centerline_fixtures.py"
        ))
        .arg(dir.path())
        .output()
        .expect("run the fixture writer");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for name in ["vmtk_ascii.vtp", "vmtk_base64.vtp", "slicer.vtk"] {
        let c = load(dir.path().join(name), &MM).unwrap_or_else(|e| panic!("{name}: {e}"));
        check_arc(&c);
    }
    // VTK's default (raw appended, zlib) and raw appended data: clear errors.
    let e = load(dir.path().join("vmtk_zlib.vtp"), &MM)
        .unwrap_err()
        .to_string();
    assert!(e.contains("compressed"), "{e}");
    let e = load(dir.path().join("vmtk_raw.vtp"), &MM)
        .unwrap_err()
        .to_string();
    assert!(e.contains("raw"), "{e}");
}

#[test]
fn ib2d_structures_read_and_round_trip() {
    let s = ib2d::read_structure(fixture("ib2d/wall.vertex")).unwrap();
    assert_eq!(s.vertices.len(), 4);
    assert_eq!(s.springs[2], (2, 3, 1000.0, 0.5));
    assert_eq!(s.beams[1], (1, 2, 3, 50.0, 0.25));
    assert_eq!(s.targets, vec![(0, 1e5), (3, 1e5)]);
    let dir = tempfile::tempdir().unwrap();
    ib2d::write_structure(&s, dir.path(), "copy").unwrap();
    assert_eq!(
        ib2d::read_structure(dir.path().join("copy.vertex")).unwrap(),
        s
    );
    std::fs::write(dir.path().join("bad.vertex"), "2\n0 0\n1 x\n").unwrap();
    let e = ib2d::read_structure(dir.path().join("bad.vertex"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("bad.vertex:3") && e.contains("`x`"), "{e}");
    std::fs::write(dir.path().join("bad.spring"), "1\n1 3 1 1\n").unwrap();
    std::fs::write(dir.path().join("bad.vertex"), "2\n0 0\n1 1\n").unwrap();
    let e = ib2d::read_structure(dir.path().join("bad.vertex"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("bad.spring:2") && e.contains("index 3"), "{e}");
}

fn planar(points: Vec<[f64; 2]>, radius: Vec<f64>) -> PlanarCenterline {
    PlanarCenterline {
        lines: (0..points.len()).map(|k| k + 2).collect(),
        points,
        radius,
        columns: Vec::new(),
        source: "c.csv".into(),
        warnings: Vec::new(),
    }
}

fn open_options(h: f64) -> BuildOptions {
    BuildOptions {
        ds: h / 2.0,
        h,
        domain: [[-2.0, 2.0], [0.0, 16.0]],
        layout: VesselLayout::Open,
        placement: Placement::default(),
        radius_scale: 1.0,
        extend_ends: 0.0,
        reach_cells: 2.0,
        bridge_length: 1.0,
    }
}

#[test]
fn a_straight_centerline_reproduces_the_builtin_open_vessel() {
    let h = 4.0 / 64.0;
    let spec = VesselSpec {
        layout: VesselLayout::Open,
        ..VesselSpec::default()
    };
    let builtin = builtin_walls(&spec, h / 2.0).unwrap();
    let c = planar(vec![[0.0, 13.0], [0.0, 3.0]], vec![0.925, 0.78]);
    let ours = build_walls(&c, &open_options(h)).unwrap();
    for (a, b) in [(&builtin.left, &ours.left), (&builtin.right, &ours.right)] {
        assert_eq!(a.segments, b.segments);
        assert_eq!(a.len(), b.len());
        let worst = a
            .points
            .iter()
            .zip(&b.points)
            .map(|(p, q)| (p[0] - q[0]).abs().max((p[1] - q[1]).abs()))
            .fold(0.0, f64::max);
        assert!(worst < 1e-12, "{worst:e}");
    }
    assert_eq!(ours.ends[0].side.name(), "north");
    assert_eq!(ours.ends[1].side.name(), "south");
}

/// Largest |distance from the centre − (R ± r)| over the artery walls of a quarter circle of
/// radius R from n + 1 points: it leaves the south side and meets the west side squarely.
fn arc_wall_error(n: usize) -> f64 {
    let (big_r, r) = (3.0, 0.5);
    let points: Vec<[f64; 2]> = (0..=n)
        .map(|k| {
            let a = std::f64::consts::FRAC_PI_2 * k as f64 / n as f64;
            [big_r * a.cos(), big_r * a.sin() - 1.0]
        })
        .collect();
    let c = planar(points, vec![r; n + 1]);
    let o = BuildOptions {
        domain: [[-1.0, 4.0], [-2.0, 3.0]],
        ..open_options(1.0 / 32.0)
    };
    let walls = build_walls(&c, &o).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(walls.ends[0].side.name(), "south");
    assert_eq!(walls.ends[1].side.name(), "west");
    let mut worst = 0.0f64;
    for (w, target) in [(&walls.left, big_r + r), (&walls.right, big_r - r)] {
        for range in w.ranges_of(SegmentKind::Artery) {
            for p in &w.points[range] {
                worst = worst.max((p[0].hypot(p[1] + 1.0) - target).abs());
            }
        }
    }
    worst
}

#[test]
fn walls_of_a_circular_arc_lie_at_the_offset_radius_and_converge() {
    let (e1, e2, e3) = (arc_wall_error(6), arc_wall_error(12), arc_wall_error(24));
    let (o1, o2) = ((e1 / e2).log2(), (e2 / e3).log2());
    assert!(e3 < 1e-5, "{e1:e} {e2:e} {e3:e}");
    assert!(
        o1 > 3.5 && o2 > 3.5,
        "orders {o1} {o2} ({e1:e} {e2:e} {e3:e})"
    );
}

fn build_err(points: Vec<[f64; 2]>, radius: Vec<f64>, o: &BuildOptions) -> String {
    build_walls(&planar(points, radius), o)
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_centerlines_are_clear_errors() {
    let o = open_options(4.0 / 64.0);
    let e = build_err(vec![[0.0, 13.0]], vec![0.9], &o);
    assert!(e.contains("c.csv") && e.contains("at least 2"), "{e}");
    let e = build_err(
        vec![[0.0, 13.0], [0.0, 8.0], [0.0, 8.0], [0.0, 3.0]],
        vec![0.9; 4],
        &o,
    );
    assert!(e.contains("c.csv:4") && e.contains("repeats"), "{e}");
    let e = build_err(vec![[0.0, 13.0], [0.0, 3.0]], vec![0.9, -1.0], &o);
    assert!(e.contains("c.csv:3") && e.contains("radius"), "{e}");
    let e = build_err(vec![[0.0, 13.0], [0.0, 3.0]], vec![0.9, f64::NAN], &o);
    assert!(e.contains("c.csv:3") && e.contains("finite"), "{e}");
    // A bend tighter than the radius folds the inner wall.
    let e = build_err(
        vec![[0.0, 13.0], [0.0, 9.0], [1.0, 8.0], [0.0, 7.0], [0.0, 3.0]],
        vec![0.9; 5],
        &o,
    );
    assert!(e.contains("fold") && e.contains("c.csv:"), "{e}");
    // Under 2h the lumen is unresolved; under 4h a warning.
    let e = build_err(vec![[0.0, 13.0], [0.0, 3.0]], vec![0.1; 2], &o);
    assert!(e.contains("cells") && e.contains("< 2"), "{e}");
    let ok = build_walls(&planar(vec![[0.0, 13.0], [0.0, 3.0]], vec![0.2; 2]), &o).unwrap();
    assert!(
        ok.warnings.iter().any(|w| w.contains("< 4")),
        "{:?}",
        ok.warnings
    );
    // A wall within the kernel's reach of the east side.
    let e = build_err(vec![[1.8, 13.0], [1.8, 3.0]], vec![0.5; 2], &o);
    assert!(e.contains("east") && e.contains("reach"), "{e}");
    // An oblique end does not meet its side squarely.
    let e = build_err(vec![[0.0, 13.0], [0.5, 3.0]], vec![0.5; 2], &o);
    assert!(e.contains("squarely"), "{e}");
    // An end outside the domain.
    let e = build_err(vec![[0.0, 17.0], [0.0, 3.0]], vec![0.5; 2], &o);
    assert!(e.contains("outside"), "{e}");
    // A centerline that loops back across itself: its walls cross far from any fold.
    let fine = open_options(1.0 / 32.0);
    // The nodal cubic (u³ − u, 9 − u²) passes (0, 8) at u = −1 and u = 1.
    let pretzel: Vec<[f64; 2]> = (0..=28)
        .map(|k| {
            let u = -1.4 + 0.1 * k as f64;
            [u * u * u - u, 9.0 - u * u]
        })
        .collect();
    let e = build_err(pretzel, vec![0.15; 29], &fine);
    assert!(e.contains("cross"), "{e}");
    // The periodic box needs ends lined up through the wrap.
    let p = BuildOptions {
        layout: VesselLayout::PeriodicBox,
        ..o.clone()
    };
    let e = build_err(vec![[0.0, 13.0], [0.0, 3.0]], vec![0.5, 0.6], &p);
    assert!(e.contains("open") && e.contains("wrap"), "{e}");
    let ok = build_walls(&planar(vec![[0.0, 13.0], [0.0, 3.0]], vec![0.5; 2]), &p).unwrap();
    assert_eq!(ok.left.closed_periodic_y, Some(16.0));
}

#[test]
fn three_d_files_are_projected_with_a_warning_and_units_convert() {
    let c = read(fixture("vmtk_centerline.dat")).unwrap();
    let mut tilted = c.clone();
    for (k, p) in tilted.points.iter_mut().enumerate() {
        p[2] += 0.5 * p[0] + 0.01 * (k as f64).sin();
    }
    let flat = prepare(tilted, &MM).unwrap();
    assert_eq!(flat.warnings.len(), 1);
    assert!(
        flat.warnings[0].contains("best-fit plane") && flat.warnings[0].contains("% of the radius")
    );
    let m = prepare(
        c,
        &LoadOptions {
            units: Some(Units::M),
            ..LoadOptions::default()
        },
    )
    .unwrap();
    assert!((m.points[0][1] - 13000.0).abs() < 1e-9);
    let e = load(fixture("missing.csv"), &MM).unwrap_err().to_string();
    assert!(
        e.contains("missing.csv") && e.contains("cannot read"),
        "{e}"
    );
}

#[test]
fn csv_errors_name_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let run = |text: &str| {
        let p = dir.path().join("c.csv");
        std::fs::write(&p, text).unwrap();
        load(&p, &LoadOptions::default()).unwrap_err().to_string()
    };
    let e = run("# hi, there\nx_cm,y_cm\n0,0\n0,1\n");
    assert!(e.contains("c.csv:2") && e.contains("radius"), "{e}");
    let e = run("x_cm,y_cm,radius_cm\n0,0,0.8\n0,1,abc\n");
    assert!(
        e.contains("c.csv:3") && e.contains("radius_cm") && e.contains("abc"),
        "{e}"
    );
    let e = run("x_cm,y_cm,radius_cm\n0,0,0.8\n0,1\n");
    assert!(e.contains("c.csv:3") && e.contains("columns"), "{e}");
    let e = run("x_cm,y_mm,radius_cm\n0,0,0.8\n0,1,1\n");
    assert!(e.contains("c.csv:1") && e.contains("y_mm"), "{e}");
    let e = run("x_cm,y_cm,radius_cm\n0,0,0.8\n");
    assert!(e.contains("at least 2"), "{e}");
    let p = dir.path().join("c.csv");
    std::fs::write(&p, "x_cm,y_cm,radius_cm\n0,0,0.8\n0,1,1\n").unwrap();
    let e = load(&p, &MM).unwrap_err().to_string();
    assert!(e.contains("units"), "{e}");
}

mod property {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        /// Random point sets give walls or an error, never a panic.
        #[test]
        fn random_centerlines_never_panic(
            pts in prop::collection::vec((-3.0f64..3.0, -1.0f64..17.0, -0.5f64..1.5), 0..12),
            layout in prop::bool::ANY,
        ) {
            let c = planar(
                pts.iter().map(|p| [p.0, p.1]).collect(),
                pts.iter().map(|p| p.2).collect(),
            );
            let o = BuildOptions {
                layout: if layout { VesselLayout::Open } else { VesselLayout::PeriodicBox },
                ..open_options(0.125)
            };
            let _ = build_walls(&c, &o);
        }
    }
}

fn ibvessel(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_ibvessel"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("run ibvessel")
}

#[test]
fn geometry_command_builds_reports_and_exports() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("g");
    let out = ibvessel(&[
        "geometry",
        "geometry/s_bend.csv",
        "--scene",
        "cases/centerline_s_bend.toml",
        "--out",
        out_dir.to_str().unwrap(),
        "--export",
        "ib2d",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("meets the north side") && text.contains("meets the south side"),
        "{text}"
    );
    assert!(
        text.contains("wall to wall") && text.contains("cells"),
        "{text}"
    );
    for f in [
        "walls.vtp",
        "centerline.vtp",
        "vessel.vertex",
        "vessel.spring",
        "vessel.beam",
        "vessel.target",
    ] {
        assert!(out_dir.join(f).is_file(), "{f}");
    }
    let s = ib2d::read_structure(out_dir.join("vessel.vertex")).unwrap();
    assert_eq!(s.targets.len(), s.vertices.len());
    // Bad input exits 2 naming the file; nothing written.
    let bad_dir = dir.path().join("bad");
    let out = ibvessel(&[
        "geometry",
        "tests/fixtures/centerlines/folding.csv",
        "--out",
        bad_dir.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("folding.csv") && err.contains("fold"), "{err}");
    assert!(!bad_dir.exists());
}

#[test]
fn a_centerline_scene_builds_its_walls_from_the_file() {
    let loaded = ibvessel::scene::load_scene(
        Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/cases/centerline_s_bend.toml"
        )),
        &[],
    )
    .unwrap();
    let spec = loaded.scene.vessel.clone().unwrap();
    assert!(spec.centerline.as_deref().unwrap().ends_with("s_bend.csv"));
    let v = ibvessel::vessel::Vessel::build(&spec, &Default::default(), 4.0 / 64.0).unwrap();
    let kinds: Vec<SegmentKind> = v.walls.left.segments.iter().map(|(k, _)| *k).collect();
    assert_eq!(
        kinds,
        [
            SegmentKind::Anchor,
            SegmentKind::Artery,
            SegmentKind::Anchor
        ]
    );
    // The S-bend's inlet is centred at x = −0.3 on the north side, its outlet at +0.3 on south.
    // (Within the spline's end-tangent error, O(Δ³) for the 0.25 cm point spacing.)
    let first = v.walls.left.points[0];
    assert!(
        (first[0] - (-0.3 - 0.4)).abs() < 1e-4 && (first[1] - (12.0 - 1.0 / 64.0)).abs() < 1e-4,
        "{first:?}"
    );
    let e = ibvessel::scene::load_scene(
        Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/cases/bad/centerline_folds.toml"
        )),
        &[],
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("vessel.centerline") && e.contains("folding.csv:") && e.contains("fold"),
        "{e}"
    );
}
