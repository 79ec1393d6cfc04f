//! Output paths (adversarial round 3, items 4, 7, 9, 10): an output never overwrites or
//! removes an input of the same command; every output-path problem is refused before anything
//! runs (exit 2, naming the flag and the file) and leaves nothing written; compare stops on
//! SIGINT/SIGTERM as `run` and `sweep` do and refuses an interrupted run folder; `study
//! accuracy` runs from any working directory.

mod common;
use common::*;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Ten steps of the default scene: a finished run in a moment.
const SHORT: &str = "time.cycles=0.002";

/// A finished ten-step run of the default scene in `dir`.
fn short_run(dir: &Path) {
    let out = ibvessel(&["run", "--set", SHORT, "--out", path(dir), "--quiet"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

/// Every name in `dir` (not recursive), sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|r| {
            r.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

#[test]
fn run_refuses_to_overwrite_its_own_scene_file() {
    let tmp = tempfile::tempdir().unwrap();
    let own = tmp.path().join("own");
    std::fs::create_dir(&own).unwrap();
    let scene = own.join("scene.toml");
    let text = std::fs::read_to_string("cases/default.toml").unwrap();
    std::fs::write(&scene, &text).unwrap();
    let out = ibvessel(&["run", path(&scene), "--out", path(&own), "--set", SHORT]);
    assert_refused(
        "run into its scene's folder",
        &out,
        &[path(&scene), "--out"],
    );
    assert_eq!(std::fs::read_to_string(&scene).unwrap(), text);
    assert_eq!(names(&own), ["scene.toml"], "nothing written");
}

#[test]
fn compare_refuses_to_run_a_scene_over_an_input_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let c = tmp.path().join("c");
    let input = c.join("normal_artery");
    short_run(&input);
    let before = std::fs::read_to_string(input.join("summary.json")).unwrap();
    let out = ibvessel(&[
        "compare",
        "cases/default.toml",
        path(&input),
        "--set",
        SHORT,
        "--out",
        path(&c),
    ]);
    assert_refused("compare over its input", &out, &[path(&input), "--out"]);
    assert_eq!(
        std::fs::read_to_string(input.join("summary.json")).unwrap(),
        before
    );
    // The run's own scene.toml given as the scene is an input the run would overwrite.
    let scene = input.join("scene.toml");
    let out = ibvessel(&["compare", path(&scene), "--out", path(&c)]);
    assert_refused("compare over its scene", &out, &[path(&scene), "--out"]);
    assert!(!c.join("comparison.csv").exists());
}

#[test]
fn compare_refuses_an_interrupted_run_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("ri");
    short_run(&dir);
    let file = dir.join("summary.json");
    let mut s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    s["status"] = "interrupted".into();
    s["interrupted"] = serde_json::json!({"signal": "SIGINT", "step": 4, "t": 0.0008});
    std::fs::write(&file, s.to_string()).unwrap();
    let out = ibvessel(&["compare", path(&dir), "--out", path(&tmp.path().join("c"))]);
    assert_refused(
        "interrupted input",
        &out,
        &["summary.json", "interrupted", "SIGINT", "run --resume"],
    );
}

/// Waits until `file` has at least `lines` lines (the run is under way), at most 120 s.
fn wait_for_lines(child: &mut Child, file: &Path, lines: usize) {
    let start = Instant::now();
    while std::fs::read_to_string(file).map_or(0, |t| t.lines().count()) < lines {
        assert!(
            child.try_wait().unwrap().is_none(),
            "ended before the signal"
        );
        assert!(start.elapsed() < Duration::from_secs(120), "did not start");
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn sigterm_stops_a_compare_with_a_checkpoint_and_no_comparison() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("c");
    let mut child = Command::new(env!("CARGO_BIN_EXE_ibvessel"))
        .args(["compare", "cases/default.toml", "--set", "time.cycles=0.5"])
        .args(["--jobs", "1", "--quiet", "--out", path(&out)])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let run = out.join("normal_artery");
    wait_for_lines(&mut child, &run.join("series.csv"), 10);
    let kill = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let output = child.wait_with_output().unwrap();
    let err = stderr(&output);
    assert_eq!(output.status.code(), Some(143), "{err}");
    assert!(err.contains("no comparison written"), "{err}");
    assert!(err.contains("run --resume"), "{err}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "interrupted", "{s}");
    assert_eq!(names(&out), ["normal_artery"], "no comparison file");
    assert!(
        !names(&run).iter().any(|n| n.ends_with(".tmp")),
        "{:?}",
        names(&run)
    );
}

#[test]
fn a_folder_where_an_output_file_goes_is_refused_before_anything_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let r1 = t.join("r1");
    short_run(&r1);

    // compare: a folder at comparison.md; nothing written, no temporary file left.
    let c = t.join("cpf");
    std::fs::create_dir_all(c.join("comparison.md")).unwrap();
    let out = ibvessel(&["compare", path(&r1), "--out", path(&c)]);
    assert_refused("compare", &out, &["comparison.md", "--out"]);
    assert_eq!(names(&c), ["comparison.md"]);

    // sweep: a folder at sweep.csv; no variant runs.
    let s = t.join("sws");
    std::fs::create_dir_all(s.join("sweep.csv")).unwrap();
    let vary = [
        "--vary",
        "wall.damping=0,1",
        "--set",
        SHORT,
        "--out",
        path(&s),
    ];
    let out = ibvessel(&[&["sweep"][..], &vary].concat());
    assert_refused("sweep", &out, &["sweep.csv", "--out"]);
    assert_eq!(names(&s), ["sweep.csv"]);

    // run: a folder at summary.json, and one at a frame's name.
    for blocked in ["summary.json", "series.csv", "fields/000000.vtr"] {
        let od = t.join(format!("od-{}", blocked.replace('/', "-")));
        std::fs::create_dir_all(od.join(blocked)).unwrap();
        let out = ibvessel(&["run", "--set", SHORT, "--out", path(&od)]);
        assert_refused(blocked, &out, &[path(&od.join(blocked)), "--out"]);
        assert!(!od.join("log.txt").exists(), "{blocked}: nothing ran");
    }
}

#[test]
fn a_file_where_a_run_folder_goes_is_refused_before_anything_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let s = t.join("swf");
    std::fs::create_dir_all(&s).unwrap();
    let variant = s.join("wall.damping=0");
    std::fs::write(&variant, "").unwrap();
    let vary = [
        "--vary",
        "wall.damping=0,1",
        "--set",
        SHORT,
        "--out",
        path(&s),
    ];
    let out = ibvessel(&[&["sweep"][..], &vary].concat());
    assert_refused("sweep", &out, &[path(&variant), "--out"]);
    assert_eq!(names(&s), ["wall.damping=0"], "no variant ran");

    let c = t.join("cpf");
    std::fs::create_dir_all(&c).unwrap();
    let run = c.join("normal_artery");
    std::fs::write(&run, "").unwrap();
    let out = ibvessel(&[
        "compare",
        "cases/default.toml",
        "--set",
        SHORT,
        "--out",
        path(&c),
    ]);
    assert_refused("compare", &out, &[path(&run), "--out"]);

    let od = t.join("od");
    std::fs::create_dir_all(&od).unwrap();
    std::fs::write(od.join("fields"), "").unwrap();
    let out = ibvessel(&["run", "--set", SHORT, "--out", path(&od)]);
    assert_refused("run", &out, &[path(&od.join("fields")), "--out"]);
}

#[test]
fn an_output_folder_that_cannot_be_made_is_named_as_such_not_as_a_full_disk() {
    let out = ibvessel(&["run", "--out", "/proc/ibvessel-x", "--set", SHORT]);
    assert_refused(
        "/proc",
        &out,
        &[
            "/proc/ibvessel-x",
            "cannot create the output folder",
            "--out",
        ],
    );
    assert!(!stderr(&out).contains("GB"), "{}", stderr(&out));
}

#[test]
fn the_quick_study_runs_outside_the_repository() {
    let tmp = tempfile::tempdir().unwrap();
    // A folder in the way of a scene run is refused before the first run.
    let blocked = tmp.path().join("blocked");
    std::fs::create_dir_all(blocked.join("accuracy.md")).unwrap();
    let out = ibvessel_in(
        tmp.path(),
        &["study", "accuracy", "--quick", "--out", "blocked"],
    );
    assert_refused("study", &out, &["accuracy.md", "--out"]);
    assert_eq!(names(&blocked), ["accuracy.md"]);

    let out = ibvessel_in(
        tmp.path(),
        &["study", "accuracy", "--quick", "--jobs", "2", "--out", "st"],
    );
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(!err.contains("cannot read"), "{err}");
    let csv = std::fs::read_to_string(tmp.path().join("st/accuracy.csv")).unwrap();
    assert!(!csv.contains(",failed,"), "{csv}");
    let files: Vec<PathBuf> = ["accuracy.md", "pareto.png"]
        .iter()
        .map(|n| tmp.path().join("st").join(n))
        .collect();
    assert!(files.iter().all(|f| f.is_file()));
}

#[test]
fn emit_slurm_refuses_to_overwrite_its_scene_file() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("e");
    std::fs::create_dir_all(dir.join("scenes")).unwrap();
    let scene = dir.join("scenes/wall.damping=0.toml");
    let text = std::fs::read_to_string("cases/default.toml").unwrap();
    std::fs::write(&scene, &text).unwrap();
    let out = ibvessel(&[
        "sweep",
        path(&scene),
        "--vary",
        "wall.damping=0,1",
        "--emit-slurm",
        path(&dir),
    ]);
    assert_refused("emit over the scene", &out, &[path(&scene), "--emit-slurm"]);
    assert_eq!(std::fs::read_to_string(&scene).unwrap(), text);
    assert_eq!(names(&dir), ["scenes"]);
}
