//! The bad-input corpus (issue 17): every scene in `cases/bad/` (some naming the broken waveform
//! files of `cases/bad/waveforms/`) and a set of bad command lines. Each must exit 2 with an
//! error that names the file (or the `--set` / flag) and the problem, never panic, and leave no
//! output folder behind.

mod common;
use common::*;

use std::path::Path;
use std::process::Output;

/// Every fixture in `cases/bad/` and a distinctive part of the message it must produce. The
/// file (or the waveform it names) is the first thing the error names.
const SCENES: &[(&str, &str)] = &[
    // Not a scene at all.
    ("empty", "missing key \"domain\" at the top level"),
    ("only_comments", "missing key \"domain\" at the top level"),
    ("truncated", "invalid TOML: invalid exponent"),
    ("malformed", "invalid TOML: missing comma"),
    (
        "binary",
        "cannot read the scene file: stream did not contain valid UTF-8",
    ),
    (
        "invalid_utf8",
        "cannot read the scene file: stream did not contain valid UTF-8",
    ),
    ("duplicate_key", "invalid TOML: duplicate key"),
    ("duplicate_table", "invalid TOML: duplicate key"),
    ("unknown_key", "unknown key \"viscositty\" in [fluid]"),
    // A name that would make a folder with a line break in it.
    (
        "file_name_newline",
        ":2:1: name = \"a\\nb\": expected a non-empty name without /, \\ or control characters",
    ),
    (
        "unknown_section",
        "unknown key \"turbulence\" at the top level",
    ),
    // Wrong types.
    (
        "wrong_type",
        "fluid.viscosity: expected a number, found a string",
    ),
    (
        "viscosity_bool",
        "fluid.viscosity: expected a number, found a boolean",
    ),
    (
        "domain_string",
        "domain.x: expected an array of length 2, found a string",
    ),
    (
        "cells_too_short",
        "domain.cells: expected an array of length 2, found 1 element",
    ),
    (
        "float_cells",
        "domain.cells.0: expected a non-negative integer",
    ),
    // NaN, infinity, huge and negative numbers.
    ("nan_viscosity", "fluid.viscosity = NaN"),
    ("nan_dt", "time.dt = NaN"),
    ("inf_density", "fluid.density = inf"),
    ("huge_mass", "wall.mass: floating-point number overflowed"),
    (
        "stiff_aligned_curved",
        "ib.stiff_mobility: \"aligned\" leaves the walls' saw-tooth to the explicit force, but \
         curve \"left\" shows it to the kernel",
    ),
    ("huge_dt", "s exceeds the run's length 1 s"),
    ("huge_cells", "expected at most 67108864 cells in all"),
    (
        "negative_cells",
        "domain.cells.0: expected a non-negative integer, found -32",
    ),
    ("negative_dt", "time.dt = -0.002"),
    (
        "dt_word",
        "time.dt: expected a time step in s (e.g. 1e-4) or \"auto\", found \"automatic\"",
    ),
    (
        "negative_safety",
        "time.safety = -0.5: expected a factor in (0, 1]",
    ),
    (
        "dt_over_twice_the_limit",
        "time.dt = 0.015 s is 4.80× the binding limit 3.1250e-3 s",
    ),
    ("negative_end", "time.end = -1"),
    ("negative_viscosity", "fluid.viscosity = -0.04"),
    ("negative_stiffness", "wall.stiffness = -700000"),
    ("negative_mass", "wall.mass = -1.06"),
    ("negative_response_time", "feedback.response_time = -0.01"),
    ("negative_fields_every", "output.fields_every = -0.1"),
    ("zero_series_every", "output.series_every = 0"),
    // The domain and what lies in it.
    ("zero_cells", "domain.cells.0 = 0"),
    ("centerline_folds", "the inner wall would fold"),
    // Centerline files (cases/bad/centerlines/): each error names the file.
    (
        "centerline_empty",
        "centerlines/empty.csv: no header line `x,y,radius`",
    ),
    (
        "centerline_truncated",
        "centerlines/truncated.csv:11: expected 3 columns, found 2",
    ),
    ("centerline_binary", "centerlines/binary.csv: not UTF-8 text"),
    (
        "centerline_nan",
        "centerlines/nan.csv:8 (column y_cm): NaN is not finite",
    ),
    (
        "centerline_one_point",
        "centerlines/one_point.csv: 1 centerline points; need at least 2",
    ),
    (
        "centerline_self_intersecting",
        "centerlines/self_intersecting.csv: the left wall crosses itself",
    ),
    (
        "centerline_outside_domain",
        "centerlines/outside_domain.csv: the first point's end at (2.5000, 11.0000) cm lies outside the domain",
    ),
    ("non_square_cells", "expected square cells"),
    (
        "inverted_domain",
        "domain.x = [0.5, -0.5]: expected [x0, x1] in cm with x1 > x0",
    ),
    ("zero_size_domain", "domain.y = [1, 1]"),
    ("infinite_domain", "domain.y = [0, inf]"),
    (
        "vessel_outside_domain",
        "the vessel is laid out for the domain [-2, 2] × [0, 16] cm",
    ),
    (
        "vessel_domain_too_narrow",
        "the scene's is [-0.25, 0.25] × [0, 16]",
    ),
    ("overlapping_segments", "overlaps boundary.north.segments.0"),
    (
        "fft_with_walls",
        "solver.pressure = \"fft\" needs a fully periodic domain",
    ),
    // Unknown names.
    ("unknown_kernel", "ib.kernel: unknown value \"gaussian9\""),
    (
        "unknown_convection",
        "fluid.convection: unknown value \"quick\"",
    ),
    ("unknown_shape", "vessel.shape: unknown value \"banana\""),
    (
        "unknown_boundary_kind",
        "boundary.west.kind: unknown value \"sponge\"",
    ),
    // The open vessel.
    (
        "open_negative_compliance",
        "outlets.0.compliance = -0.00038",
    ),
    ("open_negative_resistance", "outlets.0.resistance = -3600"),
    ("open_no_outlet", "needs at least one [[outlets]] entry"),
    (
        "open_unknown_key",
        "unknown key \"resistence\" in [outlets.0]",
    ),
    (
        "open_unknown_outlet_kind",
        "outlets.0.kind: unknown value \"lumped\"",
    ),
    (
        "open_windkessel_missing_parameter",
        "needs r_proximal, compliance and r_distal",
    ),
    (
        "open_with_feedback",
        "[driving] belongs to the periodic box",
    ),
    // Waveform files (cases/bad/waveforms/).
    (
        "missing_waveform",
        "driving.inlet_waveform: waveform file waveforms/no_such_waveform.csv not found",
    ),
    (
        "waveform_is_directory",
        "driving.inlet_waveform: cases/bad/waveforms: cannot read: not a regular file",
    ),
    (
        "waveform_one_point",
        "waveforms/one_point.csv: 1 samples; a periodic spline needs at least 4",
    ),
    (
        "waveform_non_monotonic",
        "waveforms/non_monotonic.csv:4: time 0.05 s does not increase",
    ),
    ("waveform_empty", "waveforms/empty.csv: 0 samples"),
    (
        "waveform_binary",
        "waveforms/binary.csv: cannot read: stream did not contain valid UTF-8",
    ),
    (
        "waveform_nan",
        "waveforms/nan_value.csv:3: column 2 (`pressure_mmhg`): value NaN is not finite",
    ),
    (
        "waveform_no_header",
        "waveforms/no_header.csv:1: expected a header line",
    ),
    (
        "waveform_three_columns",
        "waveforms/three_columns.csv:2: expected 2 comma-separated columns, found 3",
    ),
    (
        "waveform_text_value",
        "waveforms/text_value.csv:3: column 2 (`pressure_mmhg`): `high` is not a number",
    ),
];

fn project() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A folder is "left behind" if it exists with anything in it.
fn left_behind(dir: &Path) -> bool {
    dir.exists() && std::fs::read_dir(dir).map_or(true, |mut d| d.next().is_some())
}

/// Exit 2, the error starts with `error: {names}` and contains `problem`, no panic.
fn assert_refused(what: &str, out: &Output, names: &str, problem: &str) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(2), "{what}: {err}");
    assert!(
        err.starts_with(&format!("error: {names}")),
        "{what}: wanted the error to name {names:?} first, got {err}"
    );
    assert!(err.contains(problem), "{what}: wanted {problem:?} in {err}");
    assert!(!err.contains("panicked"), "{what}: {err}");
}

#[test]
fn the_table_lists_every_bad_scene() {
    let mut on_disk: Vec<String> = std::fs::read_dir(project().join("cases/bad"))
        .expect("cases/bad")
        .filter_map(|e| {
            let p = e.expect("entry").path();
            let stem = p.file_stem()?.to_str()?.to_string();
            (p.extension()? == "toml").then_some(stem)
        })
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = SCENES.iter().map(|(n, _)| n.to_string()).collect();
    listed.sort();
    assert_eq!(on_disk, listed, "cases/bad/*.toml and SCENES differ");
    assert!(SCENES.len() >= 40, "{} cases", SCENES.len());
}

#[test]
fn every_bad_scene_is_refused_by_check_and_run() {
    let tmp = tempfile::tempdir().unwrap();
    for (name, problem) in SCENES {
        let file = format!("cases/bad/{name}.toml");
        let out = ibvessel(&["check", &file]);
        assert_refused(&file, &out, &file, problem);

        let out_dir = tmp.path().join(name);
        let out = ibvessel(&["run", &file, "--quiet", "--out", path(&out_dir)]);
        assert_refused(&format!("run {file}"), &out, &file, problem);
        assert!(
            !left_behind(&out_dir),
            "run {file} left {}",
            out_dir.display()
        );
    }
}

/// Runs `run ARGS --quiet --out OUT` in `dir`; `OUT` must not be left behind.
fn run_refused(dir: &Path, args: &[&str], out_dir: &Path, names: &str, problem: &str) {
    let all = [&["run"], args, &["--quiet", "--out", path(out_dir)]].concat();
    let out = ibvessel_in(dir, &all);
    assert_refused(&format!("{all:?}"), &out, names, problem);
    assert!(!left_behind(out_dir), "{all:?} left {}", out_dir.display());
}

#[test]
fn bad_scene_paths_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let out_dir = dir.join("out");
    // A directory as the scene.
    let folder = dir.join("scene_dir.toml");
    std::fs::create_dir(&folder).unwrap();
    let p = path(&folder);
    assert_refused(
        "dir",
        &ibvessel(&["check", p]),
        p,
        "cannot read the scene file",
    );
    run_refused(dir, &[p], &out_dir, p, "cannot read the scene file");
    // A dangling symbolic link.
    let link = dir.join("dangling.toml");
    std::os::unix::fs::symlink(dir.join("nowhere.toml"), &link).unwrap();
    let p = path(&link);
    assert_refused(
        "link",
        &ibvessel(&["check", p]),
        p,
        "cannot read the scene file",
    );
    run_refused(dir, &[p], &out_dir, p, "cannot read the scene file");
    // A missing file.
    let p = path(&dir.join("no_such_scene.toml")).to_string();
    run_refused(dir, &[&p], &out_dir, &p, "cannot read the scene file");
}

#[test]
fn unusable_output_folders_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let scene = project().join("cases/flows/channel.toml");
    let scene = path(&scene);
    // --out names a file: it stays the file it was.
    let file = dir.join("a_file");
    std::fs::write(&file, "keep me").unwrap();
    let out = ibvessel(&["run", scene, "--quiet", "--out", path(&file)]);
    assert_refused(
        "out is a file",
        &out,
        path(&file),
        "cannot create the output folder",
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep me");
    // --out below a file.
    let below = file.join("run");
    let out = ibvessel(&["run", scene, "--quiet", "--out", path(&below)]);
    assert_refused("out below a file", &out, path(&below), "Not a directory");
    // --out in a read-only folder. Root may write there anyway; then there is nothing to test.
    let read_only = dir.join("read_only");
    std::fs::create_dir(&read_only).unwrap();
    let mut perms = std::fs::metadata(&read_only).unwrap().permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut perms, 0o555);
    std::fs::set_permissions(&read_only, perms).unwrap();
    let probe = read_only.join("probe");
    if std::fs::create_dir(&probe).is_ok() {
        eprintln!("running as a user who writes into read-only folders: read-only --out skipped");
        std::fs::remove_dir(&probe).unwrap();
        return;
    }
    let inside = read_only.join("run");
    let out = ibvessel(&["run", scene, "--quiet", "--out", path(&inside)]);
    assert_refused("read-only out", &out, path(&inside), "Permission denied");
    assert!(!inside.exists());
}

#[test]
fn bad_command_lines_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let out_dir = dir.join("out");
    let scene = project().join("cases/default.toml");
    let scene = path(&scene);
    // `--set` syntax and values: (override, message).
    let sets = [
        ("fluid.viscosity", "expected KEY=VALUE"),
        ("=1", "\"\" is not a dotted key path"),
        (
            "fluid..viscosity=1",
            "\"fluid..viscosity\" is not a dotted key path",
        ),
        ("fluid.viscosity=[1,", "invalid value: unclosed array"),
        (
            "fluid.viscosity=",
            "fluid.viscosity: expected a number, found a string",
        ),
        (
            "domain.cells=7",
            "domain.cells: expected an array of length 2, found an integer",
        ),
        (
            "fluid.viscositty=1",
            "unknown key \"viscositty\" in [fluid]",
        ),
        ("time.dt=nan", "time.dt = NaN"),
        ("domain.cells=[0,128]", "domain.cells.0 = 0"),
        // Refused only once the model knows its limits, still located at the override.
        (
            "time.dt=0.01",
            "time.dt = 0.01 s is 24.02× the binding limit 4.1634e-4 s (convective CFL",
        ),
    ];
    for (set, problem) in sets {
        let names = format!("--set {set}");
        let out = ibvessel(&["check", scene, "--set", set]);
        assert_refused(&names, &out, &names, problem);
        run_refused(dir, &[scene, "--set", set], &out_dir, &names, problem);
    }
    // Flags: clap's usage errors name the flag.
    let flags: [(&[&str], &str); 5] = [
        (
            &["check", scene, "--frobnicate"],
            "unexpected argument '--frobnicate'",
        ),
        (
            &["run", scene, "--frobnicate"],
            "unexpected argument '--frobnicate'",
        ),
        (
            &["run", scene, "--threads", "x"],
            "invalid value 'x' for '--threads <N>'",
        ),
        (&["run", scene, "--threads", "0"], "'--threads <N>'"),
        (&["run", scene, "--out"], "'--out <DIR>'"),
    ];
    for (args, problem) in flags {
        let out = ibvessel_in(dir, args);
        assert_refused(&format!("{args:?}"), &out, "", problem);
    }
    assert!(!dir.join("out").exists());
}

/// The resource guard: 4096 × 16384 cells (about 32 GB) is refused by `check` and `run` before
/// anything is allocated, naming the key to change; `--force` lets `check` through.
#[test]
fn a_grid_too_large_for_memory_is_refused_before_allocating() {
    let available_gb = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|m| {
            let line = m
                .lines()
                .find(|l| l.starts_with("MemAvailable:"))?
                .to_string();
            line.split_whitespace().nth(1)?.parse::<f64>().ok()
        })
        .map(|kib| kib * 1024.0 / 1e9);
    let Some(available_gb) = available_gb.filter(|&gb| gb < 31.0) else {
        eprintln!("no MemAvailable below 31 GB here ({available_gb:?}): guard test skipped");
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let scene = "cases/flows/channel.toml";
    let set = ["--set", "domain.cells=[4096,16384]"];
    let problem = "domain.cells = [4096, 16384] needs about 31.6 GB of memory";
    let out = ibvessel(&[&["check", scene][..], &set[..]].concat());
    assert_refused("check 4096×16384", &out, scene, problem);
    assert!(stderr(&out).contains("use fewer cells (domain.cells) or pass --force"));
    let shown = format!("more than the {available_gb:.1} GB available");
    let shown_below = format!("more than the {:.1} GB available", available_gb - 0.1);
    let err = stderr(&out);
    assert!(err.contains(&shown) || err.contains(&shown_below), "{err}");
    let out_dir = tmp.path().join("big");
    let args = [&[scene][..], &set[..]].concat();
    run_refused(project(), &args, &out_dir, scene, problem);
    let out = ibvessel(&[&["check", scene, "--force"][..], &set[..]].concat());
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

/// The output guard: frames every step of a 512 × 2048 run (15 000 steps of the default and the
/// initial frame: an interval of 1e-4 s below its Δt of 2e-4 s writes one per step, over a TB) are
/// refused by `check` and `run` before anything is written, naming the keys to change, unless
/// the file system really has that much room.
#[test]
fn output_too_large_for_the_disk_is_refused_before_writing() {
    let tmp = tempfile::tempdir().unwrap();
    let set = [
        "--set",
        "domain.cells=[512,2048]",
        "--set",
        "output.fields_every=1e-4",
    ];
    let out = ibvessel(&[&["check", "cases/default.toml"][..], &set[..]].concat());
    let err = stderr(&out);
    if out.status.code() == Some(0) {
        eprintln!("this file system holds over a TB: output guard test skipped");
        return;
    }
    let problem = "the run would write about";
    assert_refused(
        "check with 15 001 frames",
        &out,
        "cases/default.toml",
        problem,
    );
    assert!(
        err.contains("15001 frames") && err.contains("output.fields_every"),
        "{err}"
    );
    let out_dir = tmp.path().join("huge");
    let args = [&["cases/default.toml"][..], &set[..]].concat();
    run_refused(project(), &args, &out_dir, "cases/default.toml", problem);
}

/// A fixed dt over twice the binding limit is refused (above); `--force` lets `check` through
/// with the warning that the run is likely to go unstable.
#[test]
fn force_accepts_a_dt_over_twice_the_limit_with_a_warning() {
    let out = ibvessel(&["check", "cases/bad/dt_over_twice_the_limit.toml", "--force"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("warning: dt = 0.015 s exceeds the binding limit"),
        "{text}"
    );
}

/// An open polyline whose two ends are one point through the periodic wrap (a doubled point)
/// is allowed but warned about, by `check` and by `run` (also under `--quiet`); one that ends
/// short of the wrap is not.
#[test]
fn an_open_polyline_doubled_through_the_wrap_is_warned_about() {
    let tmp = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(project().join("cases/flows/taylor_green.toml")).unwrap();
    let line = |x1: f64| {
        format!(
            "\n[[structures]]\nname = \"thread\"\nshape = {{ kind = \"polyline\", points = [[0.0, 0.5], [{x1}, 0.5]] }}\nstiffness = 0\ntension = 0.01\n"
        )
    };
    let doubled = tmp.path().join("doubled.toml");
    std::fs::write(&doubled, format!("{base}{}", line(1.0))).unwrap();
    let warning = "warning: structure \"thread\": its first point (0, 0.5) and last point (1, 0.5) are the same point through the periodic wrap";
    let out = ibvessel(&["check", path(&doubled)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(String::from_utf8_lossy(&out.stdout).contains(warning));
    let out_dir = tmp.path().join("out");
    let out = ibvessel(&[
        "run",
        path(&doubled),
        "--quiet",
        "--out",
        path(&out_dir),
        "--set",
        "time.end=0.02",
        "--set",
        "output.plots=false",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stderr(&out).contains(warning), "{}", stderr(&out));
    let short = tmp.path().join("short.toml");
    std::fs::write(&short, format!("{base}{}", line(0.9))).unwrap();
    let out = ibvessel(&["check", path(&short)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(!String::from_utf8_lossy(&out.stdout).contains("warning: structure"));
}
