//! `ibvessel compare`: the figures from synthetic run folders with known sinusoids (exact
//! values), the files and their formats, one end-to-end run of two short real scenes, and bad
//! input (exit 2, nothing written).

mod common;
use common::*;

use std::collections::HashMap;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use ibvessel::compare::table::{DtLimit, FinishedRun};
use ibvessel::compare::{self, Treatment};

/// Samples per period of the synthetic runs.
const N: usize = 200;
const W: f64 = 2.0 * PI;
/// The diameter lags the pressure by ten samples: a counterclockwise loop of known area.
const LAG: f64 = 2.0 * PI * 10.0 / N as f64;

const HEADER: &str = "t,kinetic_energy,max_velocity,max_divergence,pressure_cycles,helmholtz_cycles,rel_l2_error,diameter,p_transmural,p_target,v_up,v_up_target,v_dw,v_dw_target,q_up,q_dw,v_mid,wall_disp_mid,lumen_area";

/// The signals of a synthetic run at time t: (diameter, p_transmural, p_target, q_dw, v_mid).
type Signals = fn(f64) -> (f64, f64, f64, f64, f64);

/// Reference: D = 1 + 0.1 sin(ωt − φ), p = 100 + 20 sin ωt, target 2 mmHg above it,
/// q_dw = 5 + 3 sin ωt, v_mid = −10 sin ωt.
fn reference(t: f64) -> (f64, f64, f64, f64, f64) {
    let s = (W * t).sin();
    let p = 100.0 + 20.0 * s;
    (
        1.0 + 0.1 * (W * t - LAG).sin(),
        p,
        p + 2.0,
        5.0 + 3.0 * s,
        -10.0 * s,
    )
}

/// The diameter leads the pressure (clockwise loop); v_mid 0.5 cm/s above the reference.
fn leading(t: f64) -> (f64, f64, f64, f64, f64) {
    let (_, p, target, q, v) = reference(t);
    (1.0 + 0.1 * (W * t + LAG).sin(), p, target, q, v + 0.5)
}

/// v_mid differs from the reference by 4 cos ωt.
fn cosine(t: f64) -> (f64, f64, f64, f64, f64) {
    let (d, p, target, q, v) = reference(t);
    (d, p, target, q, v + 4.0 * (W * t).cos())
}

/// Writes a run folder: `cycles` periods of 1 s at N samples each, and its summary.
fn write_run(dir: &Path, cycles: usize, signals: Signals, summary: serde_json::Value) {
    std::fs::create_dir_all(dir).unwrap();
    let mut csv = format!("{HEADER}\n");
    for k in 0..=cycles * N {
        let t = k as f64 / N as f64;
        let (d, p, target, q, v) = signals(t);
        csv.push_str(&format!(
            "{t:e},1,1,0,1,2,,{d:e},{p:e},{target:e},0,0,0,0,0,{q:e},{v:e},0,1\n"
        ));
    }
    std::fs::write(dir.join("series.csv"), csv).unwrap();
    std::fs::write(dir.join("summary.json"), summary.to_string()).unwrap();
}

fn summary(name: &str, cycles: usize) -> serde_json::Value {
    let t_end = cycles as f64;
    serde_json::json!({
        "scene": name, "cells": [16, 64], "dt": 1e-3, "t_end": t_end, "steps": 1000 * cycles,
        "wall_seconds": 6.0 * t_end, "wall_seconds_per_simulated_second": 6.0,
        "period": 1.0, "dt_limit": 2e-3, "dt_limit_reason": "test",
    })
}

/// Three folders: the reference (2 cycles), the leading diameter (2 cycles), the cosine
/// difference (3 cycles, older summary without dt_limit and period, with a scene.toml).
fn three_runs(root: &Path) -> [PathBuf; 3] {
    let dirs = [root.join("a"), root.join("b"), root.join("c")];
    write_run(&dirs[0], 2, reference, summary("ref", 2));
    write_run(&dirs[1], 2, leading, summary("lead", 2));
    let mut old = summary("cos", 3);
    let o = old.as_object_mut().unwrap();
    for k in [
        "dt_limit",
        "dt_limit_reason",
        "period",
        "wall_seconds_per_simulated_second",
    ] {
        o.remove(k);
    }
    write_run(&dirs[2], 3, cosine, old);
    std::fs::write(
        dirs[2].join("scene.toml"),
        "[time]\ndt = 1e-3\ncycles = 3\n",
    )
    .unwrap();
    dirs
}

fn close(a: f64, b: f64) {
    assert!((a - b).abs() <= 1e-10 * b.abs().max(1.0), "{a} is not {b}");
}

#[test]
fn figures_match_the_known_signals() {
    let tmp = tempfile::tempdir().unwrap();
    let dirs = three_runs(tmp.path());
    let treatments: Vec<Treatment> = dirs
        .iter()
        .map(|d| Treatment {
            folder: FinishedRun::read(d).unwrap(),
            source: d.display().to_string(),
        })
        .collect();
    let rows = compare::rows(&treatments).unwrap();
    let (a, b, c) = (&rows[0], &rows[1], &rows[2]);

    // The last full cycle: [1, 2] for two cycles, [2, 3] for three.
    assert_eq!((a.window, a.full_cycle), ((1.0, 2.0), true));
    assert_eq!(c.window, (2.0, 3.0));
    // The diameter peaks on samples (the lag is ten samples): (1.1 − 0.9)/0.9.
    close(a.diameter_change_percent, 0.2 / 0.9 * 100.0);
    close(a.p_systolic, 120.0);
    close(a.p_diastolic, 80.0);
    close(a.p_rms_error, 2.0);
    close(a.systolic_pressure_ratio.unwrap(), 120.0 / 122.0);
    // The loop is an affine image of the regular N-gon: (N/2) sin(2π/N) · P a sin φ, positive
    // (counterclockwise) when the diameter lags, negative when it leads.
    let area = 0.5 * N as f64 * (2.0 * PI / N as f64).sin() * 20.0 * 0.1 * LAG.sin();
    close(a.loop_area, area);
    close(b.loop_area, -area);
    close(a.q_mean, 5.0);
    close(a.q_peak, 8.0);
    assert!(a.v_mid_mean.abs() < 1e-12, "{}", a.v_mid_mean);
    // RMS differences from the first run, phase-aligned on each run's own last cycle.
    assert_eq!(a.v_mid_rms_diff, Some(0.0));
    close(b.v_mid_rms_diff.unwrap(), 0.5);
    close(c.v_mid_rms_diff.unwrap(), 4.0 / 2f64.sqrt());
    // Run figures from summary.json.
    assert_eq!((a.cells(), a.steps), (Some(1024), Some(2000)));
    close(a.wall_per_simulated.unwrap(), 6.0);
    close(c.wall_per_simulated.unwrap(), 6.0); // wall_seconds / t_end
    assert_eq!(a.dt_limit, DtLimit::Limit(2e-3, "test".into()));
    assert_eq!(c.dt_limit, DtLimit::Unknown);
    assert!(
        c.notes.iter().any(|n| n.contains("dt_limit")),
        "{:?}",
        c.notes
    );
    assert_eq!(c.period, 1.0, "from scene.toml (schema default)");
}

#[test]
fn a_run_shorter_than_a_period_is_flagged() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("short");
    let mut s = summary("short", 1);
    s["period"] = 2.0.into();
    write_run(&dir, 1, reference, s);
    let t = Treatment {
        folder: FinishedRun::read(&dir).unwrap(),
        source: "x".into(),
    };
    let rows = compare::rows(std::slice::from_ref(&t)).unwrap();
    assert!(!rows[0].full_cycle);
    assert_eq!(rows[0].window, (0.0, 1.0));
    let md = String::from_utf8(
        compare::build(&[t])
            .unwrap()
            .into_iter()
            .find(|(n, _)| *n == compare::MD_FILE)
            .unwrap()
            .1,
    )
    .unwrap();
    assert!(md.contains("shorter than one period"), "{md}");
}

/// `comparison.csv` as rows of column → value (no field of these tests is quoted).
fn read_table(file: &Path) -> Vec<HashMap<String, String>> {
    let text = std::fs::read_to_string(file).expect("comparison.csv exists");
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            let fields: Vec<&str> = l.split(',').collect();
            assert_eq!(fields.len(), header.len(), "{l}");
            header
                .iter()
                .cloned()
                .zip(fields.iter().map(|f| f.to_string()))
                .collect()
        })
        .collect()
}

fn assert_outputs(out: &Path, rows: usize) -> Vec<HashMap<String, String>> {
    for png in [
        "diameter.png",
        "pressure.png",
        "outlet_flow.png",
        "mid_velocity.png",
    ] {
        let bytes = std::fs::read(out.join(png)).unwrap_or_else(|e| panic!("{png}: {e}"));
        assert!(bytes.len() > 1000, "{png}: {} bytes", bytes.len());
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{png} is a PNG");
    }
    let md = std::fs::read_to_string(out.join("comparison.md")).unwrap();
    assert!(
        md.contains("## Definitions") && md.contains("## Inputs"),
        "{md}"
    );
    let table = read_table(&out.join("comparison.csv"));
    assert_eq!(table.len(), rows);
    // No temporary file is left behind.
    let leftovers: Vec<_> = std::fs::read_dir(out)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    table
}

#[test]
fn cli_compares_folders() {
    let tmp = tempfile::tempdir().unwrap();
    let dirs = three_runs(tmp.path());
    let out = tmp.path().join("cmp");
    let o = ibvessel(&[
        "compare",
        path(&dirs[0]),
        path(&dirs[1]),
        path(&dirs[2]),
        "--out",
        path(&out),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = assert_outputs(&out, 3);
    let num = |r: usize, c: &str| -> f64 { table[r][c].parse().unwrap() };
    assert_eq!(table[0]["treatment"], "ref");
    close(num(0, "diameter_change_percent"), 0.2 / 0.9 * 100.0);
    assert!(num(0, "loop_area_mmhg_cm") > 0.0 && num(1, "loop_area_mmhg_cm") < 0.0);
    close(num(1, "v_mid_rms_diff_cm_s"), 0.5);
    close(num(0, "wall_seconds_per_simulated_second"), 6.0);
    assert_eq!(table[0]["cells"], "1024");
    assert_eq!(table[0]["dt_limit_s"], "0.002");
    assert_eq!(table[2]["dt_limit_s"], "", "an older summary: unknown");
    assert_eq!(table[0]["full_cycle"], "true");
    let md = std::fs::read_to_string(out.join("comparison.md")).unwrap();
    assert!(md.contains("**cos**: summary.json has no dt_limit"), "{md}");
}

/// Two real scenes, 100 steps each at 32×128 (the quick overrides of the abnormal scenes).
#[test]
fn cli_runs_two_short_scenes_and_reads_them_back() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("cmp");
    let quick = [
        "--set",
        "time.cycles=0.01",
        "--set",
        "output.fields=false",
        "--set",
        "domain.cells=[32,128]",
        "--set",
        "time.dt=1e-4",
        "--set",
        "driving.alpha=5e5",
        "--set",
        "wall.initial_pressure=35",
    ];
    let mut args = vec![
        "compare",
        "cases/normal_quick.toml",
        "cases/stenosis_symmetric.toml",
        "--jobs",
        "2",
        "--out",
        path(&out),
        "--quiet",
    ];
    args.extend(quick);
    let o = ibvessel(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = assert_outputs(&out, 2);
    assert_eq!(table[0]["treatment"], "normal_quick");
    assert_eq!(table[1]["treatment"], "stenosis_symmetric");
    assert_eq!(table[0]["full_cycle"], "false");
    assert_eq!(table[0]["cells"], "4096");
    assert_eq!(table[0]["steps"], "100");
    assert_eq!(table[0]["v_mid_rms_diff_cm_s"], "0");
    let limit: f64 = table[0]["dt_limit_s"].parse().expect("run writes dt_limit");
    assert!(limit > 0.0);
    let md = std::fs::read_to_string(out.join("comparison.md")).unwrap();
    assert!(md.contains("shorter than one period"), "{md}");

    // The run folders are inputs too: reading them back gives the same figures.
    let again = tmp.path().join("again");
    let o = ibvessel(&[
        "compare",
        path(&out.join("normal_quick")),
        path(&out.join("stenosis_symmetric")),
        "--out",
        path(&again),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let reread = assert_outputs(&again, 2);
    for (a, b) in table.iter().zip(&reread) {
        for (k, v) in a {
            if k != "dir" {
                assert_eq!(&b[k], v, "{k}");
            }
        }
    }
}

/// Runs compare on `inputs` and expects exit 2, a message containing every `needles`, and no
/// output folder.
fn refused(inputs: &[&str], needles: &[&str]) {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("cmp");
    let mut args = vec!["compare"];
    args.extend(inputs);
    args.extend(["--out", path(&out)]);
    let o = ibvessel(&args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for n in needles {
        assert!(err.contains(n), "{n:?} not in {err}");
    }
    assert!(!out.exists(), "nothing is written on bad input");
}

#[test]
fn bad_input_is_refused_before_anything_is_written() {
    let tmp = tempfile::tempdir().unwrap();
    let dirs = three_runs(tmp.path());
    let good = path(&dirs[0]);

    let nowhere = tmp.path().join("nowhere");
    refused(
        &[good, path(&nowhere)],
        &["nowhere", "no such file or folder"],
    );
    let plain = dirs[0].join("series.csv");
    refused(
        &[good, path(&plain)],
        &["series.csv", "neither a scene file"],
    );

    let no_summary = tmp.path().join("no_summary");
    write_run(&no_summary, 1, reference, summary("x", 1));
    std::fs::remove_file(no_summary.join("summary.json")).unwrap();
    refused(
        &[good, path(&no_summary)],
        &["no_summary/summary.json", "missing"],
    );

    let malformed = tmp.path().join("malformed");
    write_run(&malformed, 1, reference, summary("x", 1));
    let text = std::fs::read_to_string(malformed.join("series.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[2] = lines[2].replacen(",1,1,0,", ",1,zz,0,", 1);
    std::fs::write(malformed.join("series.csv"), lines.join("\n")).unwrap();
    refused(
        &[good, path(&malformed)],
        &[
            "malformed/series.csv:3:",
            "column 3 (max_velocity)",
            "\"zz\"",
        ],
    );

    let no_column = tmp.path().join("no_column");
    write_run(&no_column, 1, reference, summary("x", 1));
    let text = std::fs::read_to_string(no_column.join("series.csv")).unwrap();
    std::fs::write(
        no_column.join("series.csv"),
        text.replacen(",v_mid,", ",v_middle,", 1),
    )
    .unwrap();
    refused(&[path(&no_column)], &["no_column/series.csv", "\"v_mid\""]);

    let bad_json = tmp.path().join("bad_json");
    write_run(&bad_json, 1, reference, summary("x", 1));
    std::fs::write(bad_json.join("summary.json"), "{\"scene\": \n").unwrap();
    refused(
        &[path(&bad_json)],
        &["bad_json/summary.json:", "not valid JSON"],
    );

    // A scene that does not validate: the override's error, exit 2, nothing run.
    refused(
        &[
            good,
            "cases/normal_quick.toml",
            "--set",
            "fluid.viscosity=-1",
        ],
        &["fluid.viscosity"],
    );
}
