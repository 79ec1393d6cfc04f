//! Comparing finished runs ("treatments"): the figures of each run's last full cycle in one
//! table (`comparison.csv`, `comparison.md`) and overlay plots of diameter, transmural
//! pressure and outlet flow against time. `ibvessel compare` (src/cli/compare.rs) runs scenes
//! or reads folders and calls [`build`] and [`write_files`]; see `docs/compare.md`.
//!
//! Everything is read by column name from `series.csv` and by key from `summary.json`, so
//! periodic-box runs and open-boundary runs (with extra per-outlet columns) compare alike.

pub mod plots;
pub mod report;
pub mod series;
pub mod table;

use std::path::{Path, PathBuf};

use plots::{Line, Plot};
use table::{metrics, rms_differences, FinishedRun, Metrics};

/// A problem with the input of a comparison; the message names the file (and line).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct CompareError {
    pub message: String,
}

impl CompareError {
    pub fn new(message: impl Into<String>) -> Self {
        CompareError {
            message: message.into(),
        }
    }
}

/// The names of the files a comparison writes (interfaces: keep them).
pub const CSV_FILE: &str = "comparison.csv";
pub const MD_FILE: &str = "comparison.md";
pub const DIAMETER_PNG: &str = "diameter.png";
pub const PRESSURE_PNG: &str = "pressure.png";
pub const OUTLET_FLOW_PNG: &str = "outlet_flow.png";
pub const MID_VELOCITY_PNG: &str = "mid_velocity.png";
/// Every file [`build`] makes, for the checks before a comparison runs.
pub const FILES: [&str; 6] = [
    CSV_FILE,
    MD_FILE,
    DIAMETER_PNG,
    PRESSURE_PNG,
    OUTLET_FLOW_PNG,
    MID_VELOCITY_PNG,
];

/// One compared run and where it came from (a sentence for the inputs list).
pub struct Treatment {
    pub folder: FinishedRun,
    pub source: String,
}

/// The rows of the comparison, in input order, with the RMS differences from the first.
pub fn rows(treatments: &[Treatment]) -> Result<Vec<Metrics>, CompareError> {
    let mut rows = treatments
        .iter()
        .map(|t| metrics(&t.folder))
        .collect::<Result<Vec<_>, _>>()?;
    rms_differences(&mut rows);
    Ok(rows)
}

/// Every output file, name and bytes, built in memory (nothing is written yet).
pub fn build(treatments: &[Treatment]) -> Result<Vec<(&'static str, Vec<u8>)>, CompareError> {
    let rows = rows(treatments)?;
    let sources: Vec<String> = treatments.iter().map(|t| t.source.clone()).collect();
    let mut files = vec![
        (CSV_FILE, report::csv(&rows).into_bytes()),
        (MD_FILE, report::markdown(&rows, &sources).into_bytes()),
    ];
    for (name, plot) in overlay_plots(treatments)? {
        let png = plots::render_png(&plot).map_err(CompareError::new)?;
        files.push((name, png));
    }
    Ok(files)
}

/// The overlay plots over each run's whole time span: the three, plus the mid-section
/// velocity (the left panel of the paper's Fig. 8).
fn overlay_plots(treatments: &[Treatment]) -> Result<Vec<(&'static str, Plot)>, CompareError> {
    let mut diameter = Vec::new();
    let mut pressure = Vec::new();
    let mut flow = Vec::new();
    let mut mid = Vec::new();
    for (k, tr) in treatments.iter().enumerate() {
        let s = &tr.folder.series;
        let t = s.required("t")?;
        let curve = |name: &str| -> Result<Vec<(f64, f64)>, CompareError> {
            Ok(t.iter()
                .copied()
                .zip(s.required(name)?.iter().copied())
                .collect())
        };
        let line = |label: String, points, dashed| Line {
            label,
            points,
            color: k,
            dashed,
            markers: false,
        };
        let label = &tr.folder.label;
        diameter.push(line(label.clone(), curve("diameter")?, false));
        pressure.push(line(label.clone(), curve("p_transmural")?, false));
        pressure.push(line(format!("{label} target"), curve("p_target")?, true));
        flow.push(line(label.clone(), curve("q_dw")?, false));
        mid.push(line(label.clone(), curve("v_mid")?, false));
    }
    let plot = |title: &str, y: &str, lines| Plot {
        title: title.into(),
        x_label: "t (s)".into(),
        y_label: y.into(),
        lines,
    };
    Ok(vec![
        (
            DIAMETER_PNG,
            plot("Mid-section diameter", "diameter (cm)", diameter),
        ),
        (
            PRESSURE_PNG,
            plot(
                "Transmural pressure (dashed: target)",
                "p_transmural (mmHg)",
                pressure,
            ),
        ),
        (
            OUTLET_FLOW_PNG,
            plot("Outlet flow q_dw", "q_dw (cm²/s)", flow),
        ),
        (
            MID_VELOCITY_PNG,
            plot(
                "Velocity at the middle of the mid-section (negative: downstream)",
                "v_mid (cm/s)",
                mid,
            ),
        ),
    ])
}

/// Writes `files` into `dir` (created if needed) all or nothing
/// ([`crate::output::write_all_or_none`]): a failure leaves no partial or mixed set of outputs.
pub fn write_files(dir: &Path, files: &[(&str, Vec<u8>)]) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let files: Vec<(PathBuf, &[u8])> = files
        .iter()
        .map(|(name, bytes)| (dir.join(name), bytes.as_slice()))
        .collect();
    crate::output::write_all_or_none(&files)
}
