//! `ibvessel study accuracy`: what accuracy costs in wall time. A designed set of runs
//! ([`design`]) over three problems — Womersley flow in a rigid IB channel against the exact
//! solution, the normal artery and an open-boundary artery against their finest runs — each
//! run in-process through the library and timed; written as `accuracy.csv` (one row per run),
//! `pareto.png` (error against wall time) and `accuracy.md` (orders, cheapest settings).
//! docs/accuracy.md holds the full study.

pub mod design;
pub mod knobs;
pub mod orders;
pub mod outcome;
pub mod pareto;
mod pool;
pub mod report;
pub mod scene;
pub mod table;
pub mod womersley;

use std::path::{Path, PathBuf};

use design::{Problem, Role, Variant};
use outcome::{Outcome, Status};

/// One run of the study: what was run and what it measured.
#[derive(Clone, Debug)]
pub struct Record {
    pub variant: Variant,
    pub outcome: Outcome,
}

/// How the study is run.
pub struct AccuracyOptions {
    pub quick: bool,
    pub out: PathBuf,
    pub jobs: usize,
    /// One line per finished run on stderr.
    pub verbose: bool,
    /// The command line, quoted in accuracy.md.
    pub command: String,
}

/// What the study wrote.
pub struct AccuracyReport {
    pub records: Vec<Record>,
    pub files: Vec<PathBuf>,
}

/// A rough cost, to start the long runs first: cells × steps (the limit falls as √h; the
/// scenes' limit is about 1/40 of the Womersley channel's).
fn cost(v: &Variant) -> f64 {
    let n = v.knobs.n_across as f64;
    let cells = match v.problem {
        Problem::Womersley => 8.0 * n,
        Problem::Artery => 40.0 * 4.0 * n * n,
        Problem::Open => 40.0 * 3.0 * n * n,
    };
    let solves = if v.knobs.scheme == crate::ib::IbScheme::PaperTwoStep {
        2.0
    } else {
        1.0
    };
    cells * solves * v.horizon * n.sqrt() / v.knobs.dt_factor
}

/// The files the study writes into its output folder: the table, the plot, the report.
pub const OUTPUT_FILES: [&str; 3] = ["accuracy.csv", "pareto.png", "accuracy.md"];

/// The folder of scene run `i` under `out`.
fn run_dir(out: &Path, i: usize) -> PathBuf {
    out.join("runs").join(format!("{i:03}"))
}

/// The folders the scene runs of the design write into (for the checks before it runs).
pub fn run_dirs(opts: &AccuracyOptions) -> Vec<PathBuf> {
    let plan = design::design(opts.quick);
    plan.iter()
        .flat_map(|d| d.variants())
        .enumerate()
        .filter(|(_, v)| v.problem != Problem::Womersley)
        .map(|(i, _)| run_dir(&opts.out, i))
        .collect()
}

/// Runs one variant; scene runs write into `runs/<index>` under `out`.
fn run_variant(v: &Variant, i: usize, out: &Path) -> (Outcome, scene::Trace) {
    match v.problem {
        Problem::Womersley => (womersley::run(&v.knobs, v.horizon), scene::Trace::default()),
        p => scene::run(p, &v.knobs, v.horizon, &run_dir(out, i)),
    }
}

/// Fills the scene problems' errors and signals from the traces, against each problem's
/// reference run.
fn measure_scenes(records: &mut [Record], traces: &[scene::Trace]) {
    for p in [Problem::Artery, Problem::Open] {
        let reference = records.iter().position(|r| {
            r.variant.problem == p
                && r.variant.role == Role::Reference
                && r.outcome.status == Status::Ok
        });
        for (i, r) in records.iter_mut().enumerate() {
            if r.variant.problem != p || r.outcome.status != Status::Ok {
                continue;
            }
            r.outcome.signal = scene::signal(&traces[i], scene::PERIOD);
            match reference {
                Some(k) if k != i => {
                    r.outcome.errors = scene::errors(&traces[i], &traces[k], scene::PERIOD)
                }
                _ => {}
            }
        }
    }
}

/// Runs the design and writes accuracy.csv, pareto.png and accuracy.md into `opts.out`.
pub fn accuracy(opts: &AccuracyOptions) -> Result<AccuracyReport, String> {
    let plan = design::design(opts.quick);
    let variants: Vec<Variant> = plan.iter().flat_map(|d| d.variants()).collect();
    std::fs::create_dir_all(&opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
    let mut order: Vec<usize> = (0..variants.len()).collect();
    order.sort_by(|&a, &b| cost(&variants[b]).total_cmp(&cost(&variants[a])));
    let done = std::sync::atomic::AtomicUsize::new(0);
    let results = pool::run_parallel(&order, opts.jobs, &|i| {
        let v = &variants[i];
        let r = run_variant(v, i, &opts.out);
        if opts.verbose {
            let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            crate::say_stderr!(
                "[{k}/{}] {} {}: {} in {:.1} s{}",
                variants.len(),
                v.problem.name(),
                v.label,
                r.0.status.name(),
                r.0.wall_seconds,
                if r.0.message.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", r.0.message)
                }
            );
        }
        r
    });
    let (mut records, traces): (Vec<Record>, Vec<scene::Trace>) = variants
        .into_iter()
        .zip(results)
        .map(|(variant, r)| {
            let (outcome, trace) = r.unwrap_or_else(|| {
                (
                    Outcome::failed(Status::Failed, "the run did not report".into()),
                    scene::Trace::default(),
                )
            });
            (Record { variant, outcome }, trace)
        })
        .unzip();
    measure_scenes(&mut records, &traces);
    let problems: Vec<Problem> = plan.iter().map(|d| d.problem).collect();
    let files = write_outputs(&records, &problems, opts)?;
    Ok(AccuracyReport { records, files })
}

fn write_outputs(
    records: &[Record],
    problems: &[Problem],
    opts: &AccuracyOptions,
) -> Result<Vec<PathBuf>, String> {
    let outputs = [
        (OUTPUT_FILES[0], table::csv_text(records)?.into_bytes()),
        (OUTPUT_FILES[1], pareto::png(records, problems)?),
        (
            OUTPUT_FILES[2],
            report::markdown(records, &opts.command).into_bytes(),
        ),
    ];
    // All three or none: a table without its report would pass for a finished study.
    let files: Vec<(PathBuf, &[u8])> = outputs
        .iter()
        .map(|(name, bytes)| (opts.out.join(name), bytes.as_slice()))
        .collect();
    crate::output::write_all_or_none(&files).map_err(|e| e.to_string())?;
    Ok(files.into_iter().map(|(p, _)| p).collect())
}
