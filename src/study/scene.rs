//! Problems 2 and 3: a shipped scene (the normal artery, the open-boundary artery) run through
//! the simulation library as `ibvessel run` runs it, at a short horizon on coarse grids, and
//! measured against the design's finest run of the same scene.

use std::path::Path;
use std::time::Instant;

use super::design::Problem;
use super::knobs::Knobs;
use super::outcome::{Errors, Outcome, Status};
use crate::compare::series::Series;
use crate::model::Model;
use crate::output::RunFolder;
use crate::scene::parse_scene;
use crate::simulation::{self, NoProgress, RunError, RunOptions};

/// dt the binding limit is probed at: the default penalty stiffness K = 0.01 g/cm² / dt² makes
/// the penalty limit ≈ 10 dt, so probing at the scene's own 5 µs would let it bind falsely.
const PROBE_DT: f64 = 1e-4;
/// `[time].period` of both scenes (s): the error window is at most one.
pub const PERIOD: f64 = 1.0;
/// Points of the resampled diameter the dt ladder differences.
const SIGNAL_POINTS: usize = 100;

/// The time series a scene run is judged by (and the figure made from them).
#[derive(Clone, Debug, Default)]
pub struct Trace {
    pub t: Vec<f64>,
    pub diameter: Vec<f64>,
    pub pressure: Vec<f64>,
    /// The summary figure `diameter_change_percent`, (max − min)/min of the diameter in %, over
    /// the error window (the summary's own needs a full cycle; the study's horizons are
    /// shorter).
    pub diameter_change: f64,
}

/// The scene file and the overrides that hold for every run of `problem`.
fn scene_of(problem: Problem) -> (&'static str, f64, Vec<String>) {
    let common = ["output.fields=false", "output.plots=false"].map(String::from);
    match problem {
        // normal.toml at coarse grids needs normal_quick.toml's two coarse-grid settings
        // (docs/validation.md): start at the diastolic shape, pumps 10× stiffer.
        Problem::Artery => (
            "cases/normal.toml",
            16.0,
            [
                &common[..],
                &[
                    "wall.initial_pressure=35".into(),
                    "driving.alpha=5e5".into(),
                ],
            ]
            .concat(),
        ),
        Problem::Open => ("cases/open_pressure.toml", 12.0, common.to_vec()),
        Problem::Womersley => unreachable!("the Womersley problem is not a scene"),
    }
}

/// The overrides that set `k` and `horizon`, for a given dt.
fn overrides(problem: Problem, k: &Knobs, horizon: f64, dt: f64) -> Vec<String> {
    let (_, length, mut sets) = scene_of(problem);
    let ny = (k.n_across as f64 * length / 4.0).round() as usize;
    sets.extend([
        format!("domain.cells=[{}, {ny}]", k.n_across),
        format!("time.dt={dt:e}"),
        format!("time.cycles={horizon}"),
        format!("ib.kernel=\"{}\"", k.kernel_name()),
        format!("ib.scheme=\"{}\"", k.scheme_name()),
        format!("fluid.convection=\"{}\"", k.convection_name()),
        format!("fluid.viscous=\"{}\"", k.viscous_name()),
        format!("solver.tolerance={:e}", k.tolerance),
        format!("vessel.ds={:e}", k.ds_over_h * k.h()),
        // A row about every millisecond of simulated time.
        format!(
            "output.series_every={}",
            ((1e-3 / dt).round() as usize).max(1)
        ),
    ]);
    sets
}

/// The text of `origin` (a scene of `scene_of`), compiled in: the study measures the shipped
/// scenes from any working directory (their waveforms have built-in copies too).
fn scene_text(origin: &str) -> &'static str {
    match origin {
        "cases/normal.toml" => include_str!("../../cases/normal.toml"),
        "cases/open_pressure.toml" => include_str!("../../cases/open_pressure.toml"),
        _ => unreachable!("scene_of names only the two scenes above"),
    }
}

/// The model of `k`: probed once for its binding limit, then built at `dt_factor` of it.
fn model(problem: Problem, k: &Knobs, horizon: f64) -> Result<Model, String> {
    let origin = scene_of(problem).0;
    let path = Path::new(origin);
    let build = |dt: f64| {
        parse_scene(
            scene_text(origin),
            origin,
            &overrides(problem, k, horizon, dt),
        )
        .and_then(|s| Model::from_scene(&s))
        .map_err(|e| e.to_string())
    };
    let probe = build(PROBE_DT)?;
    let limit = probe
        .binding_dt_limit()
        .ok_or_else(|| format!("{}: nothing limits dt", path.display()))?;
    build(k.dt_factor * limit.dt)
}

/// Runs `k` into `dir`; the outcome (errors still unset) and the trace.
pub fn run(problem: Problem, k: &Knobs, horizon: f64, dir: &Path) -> (Outcome, Trace) {
    let started = Instant::now();
    let model = match model(problem, k, horizon) {
        Ok(m) => m,
        Err(e) => return (Outcome::failed(Status::Failed, e), Trace::default()),
    };
    let mut outcome = Outcome::failed(Status::Failed, String::new());
    outcome.dt = model.dt;
    outcome.cells = model.grid.nx * model.grid.ny;
    outcome.wall_points = model.structures.curves.iter().map(|c| c.len()).sum();
    let opts = RunOptions {
        out_dir: dir.to_path_buf(),
        quiet: true,
        ..Default::default()
    };
    let result = RunFolder::create(dir)
        .map_err(RunError::from)
        .and_then(|_| simulation::run(&model, &opts, &mut NoProgress));
    outcome.wall_seconds = started.elapsed().as_secs_f64();
    let report = match result {
        Ok(r) => r,
        Err(e) => {
            outcome.status = match e {
                RunError::Unstable(_) => Status::Unstable,
                _ => Status::Failed,
            };
            outcome.message = e.to_string();
            return (outcome, Trace::default());
        }
    };
    outcome.steps = report.steps;
    match read_trace(dir, model.period) {
        Ok(trace) => {
            outcome.status = Status::Ok;
            (outcome, trace)
        }
        Err(e) => {
            outcome.message = e;
            (outcome, Trace::default())
        }
    }
}

fn read_trace(dir: &Path, period: f64) -> Result<Trace, String> {
    let series = Series::read(&RunFolder::new(dir).series()).map_err(|e| e.to_string())?;
    let col = |name: &str| series.required(name).map(<[f64]>::to_vec);
    let col = |name: &str| col(name).map_err(|e| e.to_string());
    let mut trace = Trace {
        t: col("t")?,
        diameter: col("diameter")?,
        pressure: col("p_transmural")?,
        diameter_change: f64::NAN,
    };
    let w = window(&trace, period);
    let (lo, hi) = trace
        .t
        .iter()
        .zip(&trace.diameter)
        .filter(|(t, d)| **t >= w.0 && d.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (_, &d)| {
            (a.min(d), b.max(d))
        });
    trace.diameter_change = 100.0 * (hi - lo) / lo;
    Ok(trace)
}

/// Linear interpolation of `(t, y)` at `s` (clamped at the ends).
fn interpolate(t: &[f64], y: &[f64], s: f64) -> f64 {
    let k = t.partition_point(|&x| x < s);
    if k == 0 {
        return y.first().copied().unwrap_or(f64::NAN);
    }
    if k >= t.len() {
        return y.last().copied().unwrap_or(f64::NAN);
    }
    let w = (s - t[k - 1]) / (t[k] - t[k - 1]);
    y[k - 1] + w * (y[k] - y[k - 1])
}

/// The window the errors cover: the last period, or the whole run when it is shorter.
fn window(trace: &Trace, period: f64) -> (f64, f64) {
    let end = trace.t.last().copied().unwrap_or(0.0);
    ((end - period).max(0.0), end)
}

/// `‖y − y_ref‖₂ / ‖y_ref − mean(y_ref)‖₂` over the run's samples in the window: relative to
/// the reference's swing, so 10 % means a tenth of the pulse, not of the mean diameter.
fn relative_l2(run: &Trace, y: &[f64], reference: &Trace, y_ref: &[f64], w: (f64, f64)) -> f64 {
    let pairs: Vec<(f64, f64)> = run
        .t
        .iter()
        .zip(y)
        .filter(|(t, _)| **t >= w.0 && **t <= w.1)
        .map(|(&t, &v)| (v, interpolate(&reference.t, y_ref, t)))
        .collect();
    let n = pairs.len().max(1) as f64;
    let mean = pairs.iter().map(|p| p.1).sum::<f64>() / n;
    let num: f64 = pairs.iter().map(|(a, b)| (a - b).powi(2)).sum();
    let den: f64 = pairs.iter().map(|(_, b)| (b - mean).powi(2)).sum();
    (num / den.max(1e-300)).sqrt()
}

/// The errors of `run` against `reference`.
pub fn errors(run: &Trace, reference: &Trace, period: f64) -> Errors {
    let w = window(reference, period);
    Errors {
        diameter: relative_l2(run, &run.diameter, reference, &reference.diameter, w),
        pressure: relative_l2(run, &run.pressure, reference, &reference.pressure, w),
        summary: ((run.diameter_change - reference.diameter_change) / reference.diameter_change)
            .abs(),
        ..Errors::default()
    }
}

/// The diameter at fixed times of the window: what the dt ladder differences.
pub fn signal(trace: &Trace, period: f64) -> Vec<f64> {
    let (a, b) = window(trace, period);
    (0..SIGNAL_POINTS)
        .map(|k| {
            let s = a + (b - a) * k as f64 / (SIGNAL_POINTS - 1) as f64;
            interpolate(&trace.t, &trace.diameter, s)
        })
        .collect()
}
