//! The input files a run reads besides its scene (centerline, waveforms) keep their identity
//! (docs/outputs.md): `OUT/scene.toml` and `sweep --emit-slurm`'s scenes name them by the
//! absolute paths the run read, so a rerun from another folder reads the same file; and
//! `run --resume` refuses (exit 2) a file changed or gone since the run started, naming it and
//! its key, while an unchanged one still resumes to the uninterrupted run's bytes.

mod common;
use common::*;

use std::path::{Path, PathBuf};

fn project() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A short periodic-box run of the default scene, no frames or plots.
const SHORT: &[&str] = &[
    "--set",
    "time.cycles=0.02",
    "--set",
    "output.fields=false",
    "--set",
    "output.plots=false",
    "--threads",
    "1",
    "--quiet",
];

/// `dir/scene.toml`: the default scene, beside it `cases/data/aorta_velocity.csv` with the
/// built-in waveform's velocities doubled (the name a built-in copy also has, so a path
/// looked up in the wrong folder silently falls back to it). Returns the waveform's path.
fn scene_with_own_waveform(dir: &Path) -> PathBuf {
    let data = dir.join("cases/data");
    std::fs::create_dir_all(&data).unwrap();
    std::fs::copy(project().join("cases/default.toml"), dir.join("scene.toml")).unwrap();
    let builtin = std::fs::read_to_string(project().join("cases/data/aorta_velocity.csv")).unwrap();
    let doubled: String = builtin
        .lines()
        .map(|l| match l.split_once(',') {
            Some((t, v)) if v.parse::<f64>().is_ok() => {
                format!("{t},{}\n", 2.0 * v.parse::<f64>().unwrap())
            }
            _ => format!("{l}\n"),
        })
        .collect();
    let file = data.join("aorta_velocity.csv");
    std::fs::write(&file, doubled).unwrap();
    file
}

/// The `v_up_target` column of `dir/series.csv`.
fn target_column(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("series.csv")).expect("series.csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header.iter().position(|h| *h == "v_up_target").unwrap();
    lines
        .map(|l| l.split(',').nth(k).unwrap().to_string())
        .collect()
}

fn run_ok_in(dir: &Path, args: &[&str]) {
    let out = ibvessel_in(dir, args);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr(&out));
}

#[test]
fn a_rerun_of_scene_toml_from_another_folder_reads_the_same_waveform() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().canonicalize().unwrap();
    let waveform = scene_with_own_waveform(&root.join("sc"));
    // A relative scene path from a folder without cases/: the waveform is found beside it.
    run_ok_in(
        &root,
        &[&["run", "sc/scene.toml", "--out", "first"], SHORT].concat(),
    );
    let scene = std::fs::read_to_string(root.join("first/scene.toml")).unwrap();
    assert!(
        scene.contains(&format!("inlet_waveform = \"{}\"", waveform.display())),
        "{scene}"
    );
    // The pressure waveform was the built-in copy, so its name stays as it was.
    assert!(
        scene.contains("pressure_waveform = \"cases/data/aorta_pressure.csv\""),
        "{scene}"
    );
    let other = root.join("other");
    std::fs::create_dir(&other).unwrap();
    run_ok_in(
        &other,
        &[
            "run",
            "../first/scene.toml",
            "--out",
            "../second",
            "--quiet",
        ],
    );
    let (a, b) = (
        target_column(&root.join("first")),
        target_column(&root.join("second")),
    );
    assert_eq!(a, b, "the rerun drove towards another waveform");
    // The user's doubled waveform, not the built-in 0.4038 cm/s at t = 0.
    let first: f64 = a[0].parse().unwrap();
    assert!((first + 0.8076).abs() < 1e-9, "{first}");
}

#[test]
fn emitted_slurm_scenes_name_every_waveform_absolute() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().canonicalize().unwrap();
    let sc = root.join("sc");
    std::fs::create_dir(&sc).unwrap();
    let text = std::fs::read_to_string(project().join("cases/open_windkessel.toml")).unwrap();
    let text = text.replace(
        "waveform = \"cases/data/aorta_velocity.csv\"",
        "waveform = \"myflow.csv\"",
    );
    assert!(text.contains("myflow.csv"));
    std::fs::write(sc.join("ow.toml"), text).unwrap();
    std::fs::copy(
        project().join("cases/data/aorta_velocity.csv"),
        sc.join("myflow.csv"),
    )
    .unwrap();
    run_ok_in(
        &root,
        &[
            "sweep",
            "sc/ow.toml",
            "--vary",
            "wall.damping=0,10",
            "--emit-slurm",
            "em",
        ],
    );
    let mut scenes: Vec<PathBuf> = std::fs::read_dir(root.join("em/scenes"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    scenes.sort();
    assert_eq!(scenes.len(), 2, "{scenes:?}");
    let wanted = format!("waveform = \"{}\"", sc.join("myflow.csv").display());
    for s in &scenes {
        let text = std::fs::read_to_string(s).unwrap();
        assert!(text.contains(&wanted), "{}: {text}", s.display());
    }
}

/// Runs `args` in `root` into `a` with checkpoints, then copies `a` to `b` as a run killed
/// after its second-last checkpoint (newest checkpoint and summary dropped, as in
/// tests/checkpoint.rs).
fn interrupted_copy(root: &Path, args: &[&str]) -> (PathBuf, PathBuf) {
    let (a, b) = (root.join("a"), root.join("b"));
    let all = [args, &["--out", "a", "--checkpoint-every", "0.005"]].concat();
    run_ok_in(root, &all);
    copy_dir(&a, &b);
    let mut kept: Vec<PathBuf> = std::fs::read_dir(b.join("checkpoints"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    kept.sort();
    std::fs::remove_file(kept.last().unwrap()).unwrap();
    std::fs::remove_file(b.join("summary.json")).unwrap();
    (a, b)
}

/// `run --resume b` (in `dir`) is refused, naming `file` and `key`, and leaves `b` as it was.
fn assert_resume_refused(dir: &Path, b: &Path, file: &Path, key: &str, why: &str) {
    let log = std::fs::read(b.join("log.txt")).unwrap();
    let out = ibvessel_in(dir, &["run", "--resume", path(b), "--quiet"]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.starts_with(&format!("error: {}: ", file.display())),
        "{err}"
    );
    for part in [key, why, "restore it", "without --resume"] {
        assert!(err.contains(part), "wanted {part:?} in {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(
        std::fs::read(b.join("log.txt")).unwrap(),
        log,
        "log.txt changed"
    );
    assert!(!b.join("summary.json").exists());
}

/// After a refusal the file restored: the resume (from another folder) ends as the
/// uninterrupted run, byte for byte.
fn assert_resumes_to(dir: &Path, a: &Path, b: &Path) {
    run_ok_in(
        dir,
        &["run", "--resume", path(b), "--quiet", "--threads", "2"],
    );
    let (x, y) = (
        std::fs::read(a.join("series.csv")).unwrap(),
        std::fs::read(b.join("series.csv")).unwrap(),
    );
    assert!(x == y, "series.csv differs after the resume");
}

#[test]
fn a_resume_refuses_a_changed_or_vanished_waveform() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().canonicalize().unwrap();
    let waveform = scene_with_own_waveform(&root.join("sc"));
    let (a, b) = interrupted_copy(&root, &[&["run", "sc/scene.toml"], SHORT].concat());
    let original = std::fs::read_to_string(&waveform).unwrap();
    let key = "driving.inlet_waveform";
    std::fs::write(&waveform, original.replacen("0.005,", "0.005,1", 1)).unwrap();
    assert_resume_refused(&root, &b, &waveform, key, "changed since the run started");
    std::fs::remove_file(&waveform).unwrap();
    assert_resume_refused(&root, &b, &waveform, key, "is gone");
    std::fs::write(&waveform, &original).unwrap();
    // From the project folder, whose cases/data/aorta_pressure.csv is the built-in copy the
    // run used for the feedback: accepted.
    assert_resumes_to(project(), &a, &b);
}

#[test]
fn a_resume_refuses_a_changed_centerline() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().canonicalize().unwrap();
    let sc = root.join("sc");
    std::fs::create_dir(&sc).unwrap();
    let scene = "[domain]\nx = [-2.0, 2.0]\ny = [0.0, 16.0]\ncells = [32, 128]\n\
        [time]\ndt = 2e-4\nend = 0.02\n[ib]\nscheme = \"stiff\"\npenalty_stiffness = 1e6\n\
        [vessel]\ncenterline = \"cl.csv\"\n[output]\nfields = false\nplots = false\n";
    std::fs::write(sc.join("pb.toml"), scene).unwrap();
    let centerline = sc.join("cl.csv");
    let original = "x,y,radius\n0,13,0.7\n0,8,0.7\n0,3,0.7\n";
    std::fs::write(&centerline, original).unwrap();
    let (a, b) = interrupted_copy(&root, &["run", "sc/pb.toml", "--threads", "1", "--quiet"]);
    let scene = std::fs::read_to_string(a.join("scene.toml")).unwrap();
    assert!(
        scene.contains(&format!("centerline = \"{}\"", centerline.display())),
        "{scene}"
    );
    std::fs::write(&centerline, original.replace("0,8,0.7", "0,8,0.65")).unwrap();
    let key = "vessel.centerline";
    assert_resume_refused(&root, &b, &centerline, key, "changed since the run started");
    std::fs::write(&centerline, original).unwrap();
    assert_resumes_to(&sc, &a, &b);
}
