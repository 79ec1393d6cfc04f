//! `ibvessel run [SCENE]`.

use std::path::{Path, PathBuf};

use super::{Bar, CliError, RunArgs};
use crate::model::Model;
use crate::output::{write_atomic, RunFolder};
use crate::scene::{default_scene, load_scene};
use crate::simulation::{self, RunOptions};

pub fn run(args: &RunArgs) -> Result<u8, CliError> {
    // Everything that can be wrong with the input is found here, before any output exists.
    let loaded = match &args.scene {
        Some(path) => load_scene(path, &args.set),
        None => default_scene(&args.set),
    }
    .map_err(CliError::input)?;
    let model = Model::from_scene(&loaded).map_err(CliError::input)?;

    if let Some(n) = args.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(usize::from(n))
            .build_global()
            .map_err(|e| CliError::failed(format!("cannot start {n} threads: {e}")))?;
    }

    let out_dir = out_dir(args.out.as_deref(), &model);
    if !args.quiet {
        eprintln!(
            "ibvessel: {} ({}): {} × {} cells, {} steps of {} s → {}",
            model.name,
            model.origin,
            model.grid.nx,
            model.grid.ny,
            model.steps,
            model.dt,
            out_dir.display()
        );
    }
    if let Some(limit) = model.binding_dt_limit() {
        if model.dt > limit.dt {
            eprintln!(
                "warning: dt = {} s exceeds the binding limit {:.4e} s ({})",
                model.dt, limit.dt, limit.reason
            );
        }
    }

    let folder = RunFolder::create(&out_dir).map_err(|e| {
        CliError::failed(format!(
            "cannot create the output folder {}: {e}",
            out_dir.display()
        ))
    })?;
    // The scene as resolved (file + overrides): a run can be repeated from its output alone.
    match toml::to_string(&model.scene) {
        Ok(text) => write_atomic(&folder.scene(), text.as_bytes()).map_err(|e| {
            CliError::failed(format!("cannot write {}: {e}", folder.scene().display()))
        })?,
        Err(e) => eprintln!("warning: the resolved scene could not be written: {e}"),
    }

    let opts = RunOptions {
        out_dir: out_dir.clone(),
        quiet: args.quiet,
    };
    let mut bar = Bar::new(args.quiet);
    let report = simulation::run(&model, &opts, &mut bar).map_err(CliError::failed)?;
    if let Err(e) = crate::plots::after_run(&folder, model.scene.output.plots) {
        eprintln!("warning: plots not drawn: {e}");
    }
    if !args.quiet {
        eprintln!(
            "ibvessel: {} steps in {:.1} s; output in {}",
            report.steps,
            report.wall_seconds,
            out_dir.display()
        );
    }
    Ok(0)
}

/// `--out` wins, then `[output].dir`, then `out/<scene name>/`.
fn out_dir(flag: Option<&Path>, model: &Model) -> PathBuf {
    if let Some(dir) = flag {
        return dir.to_path_buf();
    }
    if let Some(dir) = &model.scene.output.dir {
        return PathBuf::from(dir);
    }
    Path::new("out").join(&model.name)
}
