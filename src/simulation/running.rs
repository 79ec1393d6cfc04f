//! The time loop of a run, fresh or resumed: step, record, checkpoint when due, stop when
//! asked; and the three ways a run ends (its end time, a guard, an interruption), each leaving
//! a `summary.json` that says which.

use super::checkpoint::{self, Checkpoint};
use super::interrupt::{signal_name, Interrupt};
use super::{summary, Progress, Recorder, RunError, RunOptions, RunReport, Simulation};
use crate::output::{FrameClock, RunFolder};
use std::path::PathBuf;
use std::time::Instant;

/// Where an interrupted run stopped and how to continue it.
#[derive(Debug)]
pub struct Interrupted {
    pub signal: i32,
    pub step: usize,
    pub t: f64,
    pub checkpoint: PathBuf,
    pub out_dir: PathBuf,
}

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "interrupted by {} after step {} (t = {:.6} s); checkpoint {}; continue with: ibvessel run --resume {}",
            signal_name(self.signal),
            self.step,
            self.t,
            self.checkpoint.display(),
            self.out_dir.display()
        )
    }
}

/// A run in progress: its state, its outputs and its checkpoint schedule.
pub(super) struct Running<'m> {
    pub sim: Simulation<'m>,
    folder: RunFolder,
    /// When the next scheduled checkpoint is due.
    pub checkpoints: FrameClock,
    /// The step of the last checkpoint written by this process.
    last_checkpoint: Option<usize>,
    /// The resolved scene as `OUT/scene.toml` holds it (a checkpoint carries it).
    scene_text: String,
    /// The input files' fingerprints (a checkpoint carries them).
    inputs: Vec<crate::scene::inputs::InputPrint>,
    started: Instant,
    /// Wall seconds spent before this process (a resumed run).
    wall_before: f64,
    pub resumed_from: Option<usize>,
}

impl<'m> Running<'m> {
    pub fn new(
        sim: Simulation<'m>,
        folder: RunFolder,
        started: Instant,
        wall_before: f64,
    ) -> Result<Self, RunError> {
        let model = sim.model;
        let scene_text = toml::to_string(&model.written_scene()).map_err(|e| {
            RunError::Failed(format!("the resolved scene cannot be written out: {e}"))
        })?;
        let inputs = crate::scene::inputs::fingerprints(&model.scene, &model.origin)
            .map_err(RunError::Failed)?;
        Ok(Running {
            checkpoints: checkpoint::clock(model.output.checkpoint_every, model.dt),
            sim,
            folder,
            last_checkpoint: None,
            scene_text,
            inputs,
            started,
            wall_before,
            resumed_from: None,
        })
    }

    /// A resumed run: the scene text and input files of the run it continues.
    pub fn continues(&mut self, scene: String, inputs: Vec<crate::scene::inputs::InputPrint>) {
        self.scene_text = scene;
        self.inputs = inputs;
    }

    fn wall_seconds(&self) -> f64 {
        self.wall_before + self.started.elapsed().as_secs_f64()
    }

    /// Steps to the model's end time; `recorder` has recorded the current state.
    pub fn run_to_end(
        mut self,
        mut recorder: Recorder,
        opts: &RunOptions,
        progress: &mut dyn Progress,
    ) -> Result<RunReport, RunError> {
        let model = self.sim.model;
        progress.start(model.t_end, model.steps);
        let mut warned = recorder.unconverged.first_step.is_some();
        while self.sim.step < model.steps {
            if let Err(e) = self.sim.advance() {
                return Err(self.stopped(&mut recorder, e));
            }
            recorder.record(&mut self.sim)?;
            if !warned && recorder.unconverged.first_step.is_some() {
                warned = true;
                progress.warn(&summary::unconverged_warning(&recorder.unconverged));
            }
            progress.update(self.sim.time(), self.sim.step);
            if self.sim.step == model.steps {
                break;
            }
            if self.checkpoints.due(self.sim.time(), false) {
                self.write_checkpoint(&mut recorder)?;
            }
            if let Some(signal) = opts.interrupt.as_ref().and_then(Interrupt::requested) {
                return Err(self.interrupted(&mut recorder, signal, opts));
            }
        }
        progress.finish();
        let wall_shear = recorder.finish(&mut self.sim)?;
        let wall = self.wall_seconds();
        let mut summary = summary::build(model, &self.sim, &recorder, wall, wall_shear, None);
        self.note_resume(&mut summary);
        write_summary(&self.folder, &summary)?;
        Ok(RunReport {
            steps: model.steps,
            wall_seconds: wall,
            summary,
        })
    }

    /// Writes a checkpoint of the current state (the recorder flushed first, so the rows it
    /// counts are in the file).
    fn write_checkpoint(&mut self, recorder: &mut Recorder) -> Result<PathBuf, RunError> {
        recorder.flush()?;
        let sim = &self.sim;
        let model = sim.model;
        let c = Checkpoint {
            program: checkpoint::program(),
            scene: self.scene_text.clone(),
            name: model.name.clone(),
            origin: model.origin.clone(),
            inputs: self.inputs.clone(),
            step: sim.step,
            t: sim.time(),
            wall_seconds: self.wall_seconds(),
            clock: self.checkpoints.clone(),
            simulation: sim.save_state(),
            recorder: recorder.save_state(),
        };
        let path = checkpoint::write(&self.folder, &c).map_err(|e| match e {
            checkpoint::CheckpointError::Io(io) => RunError::Io(io),
            other => RunError::Failed(other.to_string()),
        })?;
        self.last_checkpoint = Some(sim.step);
        Ok(path)
    }

    /// Stopped by `signal` between two steps: a checkpoint of this state (unless one was just
    /// written), whole rows, and a summary with `"status": "interrupted"`.
    fn interrupted(&mut self, recorder: &mut Recorder, signal: i32, opts: &RunOptions) -> RunError {
        let step = self.sim.step;
        let written = match self.last_checkpoint {
            Some(s) if s == step => Ok(checkpoint::folder_of(&self.folder)),
            _ => self.write_checkpoint(recorder),
        };
        let path = match written {
            Ok(p) => p,
            Err(e) => return e,
        };
        let stop = Interrupted {
            signal,
            step,
            t: self.sim.time(),
            checkpoint: path,
            out_dir: opts.out_dir.clone(),
        };
        let model = self.sim.model;
        let wall = self.wall_seconds();
        let mut summary = summary::build(model, &self.sim, recorder, wall, None, None);
        self.note_resume(&mut summary);
        if let Some(obj) = summary.as_object_mut() {
            obj.insert("status".into(), "interrupted".into());
            obj.insert(
                "interrupted".into(),
                serde_json::json!({
                    "signal": signal_name(signal),
                    "step": stop.step,
                    "t": stop.t,
                    "checkpoint": stop.checkpoint.display().to_string(),
                    "resume": format!("ibvessel run --resume {}", stop.out_dir.display()),
                }),
            );
        }
        match write_summary(&self.folder, &summary) {
            Ok(()) => RunError::Interrupted(Box::new(stop)),
            Err(io) => io.into(),
        }
    }

    /// A run stopped by `e`: when a guard fired, the last good frame and a summary saying
    /// why; returns the error the run ends with.
    fn stopped(&mut self, recorder: &mut Recorder, e: RunError) -> RunError {
        let RunError::Unstable(failure) = &e else {
            return recorder.flush().err().map_or(e, RunError::Io);
        };
        let written = recorder
            .failure_frame(&mut self.sim, failure.t)
            .and_then(|frame| recorder.flush().map(|()| frame));
        let frame = match written {
            Ok(frame) => frame,
            Err(io) => return io.into(),
        };
        let wall = self.wall_seconds();
        let model = self.sim.model;
        let mut summary = summary::build(model, &self.sim, recorder, wall, None, Some(failure));
        self.note_resume(&mut summary);
        if let Some(obj) = summary.as_object_mut() {
            obj.insert("last_frame".into(), frame);
        }
        match write_summary(&self.folder, &summary) {
            Ok(()) => e,
            Err(io) => io.into(),
        }
    }

    fn note_resume(&self, summary: &mut serde_json::Value) {
        if let (Some(step), Some(obj)) = (self.resumed_from, summary.as_object_mut()) {
            obj.insert("resumed_from_step".into(), step.into());
        }
    }
}

pub(super) fn write_summary(
    folder: &RunFolder,
    summary: &serde_json::Value,
) -> std::io::Result<()> {
    let path = folder.summary();
    crate::output::write_atomic(
        &path,
        serde_json::to_string_pretty(summary)
            .unwrap_or_default()
            .as_bytes(),
    )
    .map_err(crate::output::naming(&path))
}
