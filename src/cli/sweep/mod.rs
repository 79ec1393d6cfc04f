//! `ibvessel sweep`: one run per combination of `--vary` values, in parallel across variants,
//! summarised in `sweep.csv`; or, for a cluster, the resolved scenes and a Slurm job array
//! (`--emit-slurm`) whose finished runs `--collect` gathers into the same table.
//!
//! Every variant is loaded and validated before anything is written, so bad input leaves no
//! output behind. See `docs/sweep.md`.
//!
//! This file is the command: it loads and assembles every variant, then runs them here or
//! hands them to `cluster.rs`. `plan.rs` turns the `--vary` texts into variants; `table.rs`
//! writes `sweep.csv` for both the local run and `--collect`.

use std::path::{Path, PathBuf};

mod cluster;
mod plan;
mod table;
use cluster::{collect, emit_slurm, emitted_scene};
use plan::{check_keys, parse_vary, sanitise, variants, Variant};
use table::{finish, Row};

use super::batch::{job_count, run_all, RunResult, Status};
use super::{CliError, SweepArgs};
use crate::model::Model;
use crate::scene::{default_scene, load_scene, parse_scene, LoadedScene, Scene};
use crate::simulation::interrupt::{exit_status, signal_name};
use crate::simulation::Interrupt;
#[cfg(test)]
use crate::simulation::RunError;

/// How `ibvessel run` words an instability ([`RunError::Unstable`]); `--collect` looks for it
/// in a failed task's `run.log`.
const UNSTABLE_MARKER: &str = "run became unstable";

/// Format tag of `sweep.json`.
const MANIFEST_FORMAT: &str = "ibvessel-sweep/1";

/// Invalid variants listed in full before the rest are only counted.
const MAX_LISTED: usize = 8;

/// `ibvessel sweep`.
pub fn sweep(args: &SweepArgs) -> Result<u8, CliError> {
    if let Some(dir) = &args.collect {
        return collect(dir, args.quiet);
    }
    let axes = args
        .vary
        .iter()
        .map(|v| parse_vary(v))
        .collect::<Result<Vec<_>, _>>()?;
    check_keys(&axes, &args.set)?;
    let variants = variants(&axes)?;
    let keys: Vec<String> = axes.iter().map(|a| a.key.clone()).collect();
    let base = load_base(args)?;
    let emit = args.emit_slurm.is_some();
    let models = resolve(args, &variants, emit)?;
    let plan = Plan {
        base,
        keys,
        variants,
        models,
    };
    match &args.emit_slurm {
        Some(dir) => emit_slurm(dir, args, &plan),
        None => run_sweep(args, &plan),
    }
}

/// What a sweep runs or emits, all validated before anything is written: the base scene (its
/// name and origin head the sweep), the varied keys in `--vary` order, and every variant with
/// its assembled model.
struct Plan {
    base: LoadedScene,
    keys: Vec<String>,
    variants: Vec<Variant>,
    models: Vec<Model>,
}

fn load(
    scene: Option<&Path>,
    overrides: &[String],
) -> Result<LoadedScene, crate::error::SceneError> {
    match scene {
        Some(path) => load_scene(path, overrides),
        None => default_scene(overrides),
    }
}

/// The scene with the `--set` overrides only (its name and origin head the sweep).
fn load_base(args: &SweepArgs) -> Result<LoadedScene, CliError> {
    load(args.scene.as_deref(), &args.set).map_err(CliError::input)
}

/// Loads and assembles every variant; all problems are reported together, each once, before
/// anything is written. With `emit`, also checks that each resolved scene reads back.
fn resolve(args: &SweepArgs, variants: &[Variant], emit: bool) -> Result<Vec<Model>, CliError> {
    let mut models = Vec::with_capacity(variants.len());
    let mut problems: Vec<(String, String)> = Vec::new();
    let mut failing = 0usize;
    for v in variants {
        let mut overrides = args.set.clone();
        overrides.extend(v.overrides.iter().cloned());
        let model = load(args.scene.as_deref(), &overrides)
            .map_err(|e| e.to_string())
            .and_then(|loaded| Model::from_scene(&loaded).map_err(|e| e.to_string()));
        match model {
            Ok(m) => models.push(m),
            Err(message) => {
                failing += 1;
                if !problems.iter().any(|(_, m)| *m == message) {
                    problems.push((v.overrides.join(","), message));
                }
            }
        }
    }
    if !problems.is_empty() {
        let mut message = problems
            .iter()
            .take(MAX_LISTED)
            .map(|(name, m)| format!("variant {name}: {m}"))
            .collect::<Vec<_>>()
            .join("\nerror: ");
        if failing > problems.len().min(MAX_LISTED) {
            message.push_str(&format!(
                "\nerror: {failing} of {} variants are invalid; nothing was run",
                variants.len()
            ));
        }
        return Err(CliError::input(message));
    }
    for (v, m) in variants.iter().zip(&models) {
        if let Some(limit) = m.binding_dt_limit() {
            if m.dt > limit.dt {
                crate::say_stderr!(
                    "warning: variant {}: dt = {} s exceeds the binding limit {:.4e} s ({})",
                    v.overrides.join(","),
                    m.dt,
                    limit.dt,
                    limit.reason
                );
            }
        }
        if emit {
            // What `ibvessel run` will read on the cluster must be what was validated here.
            let text = emitted_scene(m).map_err(CliError::failed)?;
            let origin = format!("{}.toml", v.name);
            parse_scene(&text, &origin, &[])
                .map_err(|e| e.to_string())
                .and_then(|l| Model::from_scene(&l).map_err(|e| e.to_string()))
                .map_err(|e| {
                    CliError::failed(format!(
                        "variant {}: the resolved scene does not read back: {e}",
                        v.overrides.join(",")
                    ))
                })?;
        }
    }
    Ok(models)
}

/// Runs the variants here, `--jobs` at a time, and writes `sweep.csv`.
fn run_sweep(args: &SweepArgs, plan: &Plan) -> Result<u8, CliError> {
    let (base, keys, variants, models) = (&plan.base, &plan.keys, &plan.variants, &plan.models);
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(format!("{}-sweep", base.name)));
    let runs: Vec<(&Model, PathBuf)> = models
        .iter()
        .zip(variants)
        .map(|(m, v)| (m, out.join(&v.name)))
        .collect();
    check_outputs(args.scene.as_deref(), &out, &runs)?;
    super::output_folder(&out, "--out")?;
    let n = variants.len();
    let jobs = job_count(args.jobs, n);
    if !args.quiet {
        crate::say_stderr!(
            "ibvessel sweep: {} ({}): {n} variant{} over {}, {jobs} at a time → {}",
            base.name,
            base.origin,
            if n == 1 { "" } else { "s" },
            keys.join(", "),
            out.display()
        );
    }

    let report = |i: usize, k: usize, result: &RunResult, seconds: f64| {
        let label = variants[i].overrides.join(",");
        match result {
            Ok(_) => {
                if !args.quiet {
                    crate::say_stderr!("ibvessel sweep: [{k}/{n}] {label}: ok in {seconds:.1} s");
                }
            }
            Err((status, message)) => crate::say_stderr!(
                "ibvessel sweep: [{k}/{n}] {label}: {}: {message}",
                status.as_str()
            ),
        }
    };
    // Ctrl-C or a scheduler's SIGTERM stops every variant under way with a checkpoint.
    let interrupt = Interrupt::on_signals()
        .map_err(|e| CliError::failed(format!("cannot catch SIGINT/SIGTERM: {e}")))?;
    let results = run_all(&runs, jobs, Some(&interrupt), &report);
    let rows: Vec<Row> = variants
        .iter()
        .zip(results)
        .map(|(v, r)| {
            let (status, summary) = match r {
                Ok(summary) => (Status::Ok, Some(summary)),
                Err((status, _)) => (status, None),
            };
            Row {
                values: v.values.clone(),
                status,
                summary,
                dir: v.name.clone(),
            }
        })
        .collect();
    let code = finish(&out.join("sweep.csv"), keys, &rows, args.quiet)?;
    match interrupt.requested() {
        Some(signal) => {
            crate::say_stderr!(
                "ibvessel sweep: interrupted by {}; each interrupted variant continues with `ibvessel run --resume {}/<variant>`",
                signal_name(signal),
                out.display()
            );
            Ok(exit_status(signal))
        }
        None => Ok(code),
    }
}

/// Every place a local sweep writes, checked before any variant runs: `sweep.csv`, each
/// variant's folder, and neither over the scene file the sweep reads.
fn check_outputs(
    scene: Option<&Path>,
    out: &Path,
    runs: &[(&Model, PathBuf)],
) -> Result<(), CliError> {
    use super::output_paths as paths;
    let flag = "--out";
    paths::can_make_folder(out, flag)?;
    let table = out.join("sweep.csv");
    paths::output_file(&table, flag)?;
    if let Some(scene) = scene {
        paths::keeps_input_as(scene, &table, flag)?;
    }
    for (_, dir) in runs {
        paths::run_folder(dir, flag)?;
        if let Some(scene) = scene {
            paths::keeps_input_file(scene, dir, flag)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unstable_marker_matches_the_run_error() {
        let failure = crate::simulation::Failure {
            guard: "cfl",
            message: "x".into(),
            step: 1,
            t: 0.1,
            dt: 0.1,
            at: None,
        };
        let e = RunError::Unstable(Box::new(failure)).to_string();
        assert!(e.starts_with(UNSTABLE_MARKER), "{e}");
    }
}
