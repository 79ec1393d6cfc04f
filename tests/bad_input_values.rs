//! Values in range (issue 17, second round): spacings and iteration counts that would hang or
//! exhaust memory, NaN and out-of-range numbers, degenerate curves, over-long arrays, waveform
//! units, exact solutions that do not fit the scene and keys that do not apply. Each must be
//! refused by `check` with exit 2, naming the key, in well under a second.

mod common;
use common::*;

use std::time::{Duration, Instant};

/// A 32×32 periodic box with a ring (the adversarial tester's `struct.toml`).
const RING: &str = r#"name = "ring_box"
[domain]
x = [0.0, 1.0]
y = [0.0, 1.0]
cells = [32, 32]
[fluid]
density = 1.0
viscosity = 0.1
[time]
dt = 1e-4
end = 0.002
[body_force]
value = [10.0, 0.0]
[[structures]]
name = "ring"
shape = { kind = "circle", center = [0.5, 0.5], radius = 0.2 }
stiffness = 1e3
tension = 10.0
bending = 0.01
"#;

/// The ring scene written to a temporary folder (kept alive by the returned guard).
fn ring_scene() -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("ring.toml");
    std::fs::write(&file, RING).unwrap();
    let file = path(&file).to_string();
    (dir, file)
}

/// `check SCENE --set …` exits 2, naming `names` first and saying `problem` — and does not
/// hang (the bound catches a refusal that comes only after building or allocating without
/// limit; it is not a measurement: a loaded CI machine took 2.1 s for a 0.3 s check).
fn refused(scene: &str, sets: &[&str], names: &str, problem: &str) {
    let mut args = vec!["check", scene];
    for s in sets {
        args.extend(["--set", s]);
    }
    let start = Instant::now();
    let out = ibvessel(&args);
    let err = stderr(&out);
    assert!(
        start.elapsed() < Duration::from_secs(30),
        "{args:?} took {:?}",
        start.elapsed()
    );
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(
        err.starts_with(&format!("error: {names}")),
        "{args:?}: wanted the error to name {names:?} first, got {err}"
    );
    assert!(
        err.contains(problem),
        "{args:?}: wanted {problem:?} in {err}"
    );
    assert!(!err.contains("panicked"), "{args:?}: {err}");
}

/// `check SCENE --set …` succeeds; its stdout and stderr.
fn accepted(scene: &str, sets: &[&str]) -> (String, String) {
    let mut args = vec!["check", scene];
    for s in sets {
        args.extend(["--set", s]);
    }
    let out = ibvessel(&args);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr(&out));
    (stdout(&out), stderr(&out))
}

#[test]
fn a_tiny_wall_spacing_is_refused_before_anything_is_built() {
    let (_dir, ring) = ring_scene();
    refused(
        &ring,
        &["structures.0.ds=1e-9"],
        "--set structures.0.ds=1e-9",
        "structures.0.ds = 1e-9 cm is below h/100",
    );
    for scene in ["cases/normal_quick.toml", "cases/centerline_s_bend.toml"] {
        for ds in ["1e-7", "1e-6"] {
            let set = format!("vessel.ds={ds}");
            refused(scene, &[&set], &format!("--set {set}"), "is below h/100");
        }
    }
    // A huge curve at the default spacing: too many points.
    refused(
        &ring,
        &["structures.0.shape.radius=1e10"],
        &ring,
        "points on a curve 6.283185307179586e10 cm long: expected at most 1e7",
    );
    // h/50 is fine (a resolution study may want it).
    accepted(&ring, &["structures.0.ds=6.25e-4", "time.dt=1e-8"]);
}

#[test]
fn wall_points_count_in_the_memory_estimate() {
    let (_dir, ring) = ring_scene();
    // 4000 points at ds = h/100: 10 MB of points beside the 32×32 grid's 0.5 MB.
    let (out, _) = accepted(&ring, &["structures.0.ds=3.125e-4", "time.dt=1e-9"]);
    let line = out.lines().find(|l| l.starts_with("resources:")).unwrap();
    assert!(line.contains("memory ≈ 0.01 GB"), "{line}");
}

#[test]
fn iteration_counts_have_upper_bounds() {
    let channel = "cases/flows/channel.toml";
    refused(
        channel,
        &["solver.pre_sweeps=1000000000"],
        "--set solver.pre_sweeps=1000000000",
        "expected at most 20 sweeps",
    );
    refused(
        channel,
        &["solver.post_sweeps=21"],
        "--set solver.post_sweeps=21",
        "expected at most 20 sweeps",
    );
    refused(
        channel,
        &["solver.max_cycles=1001"],
        "--set solver.max_cycles=1001",
        "expected 1 to 1000 cycles",
    );
    accepted(channel, &["solver.max_cycles=1000", "solver.pre_sweeps=20"]);
    let open = "cases/open_windkessel.toml";
    let base = ["domain.cells=[32,96]", "inlet.profile=womersley"];
    refused(
        open,
        &[base[0], base[1], "inlet.harmonics=10000000"],
        // Found by the model, located like any other key: at the --set that gave it.
        "--set inlet.harmonics=10000000",
        "inlet.harmonics = 10000000: more than the 100 harmonics the 200 samples of cases/data/aorta_velocity.csv resolve",
    );
    accepted(open, &[base[0], base[1], "inlet.harmonics=100"]);
}

#[test]
fn nan_and_out_of_range_values_are_refused() {
    let normal = "cases/normal_quick.toml";
    for v in ["nan", "inf", "1e9"] {
        let set = format!("wall.initial_pressure={v}");
        refused(
            normal,
            &[&set],
            &format!("--set {set}"),
            "wall.initial_pressure = ",
        );
    }
    for v in ["nan", "-1", "1e300"] {
        let set = format!("wall.preload_taper={v}");
        refused(
            normal,
            &[&set],
            &format!("--set {set}"),
            "expected a length in cm in [0, 16]",
        );
    }
    refused(
        normal,
        &["wall.preload_taper=1e300"],
        "--set wall.preload_taper=1e300",
        "wall.preload_taper = 1e300:",
    );
    refused(
        normal,
        &["fluid.density=5e-324"],
        "--set fluid.density=5e-324",
        "fluid.density = 5e-324: expected a value in [1e-6, 1e3] g/cm³",
    );
    refused(
        normal,
        &["regions.probe_ex_x=[1.0,nan]"],
        "--set regions.probe_ex_x=[1.0,nan]",
        "regions.probe_ex_x = NaN: must be finite",
    );
    let driven = "cases/womersley_driven.toml";
    for (desired, problem) in [
        (
            "amplitude=nan,frequency=1",
            "driving.desired.amplitude = NaN",
        ),
        ("amplitude=1,frequency=-1", "driving.desired.frequency = -1"),
        ("amplitude=1,frequency=0", "driving.desired.frequency = 0"),
    ] {
        let set = format!("driving.desired={{kind=\"womersley\",{desired}}}");
        refused(driven, &[&set], &format!("--set {set}"), problem);
    }
    let (_dir, ring) = ring_scene();
    refused(
        &ring,
        &["structures.0.shape.center=[0.5,nan]"],
        "--set structures.0.shape.center=[0.5,nan]",
        "structures.0.shape.center.1 = NaN",
    );
}

#[test]
fn degenerate_curves_are_refused() {
    let (_dir, ring) = ring_scene();
    refused(
        &ring,
        &["structures.0.shape.radius=1e-300"],
        &ring,
        "structures.0.shape: the curve is 2e-300 cm across, smaller than one grid cell",
    );
    let set = r#"structures.0.shape={kind="polyline",points=[[0.5,0.5],[0.5,0.5]]}"#;
    refused(
        &ring,
        &[set],
        &format!("--set {set}"),
        "structures.0.shape: the curve has length 0 cm",
    );
    let set = r#"structures.0.reference={kind="polyline",points=[[0.3,0.5],[0.7,0.5]]}"#;
    refused(
        &ring,
        &[set],
        &format!("--set {set}"),
        "structures.0.reference is open but structures.0.shape is closed",
    );
    // A reference of another kind, closed like the shape, is resampled and accepted.
    accepted(
        &ring,
        &[r#"structures.0.reference={kind="ellipse",center=[0.5,0.5],a=0.25,b=0.15}"#],
    );
}

#[test]
fn fixed_length_arrays_refuse_extra_elements() {
    let found3 = "expected an array of length 2, found 3 elements";
    for (scene, set, key) in [
        (
            "cases/flows/channel.toml",
            "domain.cells=[32,128,4]",
            "domain.cells",
        ),
        (
            "cases/flows/channel.toml",
            "domain.x=[-0.5,0.5,9]",
            "domain.x",
        ),
        (
            "cases/womersley_bodyforce.toml",
            "body_force.value=[0.0,1.0,5.0]",
            "body_force.value",
        ),
        (
            "cases/normal_quick.toml",
            "regions.probe_ex_x=[1.0,1.5,7]",
            "regions.probe_ex_x",
        ),
        (
            "cases/centerline_s_bend.toml",
            "vessel.placement.translate=[0,0,5]",
            "vessel.placement.translate",
        ),
        (
            "cases/centerline_s_bend.toml",
            "vessel.centerline_radius_table=[[0,0.4,9],[1,0.4]]",
            "vessel.centerline_radius_table.0",
        ),
    ] {
        refused(
            scene,
            &[set],
            &format!("--set {set}"),
            &format!("{key}: {found3}"),
        );
    }
    // In the file: the line is named; a text element after the pair is still an extra one.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("arr3.toml");
    let channel = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/flows/channel.toml");
    let text = std::fs::read_to_string(channel)
        .unwrap()
        .replace("x = [-0.5, 0.5]", "x = [-0.5, 0.5, \"junk\"]");
    assert!(text.contains("\"junk\""));
    std::fs::write(&file, text).unwrap();
    let file = path(&file);
    refused(file, &[], file, &format!("domain.x: {found3}"));
}

#[test]
fn waveform_units_are_converted_or_refused() {
    let dir = tempfile::tempdir().unwrap();
    let csv = |name: &str, text: &str| {
        let f = dir.path().join(name);
        std::fs::write(&f, text).unwrap();
        path(&f).to_string()
    };
    let normal = "cases/normal_quick.toml";
    let ms = csv("ms.csv", "t_ms,velocity_cm_s\n0,1\n250,1\n500,2\n750,1\n");
    let (out, _) = accepted(normal, &[&format!("driving.inlet_waveform={ms}")]);
    assert!(!out.contains("warning: "), "a 1 s period in ms: {out}");
    for (name, header, problem) in [
        (
            "p.csv",
            "pressure_mmhg",
            "column 2 (`pressure_mmhg`): a pressure unit (mmhg) where a velocity waveform is expected",
        ),
        (
            "f.csv",
            "velocity_furlong_s",
            "column 2 (`velocity_furlong_s`): no known velocity unit: expected the header to end in one of _cm_s, _mm_s, _m_s",
        ),
    ] {
        let f = csv(name, &format!("t_s,{header}\n0,1\n0.25,1\n0.5,2\n0.75,1\n"));
        let set = format!("driving.inlet_waveform={f}");
        let names = format!("--set {set}");
        refused(normal, &[&set], &names, &format!("{f}:1: {problem}"));
    }
    let v = csv("v.csv", "t_s,velocity_mm_s\n0,1\n0.25,1\n0.5,2\n0.75,1\n");
    let set = format!("feedback.pressure_waveform={v}");
    refused(
        normal,
        &[&set],
        &format!("--set {set}"),
        "a velocity unit (mm_s) where a pressure waveform is expected",
    );
    let min = csv(
        "min.csv",
        "t_min,velocity_cm_s\n0,1\n0.25,1\n0.5,2\n0.75,1\n",
    );
    let set = format!("driving.inlet_waveform={min}");
    refused(
        normal,
        &[&set],
        &format!("--set {set}"),
        "column 1 (`t_min`): unknown time unit",
    );
    // A 2 s waveform beside time.period = 1 s: run, with a warning.
    let long = csv("long.csv", "t_s,velocity_cm_s\n0,1\n0.5,1\n1,2\n1.5,1\n");
    let (out, _) = accepted(normal, &[&format!("driving.inlet_waveform={long}")]);
    assert!(
        out.contains("the waveform's period is 2 s, time.period is 1 s"),
        "{out}"
    );
}

#[test]
fn exact_solutions_must_fit_the_scene() {
    let tg = "cases/flows/taylor_green.toml";
    for waves in ["0.5", "1.5"] {
        let set = format!("exact.waves={waves}");
        refused(
            tg,
            &[&set],
            &format!("--set {set}"),
            "expected a whole number ≥ 1",
        );
    }
    refused(
        tg,
        &["exact.waves=1000"],
        "--set exact.waves=1000",
        "cells per wavelength",
    );
    accepted(tg, &["exact.waves=2"]);
    let channel = "cases/flows/womersley_channel.toml";
    refused(
        channel,
        &["exact.radius=0.5"],
        "--set exact.radius=0.5",
        "exact.radius = 0.5 cm: the channel's walls (the west and east walls) are at 0.925",
    );
    refused(
        "cases/womersley_driven.toml",
        &["exact.radius=0.8"],
        "--set exact.radius=0.8",
        "(vessel.r_up, vessel.r_dw)",
    );
}

#[test]
fn keys_that_do_not_apply_are_refused() {
    let bend = "cases/centerline_s_bend.toml";
    for set in [
        "vessel.shape=\"aneurysm_symmetric\"",
        "vessel.height=0.2",
        "vessel.r_up=0.5",
    ] {
        let key = set.split('=').next().unwrap();
        refused(
            bend,
            &[set],
            &format!("--set {set}"),
            &format!("{key} does not apply to a centerline vessel"),
        );
    }
    refused(
        "cases/normal_quick.toml",
        &["vessel.radius_scale=2"],
        "--set vessel.radius_scale=2",
        "vessel.radius_scale applies only to a centerline vessel",
    );
}

#[test]
fn a_centerline_column_that_misses_a_coefficient_name_is_warned_about() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("geometry/s_bend.csv")).unwrap();
    let mut lines = Vec::new();
    for line in text.lines() {
        lines.push(match line {
            l if l.starts_with('#') || l.trim().is_empty() => l.to_string(),
            l if l.starts_with("x_cm") => format!("{l},Stiffnes"),
            l => format!("{l},7e5"),
        });
    }
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bend.csv");
    std::fs::write(&file, lines.join("\n") + "\n").unwrap();
    let set = format!("vessel.centerline={}", path(&file));
    let (out, _) = accepted("cases/centerline_s_bend.toml", &[&set]);
    assert!(
        out.contains("column `Stiffnes` is not a coefficient column and is ignored: did you mean `stiffness`?"),
        "{out}"
    );
}

#[test]
fn a_huge_ratio_to_the_time_step_limit_is_printed_short() {
    let set = "wall.stiffness=1e300";
    let out = ibvessel(&["check", "cases/normal_quick.toml", "--set", set]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("is 8.45e145× the binding limit"), "{err}");
    assert!(err.len() < 600, "{err}");
}

#[test]
fn a_vanishing_exact_solution_is_warned_about() {
    let tg = "cases/flows/taylor_green.toml";
    let (out, _) = accepted(
        tg,
        &["fluid.viscosity=100", "time.dt=1e-6", "time.end=0.05"],
    );
    assert!(
        out.contains("warning: exact: the Taylor–Green vortex decays to"),
        "{out}"
    );
    let (out, _) = accepted(tg, &[]);
    assert!(!out.contains("warning: exact"), "{out}");
}

/// Pressures and waveform factors that are finite but absurd (1e300) passed `check` and
/// overflowed at step 1 (second adversarial round); a Windkessel whose R_d·C is 1e303 s wrote
/// NaN into series.csv at t = 0; a gap of 1e300 cells wrapped into open faces in the lumen.
#[test]
fn absurd_pressures_time_constants_and_gaps_are_refused() {
    let open = ["domain.cells=[32,96]", "time.dt=1e-4"];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        open.iter().chain(extra).copied().collect()
    };
    let channel = "cases/flows/channel.toml";
    let set = "boundary.south.pressure=1e300";
    refused(channel, &[set], &format!("--set {set}"), "|x| ≤ 1333220");
    let set = "outlets.0.pressure_scale=1e300";
    let sets = with(&[set]);
    refused(
        "cases/open_pressure.toml",
        &sets,
        &format!("--set {set}"),
        "|x| ≤ 100",
    );
    let set = "feedback.pressure_scale=-1e300";
    refused(
        "cases/normal_quick.toml",
        &[set],
        &format!("--set {set}"),
        "|x| ≤ 100",
    );
    let sets = with(&[
        "outlets.0.fit=false",
        "outlets.0.r_proximal=100",
        "outlets.0.compliance=1e300",
        "outlets.0.r_distal=3000",
    ]);
    let problem = "expected a time constant ≤ 1e6 s";
    refused(
        "cases/open_windkessel.toml",
        &sets,
        "--set outlets.0.compliance",
        problem,
    );
    let sets = with(&["exterior.gap_cells=1e300"]);
    let scene = "cases/open_windkessel.toml";
    refused(
        scene,
        &sets,
        "--set exterior.gap_cells=1e300",
        "leaves no open exterior face",
    );
    // Ordinary values of the same keys still pass.
    accepted(channel, &["boundary.south.pressure=1333"]);
}

/// The frame count behind the disk check: at most one frame per step and the initial one,
/// however small `output.fields_every` (1e-20 wrapped to one frame; 1e-8 counted 3e8).
#[test]
fn the_frame_estimate_is_at_most_one_frame_per_step() {
    for every in ["1e-20", "1e-8"] {
        let sets = [
            format!("output.fields_every={every}"),
            "time.cycles=3".into(),
        ];
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        let (out, _) = accepted("cases/normal_quick.toml", &sets);
        let line = out.lines().find(|l| l.starts_with("resources:")).unwrap();
        let steps = "30001 frames";
        assert!(line.contains(steps), "fields_every = {every}: {line}");
    }
}

/// A preload p₀/c_s that moves the walls out of the domain (35 mmHg on c_s = 70 dyn/cm³:
/// 667 cm in a ±2 cm box) passed `check` and ran to the end (second adversarial round).
#[test]
fn a_preload_that_moves_the_walls_out_of_the_domain_is_refused() {
    let scene = "cases/normal_quick.toml";
    let soft = [
        "wall.stiffness=70",
        "wall.reservoir_stiffness=3.5",
        "time.dt=auto",
    ];
    refused(
        scene,
        &soft,
        scene,
        "wall.initial_pressure: 35 mmHg moves the wall by up to 666.61 cm",
    );
    // The same soft wall without the preload is a valid (slow) scene.
    let mut unloaded = soft.to_vec();
    unloaded.push("wall.initial_pressure=0");
    accepted(scene, &unloaded);
}
