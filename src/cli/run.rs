//! `ibvessel run [SCENE]` and `ibvessel run --resume OUT`.

use std::path::{Path, PathBuf};

use super::run_files::{LoggedProgress, RunFiles};
use super::{Bar, CliError, RunArgs};
use crate::model::Model;
use crate::output::Echo;
use crate::scene::{default_scene, load_scene, locate_key, parse_resolved_scene};
use crate::simulation::checkpoint::{self, Checkpoint};
use crate::simulation::interrupt::exit_status;
use crate::simulation::{self, Interrupt, Progress, RunError, RunOptions, RunReport};

pub fn run(args: &RunArgs) -> Result<u8, CliError> {
    // First: resolving the model already works in parallel (the stiff filter measures each
    // wall's saw-tooth visibility by spreading), which would fix the global pool's size.
    start_threads(args.threads)?;
    if let Some(dir) = &args.resume {
        return resume(args, dir);
    }
    // Everything that can be wrong with the input is found here, before any output exists.
    let mut overrides = args.set.clone();
    if let Some(every) = args.checkpoint_every {
        if !(every.is_finite() && every > 0.0) {
            return Err(CliError::input(format!(
                "--checkpoint-every {every}: expected a finite interval > 0 in simulated seconds"
            )));
        }
        // One home for the setting: the scene key, validated and located like any other.
        overrides.push(format!("output.checkpoint_every={every:?}"));
    }
    let loaded = match &args.scene {
        Some(path) => load_scene(path, &overrides),
        None => default_scene(&overrides),
    }
    .map_err(CliError::input)?;
    let model = Model::from_scene(&loaded).map_err(CliError::input)?;
    let out_dir = out_dir(args.out.as_deref(), &model);
    // A folder that cannot be made (a file, a read-only parent), a folder where a file goes, or
    // the scene file among the outputs is bad input (exit 2); asked before the disk guard,
    // whose free space means nothing for a path that cannot be made.
    let flag = "--out or [output].dir";
    super::output_paths::can_make_folder(&out_dir, flag)?;
    super::output_paths::run_folder(&out_dir, flag)?;
    if let Some(scene) = &args.scene {
        super::output_paths::keeps_input_file(scene, &out_dir, flag)?;
    }
    crate::resources::guard(&model, &out_dir, args.force).map_err(CliError::input)?;
    crate::model::time_step::guard(&model, args.force)
        .map_err(|m| CliError::input(locate_key(&loaded, &overrides, "time.dt", m)))?;
    super::output_folder(&out_dir, flag)?;
    // What the terminal shows goes to log.txt too.
    let files = RunFiles::prepare(&model, &out_dir, echo(args.quiet)).map_err(CliError::failed)?;
    execute(&model, files, args.quiet, |opts, progress| {
        simulation::run(&model, opts, progress)
    })
}

/// `run --resume OUT`: the newest usable checkpoint of OUT, checked against OUT/scene.toml,
/// and the run continued from it. Every reason not to resume is bad input (exit 2).
fn resume(args: &RunArgs, dir: &Path) -> Result<u8, CliError> {
    let (c, path, note) = checkpoint::latest(dir).map_err(CliError::input)?;
    let model = model_of_checkpoint(dir, &path, &c)?;
    if let Some((steps, t_end)) = completed(dir, &model) {
        // Resuming would recompute the stretch after the last checkpoint and rewrite the
        // finished run's files for nothing; shown even when quiet, as the only output.
        crate::say_stderr!(
            "ibvessel: {}: the run is already complete (step {steps} of {}, t = {t_end} s; summary.json status \"ok\"): nothing to resume, the folder is left as it is",
            dir.display(),
            model.steps
        );
        return Ok(0);
    }
    crate::resources::guard(&model, dir, args.force).map_err(CliError::input)?;
    let resuming = format!(
        "ibvessel: resuming {} ({}) from {} at step {} of {} (t = {:.6} s)",
        model.name,
        model.origin,
        path.display(),
        c.step,
        model.steps,
        c.t
    );
    let files = RunFiles::reopen(dir, echo(args.quiet), note.as_deref(), &resuming)
        .map_err(CliError::failed)?;
    execute(&model, files, args.quiet, |opts, progress| {
        simulation::resume(&model, opts, progress, c)
    })
}

fn echo(quiet: bool) -> Echo {
    if quiet {
        Echo::Warnings
    } else {
        Echo::Everything
    }
}

/// The steps and end time of the run in `dir` when its `summary.json` says it finished
/// (`"status": "ok"`) all the steps `model` asks for; `None` (resume) for a run interrupted,
/// stopped by a guard, cut short of the scene's end, or without a readable summary.
fn completed(dir: &Path, model: &Model) -> Option<(u64, f64)> {
    let text = crate::input_file::read_text(crate::output::RunFolder::new(dir).summary()).ok()?;
    let summary: serde_json::Value = serde_json::from_str(&text).ok()?;
    let steps = summary.get("steps")?.as_u64()?;
    let t_end = summary.get("t_end")?.as_f64()?;
    let ok = summary.get("status")?.as_str()? == "ok";
    (ok && steps >= model.steps as u64).then_some((steps, t_end))
}

/// The model a checkpoint was written for, rebuilt from OUT/scene.toml; refused when that file
/// is not the scene the checkpoint carries (edited since, or another run's folder).
fn model_of_checkpoint(dir: &Path, path: &Path, c: &Checkpoint) -> Result<Model, CliError> {
    let scene_path = dir.join("scene.toml");
    let text = crate::input_file::read_text(&scene_path).map_err(|e| {
        CliError::input(format!(
            "{}: cannot read the run's scene: {e}",
            scene_path.display()
        ))
    })?;
    if text != c.scene {
        return Err(CliError::input(format!(
            "{}: not the scene the checkpoint {} was written with (edited since?): resume needs the run's own scene; start a new run for a changed one",
            scene_path.display(),
            path.display()
        )));
    }
    let mut loaded =
        parse_resolved_scene(&text, &scene_path.display().to_string()).map_err(CliError::input)?;
    // The name and origin the first run showed (a scene without `name` is named by its file).
    loaded.name = c.name.clone();
    loaded.origin = c.origin.clone();
    // Before the model reads them: a changed centerline or waveform would silently compute
    // other numbers than the run's first part.
    crate::scene::inputs::unchanged(&c.inputs, &loaded.scene, &loaded.origin)
        .map_err(CliError::input)?;
    let model = Model::from_scene(&loaded).map_err(CliError::input)?;
    if toml::to_string(&model.scene).ok().as_deref() != Some(c.scene.as_str()) {
        return Err(CliError::input(format!(
            "{}: the scene does not read back as the one the checkpoint was written with",
            scene_path.display()
        )));
    }
    Ok(model)
}

/// Runs `go` on a pool thread with the progress bar and signal handling, then the files
/// after the run (plots, closing line, figures); a run stopped by a signal exits 128 + its
/// number.
fn execute(
    model: &Model,
    mut files: RunFiles,
    quiet: bool,
    go: impl FnOnce(&RunOptions, &mut dyn Progress) -> Result<RunReport, RunError> + Send,
) -> Result<u8, CliError> {
    let interrupt = Interrupt::on_signals()
        .map_err(|e| CliError::failed(format!("cannot catch SIGINT/SIGTERM: {e}")))?;
    let opts = RunOptions {
        out_dir: files.folder.root().to_path_buf(),
        quiet,
        interrupt: Some(interrupt),
    };
    let mut bar = Bar::new(quiet);
    let mut progress = LoggedProgress {
        inner: &mut bar,
        log: &mut files.log,
    };
    // On a pool thread, not the main one: a parallel kernel called from outside the pool
    // parks the caller on a futex and wakes a worker, every call (docs/benchmarks.md).
    let result = rayon::scope(|_| go(&opts, &mut progress));
    match result {
        Ok(report) => {
            files.finished(model, &report).map_err(CliError::failed)?;
            Ok(0)
        }
        Err(RunError::Interrupted(stop)) => {
            // Shown even when quiet: the user must learn how to continue.
            files
                .interrupted(&format!("ibvessel: {stop}"))
                .map_err(CliError::failed)?;
            Ok(exit_status(stop.signal))
        }
        Err(e) => {
            files.stopped(model, &e);
            Err(CliError::failed(e))
        }
    }
}

fn start_threads(threads: Option<usize>) -> Result<(), CliError> {
    if let Some(n) = threads {
        super::threads::warn_oversubscribed("--threads", n);
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| CliError::failed(format!("cannot start {n} threads: {e}")))?;
    }
    Ok(())
}

/// `--out` wins, then `[output].dir`, then `out/<scene name>/`.
pub(super) fn out_dir(flag: Option<&Path>, model: &Model) -> PathBuf {
    if let Some(dir) = flag {
        return dir.to_path_buf();
    }
    if let Some(dir) = &model.scene.output.dir {
        return PathBuf::from(dir);
    }
    Path::new("out").join(&model.name)
}
