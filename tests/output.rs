//! A run writes a loadable, tidy run folder: `fields.pvd` lists every `fields/NNNNNN.vtr`,
//! `walls.pvd` every `walls/NNNNNN.vtp`, each with its time as field data. With
//! `IBVESSEL_PYTHON` pointing at a Python that has the `vtk` wheel (`.ci/run` sets it up), the
//! files are also read back with VTK's own readers, and a run killed at random moments leaves
//! only files that load.

use std::path::{Path, PathBuf};
use std::process::Command;

fn ibvessel() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ibvessel"))
}

fn run_scene(dir: &Path) {
    let status = ibvessel()
        .args([
            "run",
            "cases/flows/taylor_green.toml",
            "--quiet",
            "--set",
            "domain.cells=[16,16]",
            "--set",
            "time.end=0.1",
            "--set",
            "output.fields_every=0.05",
            "--set",
            r#"output.fields=["velocity","pressure","vorticity","divergence"]"#,
            "--out",
        ])
        .arg(dir)
        .status()
        .expect("run ibvessel");
    assert!(status.success());
}

/// The files a `.pvd` lists, with their times.
fn pvd_entries(pvd: &Path) -> Vec<(f64, String)> {
    let text = std::fs::read_to_string(pvd).unwrap();
    assert!(
        text.trim_end().ends_with("</VTKFile>"),
        "{pvd:?} is cut: {text}"
    );
    text.split("<DataSet ")
        .skip(1)
        .map(|e| {
            let attr = |name: &str| {
                e.split(&format!("{name}=\""))
                    .nth(1)
                    .and_then(|s| s.split('"').next())
                    .unwrap_or_else(|| panic!("{pvd:?}: entry without {name}: {e}"))
                    .to_string()
            };
            (attr("timestep").parse().unwrap(), attr("file"))
        })
        .collect()
}

fn all_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            out.extend(all_files(&path));
        } else {
            out.push(path);
        }
    }
    out
}

/// Runs `tools/check_vtk.py ARGS` under `IBVESSEL_PYTHON`; None when it is not set.
fn check_vtk(args: &[&std::ffi::OsStr]) -> Option<String> {
    let python = std::env::var("IBVESSEL_PYTHON").ok()?;
    let out = Command::new(python)
        .arg("tools/check_vtk.py")
        .args(args)
        .output()
        .expect("run the VTK check");
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    Some(String::from_utf8_lossy(&out.stdout).into_owned())
}

#[test]
fn vtk_series_is_complete_and_loadable() {
    let dir = tempfile::tempdir().unwrap();
    run_scene(dir.path());
    let entries = pvd_entries(&dir.path().join("fields.pvd"));
    let times: Vec<f64> = entries.iter().map(|e| e.0).collect();
    assert_eq!(times, [0.0, 0.05, 0.1], "frames at k·every and the end");
    for (k, (_, f)) in entries.iter().enumerate() {
        assert_eq!(f, &format!("fields/{k:06}.vtr"));
        let text = std::fs::read_to_string(dir.path().join(f)).unwrap();
        assert!(
            text.contains("RectilinearGrid")
                && text.contains("WholeExtent=\"0 16 0 16 0 0\"")
                && text.contains("compressor=\"vtkZLibDataCompressor\"")
                && text.contains("Name=\"TimeValue\""),
            "{f}"
        );
        for name in ["velocity", "pressure", "vorticity", "divergence"] {
            assert!(
                text.contains(&format!("Name=\"{name}\"")),
                "{f} lacks {name}"
            );
        }
        assert!(
            !text.contains("Name=\"force\""),
            "{f}: force was not asked for"
        );
    }
    // No temporary files are left behind, and nothing outside the layout.
    for path in all_files(dir.path()) {
        let name = path.strip_prefix(dir.path()).unwrap().to_string_lossy();
        assert!(!name.ends_with(".tmp"), "leftover {name}");
        assert!(
            [
                "scene.toml",
                "series.csv",
                "summary.json",
                "fields.pvd",
                "log.txt"
            ]
            .contains(&&*name)
                || name.starts_with("fields/")
                || name.starts_with("plots/"),
            "unexpected {name}"
        );
    }
    let log = std::fs::read_to_string(dir.path().join("log.txt")).unwrap();
    assert!(
        log.starts_with("ibvessel: taylor_green") && log.contains("max_divergence: "),
        "{log}"
    );
    assert!(dir.path().join("plots/exact_error.png").is_file());
    let pvd = dir.path().join("fields.pvd");
    if let Some(json) = check_vtk(&["--json".as_ref(), pvd.as_os_str()]) {
        // VTK's decoding agrees with vtkio's (two independent readers of the same bytes).
        let report: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_vtk_decodes_like_vtkio(dir.path(), &entries, &report);
    }
}

/// Equal up to serde_json's float parsing, which may land one ulp off the shortest
/// representation Python printed (serde_json without `float_roundtrip`).
fn same_number(json: &serde_json::Value, value: f64) -> bool {
    let parsed = json.as_f64().unwrap();
    (parsed - value).abs() <= 2.0 * f64::EPSILON * value.abs()
}

/// The scalar cell arrays' ranges as the writer recorded them from the in-memory values
/// (`RangeMin`/`RangeMax` of each `<DataArray>`, shortest round-trip decimals): vtkio 0.7
/// reads no cell data back from a `.vtr`.
fn written_ranges(text: &str) -> Vec<(String, Option<(f64, f64)>)> {
    let attr = |tag: &str, name: &str| {
        tag.split(&format!(" {name}=\""))
            .nth(1)
            .and_then(|s| s.split('"').next())
            .map(str::to_string)
    };
    let cells = text.split("<CellData").nth(1).unwrap_or("");
    let cells = cells.split("</CellData>").next().unwrap_or("");
    cells
        .split("<DataArray")
        .skip(1)
        .filter_map(|tag| {
            let tag = tag.split('>').next()?;
            let name = attr(tag, "Name")?;
            let scalar = attr(tag, "NumberOfComponents").is_none();
            let range = (|| {
                let lo = attr(tag, "RangeMin")?.parse().ok()?;
                Some((lo, attr(tag, "RangeMax")?.parse().ok()?))
            })();
            Some((name, range.filter(|_| scalar)))
        })
        .collect()
}

/// VTK's decoding (`check_vtk.py --json`) agrees with what was written for every frame of a
/// series: each cell and point array's tuples, minimum and maximum per component, against
/// vtkio's reading of the same bytes (poly data) or the writer's recorded ranges (`.vtr`,
/// scalar arrays; vectors by their tuples).
fn assert_vtk_decodes_like_vtkio(
    dir: &Path,
    entries: &[(f64, String)],
    report: &serde_json::Value,
) {
    use vtkio::model::{Attribute, DataSet, Piece};
    let frames = report.as_array().unwrap();
    assert_eq!(frames.len(), entries.len());
    for (frame, (_, file)) in frames.iter().zip(entries) {
        let seen_arrays = frame["arrays"].as_object().unwrap();
        let vtk = vtkio::Vtk::import(dir.join(file)).unwrap();
        let data = match vtk.data {
            DataSet::RectilinearGrid { extent, .. } => {
                let vtkio::model::Extent::Ranges(r) = extent else {
                    panic!("{file}: extent")
                };
                let cells = (r[0].end() - r[0].start()) * (r[1].end() - r[1].start());
                let text = std::fs::read_to_string(dir.join(file)).unwrap();
                let written = written_ranges(&text);
                assert_eq!(written.len(), seen_arrays.len(), "{file}: every array");
                for (name, range) in written {
                    let seen = &seen_arrays[&name];
                    assert_eq!(seen["tuples"].as_i64(), Some(cells as i64), "{file} {name}");
                    if let Some((lo, hi)) = range {
                        assert!(same_number(&seen["min"][0], lo), "{file} {name} min");
                        assert!(same_number(&seen["max"][0], hi), "{file} {name} max");
                    }
                }
                continue;
            }
            DataSet::PolyData { pieces, .. } => match pieces.into_iter().next() {
                Some(Piece::Inline(p)) => p.data,
                _ => panic!("{file}: no inline piece"),
            },
            _ => panic!("{file}: neither a rectilinear grid nor poly data"),
        };
        let mut compared = 0;
        for a in data.cell.iter().chain(&data.point) {
            let Attribute::DataArray(d) = a else {
                continue;
            };
            let values: Vec<f64> = d.data.clone().cast_into::<f64>().unwrap();
            let n = d.elem.num_comp() as usize;
            let seen = &seen_arrays[&d.name];
            assert_eq!(
                seen["tuples"].as_u64().unwrap() as usize,
                values.len() / n,
                "{file} {}",
                d.name
            );
            for c in 0..n {
                let col = values.iter().skip(c).step_by(n);
                let max = col.clone().cloned().fold(f64::NEG_INFINITY, f64::max);
                let min = col.cloned().fold(f64::INFINITY, f64::min);
                assert!(same_number(&seen["max"][c], max), "{file} {} max", d.name);
                assert!(same_number(&seen["min"][c], min), "{file} {} min", d.name);
            }
            compared += 1;
        }
        assert_eq!(compared, seen_arrays.len(), "{file}: every array");
    }
}

/// A short vessel run (massive walls) with frames every 0.02 s.
fn vessel_run(dir: &Path, cycles: &str) -> Command {
    let mut cmd = ibvessel();
    cmd.args([
        "run",
        "cases/normal_quick.toml",
        "--quiet",
        "--set",
        &format!("time.cycles={cycles}"),
        "--set",
        "output.fields_every=0.02",
        "--set",
        "output.series_every=1",
        "--set",
        r#"output.fields=["velocity","pressure","vorticity","bending_force"]"#,
        "--out",
    ])
    .arg(dir);
    cmd
}

#[test]
fn wall_frames_hold_segments_targets_stretch_and_massive_points() {
    let dir = tempfile::tempdir().unwrap();
    assert!(vessel_run(dir.path(), "0.04").status().unwrap().success());
    let entries = pvd_entries(&dir.path().join("walls.pvd"));
    assert_eq!(entries.len(), 3, "t = 0, 0.02, 0.04");
    let text = std::fs::read_to_string(dir.path().join(&entries[2].1)).unwrap();
    for name in [
        "TimeValue",
        "segment_names",
        "segment",
        "target",
        "stretch",
        "displacement",
        "force",
        "bending_force",
        "wss",
        "massive",
    ] {
        assert!(text.contains(&format!("Name=\"{name}\"")), "lacks {name}");
    }
    assert!(
        !text.contains("Name=\"tension\""),
        "tension was not asked for"
    );
    let walls = dir.path().join("walls.pvd");
    let arrays = ["segment", "target", "stretch", "bending_force", "wss"].map(std::ffi::OsStr::new);
    let mut args = vec![walls.as_os_str()];
    args.extend(arrays.iter());
    check_vtk(&args);
    if let Some(json) = check_vtk(&["--json".as_ref(), walls.as_os_str()]) {
        let report: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_vtk_decodes_like_vtkio(dir.path(), &entries, &report);
        let last = &report[2];
        // Two walls and their massive arteries; five named segments per wall.
        assert_eq!(last["cells"], 4, "{last}");
        let names = last["field"]["segment_names"].as_array().unwrap();
        assert_eq!(names.len(), 10);
        assert_eq!(names[2], "left/artery");
        assert_eq!(last["arrays"]["segment"]["max"][0], 9.0);
        let stretch = last["arrays"]["stretch"]["max"][0].as_f64().unwrap();
        assert!(stretch > 0.0 && stretch < 0.05, "|Y − X| = {stretch} cm");
    }
    // The periodic box's regions: driving regions and probes closed, the section a line.
    if let Some(vtk) = poly_cells_by_vtk(&dir.path().join("regions.vtp")) {
        let names = vtk["field"]["region_names"].as_array().unwrap();
        let kinds = vtk["field"]["kind_names"].as_array().unwrap();
        let seen: Vec<(String, String, usize)> = vtk["cells"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| {
                let name = names[c["region"].as_f64().unwrap() as usize]
                    .as_str()
                    .unwrap();
                let kind = kinds[c["kind"].as_f64().unwrap() as usize]
                    .as_str()
                    .unwrap();
                (
                    name.into(),
                    kind.into(),
                    c["points"].as_array().unwrap().len(),
                )
            })
            .collect();
        let expect = |n: &str, k: &str, p: usize| (n.to_string(), k.to_string(), p);
        assert_eq!(
            seen[..4],
            [
                expect("driving_up", "driving", 5),
                expect("driving_dw", "driving", 5),
                expect("probe_in", "probe", 5),
                expect("probe_ex_0", "probe", 5),
            ]
        );
        assert_eq!(seen.last(), Some(&expect("mid_section", "section", 2)));
    }
}

/// Small deterministic pseudo-random delays (no rand dependency): a linear congruential
/// sequence seeded from the clock, so every test run kills at different moments.
fn delays(n: usize, lo_ms: u64, hi_ms: u64) -> Vec<u64> {
    let mut s = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .subsec_nanos() as u64;
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            lo_ms + (s >> 33) % (hi_ms - lo_ms)
        })
        .collect()
}

#[test]
fn a_run_killed_at_any_moment_leaves_loadable_files() {
    let mut frames_seen = 0;
    for (trial, ms) in delays(4, 400, 4000).into_iter().enumerate() {
        let dir = tempfile::tempdir().unwrap();
        let mut child = vessel_run(dir.path(), "1").spawn().unwrap();
        std::thread::sleep(std::time::Duration::from_millis(ms));
        child.kill().unwrap(); // SIGKILL on Unix
        child.wait().unwrap();
        let note = format!("trial {trial}, killed after {ms} ms");
        // series.csv: every whole line is a row of the header's width.
        if let Ok(text) = std::fs::read_to_string(dir.path().join("series.csv")) {
            let whole = ibvessel::output::series::complete_lines(&text);
            let mut lines = whole.lines();
            if let Some(header) = lines.next() {
                let width = header.split(',').count();
                for l in lines {
                    assert_eq!(l.split(',').count(), width, "{note}: row {l}");
                }
                ibvessel::compare::series::Series::read(&dir.path().join("series.csv"))
                    .unwrap_or_else(|e| panic!("{note}: {e}"));
            }
        }
        for (pvd, array) in [("fields.pvd", "vorticity"), ("walls.pvd", "stretch")] {
            let path = dir.path().join(pvd);
            if !path.exists() {
                continue;
            }
            for (_, f) in pvd_entries(&path) {
                frames_seen += 1;
                let file = dir.path().join(&f);
                vtkio::Vtk::import(&file).unwrap_or_else(|e| panic!("{note}: {f}: {e}"));
            }
            check_vtk(&[path.as_os_str(), array.as_ref()]);
        }
        eprintln!("{note}: ok");
    }
    assert!(
        frames_seen > 0,
        "no trial got as far as a frame: the kills test nothing"
    );
}

/// Width, height and the number of distinct colours of a PNG.
fn png_stats(path: &Path) -> (u32, u32, usize) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let bytes = &buf[..info.buffer_size()];
    let step = info.color_type.samples();
    let colours: std::collections::HashSet<&[u8]> = bytes.chunks(step).collect();
    (info.width, info.height, colours.len())
}

#[test]
fn a_vessel_run_draws_its_plots_unless_told_not_to() {
    let dir = tempfile::tempdir().unwrap();
    // One short cycle (period 0.1 s) so that the last-cycle plots have a cycle.
    let run = |out: &Path, extra: &[&str]| {
        let status = ibvessel()
            .args(["run", "cases/normal_quick.toml", "--quiet"])
            .args(["--set", "time.period=0.1", "--set", "time.cycles=1"])
            .args(["--set", "output.fields=false"])
            .args(extra)
            .arg("--out")
            .arg(out)
            .status()
            .unwrap();
        assert!(status.success());
    };
    run(dir.path(), &[]);
    for name in [
        "kinetic_energy",
        "diameter",
        "wall_displacement",
        "transmural_pressure",
        "inlet_outlet_velocity",
        "pressure_diameter_loop",
        "tawss",
        "osi",
    ] {
        let path = dir.path().join("plots").join(format!("{name}.png"));
        let size = std::fs::metadata(&path)
            .unwrap_or_else(|_| panic!("{name}.png missing"))
            .len();
        let (w, h, colours) = png_stats(&path);
        assert!(size > 10_000, "{name}.png: {size} bytes");
        assert_eq!((w, h), (1000, 600), "{name}.png");
        assert!(colours > 20, "{name}.png has {colours} colours");
    }
    // No exact solution: no error plot.
    assert!(!dir.path().join("plots/exact_error.png").exists());
    let off = dir.path().join("off");
    run(&off, &["--set", "output.plots=false"]);
    assert!(!off.join("plots").exists());
}

#[test]
fn a_wrong_fields_value_is_refused_before_any_output() {
    let dir = tempfile::tempdir().unwrap();
    for (value, says) in [
        (r#"output.fields=["vort"]"#, "unknown array \"vort\""),
        ("output.fields=3", "true, false or a list of array names"),
    ] {
        let out = dir.path().join("run");
        let o = ibvessel()
            .args([
                "run",
                "cases/flows/taylor_green.toml",
                "--set",
                value,
                "--out",
            ])
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains("output.fields") && err.contains(says), "{err}");
        assert!(!out.exists(), "{value}: output written");
    }
}

#[test]
fn a_womersley_run_plots_its_profiles_at_eight_phases_against_the_exact_one() {
    let dir = tempfile::tempdir().unwrap();
    // Two periods of the 32-cell channel (starts from the exact solution): 1600 steps.
    let status = ibvessel()
        .args(["run", "cases/flows/womersley_channel.toml", "--quiet"])
        .args(["--set", "time.cycles=2", "--set", "output.fields=false"])
        .arg("--out")
        .arg(dir.path())
        .status()
        .unwrap();
    assert!(status.success());
    let s =
        ibvessel::compare::series::Series::read(&dir.path().join("velocity_profiles.csv")).unwrap();
    let col = |n: &str| s.required(n).unwrap().to_vec();
    let (phase, t, x) = (col("phase"), col("t"), col("position"));
    let (computed, exact) = (col("velocity"), col("exact"));
    // Eight profiles at 1.125, 1.25, …, 2.0 s, each across the whole channel (32 cells).
    assert_eq!(s.len(), 8 * 32);
    for r in 0..s.len() {
        let k = r / 32;
        assert_eq!(phase[r], k as f64);
        assert!(
            (t[r] - (1.0 + 0.125 * (k + 1) as f64)).abs() < 1e-9,
            "{}",
            t[r]
        );
    }
    // The exact column is Eq. 23 at the sample's own point and time (the scene's values).
    let w = ibvessel::analysis::exact::Womersley {
        radius: 0.925,
        center: 0.0,
        amplitude: 100.0,
        omega: 2.0 * std::f64::consts::PI,
        rho: 1.05,
        mu: 0.25,
    };
    let peak = exact.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let deviation = |reference: &dyn Fn(usize) -> f64| {
        (0..s.len())
            .map(|r| (computed[r] - reference(r)).abs())
            .fold(0.0f64, f64::max)
            / peak
    };
    for r in 0..s.len() {
        assert!((exact[r] - w.v(x[r], t[r])).abs() < 1e-8 * peak, "row {r}");
    }
    // Computed against exact: measured 1.2e-3 of the peak (16.3 cm/s).
    let error = deviation(&|r| exact[r]);
    assert!(error < 5e-3, "max deviation {error} of the peak");
    // The bound tells phase and sign apart: an eighth of a period off, or the opposite
    // direction, is far outside it.
    let shifted = deviation(&|r| w.v(x[r], t[r] + 0.125));
    let flipped = deviation(&|r| -exact[r]);
    assert!(shifted > 0.3 && flipped > 1.0, "{shifted} {flipped}");
    let png = dir.path().join("plots/velocity_profiles.png");
    let (w, h, colours) = png_stats(&png);
    assert_eq!((w, h), (1000, 600));
    assert!(std::fs::metadata(&png).unwrap().len() > 10_000 && colours > 20);
}

/// Every cell of a poly data file as VTK's own reader sees it: `{cells: [{points, <cell
/// arrays>}], field: {name: [strings]}}`; None without `IBVESSEL_PYTHON`.
fn poly_cells_by_vtk(path: &Path) -> Option<serde_json::Value> {
    let python = std::env::var("IBVESSEL_PYTHON").ok()?;
    let script = r#"
import json, sys, vtk
r = vtk.vtkXMLPolyDataReader(); r.SetFileName(sys.argv[1]); r.Update()
assert r.GetErrorCode() == 0
d = r.GetOutput(); cd = d.GetCellData(); fd = d.GetFieldData()
cells = []
for c in range(d.GetNumberOfCells()):
    cell = d.GetCell(c)
    e = {"points": [list(d.GetPoint(cell.GetPointId(i))[:2]) for i in range(cell.GetNumberOfPoints())]}
    for k in range(cd.GetNumberOfArrays()):
        e[cd.GetArrayName(k)] = cd.GetArray(k).GetValue(c)
    cells.append(e)
field = {}
for k in range(fd.GetNumberOfArrays()):
    a = fd.GetAbstractArray(k)
    field[a.GetName()] = [a.GetVariantValue(i).ToString() for i in range(a.GetNumberOfValues())]
print(json.dumps({"cells": cells, "field": field}))
"#;
    let out = Command::new(python)
        .args(["-c", script])
        .arg(path)
        .output()
        .expect("run VTK's reader");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(serde_json::from_slice(&out.stdout).unwrap())
}

#[test]
fn regions_hold_the_open_vessels_inlet_and_outlet_faces() {
    let dir = tempfile::tempdir().unwrap();
    let sets = [
        "domain.cells=[32,96]",
        "time.dt=1e-4",
        "time.cycles=0.001",
        "output.fields=false",
    ];
    let mut cmd = ibvessel();
    cmd.args(["run", "cases/open_pressure.toml", "--quiet"]);
    for s in sets {
        cmd.args(["--set", s]);
    }
    assert!(cmd.arg("--out").arg(dir.path()).status().unwrap().success());
    // What the regions must be: the model's own faces (32 faces of 0.125 cm over [-2, 2]).
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let loaded = ibvessel::scene::load_scene(Path::new("cases/open_pressure.toml"), &sets).unwrap();
    let model = ibvessel::model::Model::from_scene(&loaded).unwrap();
    let expected = ibvessel::output::regions::outlines(&model);
    let ibvessel::model::Scenario::Open(open) = &model.scenario else {
        panic!("not an open vessel")
    };
    let inlet = &open.boundary.faces.inlet;
    let x = |k: usize| -2.0 + 0.125 * k as f64;
    let inlet_line = expected.iter().find(|o| o.name == "inlet").unwrap();
    assert_eq!(
        inlet_line.points,
        [[x(inlet.start), 12.0], [x(inlet.end), 12.0]]
    );
    let outlet = &open.boundary.outlets[0].faces;
    let outlet_line = expected.iter().find(|o| o.name == "outlet_distal").unwrap();
    assert_eq!(
        outlet_line.points,
        [[x(outlet.start), 0.0], [x(outlet.end), 0.0]]
    );
    // The lumen at the ends is about 2 R = 2 × 0.8525 cm wide; the outlet keeps the wall's
    // kernel reach (2h) inside it.
    assert!((x(inlet.end) - x(inlet.start) - 2.0).abs() < 0.26);
    assert!(x(outlet.start) > x(inlet.start) && x(outlet.end) < x(inlet.end));
    let Some(vtk) = poly_cells_by_vtk(&dir.path().join("regions.vtp")) else {
        eprintln!("IBVESSEL_PYTHON not set: regions.vtp not read back with VTK");
        return;
    };
    let names = vtk["field"]["region_names"].as_array().unwrap();
    let kinds = vtk["field"]["kind_names"].as_array().unwrap();
    let cells = vtk["cells"].as_array().unwrap();
    assert_eq!(cells.len(), expected.len());
    for (cell, o) in cells.iter().zip(&expected) {
        let region = cell["region"].as_f64().unwrap() as usize;
        assert_eq!(names[region], o.name.as_str());
        let kind = cell["kind"].as_f64().unwrap() as usize;
        assert_eq!(kinds[kind], ibvessel::output::regions::KINDS[o.kind]);
        let points: Vec<[f64; 2]> = cell["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
            .collect();
        assert_eq!(points, o.points, "{}", o.name);
    }
    let kind_of = |name: &str| {
        let c = cells
            .iter()
            .find(|c| names[c["region"].as_f64().unwrap() as usize] == name);
        kinds[c.unwrap()["kind"].as_f64().unwrap() as usize].clone()
    };
    assert_eq!(kind_of("inlet"), "inlet");
    assert_eq!(kind_of("outlet_distal"), "outlet");
    assert_eq!(kind_of("exterior_south_1"), "exterior");
}

#[test]
fn solver_statistics_reach_the_summary_and_the_log() {
    let dir = tempfile::tempdir().unwrap();
    let status = ibvessel()
        .args(["run", "cases/normal_quick.toml", "--quiet"])
        .args([
            "--set",
            "time.cycles=0.02",
            "--set",
            "output.series_every=1",
        ])
        .args([
            "--set",
            "output.fields=false",
            "--set",
            "output.plots=false",
        ])
        .arg("--out")
        .arg(dir.path())
        .status()
        .unwrap();
    assert!(status.success());
    let s = ibvessel::compare::series::Series::read(&dir.path().join("series.csv")).unwrap();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    let stats = &summary["solver_statistics"];
    // Every step's row (the first row is the initial state, before any solve).
    let steps = s.len() - 1;
    assert_eq!(stats["steps"], steps as u64);
    assert_eq!(
        (stats["first_step"].as_u64(), stats["last_step"].as_u64()),
        (Some(1), Some(steps as u64))
    );
    for (key, column) in [
        ("pressure_cycles", "pressure_cycles"),
        ("helmholtz_iterations", "helmholtz_cycles"),
    ] {
        let values = &s.column(column).unwrap()[1..];
        let min = values.iter().cloned().fold(f64::INFINITY, f64::min);
        let max = values.iter().cloned().fold(0.0, f64::max);
        let mean = values.iter().sum::<f64>() / steps as f64;
        assert_eq!(stats[key]["min"].as_f64(), Some(min), "{key}");
        assert_eq!(stats[key]["max"].as_f64(), Some(max), "{key}");
        assert!(
            (stats[key]["mean"].as_f64().unwrap() - mean).abs() < 1e-12,
            "{key}"
        );
    }
    let unconverged = s.column("pressure_converged").unwrap()[1..]
        .iter()
        .filter(|&&c| c == 0.0)
        .count();
    assert_eq!(stats["pressure_unconverged"], unconverged as u64);
    let blocks = stats["blocks"].as_array().unwrap();
    assert_eq!(blocks.len(), 10);
    let covered: u64 = blocks.iter().map(|b| b["steps"].as_u64().unwrap()).sum();
    assert_eq!(covered, steps as u64);
    // log.txt: the table, one line per block and one for the run.
    let log = std::fs::read_to_string(dir.path().join("log.txt")).unwrap();
    assert!(
        log.contains("solver statistics per block of steps"),
        "{log}"
    );
    assert_eq!(
        log.lines().filter(|l| l.starts_with("  block ")).count(),
        10
    );
    let run = log.lines().find(|l| l.starts_with("  run ")).unwrap();
    let p = &stats["pressure_cycles"];
    let spread = format!(
        "{}/{:.2}/{}",
        p["min"],
        p["mean"].as_f64().unwrap(),
        p["max"]
    );
    assert!(
        run.contains(&format!("1–{steps}")) && run.contains(&spread),
        "{run}"
    );
    assert!(log.contains("ms per step"), "{log}");
}

/// The folders under `dir` that hold a finished run.
fn run_folders(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| ibvessel::output::RunFolder::is_finished_run(p))
        .collect();
    out.sort();
    out
}

/// A run folder written by `sweep` or `compare` has what `ibvessel run` writes beside its
/// series: log.txt with the header and the solver table, and the plots.
fn assert_like_a_run(folder: &Path, scene: &str, plots: &[&str]) {
    let log = std::fs::read_to_string(folder.join("log.txt"))
        .unwrap_or_else(|_| panic!("{folder:?}: no log.txt"));
    assert!(log.starts_with(&format!("ibvessel: {scene} (")), "{log}");
    assert!(
        log.contains("solver statistics per block") && log.contains(" steps in "),
        "{log}"
    );
    assert!(folder.join("scene.toml").is_file());
    for name in plots {
        let png = folder.join("plots").join(format!("{name}.png"));
        let (_, _, colours) = png_stats(&png);
        assert!(colours > 20, "{png:?}");
    }
}

#[test]
fn sweep_and_compare_runs_get_a_log_and_plots_like_a_run() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("sweep");
    let status = ibvessel()
        .args(["sweep", "cases/flows/poiseuille_body_force.toml", "--quiet"])
        .args(["--vary", "fluid.viscosity=0.1,0.2", "--set", "time.end=1"])
        .arg("--out")
        .arg(&sweep)
        .status()
        .unwrap();
    assert!(status.success());
    let variants = run_folders(&sweep);
    assert_eq!(variants.len(), 2, "{variants:?}");
    for v in &variants {
        let plots = ["kinetic_energy", "exact_error", "velocity_profiles"];
        assert_like_a_run(v, "poiseuille_body_force", &plots);
    }
    let compare = dir.path().join("compare");
    let status = ibvessel()
        .args([
            "compare",
            "cases/normal_quick.toml",
            "cases/stenosis_symmetric.toml",
        ])
        .args(["--quiet", "--jobs", "1"])
        .args(["--set", "time.cycles=0.005", "--set", "output.fields=false"])
        .args(["--set", "domain.cells=[32,128]", "--set", "time.dt=1e-4"])
        .arg("--out")
        .arg(&compare)
        .status()
        .unwrap();
    assert!(status.success());
    let runs = run_folders(&compare);
    assert_eq!(runs.len(), 2, "{runs:?}");
    assert_like_a_run(&runs[0], "normal_quick", &["kinetic_energy", "diameter"]);
    assert_like_a_run(&runs[1], "stenosis_symmetric", &["transmural_pressure"]);
    assert!(runs[0].join("regions.vtp").is_file());
}

#[test]
fn an_unconverged_solve_is_warned_in_the_log_and_counted_in_its_table() {
    let dir = tempfile::tempdir().unwrap();
    // One multigrid cycle per pressure solve cannot reach the tolerance: every step counts
    // (with the guard that would stop the run after 10 such steps off). Multigrid named: the
    // periodic box would take the exact FFT solve.
    let out = ibvessel()
        .args(["run", "cases/normal_quick.toml", "--quiet"])
        .args(["--set", "time.cycles=0.002", "--set", "solver.max_cycles=1"])
        .args(["--set", "solver.pressure=\"multigrid\""])
        .args(["--set", "solver.max_unconverged_steps=0"])
        .args([
            "--set",
            "output.fields=false",
            "--set",
            "output.plots=false",
        ])
        .arg("--out")
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let warning = "warning: a linear solve did not reach its tolerance at step 1";
    // Shown under --quiet too, and kept in log.txt.
    assert!(String::from_utf8_lossy(&out.stderr).contains(warning));
    let log = std::fs::read_to_string(dir.path().join("log.txt")).unwrap();
    assert!(log.lines().any(|l| l.starts_with(warning)), "{log}");
    let run = log.lines().find(|l| l.starts_with("  run ")).unwrap();
    assert!(run.contains("1–20") && run.ends_with("20/0"), "{run}");
}
