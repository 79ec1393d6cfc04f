//! The figures of one finished run folder (`series.csv` + `summary.json`) over its last full
//! cycle: one row of the comparison. Definitions are in `docs/compare.md`; the report repeats
//! them from [`super::report::COLUMNS`].

use std::path::{Path, PathBuf};

use serde_json::Value;

use super::series::Series;
use super::CompareError;
use crate::diagnostics::cycle::{in_window, last_cycle_window, loop_area};

/// `series.csv` columns every compared run must have (the vessel columns both the periodic
/// box and the open-boundary scenes write).
pub const REQUIRED_COLUMNS: [&str; 6] =
    ["t", "diameter", "p_transmural", "p_target", "q_dw", "v_mid"];

/// A finished run's output, read and checked.
#[derive(Clone, Debug)]
pub struct FinishedRun {
    pub dir: PathBuf,
    /// The scene name from `summary.json`, else the folder name.
    pub label: String,
    pub series: Series,
    pub summary: Value,
    /// `[time].period` of the folder's `scene.toml`, for summaries written before `period`
    /// was a key.
    scene_period: Option<f64>,
}

impl FinishedRun {
    /// Reads `dir/series.csv` and `dir/summary.json`; every problem names the file.
    pub fn read(dir: &Path) -> Result<FinishedRun, CompareError> {
        let layout = crate::output::RunFolder::new(dir);
        let series_path = layout.series();
        let summary_path = layout.summary();
        for p in [&series_path, &summary_path] {
            if !p.is_file() {
                return Err(CompareError::new(format!(
                    "{}: missing (a finished run folder holds series.csv and summary.json; a run killed before its end has none)",
                    p.display()
                )));
            }
        }
        let text = crate::input_file::read_text(&summary_path).map_err(|e| {
            CompareError::new(format!("{}: cannot read: {e}", summary_path.display()))
        })?;
        let summary: Value = serde_json::from_str(&text).map_err(|e| {
            CompareError::new(format!(
                "{}:{}:{}: not valid JSON: {e}",
                summary_path.display(),
                e.line(),
                e.column()
            ))
        })?;
        if !summary.is_object() {
            return Err(CompareError::new(format!(
                "{}: expected a JSON object (a run summary)",
                summary_path.display()
            )));
        }
        if let Some(why) = stopped_unstable(&summary) {
            return Err(CompareError::new(format!(
                "{}: the run stopped unstable ({why}): it has no figures to compare",
                summary_path.display()
            )));
        }
        if let Some(why) = interrupted(&summary) {
            return Err(CompareError::new(format!(
                "{}: the run was interrupted ({why}): its figures cover only the steps done; finish it with `ibvessel run --resume {}` first",
                summary_path.display(),
                dir.display()
            )));
        }
        let series = Series::read(&series_path)?;
        for c in REQUIRED_COLUMNS {
            series.required(c)?;
        }
        series.times_increase()?;
        if series.len() < 2 {
            return Err(CompareError::new(format!(
                "{}: {} data rows; at least 2 are needed",
                series_path.display(),
                series.len()
            )));
        }
        let t = series.required("t")?;
        if let Some(k) = t.iter().position(|x| x.is_nan()) {
            return Err(CompareError::new(format!(
                "{}:{}: column t is empty",
                series_path.display(),
                k + 2
            )));
        }
        if let Some(k) = (1..t.len()).find(|&k| t[k] < t[k - 1]) {
            // Header is line 1, so row k is on line k + 2.
            return Err(CompareError::new(format!(
                "{}:{}: t = {} does not follow t = {} (times must increase)",
                series_path.display(),
                k + 2,
                t[k],
                t[k - 1]
            )));
        }
        let label = summary
            .get("scene")
            .and_then(Value::as_str)
            .map(str::to_string)
            .or_else(|| dir.file_name().map(|n| n.to_string_lossy().into_owned()))
            .unwrap_or_else(|| dir.display().to_string());
        Ok(FinishedRun {
            dir: dir.to_path_buf(),
            label,
            series,
            summary,
            scene_period: scene_period(&layout.scene()),
        })
    }

    fn number(&self, key: &str) -> Option<f64> {
        self.summary.get(key).and_then(Value::as_f64)
    }
}

/// `guard at step N (t = … s)` when the summary says the run stopped unstable.
fn stopped_unstable(summary: &Value) -> Option<String> {
    if summary.get("status").and_then(Value::as_str) != Some("unstable") {
        return None;
    }
    let failure = summary.get("failure");
    let field = |k: &str| {
        failure
            .and_then(|f| f.get(k))
            .cloned()
            .unwrap_or(Value::Null)
    };
    Some(format!(
        "guard {} at step {} (t = {} s)",
        field("guard"),
        field("step"),
        field("t")
    ))
}

/// Where an interrupted run stopped (`status: "interrupted"`), else `None`.
fn interrupted(summary: &Value) -> Option<String> {
    if summary.get("status").and_then(Value::as_str) != Some("interrupted") {
        return None;
    }
    let stop = summary.get("interrupted");
    let field = |k: &str| stop.and_then(|f| f.get(k)).cloned().unwrap_or(Value::Null);
    let signal = field("signal");
    Some(format!(
        "{} at step {} (t = {} s)",
        signal.as_str().unwrap_or("a signal"),
        field("step"),
        field("t")
    ))
}

/// `[time].period` of a resolved scene file (1 s, the schema default, when `[time]` has none).
fn scene_period(path: &Path) -> Option<f64> {
    let doc: toml::Table = crate::input_file::read_text(path).ok()?.parse().ok()?;
    let time = doc.get("time")?.as_table()?;
    match time.get("period") {
        Some(p) => p.as_float().or_else(|| p.as_integer().map(|i| i as f64)),
        None => Some(1.0),
    }
}

/// The largest stable dt a run recorded.
#[derive(Clone, Debug, PartialEq)]
pub enum DtLimit {
    /// The binding limit (s) and its reason.
    Limit(f64, String),
    /// The run's effects impose no limit (`dt_limit: null`).
    Unlimited,
    /// `summary.json` has no `dt_limit` key (written before compare existed).
    Unknown,
}

/// One row of the comparison.
#[derive(Clone, Debug)]
pub struct Metrics {
    pub label: String,
    pub dir: PathBuf,
    /// The window the cycle figures cover (s).
    pub window: (f64, f64),
    /// False when the run is shorter than one period: the figures cover what exists.
    pub full_cycle: bool,
    pub period: f64,
    /// cm
    pub diameter_min: f64,
    pub diameter_max: f64,
    /// %
    pub diameter_change_percent: f64,
    /// mmHg
    pub p_systolic: f64,
    pub p_diastolic: f64,
    /// mmHg, RMS over the window of p_transmural − p_target.
    pub p_rms_error: f64,
    /// max p_transmural / max p_target; `None` when the target is never positive.
    pub systolic_pressure_ratio: Option<f64>,
    /// mmHg·cm, counterclockwise positive.
    pub loop_area: f64,
    /// cm²/s
    pub q_mean: f64,
    pub q_peak: f64,
    /// cm/s
    pub v_mid_mean: f64,
    /// cm/s; set by [`rms_differences`].
    pub v_mid_rms_diff: Option<f64>,
    pub grid: Option<(u64, u64)>,
    pub steps: Option<u64>,
    /// wall-clock s per simulated s
    pub wall_per_simulated: Option<f64>,
    /// s
    pub dt: Option<f64>,
    pub dt_limit: DtLimit,
    /// What a reader of the table should know about this row.
    pub notes: Vec<String>,
    /// The window's (t − window start, v_mid), for the RMS difference.
    v_mid_phase: Vec<(f64, f64)>,
}

impl Metrics {
    pub fn cells(&self) -> Option<u64> {
        self.grid.map(|(nx, ny)| nx * ny)
    }
}

/// The figures of `run` over its last full cycle.
pub fn metrics(run: &FinishedRun) -> Result<Metrics, CompareError> {
    let t = run.series.required("t")?;
    let mut notes = Vec::new();
    let period = period(run, &mut notes);
    let (window, full_cycle) = cycle_window(t, period, &mut notes);
    let w = Window::pick(&run.series, t, window, period)?;
    for (name, values) in [("diameter", &w.d), ("p_transmural", &w.p)] {
        let bad = values.iter().filter(|x| !x.is_finite()).count();
        if bad > 0 {
            notes.push(format!(
                "{bad} of the window's {} rows have no finite {name}: its figures cover the rest (the loop area needs every row)",
                values.len()
            ));
        }
    }
    let (d_min, d_max) = (min(&w.d), max(&w.d));
    let err: Vec<f64> = w.p.iter().zip(&w.target).map(|(a, b)| a - b).collect();
    let target_max = max(&w.target);
    let systolic_pressure_ratio = (target_max > 0.0).then(|| max(&w.p) / target_max);
    if systolic_pressure_ratio.is_none() {
        notes.push("p_target is never positive (no pressure feedback?): no systolic ratio".into());
    }
    let dt_limit = recorded_dt_limit(&run.summary, &mut notes);
    let (grid, wall_per_simulated) = recorded_cost(run, &mut notes);
    Ok(Metrics {
        label: run.label.clone(),
        dir: run.dir.clone(),
        window,
        full_cycle,
        period,
        diameter_min: d_min,
        diameter_max: d_max,
        diameter_change_percent: (d_max - d_min) / d_min * 100.0,
        p_systolic: max(&w.p),
        p_diastolic: min(&w.p),
        p_rms_error: rms(&w.t, &err),
        systolic_pressure_ratio,
        loop_area: loop_area(w.p.iter().copied().zip(w.d.iter().copied())),
        q_mean: mean(&w.t, &w.q),
        q_peak: max(&w.q),
        v_mid_mean: mean(&w.t, &w.v),
        v_mid_rms_diff: None,
        grid,
        steps: run.summary.get("steps").and_then(Value::as_u64),
        wall_per_simulated,
        dt: run.number("dt"),
        dt_limit,
        notes,
        v_mid_phase: w.t.iter().map(|x| x - window.0).zip(w.v).collect(),
    })
}

/// The run's period: from `summary.json`, else its `scene.toml`, else 1 s with a note.
fn period(run: &FinishedRun, notes: &mut Vec<String>) -> f64 {
    match (run.number("period"), run.scene_period) {
        (Some(p), _) => p,
        (None, Some(p)) => p,
        (None, None) => {
            notes.push(
                "period not recorded (no `period` in summary.json, no scene.toml): 1 s assumed"
                    .into(),
            );
            1.0
        }
    }
}

/// The last full cycle of the times `t`, and whether there is one; a run shorter than one
/// period is taken whole, with a note.
fn cycle_window(t: &[f64], period: f64, notes: &mut Vec<String>) -> ((f64, f64), bool) {
    let (t0, t1) = (t[0], t[t.len() - 1]);
    match last_cycle_window(t1, period) {
        Some(w) if w.0 >= t0 - 1e-9 * period => (w, true),
        _ => {
            notes.push(format!(
                "shorter than one period ({period} s): figures over the whole run, t = {t0}–{t1} s"
            ));
            ((t0, t1), false)
        }
    }
}

/// The columns the figures are made of, restricted to the window's rows.
struct Window {
    t: Vec<f64>,
    /// diameter
    d: Vec<f64>,
    /// p_transmural
    p: Vec<f64>,
    /// p_target
    target: Vec<f64>,
    /// q_dw
    q: Vec<f64>,
    /// v_mid
    v: Vec<f64>,
}

impl Window {
    /// The rows of `series` whose time `t` lies in `window` (within 1e-9 of the period), the
    /// initial state excepted ([`in_window`]).
    fn pick(
        series: &Series,
        t: &[f64],
        window: (f64, f64),
        period: f64,
    ) -> Result<Window, CompareError> {
        let eps = 1e-9 * period.abs().max(1e-300);
        let idx: Vec<usize> = (0..t.len())
            .filter(|&k| in_window(t[k], window, eps))
            .collect();
        let pick = |name: &str| -> Result<Vec<f64>, CompareError> {
            let c = series.required(name)?;
            Ok(idx.iter().map(|&k| c[k]).collect())
        };
        Ok(Window {
            t: idx.iter().map(|&k| t[k]).collect(),
            d: pick("diameter")?,
            p: pick("p_transmural")?,
            target: pick("p_target")?,
            q: pick("q_dw")?,
            v: pick("v_mid")?,
        })
    }
}

/// The largest stable dt `summary.json` records, with a note when it records none.
fn recorded_dt_limit(summary: &Value, notes: &mut Vec<String>) -> DtLimit {
    let dt_limit = match summary.get("dt_limit") {
        Some(Value::Null) => DtLimit::Unlimited,
        Some(x) => match x.as_f64() {
            Some(l) => DtLimit::Limit(
                l,
                summary
                    .get("dt_limit_reason")
                    .and_then(Value::as_str)
                    .unwrap_or("")
                    .to_string(),
            ),
            None => DtLimit::Unknown,
        },
        None => DtLimit::Unknown,
    };
    if dt_limit == DtLimit::Unknown {
        notes.push("summary.json has no dt_limit (an older run): largest stable dt unknown".into());
    }
    dt_limit
}

/// The run's grid and wall-clock seconds per simulated second, with a note for each of the
/// cells, steps and wall time `summary.json` does not record.
fn recorded_cost(run: &FinishedRun, notes: &mut Vec<String>) -> (Option<(u64, u64)>, Option<f64>) {
    let grid = run.summary.get("cells").and_then(|c| {
        let c = c.as_array()?;
        Some((c.first()?.as_u64()?, c.get(1)?.as_u64()?))
    });
    let wall_per_simulated = run
        .number("wall_seconds_per_simulated_second")
        .or_else(|| Some(run.number("wall_seconds")? / run.number("t_end").filter(|&x| x > 0.0)?));
    for (what, missing) in [
        ("cells", grid.is_none()),
        ("steps", run.number("steps").is_none()),
        ("wall time", wall_per_simulated.is_none()),
    ] {
        if missing {
            notes.push(format!("summary.json does not record the {what}"));
        }
    }
    (grid, wall_per_simulated)
}

/// Sets each row's `v_mid_rms_diff`: the RMS over the first row's window of the difference of
/// v_mid from the first row's, both taken at the same phase of their own windows (the other
/// run's v_mid interpolated linearly onto the first run's sample times). Phases the other
/// window does not cover are left out; with fewer than two common samples it stays `None`.
pub fn rms_differences(rows: &mut [Metrics]) {
    let Some(first) = rows.first() else { return };
    let reference = first.v_mid_phase.clone();
    for r in rows.iter_mut() {
        let (mut times, mut diffs) = (Vec::new(), Vec::new());
        for &(tau, v_ref) in &reference {
            if let Some(v) = interpolate(&r.v_mid_phase, tau) {
                times.push(tau);
                diffs.push(v - v_ref);
            }
        }
        r.v_mid_rms_diff = (times.len() >= 2).then(|| rms(&times, &diffs));
    }
}

/// Linear interpolation in the (sorted) points at `x`; `None` outside them.
fn interpolate(points: &[(f64, f64)], x: f64) -> Option<f64> {
    let (first, last) = (points.first()?, points.last()?);
    let tol = 1e-12 * (last.0 - first.0).abs().max(1e-300);
    if x < first.0 - tol || x > last.0 + tol {
        return None;
    }
    let k = points.partition_point(|p| p.0 < x);
    if k == 0 {
        return Some(first.1);
    }
    if k >= points.len() {
        return Some(last.1);
    }
    let (a, b) = (points[k - 1], points[k]);
    if b.0 == x || b.0 == a.0 {
        return Some(b.1);
    }
    Some(a.1 + (x - a.0) / (b.0 - a.0) * (b.1 - a.1))
}

fn max(x: &[f64]) -> f64 {
    x.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

fn min(x: &[f64]) -> f64 {
    x.iter().copied().fold(f64::INFINITY, f64::min)
}

/// Time average by the trapezoidal rule (samples need not be evenly spaced: the last row of a
/// run may fall between output intervals); the plain average if all times coincide.
pub fn mean(t: &[f64], f: &[f64]) -> f64 {
    let span = match (t.first(), t.last()) {
        (Some(a), Some(b)) => b - a,
        _ => return f64::NAN,
    };
    if span <= 0.0 {
        return f.iter().sum::<f64>() / f.len() as f64;
    }
    let integral: f64 = (1..t.len())
        .map(|k| 0.5 * (f[k] + f[k - 1]) * (t[k] - t[k - 1]))
        .sum();
    integral / span
}

/// Root mean square in time, √(mean f²).
pub fn rms(t: &[f64], f: &[f64]) -> f64 {
    let sq: Vec<f64> = f.iter().map(|x| x * x).collect();
    mean(t, &sq).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_and_means() {
        let pts = [(0.0, 0.0), (1.0, 2.0), (3.0, 0.0)];
        assert_eq!(interpolate(&pts, 0.5), Some(1.0));
        assert_eq!(interpolate(&pts, 2.0), Some(1.0));
        assert_eq!(interpolate(&pts, 3.0), Some(0.0));
        assert_eq!(interpolate(&pts, 3.5), None);
        // Uneven spacing is weighted by time.
        assert_eq!(mean(&[0.0, 1.0, 3.0], &[0.0, 2.0, 0.0]), 1.0);
        assert_eq!(rms(&[0.0, 1.0], &[3.0, 3.0]), 3.0);
    }
}
