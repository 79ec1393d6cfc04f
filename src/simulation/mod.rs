//! Running a model: [`run`] advances a [`Simulation`] step by step ([`step`]: the phases of
//! one step) and hands each state to the [`Recorder`] (series rows, snapshots, WSS); the
//! summary is assembled at the end ([`summary`]); [`checkpoint`] holds a run's state for
//! `--resume`, [`interrupt`] the request to stop between steps.

pub mod bench;
pub mod checkpoint;
pub mod failure;
pub mod interrupt;
mod lumen;
pub mod recorder;
mod running;
pub mod step;
pub mod summary;
pub mod wall_shear;

pub use checkpoint::Checkpoint;
pub use failure::Failure;
pub use interrupt::Interrupt;
pub use recorder::Recorder;
pub use running::Interrupted;
pub use step::Simulation;

use running::Running;

use std::path::PathBuf;
use std::time::Instant;

use crate::model::Model;

/// How a run writes its results.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Output folder; created by the caller after the scene validated.
    pub out_dir: PathBuf,
    pub quiet: bool,
    /// Stop between two steps when asked (SIGINT/SIGTERM); `None`: run to the end.
    pub interrupt: Option<Interrupt>,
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
    /// Stopped between two steps by a signal, with a checkpoint to resume from.
    #[error("{0}")]
    Interrupted(Box<Interrupted>),
}

/// Runs the model to its end time, writing `series.csv`, the VTK series and `summary.json`
/// into `opts.out_dir` (which must exist), and checkpoints when the scene asks for them.
pub fn run(
    model: &Model,
    opts: &RunOptions,
    progress: &mut dyn Progress,
) -> Result<RunReport, RunError> {
    let started = Instant::now();
    let sim = Simulation::new(model, series_rows(model))?;
    let folder = crate::output::RunFolder::new(&opts.out_dir);
    let mut recorder = Recorder::new(model, &sim, &folder)?;
    let mut running = Running::new(sim, folder, started, 0.0)?;
    recorder.record(&mut running.sim)?;
    running.run_to_end(recorder, opts, progress)
}

/// Continues the run in `opts.out_dir` from `checkpoint` (read by [`checkpoint::latest`] and
/// checked against `model`): the outputs continue where the checkpoint left them, and the
/// numbers are those of the uninterrupted run, bit for bit.
pub fn resume(
    model: &Model,
    opts: &RunOptions,
    progress: &mut dyn Progress,
    checkpoint: Checkpoint,
) -> Result<RunReport, RunError> {
    let started = Instant::now();
    let mut sim = Simulation::new(model, series_rows(model))?;
    let unusable = |why: String| RunError::Failed(format!("the checkpoint does not fit: {why}"));
    sim.restore_state(checkpoint.simulation).map_err(unusable)?;
    let folder = crate::output::RunFolder::new(&opts.out_dir);
    let recorder = Recorder::resume(model, &sim, &folder, checkpoint.recorder)?;
    let mut running = Running::new(sim, folder, started, checkpoint.wall_seconds)?;
    running.checkpoints = checkpoint.clock;
    running.resumed_from = Some(checkpoint.step);
    // The same run: its later checkpoints carry the scene and input files it started with,
    // even where this folder would now name a waveform differently (resumed from elsewhere).
    running.continues(checkpoint.scene, checkpoint.inputs);
    running.run_to_end(recorder, opts, progress)
}

/// How many series rows a run writes (the drivers keep a sample per row).
fn series_rows(model: &Model) -> usize {
    model.steps / model.output.series_every.max(1) + 2
}
