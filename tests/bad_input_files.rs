//! Bad input files and paths (the adversarial findings on files): absurd `--set` paths,
//! special and endless files named as inputs, unusable output paths, stale outputs in a reused
//! folder, control characters in names, and the wording of messages. Each refusal exits 2 and
//! names the file, flag or key; none may take more than a moment.

mod common;
use common::*;

use std::path::Path;
use std::process::Output;
use std::time::{Duration, Instant};

const CHANNEL: &str = "cases/flows/channel.toml";

/// Runs the binary and checks it did not hang reading (a bound for a hang, not a
/// measurement).
fn quick(args: &[&str]) -> Output {
    let start = Instant::now();
    let out = ibvessel(args);
    assert!(
        start.elapsed() < Duration::from_secs(30),
        "{args:?} took {:?}",
        start.elapsed()
    );
    out
}

#[test]
fn a_deep_or_long_set_path_is_refused_at_once() {
    let deep = format!("a{}=1", ".a".repeat(15000));
    let out = quick(&["check", CHANNEL, "--set", &deep]);
    assert_refused(
        "deep --set",
        &out,
        &["--set a.a.a", "the key path is too long"],
    );
    assert!(stderr(&out).len() < 400, "the message is not flooded");
    let long = format!("{}=1", "k".repeat(2000));
    let out = quick(&["check", CHANNEL, "--set", &long]);
    assert_refused("long --set", &out, &["--set kkk", "2000 characters"]);
    let out = quick(&[
        "sweep",
        CHANNEL,
        "--vary",
        &format!("{}=1,2", &deep[..deep.len() - 2]),
    ]);
    assert_refused(
        "deep --vary",
        &out,
        &["--vary a.a.a", "the key path is too long"],
    );
}

#[test]
fn special_files_are_refused_as_inputs() {
    let out = quick(&["check", "/dev/zero"]);
    assert_refused("scene", &out, &["/dev/zero", "not a regular file"]);
    let out = quick(&[
        "geometry",
        "/dev/zero",
        "--scene",
        "cases/centerline_s_bend.toml",
    ]);
    assert_refused("geometry", &out, &["/dev/zero", "not a regular file"]);
    let out = quick(&[
        "check",
        "cases/centerline_s_bend.toml",
        "--set",
        "vessel.centerline=/dev/zero",
    ]);
    assert_refused(
        "centerline",
        &out,
        &["vessel.centerline", "/dev/zero", "not a regular file"],
    );
    let out = quick(&[
        "check",
        "cases/open_pressure.toml",
        "--set",
        "inlet.waveform=/dev/zero",
    ]);
    assert_refused(
        "waveform",
        &out,
        &["inlet.waveform", "/dev/zero", "not a regular file"],
    );
    let out = quick(&["compare", "/dev/zero"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}

#[test]
fn a_fifo_as_the_scene_does_not_block() {
    let tmp = tempfile::tempdir().unwrap();
    let fifo = tmp.path().join("scene.toml");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    if !made {
        eprintln!("no mkfifo here: skipped");
        return;
    }
    let out = quick(&["check", path(&fifo)]);
    assert_refused("fifo", &out, &[path(&fifo), "not a regular file"]);
}

/// Whether `dir` exists with something in it.
fn left_behind(dir: &Path) -> bool {
    dir.exists() && std::fs::read_dir(dir).map_or(true, |mut d| d.next().is_some())
}

#[test]
fn an_output_path_that_is_a_file_is_refused_naming_the_flag() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("a_file");
    std::fs::write(&file, "keep me").unwrap();
    let f = path(&file);
    let cases: [(&[&str], &str); 6] = [
        (
            &[
                "geometry",
                "geometry/s_bend.csv",
                "--scene",
                "cases/centerline_s_bend.toml",
                "--out",
                f,
            ],
            "(--out)",
        ),
        (
            &[
                "sweep",
                CHANNEL,
                "--vary",
                "fluid.viscosity=0.1,0.2",
                "--out",
                f,
            ],
            "(--out)",
        ),
        (
            &[
                "sweep",
                CHANNEL,
                "--vary",
                "fluid.viscosity=0.1,0.2",
                "--emit-slurm",
                f,
            ],
            "(--emit-slurm)",
        ),
        (
            &["compare", "cases/normal_quick.toml", "--out", f],
            "(--out)",
        ),
        (&["study", "accuracy", "--quick", "--out", f], "(--out)"),
        (
            &["run", CHANNEL, "--quiet", "--out", f],
            "(--out or [output].dir)",
        ),
    ];
    for (args, flag) in cases {
        let out = quick(args);
        assert_refused(
            &format!("{args:?}"),
            &out,
            &[f, "cannot create the output folder", flag],
        );
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep me");
    }
}

#[test]
fn compare_refuses_a_scene_without_a_vessel_before_running_it() {
    let tmp = tempfile::tempdir().unwrap();
    let out_dir = tmp.path().join("cmp");
    let out = quick(&[
        "compare",
        CHANNEL,
        "--set",
        "time.end=0.01",
        "--out",
        path(&out_dir),
    ]);
    assert_refused(
        "compare channel",
        &out,
        &[CHANNEL, "the scene has no vessel"],
    );
    assert!(!out_dir.exists(), "compare created {}", out_dir.display());
}

/// Runs the channel for 0.05 s into `dir` with field frames every `every` s.
fn channel_run(dir: &Path, every: &str) -> Output {
    let every = format!("output.fields_every={every}");
    let out = quick(&[
        "run",
        CHANNEL,
        "--quiet",
        "--set",
        "time.end=0.05",
        "--set",
        &every,
        "--out",
        path(dir),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    out
}

#[test]
fn a_rerun_leaves_only_its_own_outputs_in_the_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("D");
    channel_run(&dir, "0.01");
    let frames = |d: &Path| std::fs::read_dir(d.join("fields")).map_or(0, |r| r.count());
    assert_eq!(frames(&dir), 6);
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    std::fs::create_dir(dir.join("mine")).unwrap();
    channel_run(&dir, "0");
    assert_eq!(frames(&dir), 1, "the earlier run's frames are gone");
    let pvd = std::fs::read_to_string(dir.join("fields.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 1, "{pvd}");
    assert_eq!(
        std::fs::read_to_string(dir.join("notes.txt")).unwrap(),
        "mine"
    );
    assert!(dir.join("mine").is_dir() && left_behind(&dir));
}

#[test]
fn a_name_with_a_control_character_is_refused() {
    for name in ["name=\"a\\tb\"", "name=\"run\\u0007\""] {
        let out = quick(&["check", CHANNEL, "--set", name]);
        assert_refused(
            name,
            &out,
            &[&format!("--set {name}"), "control characters"],
        );
    }
}

#[test]
fn messages_print_keys_once_and_numbers_compactly() {
    let cases: [(&str, &[&str], &[&str]); 5] = [
        (
            "cases/stenosis_symmetric.toml",
            &["vessel.bump_center_y=1e300"],
            &["vessel.bump_length = 4: the bump [1e300, 1e300]"],
        ),
        (CHANNEL, &["time.dt=1e-300"], &["time.dt = 1e-300:"]),
        (
            CHANNEL,
            &["fluid.density=-1e300"],
            &["fluid.density = -1e300:"],
        ),
        (CHANNEL, &["domain.x.0=1e300"], &["domain.x = [1e300, 0.5]"]),
        (
            CHANNEL,
            &["domain.cells=[18446744073709551616,4]"],
            &["found 18446744073709551616, which is too large"],
        ),
    ];
    for (scene, sets, parts) in cases {
        let mut args = vec!["check", scene];
        for s in sets {
            args.extend(["--set", s]);
        }
        let out = quick(&args);
        assert_refused(&format!("{args:?}"), &out, parts);
        let err = stderr(&out);
        assert!(
            !err.contains("vessel.vessel.") && !err.contains("0000000000"),
            "{err}"
        );
    }
}

#[test]
fn bench_step_names_the_grid_the_user_typed() {
    let out = quick(&["bench", "step", "--grid", "100000x400000"]);
    assert_refused(
        "bench --grid",
        &out,
        &["--grid 100000x400000", "cells in all"],
    );
    assert!(!stderr(&out).contains("--set"), "{}", stderr(&out));
}

#[test]
fn a_huge_set_value_is_named_not_echoed() {
    let value = format!("fluid.viscosity={}{}", "[".repeat(15000), "]".repeat(14999));
    let out = quick(&["check", CHANNEL, "--set", &value]);
    assert_refused(
        "huge value",
        &out,
        &["--set fluid.viscosity=[[[", "invalid value"],
    );
    assert!(stderr(&out).len() < 1000, "{} bytes", stderr(&out).len());
}

#[test]
fn a_full_disk_mid_run_names_the_file() {
    // The frame's temporary name points at /dev/full, whose writes fail as on a full disk.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("F");
    std::fs::create_dir_all(dir.join("fields")).unwrap();
    std::os::unix::fs::symlink("/dev/full", dir.join("fields/000001.vtr.tmp")).unwrap();
    let out = quick(&[
        "run",
        CHANNEL,
        "--quiet",
        "--set",
        "time.end=0.05",
        "--set",
        "output.fields_every=0.01",
        "--out",
        path(&dir),
    ]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("fields/000001.vtr: No space left on device"),
        "{err}"
    );
}

#[test]
fn an_existing_read_only_output_folder_is_refused_before_running() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("read_only");
    std::fs::create_dir(&dir).unwrap();
    let mut perms = std::fs::metadata(&dir).unwrap().permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut perms, 0o555);
    std::fs::set_permissions(&dir, perms).unwrap();
    // Root writes into read-only folders anyway; then there is nothing to test.
    if std::fs::write(dir.join("probe"), "").is_ok() {
        eprintln!("running as a user who writes into read-only folders: skipped");
        return;
    }
    let out = quick(&["run", CHANNEL, "--quiet", "--out", path(&dir)]);
    assert_refused(
        "read-only",
        &out,
        &[path(&dir), "cannot write into the output folder"],
    );
}

/// A closed stderr (`ibvessel … 2>&1 | head -1`) made `eprintln!` panic: exit 101, and a run
/// stopped half-written. Both ends of the pipe the program writes to are closed before it
/// starts, so every write fails: bad input still exits 2, a short run still finishes (0).
#[test]
fn a_closed_stderr_does_not_panic() {
    let run_dir = tempfile::tempdir().unwrap();
    let out_dir = run_dir.path().join("run");
    let cases: [(&[&str], i32); 2] = [
        (&["check", "cases/bad/empty.toml"], 2),
        (
            &[
                "run",
                CHANNEL,
                "--set",
                "time.end=0.002",
                "--threads",
                "1",
                "--out",
                path(&out_dir),
            ],
            0,
        ),
    ];
    for (args, code) in cases {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let status = std::process::Command::new(env!("CARGO_BIN_EXE_ibvessel"))
            .args(args)
            .stdout(writer.try_clone().unwrap())
            .stderr(writer)
            .status()
            .unwrap();
        assert_eq!(status.code(), Some(code), "{args:?}");
    }
    assert!(out_dir.join("summary.json").is_file());
}
