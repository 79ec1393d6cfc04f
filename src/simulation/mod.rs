//! Running a model: [`run`] advances a [`Simulation`] step by step ([`step`]: the phases of
//! one step) and hands each state to the [`Recorder`] (series rows, snapshots, WSS); the
//! summary is assembled at the end ([`summary`]).

pub mod bench;
pub mod failure;
pub mod recorder;
pub mod step;
pub mod summary;
pub mod wall_shear;

pub use failure::Failure;
pub use recorder::Recorder;
pub use step::Simulation;

use std::path::PathBuf;
use std::time::Instant;

use crate::model::Model;

/// How a run writes its results.
pub struct RunOptions {
    /// Output folder; created by the caller after the scene validated.
    pub out_dir: PathBuf,
    pub quiet: bool,
}

/// Progress reporting, called by the time loop.
pub trait Progress {
    fn start(&mut self, t_end: f64, steps: usize);
    fn update(&mut self, t: f64, step: usize);
    fn finish(&mut self);
    /// A warning the user should see while the run goes on.
    fn warn(&mut self, _message: &str) {}
}

/// A progress sink that shows nothing (tests, sweeps).
pub struct NoProgress;

impl Progress for NoProgress {
    fn start(&mut self, _t_end: f64, _steps: usize) {}
    fn update(&mut self, _t: f64, _step: usize) {}
    fn finish(&mut self) {}
}

/// What a finished run reports.
pub struct RunReport {
    pub steps: usize,
    pub wall_seconds: f64,
    pub summary: serde_json::Value,
}

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// A guard fired (boxed: the error stays small on the happy path).
    #[error("run became unstable: {0}")]
    Unstable(Box<Failure>),
    #[error("{0}")]
    Io(#[from] std::io::Error),
    #[error("{0}")]
    Failed(String),
}

/// Runs the model to its end time, writing `series.csv`, the VTK series and `summary.json`
/// into `opts.out_dir` (which must exist).
pub fn run(
    model: &Model,
    opts: &RunOptions,
    progress: &mut dyn Progress,
) -> Result<RunReport, RunError> {
    let started = Instant::now();
    let rows = model.steps / model.output.series_every.max(1) + 2;
    let mut sim = Simulation::new(model, rows)?;
    let folder = crate::output::RunFolder::new(&opts.out_dir);
    let mut recorder = Recorder::new(model, &sim, &folder)?;
    progress.start(model.t_end, model.steps);
    recorder.record(&mut sim)?;
    let mut warned = false;
    while sim.step < model.steps {
        if let Err(e) = sim.advance() {
            return Err(stopped(&mut sim, &mut recorder, &folder, started, e));
        }
        recorder.record(&mut sim)?;
        if !warned && recorder.unconverged.first_step.is_some() {
            warned = true;
            progress.warn(&summary::unconverged_warning(&recorder.unconverged));
        }
        progress.update(sim.time(), sim.step);
    }
    progress.finish();
    let wall_shear = recorder.finish(&mut sim)?;
    let wall = started.elapsed().as_secs_f64();
    let summary = summary::build(model, &sim, &recorder, wall, wall_shear, None);
    write_summary(&folder, &summary)?;
    Ok(RunReport {
        steps: model.steps,
        wall_seconds: wall,
        summary,
    })
}

/// A run stopped by `e`: when a guard fired, the last good frame and a summary saying why;
/// returns the error the run ends with.
fn stopped(
    sim: &mut Simulation,
    recorder: &mut Recorder,
    folder: &crate::output::RunFolder,
    started: Instant,
    e: RunError,
) -> RunError {
    let RunError::Unstable(failure) = &e else {
        return recorder.flush().err().map_or(e, RunError::Io);
    };
    let written = recorder
        .failure_frame(sim, failure.t)
        .and_then(|frame| recorder.flush().map(|()| frame));
    let frame = match written {
        Ok(frame) => frame,
        Err(io) => return io.into(),
    };
    let wall = started.elapsed().as_secs_f64();
    let mut summary = summary::build(sim.model, sim, recorder, wall, None, Some(failure));
    if let Some(obj) = summary.as_object_mut() {
        obj.insert("last_frame".into(), frame);
    }
    match write_summary(folder, &summary) {
        Ok(()) => e,
        Err(io) => io.into(),
    }
}

fn write_summary(
    folder: &crate::output::RunFolder,
    summary: &serde_json::Value,
) -> std::io::Result<()> {
    crate::output::write_atomic(
        &folder.summary(),
        serde_json::to_string_pretty(summary)
            .unwrap_or_default()
            .as_bytes(),
    )
}
