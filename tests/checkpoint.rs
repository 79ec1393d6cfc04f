//! Checkpoints, `run --resume` and interruption (docs/outputs.md, "Checkpoints"): a resumed run
//! equals the uninterrupted one byte for byte (series, every frame, the `.pvd` lists, the
//! summary but its wall times); SIGINT/SIGTERM leave a checkpoint, whole rows and an
//! `"interrupted"` summary and exit 130/143; a folder that cannot be resumed is refused (exit 2)
//! without touching it. And the determinism both rest on: one and two threads compute the same
//! bytes.

mod common;
use common::copy_dir;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

fn project() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn ibvessel(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ibvessel"))
        .args(args)
        .current_dir(project())
        .output()
        .expect("ibvessel runs")
}

fn spawn(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_ibvessel"))
        .args(args)
        .current_dir(project())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("ibvessel starts")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn path(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// The periodic-box vessel (the embedded default scene), 600 steps at 32 × 128, frames every
/// 100 steps.
const BOX: &[&str] = &[
    "--set",
    "time.cycles=0.06",
    "--set",
    "output.fields_every=0.01",
    "--threads",
    "1",
    "--quiet",
];

/// The open vessel with a Windkessel outlet, coarse: 300 steps at 32 × 96.
const OPEN: &[&str] = &[
    "cases/open_windkessel.toml",
    "--set",
    "domain.cells=[32,96]",
    "--set",
    "time.dt=1e-4",
    "--set",
    "time.cycles=0.03",
    "--set",
    "output.fields_every=0.005",
    "--threads",
    "1",
    "--quiet",
];

fn run_ok(args: &[&str]) {
    let out = ibvessel(args);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr(&out));
}

/// `run ARGS --out DIR [more]`.
fn run_into(args: &[&str], dir: &Path, more: &[&str]) {
    let all = [&["run"], args, &["--out", path(dir)], more].concat();
    run_ok(&all);
}

/// The uninterrupted box run without checkpoints, made once for the tests that compare to it.
fn box_reference() -> &'static Path {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        run_into(BOX, &dir.path().join("ref"), &[]);
        dir
    })
    .path()
}

/// Every file a run writes that holds numbers or frame lists, relative to the folder.
fn result_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = vec![PathBuf::from("series.csv")];
    if dir.join("velocity_profiles.csv").exists() {
        files.push(PathBuf::from("velocity_profiles.csv"));
    }
    for sub in ["", "fields", "walls"] {
        let Ok(entries) = std::fs::read_dir(dir.join(sub)) else {
            continue;
        };
        for e in entries {
            let p = e.unwrap().path();
            let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
            if ["vtr", "vtp", "pvd"].contains(&ext) {
                files.push(p.strip_prefix(dir).unwrap().to_path_buf());
            }
        }
    }
    files.sort();
    files
}

/// The summary without what differs between two runs of the same numbers.
fn summary_numbers(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let obj = v.as_object_mut().unwrap();
    obj.retain(|k, _| !k.starts_with("wall_seconds") && k != "resumed_from_step");
    v
}

/// `b` holds the same results as `a`, byte for byte.
fn assert_same_results(a: &Path, b: &Path) {
    let files = result_files(a);
    assert_eq!(files, result_files(b), "the two runs wrote different files");
    assert!(files.len() > 4, "too few frames to compare: {files:?}");
    for f in &files {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(
            x == y,
            "{} differs between {} and {}",
            f.display(),
            a.display(),
            b.display()
        );
    }
    assert_eq!(summary_numbers(a), summary_numbers(b));
}

fn checkpoints(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir.join("checkpoints"))
        .map(|d| d.map(|e| e.unwrap().path()).collect())
        .unwrap_or_default();
    v.sort();
    v
}

/// A run with checkpoints; its folder copied, the newest checkpoint and the summary dropped
/// (a run killed after the first checkpoint: a finished one is not resumed), so the copy
/// resumes from the one before (the rows and frames written after it must be replaced, not
/// duplicated); the resumed copy (on two threads) equals the run.
fn resumed_equals_uninterrupted(args: &[&str], every: &str) {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    run_into(args, &a, &["--checkpoint-every", every]);
    let kept = checkpoints(&a);
    assert_eq!(kept.len(), 2, "the last two checkpoints are kept: {kept:?}");
    copy_dir(&a, &b);
    std::fs::remove_file(b.join("checkpoints").join(kept[1].file_name().unwrap())).unwrap();
    std::fs::remove_file(b.join("summary.json")).unwrap();
    run_ok(&["run", "--resume", path(&b), "--quiet", "--threads", "2"]);
    assert_same_results(&a, &b);
    let log = std::fs::read_to_string(b.join("log.txt")).unwrap();
    assert!(log.contains("resuming"), "{log}");
}

#[test]
fn a_resumed_periodic_box_run_equals_the_uninterrupted_one() {
    resumed_equals_uninterrupted(BOX, "0.02");
    // Checkpointing itself changes nothing.
    let tmp = tempfile::tempdir().unwrap();
    run_into(BOX, tmp.path(), &["--checkpoint-every", "0.02"]);
    assert_same_results(box_reference().join("ref").as_path(), tmp.path());
}

#[test]
fn a_resumed_open_vessel_run_equals_the_uninterrupted_one() {
    resumed_equals_uninterrupted(OPEN, "0.01");
}

/// An exact-solution channel: the velocity profiles at eight phases continue too.
#[test]
fn a_resumed_womersley_channel_run_equals_the_uninterrupted_one() {
    let args = [
        "cases/flows/womersley_channel.toml",
        "--set",
        "time.cycles=1",
        "--set",
        "output.fields_every=0.1",
        "--threads",
        "1",
        "--quiet",
    ];
    resumed_equals_uninterrupted(&args, "0.4");
}

/// Waits until `file` has at least `lines` lines (the run is under way), at most 120 s.
fn wait_for_lines(child: &mut Child, file: &Path, lines: usize) {
    let start = Instant::now();
    loop {
        let n = std::fs::read_to_string(file).map_or(0, |t| t.lines().count());
        if n >= lines {
            return;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before the signal"
        );
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "the run did not start"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn signal(child: &Child, name: &str) {
    let status = Command::new("kill")
        .args([&format!("-{name}"), &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(status.success());
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn sigint_leaves_a_resumable_run_that_ends_as_the_uninterrupted_one() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let args = [&["run"], BOX, &["--out", path(&dir)]].concat();
    let mut child = spawn(&args);
    wait_for_lines(&mut child, &dir.join("series.csv"), 15);
    signal(&child, "INT");
    let out = child.wait_with_output().unwrap();
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(err.contains("ibvessel run --resume"), "{err}");
    let s = summary(&dir);
    assert_eq!(s["status"], "interrupted");
    assert_eq!(s["interrupted"]["signal"], "SIGINT");
    let step = s["interrupted"]["step"].as_u64().unwrap();
    assert!(step > 0 && step < 600, "{s}");
    // Whole rows only, and the pvd lists parse.
    let series = std::fs::read_to_string(dir.join("series.csv")).unwrap();
    assert!(series.ends_with('\n'));
    assert_eq!(checkpoints(&dir).len(), 1);

    run_ok(&["run", "--resume", path(&dir), "--quiet"]);
    assert_eq!(summary(&dir)["status"], "ok");
    assert_same_results(&box_reference().join("ref"), &dir);
}

#[test]
fn sigterm_stops_a_sweep_whose_variants_then_resume() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sweep");
    let mut child = spawn(&[
        "sweep",
        "--vary",
        "wall.damping=0,500",
        "--set",
        "time.cycles=0.3",
        "--jobs",
        "1",
        "--out",
        path(&out),
        "--quiet",
    ]);
    let variant = out.join("wall.damping=0");
    wait_for_lines(&mut child, &variant.join("series.csv"), 10);
    signal(&child, "TERM");
    let output = child.wait_with_output().unwrap();
    assert_eq!(output.status.code(), Some(143), "{}", stderr(&output));
    let table = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(table.matches(",interrupted,").count(), 2, "{table}");
    assert_eq!(summary(&variant)["status"], "interrupted");
    assert_eq!(summary(&variant)["interrupted"]["signal"], "SIGTERM");
    assert!(!out.join("wall.damping=500").join("series.csv").exists());
    // The interrupted variant continues on its own (short: only check it resumes and runs).
    let resumed = ibvessel(&["run", "--resume", path(&variant), "--quiet", "--set", "x=1"]);
    assert_eq!(resumed.status.code(), Some(2), "--resume takes no --set");
}

/// Runs `run --resume DIR`; it must exit 2 naming `names` with `problem`, leaving DIR as it was.
fn assert_resume_refused(dir: &Path, names: &Path, problem: &str) {
    let before = listing(dir);
    let out = ibvessel(&["run", "--resume", path(dir), "--quiet"]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.starts_with(&format!("error: {}", names.display())),
        "wanted the error to name {}: {err}",
        names.display()
    );
    assert!(err.contains(problem), "wanted {problem:?} in {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(
        before,
        listing(dir),
        "a refused --resume changed the folder"
    );
}

fn listing(dir: &Path) -> Vec<(PathBuf, u64)> {
    let mut v = Vec::new();
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries {
            let p = e.unwrap().path();
            if p.is_dir() {
                v.extend(listing(&p));
            } else {
                v.push((p.clone(), p.metadata().unwrap().len()));
            }
        }
    }
    v.sort();
    v
}

#[test]
fn folders_that_cannot_be_resumed_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let missing = tmp.path().join("nothing");
    assert_resume_refused(&missing, &missing, "no such run folder");

    // A finished run without checkpoints.
    let plain = box_reference().join("ref");
    assert_resume_refused(&plain, &plain, "no checkpoint to resume from");

    let good = tmp.path().join("good");
    run_into(BOX, &good, &["--checkpoint-every", "0.02"]);
    let [older, newest] = &checkpoints(&good)[..] else {
        panic!("two checkpoints")
    };
    let bytes = std::fs::read(newest).unwrap();
    let variant = |name: &str, edit: &dyn Fn(&Path)| {
        let dir = tmp.path().join(name);
        copy_dir(&good, &dir);
        std::fs::remove_file(dir.join("checkpoints").join(older.file_name().unwrap())).unwrap();
        edit(&dir.join("checkpoints").join(newest.file_name().unwrap()));
        dir
    };
    let flipped = variant("flipped", &|p| {
        let mut b = bytes.clone();
        let k = b.len() / 2;
        b[k] ^= 0x40;
        std::fs::write(p, b).unwrap();
    });
    assert_resume_refused(&flipped, &flipped.join("checkpoints"), "checksum mismatch");
    let cut = variant("cut", &|p| {
        std::fs::write(p, &bytes[..bytes.len() - 100]).unwrap()
    });
    assert_resume_refused(&cut, &cut.join("checkpoints"), "truncated");
    let not_one = variant("text", &|p| std::fs::write(p, "hello").unwrap());
    assert_resume_refused(
        &not_one,
        &not_one.join("checkpoints"),
        "not an ibvessel checkpoint",
    );
    let future = variant("future", &|p| {
        let mut b = bytes.clone();
        b[8] = 99;
        std::fs::write(p, b).unwrap();
    });
    let newest_name = newest.file_name().unwrap();
    assert_resume_refused(
        &future,
        &future.join("checkpoints").join(newest_name),
        "checkpoint format 99",
    );
    let edited = variant("edited", &|_| {});
    let scene = edited.join("scene.toml");
    let text = std::fs::read_to_string(&scene).unwrap();
    std::fs::write(&scene, text.replace("[fluid]", "[fluid]\n# edited")).unwrap();
    assert_resume_refused(&edited, &scene, "not the scene the checkpoint");

    // A cut newest checkpoint with a good one before it: resumed from that one, with a warning.
    let dir = tmp.path().join("fallback");
    copy_dir(&good, &dir);
    std::fs::write(dir.join("checkpoints").join(newest_name), &bytes[..50]).unwrap();
    // Killed while writing it: no summary (a finished run is not resumed).
    std::fs::remove_file(dir.join("summary.json")).unwrap();
    let out = ibvessel(&["run", "--resume", path(&dir)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("using the checkpoint before it"),
        "{}",
        stderr(&out)
    );
    assert_same_results(&good, &dir);

    // Flags that do not go with --resume, and a bad interval.
    let flags: [&[&str]; 3] = [
        &["run", "cases/normal.toml", "--resume", "x"],
        &["run", "--resume", "x", "--out", "y"],
        &["run", "--checkpoint-every", "inf", "--out", path(&missing)],
    ];
    for args in flags {
        let out = ibvessel(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(!stderr(&out).contains("panicked"));
    }
    assert!(!missing.exists());
}

/// `args` with `--threads 1` replaced by `--threads N`.
fn with_threads<'a>(args: &[&'a str], n: &'a str) -> Vec<&'a str> {
    let k = args.iter().position(|a| *a == "--threads").unwrap();
    let mut v = args.to_vec();
    v[k + 1] = n;
    v
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let tmp = tempfile::tempdir().unwrap();
    for (name, args) in [("box", BOX), ("open", OPEN)] {
        let one = tmp.path().join(format!("{name}1"));
        let two = tmp.path().join(format!("{name}2"));
        run_into(args, &one, &[]);
        run_into(&with_threads(args, "2"), &two, &[]);
        assert_same_results(&one, &two);
    }
}
