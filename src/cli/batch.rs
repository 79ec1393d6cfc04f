//! Running several models at once, each on a solver thread of its own: the engine of `sweep`
//! and `compare`. A run's result is its summary, or why it did not finish.

use super::run_files::{LoggedProgress, RunFiles};
use crate::output::{Echo, RunFolder};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use crate::model::Model;
use crate::simulation::{self, Interrupt, NoProgress, RunError, RunOptions};

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Status {
    Ok,
    Unstable,
    Failed,
    /// `sweep --collect` only: no result (not run yet, still running, or killed by the
    /// scheduler).
    Missing,
    /// Stopped by SIGINT/SIGTERM with a checkpoint (`run --resume` continues it), or not
    /// started because the signal came first.
    Interrupted,
}

impl Status {
    pub(super) fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Unstable => "unstable",
            Status::Failed => "failed",
            Status::Missing => "missing",
            Status::Interrupted => "interrupted",
        }
    }
}

/// The summary of a run that finished, or how it ended and why.
pub(super) type RunResult = Result<serde_json::Value, (Status, String)>;

/// How many runs go at once: `--jobs`, else one per core; at least one, at most one per run.
/// Warns when the jobs that will actually start outnumber the cores.
pub(super) fn job_count(jobs: Option<usize>, runs: usize) -> usize {
    let count = jobs
        .unwrap_or_else(super::threads::cores)
        .clamp(1, runs.max(1));
    if jobs.is_some() {
        super::threads::warn_oversubscribed("--jobs", count);
    }
    count
}

/// Runs `runs[i].0` into the folder `runs[i].1`, `jobs` at a time. `done(i, k, result,
/// seconds)` is called as run i finishes, the k-th to do so (for progress lines). Once
/// `interrupt` is asked for, the runs under way stop at their next step with a checkpoint and
/// the others are not started.
pub(super) fn run_all(
    runs: &[(&Model, PathBuf)],
    jobs: usize,
    interrupt: Option<&Interrupt>,
    done: &(dyn Fn(usize, usize, &RunResult, f64) + Sync),
) -> Vec<RunResult> {
    let n = runs.len();
    let next = AtomicUsize::new(0);
    let finished = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<RunResult>>> = Mutex::new(vec![None; n]);
    std::thread::scope(|scope| {
        for _ in 0..jobs.max(1) {
            scope.spawn(|| {
                // One solver thread per run: the parallelism is across runs.
                let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build();
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= n {
                        break;
                    }
                    let started = Instant::now();
                    let (model, dir) = &runs[i];
                    let result = match &pool {
                        _ if interrupt.and_then(Interrupt::requested).is_some() => Err((
                            Status::Interrupted,
                            "not started: interrupted by a signal".into(),
                        )),
                        Ok(pool) => run_model(model, dir, pool, interrupt),
                        Err(e) => Err((Status::Failed, format!("cannot start a thread: {e}"))),
                    };
                    let k = finished.fetch_add(1, Ordering::Relaxed) + 1;
                    done(i, k, &result, started.elapsed().as_secs_f64());
                    if let Ok(mut r) = results.lock() {
                        r[i] = Some(result);
                    }
                }
            });
        }
    });
    results
        .into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err((Status::Failed, "the run did not report".into()))))
        .collect()
}

/// Runs one model into `dir` on `pool`, as `ibvessel run` would (the same files: log.txt,
/// scene.toml, regions.vtp, plots): `Ok(summary)`, or the status and reason.
pub(super) fn run_model(
    model: &Model,
    dir: &Path,
    pool: &rayon::ThreadPool,
    interrupt: Option<&Interrupt>,
) -> RunResult {
    let failed = |m: String| (Status::Failed, m);
    RunFolder::create(dir).map_err(|e| failed(format!("{}: {e}", dir.display())))?;
    let mut files = RunFiles::prepare(model, dir, Echo::Nothing).map_err(failed)?;
    let opts = RunOptions {
        out_dir: dir.to_path_buf(),
        quiet: true,
        interrupt: interrupt.cloned(),
    };
    let mut progress = LoggedProgress {
        inner: &mut NoProgress,
        log: &mut files.log,
    };
    let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        pool.install(|| simulation::run(model, &opts, &mut progress))
    }));
    match run {
        Ok(Ok(report)) => {
            files.finished(model, &report).map_err(failed)?;
            Ok(report.summary)
        }
        Ok(Err(e)) => {
            files.stopped(model, &e);
            let status = match e {
                RunError::Unstable(_) => Status::Unstable,
                RunError::Interrupted(_) => Status::Interrupted,
                _ => Status::Failed,
            };
            Err((status, e.to_string()))
        }
        Err(_) => {
            let message = "the run panicked (a bug; please report it)";
            let _ = files.log.note(&format!("error: {message}"));
            Err(failed(message.into()))
        }
    }
}
