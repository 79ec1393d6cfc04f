//! `ibvessel sweep`: the table, unstable variants, bad input leaving nothing behind, and the
//! Slurm workflow (the script run by hand with `SLURM_ARRAY_TASK_ID`, then `--collect`).

mod common;
use common::*;

use std::collections::HashMap;
use std::path::Path;
use std::process::{Command, Output};

const SCENE: &str = "cases/flows/poiseuille_body_force.toml";
/// 10 steps of a 16 × 4 channel.
const SHORT: [&str; 4] = ["--set", "time.end=0.25", "--set", "output.fields=false"];

/// A CSV file as a header and rows of fields (RFC 4180 quoting).
fn read_csv(file: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(file).expect("sweep.csv exists");
    let mut lines = text.lines().map(|line| {
        let mut fields = vec![String::new()];
        let mut quoted = false;
        let mut chars = line.chars().peekable();
        while let Some(c) = chars.next() {
            match (c, quoted) {
                ('"', true) if chars.peek() == Some(&'"') => {
                    chars.next();
                    fields.last_mut().unwrap().push('"');
                }
                ('"', _) => quoted = !quoted,
                (',', false) => fields.push(String::new()),
                (c, _) => fields.last_mut().unwrap().push(c),
            }
        }
        fields
    });
    let header = lines.next().expect("a header row");
    (header, lines.collect())
}

/// A row as column → value.
fn record<'a>(header: &'a [String], row: &'a [String]) -> HashMap<&'a str, &'a str> {
    assert_eq!(header.len(), row.len(), "{row:?}");
    header
        .iter()
        .map(String::as_str)
        .zip(row.iter().map(String::as_str))
        .collect()
}

fn summary(file: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(file).expect("summary.json exists"))
        .expect("summary.json parses")
}

#[test]
fn two_values_give_two_rows_with_the_summary_figures() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("s");
    let mut args = vec![
        "sweep",
        SCENE,
        "--vary",
        "fluid.viscosity=0.1, 0.2",
        "--jobs",
        "2",
        "--out",
        path(&out),
        "--quiet",
    ];
    args.extend(SHORT);
    let o = ibvessel(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));

    let (header, rows) = read_csv(&out.join("sweep.csv"));
    assert_eq!(
        header[..4],
        ["fluid.viscosity", "status", "steps", "wall_seconds"]
    );
    assert_eq!(header.last().map(String::as_str), Some("dir"));
    for column in ["final_rel_l2_error", "max_divergence", "dt", "t_end"] {
        assert!(header.iter().any(|h| h == column), "{column} in {header:?}");
    }
    // Not numbers: left out.
    for column in ["cells", "scene", "effects"] {
        assert!(
            !header.iter().any(|h| h == column),
            "{column} in {header:?}"
        );
    }
    assert_eq!(rows.len(), 2);
    let mut errors = Vec::new();
    for (row, value) in rows.iter().zip(["0.1", "0.2"]) {
        let r = record(&header, row);
        assert_eq!(r["fluid.viscosity"], value);
        assert_eq!(r["status"], "ok");
        assert_eq!(r["dir"], format!("fluid.viscosity={value}"));
        let dir = out.join(r["dir"]);
        let s = summary(&dir.join("summary.json"));
        assert_eq!(r["steps"], "10");
        assert_eq!(s["steps"], 10);
        let e: f64 = r["final_rel_l2_error"].parse().unwrap();
        assert_eq!(Some(e), s["final_rel_l2_error"].as_f64());
        errors.push(e);
        // Each variant is a normal run with its override applied.
        let scene = std::fs::read_to_string(dir.join("scene.toml")).unwrap();
        assert!(scene.contains(&format!("viscosity = {value}")), "{scene}");
    }
    assert_ne!(errors[0], errors[1], "the viscosity reached the runs");
}

#[test]
fn an_unstable_variant_is_a_row_and_the_sweep_goes_on() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("u");
    // Explicit viscosity: dt = 0.05 s is far over its limit (3.9e-3 s), 1e-3 s is within.
    let mut args = vec![
        "sweep",
        SCENE,
        "--vary",
        "time.dt=0.05,1e-3",
        "--set",
        "fluid.viscous=explicit",
        "--jobs",
        "1",
        "--out",
        path(&out),
    ];
    args.extend(SHORT);
    let o = ibvessel(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("time.dt=0.05: unstable"),
        "{}",
        stderr(&o)
    );

    let (header, rows) = read_csv(&out.join("sweep.csv"));
    assert_eq!(rows.len(), 2);
    let unstable = record(&header, &rows[0]);
    assert_eq!(unstable["time.dt"], "0.05");
    assert_eq!(unstable["status"], "unstable");
    assert_eq!(unstable["steps"], "");
    assert_eq!(unstable["wall_seconds"], "");
    let ok = record(&header, &rows[1]);
    assert_eq!(ok["time.dt"], "1e-3");
    assert_eq!(ok["status"], "ok");
    assert_eq!(ok["steps"], "250");
}

#[test]
fn bad_variants_exit_2_naming_them_and_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("never");
    let cases: [(&str, &[&str]); 4] = [
        (
            "fluid.viscositty=0.1,0.2",
            &[
                "variant fluid.viscositty=0.1",
                "unknown key \"viscositty\" in [fluid]",
            ],
        ),
        (
            "fluid.viscosity=0.1,-1",
            &["variant fluid.viscosity=-1", "expected a finite value ≥ 0"],
        ),
        ("fluid.viscosity=0.1,,0.2", &["--vary", "empty value"]),
        ("fluid.viscosity", &["--vary", "expected KEY=V1,V2"]),
    ];
    for (vary, messages) in cases {
        let mut args = vec!["sweep", SCENE, "--vary", vary, "--out", path(&out)];
        args.extend(SHORT);
        let o = ibvessel(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{vary}: {err}");
        assert!(err.starts_with("error: "), "{err}");
        for m in messages {
            assert!(err.contains(m), "{vary}: expected {m:?} in {err}");
        }
        assert!(!out.exists(), "{vary}: output was created");
    }
    // The same for --emit-slurm.
    let mut args = vec![
        "sweep",
        SCENE,
        "--vary",
        "fluid.viscosity=0.1,-1",
        "--emit-slurm",
        path(&out),
    ];
    args.extend(SHORT);
    let o = ibvessel(&args);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!out.exists());
}

fn run_task(script: &Path, task: &str) -> Output {
    Command::new("bash")
        .arg(script)
        .env("SLURM_ARRAY_TASK_ID", task)
        .env("IBVESSEL", env!("CARGO_BIN_EXE_ibvessel"))
        .env_remove("SLURM_CPUS_PER_TASK")
        .output()
        .expect("bash runs")
}

#[test]
fn the_slurm_script_runs_by_hand_and_collect_matches_a_local_sweep() {
    let tmp = tempfile::tempdir().unwrap();
    let emit = tmp.path().join("cluster");
    let local = tmp.path().join("local");
    let vary = ["--vary", "fluid.viscosity=0.1,0.2"];
    let mut args = vec!["sweep", SCENE, "--emit-slurm", path(&emit), "--quiet"];
    args.extend(vary);
    args.extend(SHORT);
    let o = ibvessel(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));

    let names = ["fluid.viscosity=0.1", "fluid.viscosity=0.2"];
    let listed = std::fs::read_to_string(emit.join("variants.txt")).unwrap();
    assert_eq!(listed.lines().collect::<Vec<_>>(), names);
    for name in names {
        let scene =
            std::fs::read_to_string(emit.join("scenes").join(format!("{name}.toml"))).unwrap();
        assert!(scene.contains("end = 0.25"), "{scene}");
        assert!(scene.contains("fields = false"), "{scene}");
    }
    let script_path = emit.join("sweep.slurm");
    let script = std::fs::read_to_string(&script_path).unwrap();
    assert!(script.starts_with("#!/bin/bash\n"));
    assert!(script.contains("\n#SBATCH --array=0-1\n"), "{script}");
    assert!(script.contains("SLURM_ARRAY_TASK_ID"));
    assert!(emit.join("sweep.json").is_file());
    // Emitting twice into one folder would mix two sweeps' runs.
    let o = ibvessel(&args);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("already holds a sweep"),
        "{}",
        stderr(&o)
    );

    // Task 0 only: the other variant has no result yet.
    let o = run_task(&script_path, "0");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(emit
        .join("runs")
        .join(names[0])
        .join("summary.json")
        .is_file());
    let o = ibvessel(&["sweep", "--collect", path(&emit), "--quiet"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let (header, rows) = read_csv(&emit.join("sweep.csv"));
    assert_eq!(record(&header, &rows[0])["status"], "ok");
    assert_eq!(record(&header, &rows[1])["status"], "missing");

    let o = run_task(&script_path, "1");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = run_task(&script_path, "2");
    assert_eq!(o.status.code(), Some(2), "no task 2: {}", stderr(&o));
    let o = ibvessel(&["sweep", "--collect", path(&emit), "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));

    // The same sweep on this machine gives the same table, timings and folders aside.
    let mut args = vec!["sweep", SCENE, "--out", path(&local), "--quiet"];
    args.extend(vary);
    args.extend(SHORT);
    let o = ibvessel(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (h_emit, r_emit) = read_csv(&emit.join("sweep.csv"));
    let (h_local, r_local) = read_csv(&local.join("sweep.csv"));
    assert_eq!(h_emit, h_local);
    assert_eq!(r_emit.len(), 2);
    for ((re, rl), name) in r_emit.iter().zip(&r_local).zip(names) {
        let (e, l) = (record(&h_emit, re), record(&h_local, rl));
        for column in h_emit.iter().map(String::as_str) {
            match column {
                "dir" => {
                    assert_eq!(e[column], format!("runs/{name}"));
                    assert_eq!(l[column], name);
                }
                c if c.starts_with("wall_seconds") => {}
                c => assert_eq!(e[c], l[c], "{name}: {c}"),
            }
        }
    }
}
