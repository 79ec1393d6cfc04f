//! The `ibvessel` binary as a user meets it: exit codes, located error messages, overrides,
//! the effect list of `check`, `--help`, and no output left behind by bad input.

mod common;
use common::*;

use std::path::Path;

/// Names in the `  - NAME: description` lines of `check`.
fn effect_names(check_output: &str) -> Vec<String> {
    check_output
        .lines()
        .filter_map(|l| l.strip_prefix("  - "))
        .filter_map(|l| l.split_once(':').map(|(n, _)| n.to_string()))
        .collect()
}

#[test]
fn bad_scenes_exit_2_with_file_line_and_key() {
    let cases = [
        ("unknown_key", 9, "unknown key \"viscositty\" in [fluid]"),
        (
            "wrong_type",
            9,
            "fluid.viscosity: expected a number, found a string",
        ),
        ("negative_viscosity", 9, "fluid.viscosity = -0.04"),
        ("zero_cells", 5, "domain.cells.0 = 0"),
        ("malformed", 5, "invalid TOML"),
        ("non_square_cells", 5, "square cells"),
        ("fft_with_walls", 21, "solver.pressure = \"fft\""),
        (
            "overlapping_segments",
            24,
            "overlaps boundary.north.segments.0",
        ),
    ];
    for (name, line, message) in cases {
        let file = format!("cases/bad/{name}.toml");
        let out = ibvessel(&["check", &file]);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{file}: {err}");
        let located = format!("error: {file}:{line}:");
        assert!(
            err.starts_with(&located),
            "{file}: wanted {located}…, got {err}"
        );
        assert!(err.contains(message), "{file}: wanted {message:?} in {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn missing_scene_file_exits_2() {
    let out = ibvessel(&["check", "cases/no_such_scene.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).starts_with("error: cases/no_such_scene.toml: cannot read"));
}

#[test]
fn set_overrides_show_in_check() {
    let out = ibvessel(&[
        "check",
        "cases/flows/channel.toml",
        "--set",
        "fluid.viscosity=0.4",
        "--set",
        "time.dt=1e-3",
    ]);
    let text = stdout(&out);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(text.contains("μ = 0.4 g/(cm·s)"), "{text}");
    assert!(text.contains("1000 steps"), "{text}");
}

#[test]
fn unknown_set_path_exits_2_naming_the_override() {
    let out = ibvessel(&["check", "cases/default.toml", "--set", "fluid.viscositty=1"]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.starts_with("error: --set fluid.viscositty=1: unknown key \"viscositty\" in [fluid]"),
        "{err}"
    );
    let out = ibvessel(&["check", "cases/default.toml", "--set", "fluid.viscosity=-1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).starts_with("error: --set fluid.viscosity=-1: "));
    let out = ibvessel(&["check", "cases/default.toml", "--set", "fluid.viscosity"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("expected KEY=VALUE"));
}

#[test]
fn convection_off_is_not_listed() {
    let out = ibvessel(&["check", "cases/flows/channel.toml"]);
    assert_eq!(
        effect_names(&stdout(&out)),
        ["convection", "viscosity", "outlet", "inlet"]
    );
    let out = ibvessel(&[
        "check",
        "cases/flows/channel.toml",
        "--set",
        "fluid.convection=off",
    ]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(
        effect_names(&stdout(&out)),
        ["viscosity", "outlet", "inlet"]
    );

    // The same from a file that says so.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/flows/channel.toml"),
    )
    .unwrap()
    .replace("convection = \"centered\"", "convection = \"off\"");
    assert!(text.contains("convection = \"off\""));
    let scene = dir.path().join("stokes.toml");
    std::fs::write(&scene, text).unwrap();
    let out = ibvessel(&["check", scene.to_str().unwrap()]);
    let names = effect_names(&stdout(&out));
    assert_eq!(names, ["viscosity", "outlet", "inlet"]);
}

#[test]
fn check_warns_when_dt_exceeds_the_binding_limit() {
    // 6e-4 s is 1.44× the default scene's binding limit 4.16e-4 s (its convective CFL ½·h/U
    // under the stiff scheme): a warning.
    let out = ibvessel(&["check", "cases/default.toml", "--set", "time.dt=6e-4"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stdout(&out).contains("warning: dt = 0.0006 s exceeds the binding limit"));
    // Over twice the limit: refused (exit 2) unless --force.
    let out = ibvessel(&["check", "cases/default.toml", "--set", "time.dt=0.1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("more than 2× is refused"),
        "{}",
        stderr(&out)
    );
    let out = ibvessel(&[
        "check",
        "cases/default.toml",
        "--set",
        "time.dt=0.1",
        "--force",
    ]);
    assert_eq!(out.status.code(), Some(0));
    assert!(stdout(&out).contains("warning: dt = 0.1 s exceeds the binding limit"));
}

#[test]
fn help_works_for_every_subcommand() {
    for args in [
        vec!["--help"],
        vec!["run", "--help"],
        vec!["check", "--help"],
        vec!["validate", "--help"],
        vec!["validate", "flows", "--help"],
        vec!["validate", "ib", "--help"],
    ] {
        let out = ibvessel(&args);
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        assert!(stdout(&out).contains("Usage:"), "{args:?}");
    }
}

#[test]
fn usage_errors_exit_2() {
    for args in [
        vec!["frobnicate"],
        vec!["run", "--threads", "0"],
        vec!["check"],
        vec![],
    ] {
        let out = ibvessel(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
    }
}

#[test]
fn run_with_a_bad_scene_creates_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let bad = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/bad/negative_viscosity.toml");
    let out_dir = dir.path().join("explicit");
    let out = ibvessel_in(
        dir.path(),
        &[
            "run",
            bad.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
        ],
    );
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(!out_dir.exists());
    // Without --out the default out/<name>/ must not appear either.
    let out = ibvessel_in(dir.path(), &["run", bad.to_str().unwrap(), "--quiet"]);
    assert_eq!(out.status.code(), Some(2));
    let out = ibvessel_in(dir.path(), &["run", "--set", "fluid.density=0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).starts_with("error: --set fluid.density=0: "));
    assert!(!dir.path().join("out").exists());
}

#[test]
fn run_default_writes_to_out_scene_name() {
    let dir = tempfile::tempdir().unwrap();
    // The default is the normal artery (about two minutes): a few steps show where it writes.
    let short = ["--set", "time.cycles=0.003"];
    let out = ibvessel_in(
        dir.path(),
        &[&["run", "--quiet", "--threads", "1"][..], &short[..]].concat(),
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let resolved = dir.path().join("out/normal_artery/scene.toml");
    assert!(resolved.exists());
    // The resolved scene is itself a valid scene with the override applied.
    let out = ibvessel_in(
        dir.path(),
        &[
            "run",
            "--quiet",
            "--set",
            "fluid.viscosity=0.5",
            "--set",
            "time.cycles=0.003",
            "--out",
            "elsewhere",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let check = ibvessel_in(dir.path(), &["check", "elsewhere/scene.toml"]);
    assert!(
        stdout(&check).contains("μ = 0.5 g/(cm·s)"),
        "{}",
        stderr(&check)
    );
}
