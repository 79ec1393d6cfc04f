//! `ibvessel compare INPUT...`: run scenes or read finished output folders, then tabulate and
//! plot them side by side (`src/compare/`, `docs/compare.md`).
//!
//! All input is checked before anything runs or is written: scenes are loaded and assembled,
//! folders are read and parsed. A failed run stops the comparison before any of its files is
//! written, and those files are written all or nothing.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use super::batch::{job_count, run_all, RunResult};
use super::{CliError, CompareArgs};
use crate::compare::table::FinishedRun;
use crate::compare::{self, Treatment};
use crate::model::Model;
use crate::scene::load_scene;
use crate::simulation::interrupt::{exit_status, signal_name};
use crate::simulation::Interrupt;

/// One positional argument, understood.
enum Input {
    /// A scene to run into `dir`.
    Scene {
        path: PathBuf,
        model: Box<Model>,
        dir: PathBuf,
    },
    /// A finished run, already read.
    Folder(Box<FinishedRun>),
}

pub fn compare(args: &CompareArgs) -> Result<u8, CliError> {
    let inputs = classify(args)?;
    check_outputs(args, &inputs)?;
    super::output_folder(&args.out, "--out")?;
    // Ctrl-C or a scheduler's SIGTERM stops the scenes under way with a checkpoint, as in
    // `sweep`; no comparison is written then.
    let interrupt = Interrupt::on_signals()
        .map_err(|e| CliError::failed(format!("cannot catch SIGINT/SIGTERM: {e}")))?;
    let scenes: Vec<(&Model, PathBuf)> = inputs
        .iter()
        .filter_map(|i| match i {
            Input::Scene { model, dir, .. } => Some((model.as_ref(), dir.clone())),
            Input::Folder(_) => None,
        })
        .collect();
    let no_scenes = scenes.is_empty();
    if !no_scenes {
        run_scenes(args, &scenes, &interrupt)?;
    }
    drop(scenes);
    if let Some(signal) = interrupt.requested() {
        return Ok(interrupted(args, signal, no_scenes));
    }
    let mut treatments = Vec::with_capacity(inputs.len());
    for input in inputs {
        treatments.push(match input {
            Input::Folder(folder) => Treatment {
                source: format!("output folder `{}` (read)", folder.dir.display()),
                folder: *folder,
            },
            Input::Scene { path, dir, .. } => {
                // Our own run just wrote this folder; not reading it back is a failure, not
                // bad input.
                let folder = FinishedRun::read(&dir).map_err(CliError::failed)?;
                let sets = if args.set.is_empty() {
                    String::new()
                } else {
                    format!(" with `--set {}`", args.set.join(" --set "))
                };
                Treatment {
                    source: format!(
                        "scene `{}`{sets}, run into `{}`",
                        path.display(),
                        dir.display()
                    ),
                    folder,
                }
            }
        });
    }
    distinct_labels(&mut treatments);
    let files = compare::build(&treatments).map_err(CliError::input)?;
    if let Some(signal) = interrupt.requested() {
        return Ok(interrupted(args, signal, no_scenes));
    }
    compare::write_files(&args.out, &files).map_err(|e| {
        CliError::failed(format!(
            "cannot write the comparison into {}: {e}",
            args.out.display()
        ))
    })?;
    if !args.quiet {
        crate::say_stderr!(
            "ibvessel compare: {} treatments → {}",
            treatments.len(),
            args.out.join(compare::MD_FILE).display()
        );
    }
    Ok(0)
}

/// Sorts the arguments into scenes and folders; every problem is reported, none is run.
fn classify(args: &CompareArgs) -> Result<Vec<Input>, CliError> {
    let mut inputs = Vec::new();
    let mut problems = Vec::new();
    let mut scene_dirs = HashSet::new();
    for path in &args.inputs {
        let input = if path.is_dir() {
            FinishedRun::read(path)
                .map(|f| Input::Folder(Box::new(f)))
                .map_err(|e| e.to_string())
        } else if path.is_file() && path.extension().is_some_and(|e| e == "toml") {
            load_scene(path, &args.set)
                .map_err(|e| e.to_string())
                .and_then(|l| Model::from_scene(&l).map_err(|e| e.to_string()))
                .and_then(|model| {
                    // A run without a vessel writes none of the columns compared; running it
                    // only to fail on its series would waste the run.
                    if matches!(model.scenario, crate::model::Scenario::Plain) {
                        return Err(format!(
                            "{}: the scene has no vessel ([vessel]); compare needs the vessel's series ({})",
                            path.display(),
                            crate::compare::table::REQUIRED_COLUMNS.join(", ")
                        ));
                    }
                    // `[output].dir` is ignored: every run of a comparison goes under --out.
                    let dir = args.out.join(&model.name);
                    if !scene_dirs.insert(dir.clone()) {
                        return Err(format!(
                            "{}: a second scene named \"{}\" would run into the same folder {}; give the scenes different names",
                            path.display(),
                            model.name,
                            dir.display()
                        ));
                    }
                    Ok(Input::Scene {
                        path: path.clone(),
                        model: Box::new(model),
                        dir,
                    })
                })
        } else if path.exists() {
            Err(format!(
                "{}: neither a scene file (.toml) nor a run output folder (with series.csv and summary.json)",
                path.display()
            ))
        } else {
            Err(format!(
                "{}: no such file or folder (expected a scene file .toml or a run output folder)",
                path.display()
            ))
        };
        match input {
            Ok(i) => inputs.push(i),
            Err(m) => problems.push(m),
        }
    }
    if !problems.is_empty() {
        return Err(CliError::input(problems.join("\nerror: ")));
    }
    if !args.set.is_empty() && !inputs.iter().any(|i| matches!(i, Input::Scene { .. })) {
        crate::say_stderr!("warning: --set applies to scenes only, and no scene was given");
    }
    Ok(inputs)
}

/// Every place the comparison writes, checked before anything runs: the comparison files,
/// each scene's run folder, and no scene's run over an input (a scene file, a folder read).
fn check_outputs(args: &CompareArgs, inputs: &[Input]) -> Result<(), CliError> {
    use super::output_paths as paths;
    let flag = "--out";
    paths::can_make_folder(&args.out, flag)?;
    for name in compare::FILES {
        paths::output_file(&args.out.join(name), flag)?;
    }
    for input in inputs {
        let Input::Scene { dir, .. } = input else {
            continue;
        };
        paths::run_folder(dir, flag)?;
        for other in inputs {
            match other {
                Input::Scene { path, .. } => paths::keeps_input_file(path, dir, flag)?,
                Input::Folder(f) => paths::keeps_input_folder(&f.dir, dir, flag)?,
            }
        }
    }
    Ok(())
}

/// The exit status of a comparison a signal stopped, after saying how to go on.
fn interrupted(args: &CompareArgs, signal: i32, no_scenes: bool) -> u8 {
    let resume = if no_scenes {
        String::new()
    } else {
        format!(
            "; each interrupted scene continues with `ibvessel run --resume {}/<scene name>`, then compare its folder",
            args.out.display()
        )
    };
    crate::say_stderr!(
        "ibvessel compare: interrupted by {}: no comparison written{resume}",
        signal_name(signal)
    );
    exit_status(signal)
}

/// Runs the scenes, `--jobs` at a time; any run that does not finish fails the comparison,
/// except for a signal: then the caller reports the interruption.
fn run_scenes(
    args: &CompareArgs,
    scenes: &[(&Model, PathBuf)],
    interrupt: &Interrupt,
) -> Result<(), CliError> {
    let n = scenes.len();
    let jobs = job_count(args.jobs, n);
    for (m, _) in scenes {
        if let Some(limit) = m.binding_dt_limit() {
            if m.dt > limit.dt {
                crate::say_stderr!(
                    "warning: {}: dt = {} s exceeds the binding limit {:.4e} s ({})",
                    m.name,
                    m.dt,
                    limit.dt,
                    limit.reason
                );
            }
        }
    }
    if !args.quiet {
        crate::say_stderr!(
            "ibvessel compare: running {n} scene{}, {jobs} at a time → {}",
            if n == 1 { "" } else { "s" },
            args.out.display()
        );
    }
    let report = |i: usize, k: usize, result: &RunResult, seconds: f64| {
        let name = &scenes[i].0.name;
        match result {
            Ok(_) if !args.quiet => {
                crate::say_stderr!("ibvessel compare: [{k}/{n}] {name}: ok in {seconds:.1} s")
            }
            Ok(_) => {}
            Err((status, message)) => crate::say_stderr!(
                "ibvessel compare: [{k}/{n}] {name}: {}: {message}",
                status.as_str()
            ),
        }
    };
    let results = run_all(scenes, jobs, Some(interrupt), &report);
    if interrupt.requested().is_some() {
        return Ok(());
    }
    let failed: Vec<String> = results
        .into_iter()
        .zip(scenes)
        .filter_map(|(r, (m, dir))| {
            r.err().map(|(status, message)| {
                format!(
                    "{} ({}): {}: {message}",
                    m.name,
                    display(dir),
                    status.as_str()
                )
            })
        })
        .collect();
    if failed.is_empty() {
        Ok(())
    } else {
        Err(CliError::failed(format!(
            "{}\nerror: no comparison written",
            failed.join("\nerror: ")
        )))
    }
}

fn display(p: &Path) -> String {
    p.display().to_string()
}

/// Runs of the same scene (a sweep's variants) would share a legend entry: every run of a
/// repeated scene name gets its folder's name added (a sweep names them `key=value`), and the
/// whole path if even that repeats.
fn distinct_labels(treatments: &mut [Treatment]) {
    let mut count = std::collections::HashMap::new();
    for t in treatments.iter() {
        *count.entry(t.folder.label.clone()).or_insert(0) += 1;
    }
    let mut seen = HashSet::new();
    for t in treatments.iter_mut() {
        if count[&t.folder.label] > 1 {
            let leaf = t.folder.dir.file_name().map_or_else(
                || display(&t.folder.dir),
                |n| n.to_string_lossy().into_owned(),
            );
            t.folder.label = format!("{} ({leaf})", t.folder.label);
        }
        if !seen.insert(t.folder.label.clone()) {
            t.folder.label = format!("{} ({})", t.folder.label, t.folder.dir.display());
            seen.insert(t.folder.label.clone());
        }
    }
}
