//! The files around a simulation, the same for `ibvessel run` and for every run of `sweep`
//! and `compare`: before it `log.txt`'s header, `scene.toml` and `regions.vtp`; after it the
//! plots, the closing line and the run's figures and solver statistics in `log.txt`
//! (docs/outputs.md). Problems are messages naming the file.

use std::path::Path;

use crate::model::Model;
use crate::output::{write_atomic, Echo, RunFolder, RunLog};
use crate::simulation::{Progress, RunError, RunReport};

/// A run folder (which exists) with its open log.
pub(super) struct RunFiles {
    pub folder: RunFolder,
    pub log: RunLog,
}

impl RunFiles {
    /// Opens `log.txt` in `dir` and writes what comes before the run: the header line, a
    /// warning when dt exceeds the binding limit, the resolved scene and the regions.
    pub fn prepare(model: &Model, dir: &Path, echo: Echo) -> Result<Self, String> {
        let folder = RunFolder::new(dir);
        // A reused folder must not mix an earlier run's files with this run's.
        folder
            .clear_previous()
            .map_err(|e| format!("cannot clear the earlier run's files: {e}"))?;
        let log = RunLog::create(&folder.log(), echo).map_err(|e| cannot(&folder.log(), e))?;
        let mut files = RunFiles { folder, log };
        files.say(&format!(
            "ibvessel: {} ({}): {} × {} cells, {} steps of {} s → {}",
            model.name,
            model.origin,
            model.grid.nx,
            model.grid.ny,
            model.steps,
            model.dt,
            dir.display()
        ))?;
        if let Some(limit) = model.binding_dt_limit() {
            if model.dt > limit.dt {
                files.warn(&format!(
                    "warning: dt = {} s exceeds the binding limit {:.4e} s ({})",
                    model.dt, limit.dt, limit.reason
                ))?;
            }
        }
        for w in model.warnings() {
            files.warn(&w)?;
        }
        // The scene as resolved (file + overrides, input files by their absolute paths): a run
        // can be repeated from its output, from any folder.
        let scene = files.folder.scene();
        match toml::to_string(&model.written_scene()) {
            Ok(text) => write_atomic(&scene, text.as_bytes()).map_err(|e| cannot(&scene, e))?,
            Err(e) => files.warn(&format!(
                "warning: the resolved scene could not be written: {e}"
            ))?,
        }
        let regions = files.folder.regions();
        crate::output::regions::write_regions(&regions, model).map_err(|e| cannot(&regions, e))?;
        Ok(files)
    }

    /// The folder of a run to be resumed: `log.txt` continued with `note` (a warning about a
    /// checkpoint passed over) and the `resuming` line.
    pub fn reopen(
        dir: &Path,
        echo: Echo,
        note: Option<&str>,
        resuming: &str,
    ) -> Result<Self, String> {
        let folder = RunFolder::new(dir);
        let log = RunLog::append(&folder.log(), echo).map_err(|e| cannot(&folder.log(), e))?;
        let mut files = RunFiles { folder, log };
        if let Some(note) = note {
            files.warn(note)?;
        }
        files.say(resuming)?;
        Ok(files)
    }

    /// After a run that a signal stopped: `message` (where it stopped, how to continue), shown
    /// also when quiet. No plots: the run continues later, and a scheduler's grace is short.
    pub fn interrupted(&mut self, message: &str) -> Result<(), String> {
        self.warn(message)
    }

    /// After a run that finished: the plots, the closing line and the figures.
    pub fn finished(&mut self, model: &Model, report: &RunReport) -> Result<(), String> {
        self.plots(model)?;
        self.say(&format!(
            "ibvessel: {} steps in {:.1} s; output in {}",
            report.steps,
            report.wall_seconds,
            self.folder.root().display()
        ))?;
        let log = self.folder.log();
        self.log
            .summary_statistics(&report.summary)
            .map_err(|e| cannot(&log, e))
    }

    /// After a run that stopped with `error`: the error, and for a run a guard stopped (its
    /// `summary.json` written) the plots and figures of the steps done. Best effort: the
    /// run's own error is what the caller reports.
    pub fn stopped(&mut self, model: &Model, error: &RunError) {
        let _ = self.log.note(&format!("error: {error}"));
        if !matches!(error, RunError::Unstable(_)) {
            return;
        }
        let _ = self.plots(model);
        let summary = crate::input_file::read_text(self.folder.summary())
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
        if let Some(summary) = summary {
            let _ = self.log.summary_statistics(&summary);
        }
    }

    /// The plots (`[output] plots`); a plot that cannot be drawn is a warning, not a failure.
    fn plots(&mut self, model: &Model) -> Result<(), String> {
        match crate::plots::after_run(&self.folder, model.output.plots) {
            Ok(_) => Ok(()),
            Err(e) => self.say(&format!("warning: plots not drawn: {e}")),
        }
    }

    fn say(&mut self, text: &str) -> Result<(), String> {
        let log = self.folder.log();
        self.log.say(text).map_err(|e| cannot(&log, e))
    }

    fn warn(&mut self, text: &str) -> Result<(), String> {
        let log = self.folder.log();
        self.log.warn(text).map_err(|e| cannot(&log, e))
    }
}

fn cannot(path: &Path, e: std::io::Error) -> String {
    format!("cannot write {}: {e}", path.display())
}

/// Progress that also puts the run's warnings (an unconverged solve) into `log.txt`.
pub(super) struct LoggedProgress<'a> {
    pub inner: &'a mut (dyn Progress + Send),
    pub log: &'a mut RunLog,
}

impl Progress for LoggedProgress<'_> {
    fn start(&mut self, t_end: f64, steps: usize) {
        self.inner.start(t_end, steps);
    }

    fn update(&mut self, t: f64, step: usize) {
        self.inner.update(t, step);
    }

    fn finish(&mut self) {
        self.inner.finish();
    }

    fn warn(&mut self, message: &str) {
        self.inner.warn(message);
        // A log that cannot be written fails the run at its closing line.
        let _ = self.log.note(message);
    }
}
