//! Command-line edges: thread counts (`--threads`, `--jobs`) from 1 to the cap, warned about
//! above the cores; `run --resume` on a run that already finished; `sweep --collect` with a
//! broken `summary.json` in a variant's folder.

mod common;
use common::*;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

const CHANNEL: &str = "cases/flows/poiseuille_body_force.toml";
/// 10 steps of a 16 × 4 channel.
const SHORT: [&str; 4] = ["--set", "time.end=0.25", "--set", "output.fields=false"];

fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

#[test]
fn every_thread_count_flag_takes_one_to_the_cap() {
    let commands: [&[&str]; 5] = [
        &["run", "--threads"],
        &["bench", "step", "--threads"],
        &[
            "sweep",
            CHANNEL,
            "--vary",
            "fluid.viscosity=0.1,0.2",
            "--jobs",
        ],
        &["compare", CHANNEL, "--jobs"],
        &["study", "accuracy", "--jobs"],
    ];
    for command in commands {
        let flag = command[command.len() - 1];
        let with = |n: &str| ibvessel(&[command, &[n]].concat());
        assert_refused(&format!("{command:?} 0"), &with("0"), &[flag, "from 1 to"]);
        assert_refused(
            &format!("{command:?} two"),
            &with("two"),
            &[flag, "whole number"],
        );
        // 65 535 was the old limit: accepted, and that many threads started.
        assert_refused(
            &format!("{command:?} 65535"),
            &with("65535"),
            &[flag, "above the cap of"],
        );
        if cores() < 1000 {
            assert_refused(
                &format!("{command:?} 1000"),
                &with("1000"),
                &[flag, "above the cap of 256 threads"],
            );
        }
    }
}

#[test]
fn more_threads_than_cores_run_with_one_warning() {
    let tmp = tempfile::tempdir().unwrap();
    let n = (cores() + 1).to_string();
    let run = |threads: &str, out: &str| {
        let dir = tmp.path().join(out);
        let args = ["run", CHANNEL, "--threads", threads, "--quiet", "--out"];
        ibvessel(&[&args[..], &[path(&dir)], &SHORT].concat())
    };
    let o = run(&n, "over");
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    let warning = format!(
        "warning: --threads {n}: more than this machine's {}",
        cores()
    );
    assert_eq!(err.matches(&warning).count(), 1, "{err}");
    let o = run(&cores().to_string(), "fits");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));

    // --jobs: the jobs that start (one per variant at most) are what counts.
    let values: Vec<String> = (1..=cores() + 1).map(|i| format!("0.{i}")).collect();
    let vary = format!("fluid.viscosity={}", values.join(","));
    let sweep = tmp.path().join("sweep");
    let args = ["sweep", CHANNEL, "--vary", &vary, "--jobs", &n, "--quiet"];
    let o = ibvessel(&[&args[..], &["--out", path(&sweep)], &SHORT].concat());
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert_eq!(err.matches("warning: --jobs").count(), 1, "{err}");
    let args = [
        "sweep",
        CHANNEL,
        "--vary",
        "fluid.viscosity=0.1",
        "--jobs",
        &n,
    ];
    let one = tmp.path().join("one");
    let o = ibvessel(&[&args[..], &["--quiet", "--out", path(&one)], &SHORT].concat());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
}

/// Every file below `dir` with its bytes and modification time.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, (Vec<u8>, SystemTime)> {
    let mut files = BTreeMap::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                todo.push(p);
            } else {
                let modified = std::fs::metadata(&p).unwrap().modified().unwrap();
                files.insert(p.clone(), (std::fs::read(&p).unwrap(), modified));
            }
        }
    }
    files
}

/// The embedded default scene, 100 steps with checkpoints at steps 50 and 75, into `dir`.
fn finished_run(dir: &Path) {
    let o = ibvessel(&[
        "run",
        "--set",
        "time.cycles=0.02",
        "--checkpoint-every",
        "0.005",
        "--threads",
        "1",
        "--quiet",
        "--out",
        path(dir),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn resuming_a_finished_run_says_so_and_touches_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("done");
    finished_run(&dir);
    let before = snapshot(&dir);
    assert!(before
        .keys()
        .any(|p| p.extension() == Some("ckpt".as_ref())));
    for quiet in [&[][..], &["--quiet"]] {
        let o = ibvessel(&[&["run", "--resume", path(&dir)], quiet].concat());
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(0), "{err}");
        for part in [
            path(&dir),
            "already complete",
            "step 100 of 100",
            "t = 0.02 s",
        ] {
            assert!(err.contains(part), "wanted {part:?} in {err}");
        }
        assert!(!err.contains("resuming"), "{err}");
        assert!(snapshot(&dir) == before, "the finished run's files changed");
    }

    // A run killed (SIGKILL) after its last checkpoint left no summary: it resumes as before.
    std::fs::remove_file(dir.join("summary.json")).unwrap();
    let o = ibvessel(&["run", "--resume", path(&dir), "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let summary = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    assert!(summary.contains("\"resumed_from_step\": 75"), "{summary}");
}

/// Emits a sweep of three channel variants into `dir` and runs each as its Slurm task would.
fn emitted_and_run(dir: &Path) -> [String; 3] {
    let vary = "fluid.viscosity=0.1,0.2,0.3";
    let args = ["sweep", CHANNEL, "--vary", vary, "--emit-slurm", path(dir)];
    let o = ibvessel(&[&args[..], &["--quiet"], &SHORT].concat());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let names = ["0.1", "0.2", "0.3"].map(|v| format!("fluid.viscosity={v}"));
    for name in &names {
        let scene = dir.join("scenes").join(format!("{name}.toml"));
        let out = dir.join("runs").join(name);
        let o = ibvessel(&["run", path(&scene), "--out", path(&out), "--quiet"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    names
}

#[test]
fn collect_names_a_broken_summary_and_why_and_goes_on() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("cluster");
    let names = emitted_and_run(&dir);
    let summary = |i: usize| dir.join("runs").join(&names[i]).join("summary.json");
    // Cut as a task killed while writing it (outside write_atomic: a copy, a full disk).
    let text = std::fs::read_to_string(summary(1)).unwrap();
    std::fs::write(summary(1), &text[..text.len() / 2]).unwrap();
    std::fs::write(summary(2), "[1, 2]").unwrap();
    for quiet in [&[][..], &["--quiet"]] {
        let o = ibvessel(&[&["sweep", "--collect", path(&dir)], quiet].concat());
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{err}");
        let cut = format!("{}: cannot parse the run summary: ", path(&summary(1)));
        assert!(err.contains(&cut), "{err}");
        assert!(
            err.contains(" at line ") && err.contains(" column "),
            "{err}"
        );
        let list = format!(
            "{}: not a run summary (expected a JSON object)",
            path(&summary(2))
        );
        assert!(err.contains(&list), "{err}");
        assert!(err.contains("1 ok, 2 failed of 3 variants"), "{err}");
        let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
        let status: Vec<&str> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(1).unwrap())
            .collect();
        assert_eq!(status, ["ok", "failed", "failed"], "{csv}");
    }
    // Not text at all: the read error, with the file.
    std::fs::write(summary(1), [0xff, 0xfe, 0x00]).unwrap();
    let o = ibvessel(&["sweep", "--collect", path(&dir), "--quiet"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    let unreadable = format!("{}: cannot read the run summary: ", path(&summary(1)));
    assert!(err.contains(&unreadable), "{err}");
    // A JSON object that is no run's summary: no status, or one no run writes (both were
    // collected as `ok`).
    for (text, why) in [
        (r#"{"steps": 10}"#, "it has no `status`"),
        (r#"{"status": "bogus"}"#, "status \"bogus\""),
        (r#"{"status": 3}"#, "status 3 is not a string"),
    ] {
        std::fs::write(summary(1), text).unwrap();
        let o = ibvessel(&["sweep", "--collect", path(&dir), "--quiet"]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{text}: {err}");
        let named = format!("{}: not a run summary: {why}", path(&summary(1)));
        assert!(err.contains(&named), "{text}: {err}");
    }
}
