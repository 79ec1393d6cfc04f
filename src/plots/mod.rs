//! Plots drawn after every run from the run's own files (`series.csv`, `summary.json`,
//! `velocity_profiles.csv`, `walls_cycle.vtp`) into `plots/*.png`, chosen by what the scene computed: a column or file
//! the run did not write means its plot is not drawn. Rendering is `compare`'s (embedded font,
//! no system fonts; [`crate::compare::plots`]).

mod profiles;
mod walls;

use crate::compare::plots::{render_png, Line, Plot};
use crate::compare::series::Series;
use crate::diagnostics::cycle::{in_window, last_cycle_window, loop_area};
use crate::output::{write_atomic, RunFolder};
use std::path::PathBuf;

/// Draws the plots of `folder`'s run (nothing when `enabled` is false: `[output] plots`);
/// returns the files written. Problems name the file they come from.
pub fn after_run(folder: &RunFolder, enabled: bool) -> Result<Vec<PathBuf>, String> {
    if !enabled {
        return Ok(Vec::new());
    }
    let series = Series::read(&folder.series()).map_err(|e| e.to_string())?;
    let summary: Option<serde_json::Value> = crate::input_file::read_text(folder.summary())
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok());
    let mut plots = series_plots(&series);
    if let Some(p) = summary.as_ref().and_then(|s| loop_plot(&series, s)) {
        plots.push(p);
    }
    if folder.velocity_profiles().is_file() {
        if let Some(p) = profiles::profile_plot(&folder.velocity_profiles())? {
            plots.push(("velocity_profiles", p));
        }
    }
    if folder.walls_cycle().is_file() {
        plots.extend(walls::wall_shear_plots(&folder.walls_cycle())?);
    }
    if plots.is_empty() {
        return Ok(Vec::new());
    }
    std::fs::create_dir_all(folder.plots_dir())
        .map_err(|e| format!("{}: {e}", folder.plots_dir().display()))?;
    let mut written = Vec::new();
    for (name, plot) in plots {
        let path = folder.plot(name);
        let png = render_png(&plot)?;
        write_atomic(&path, &png).map_err(|e| format!("{}: {e}", path.display()))?;
        written.push(path);
    }
    Ok(written)
}

/// One line from two columns, if the run wrote both.
fn line(s: &Series, x: &str, y: &str, label: &str, color: usize, dashed: bool) -> Option<Line> {
    let (xs, ys) = (s.column(x)?, s.column(y)?);
    if ys.iter().all(|v| !v.is_finite()) {
        return None;
    }
    Some(Line {
        label: label.into(),
        points: xs.iter().copied().zip(ys.iter().copied()).collect(),
        color,
        dashed,
        markers: false,
    })
}

fn plot(title: &str, x: &str, y: &str, lines: Vec<Option<Line>>) -> Option<Plot> {
    let lines: Vec<Line> = lines.into_iter().flatten().collect();
    (!lines.is_empty()).then(|| Plot {
        title: title.into(),
        x_label: x.into(),
        y_label: y.into(),
        lines,
    })
}

/// Time series plots: what every run has, then the vessel's (paper Figs. 5 and 6).
fn series_plots(s: &Series) -> Vec<(&'static str, Plot)> {
    let t = "t (s)";
    let candidates = [
        (
            "kinetic_energy",
            plot(
                "Kinetic energy",
                t,
                "kinetic energy (erg/cm)",
                vec![line(s, "t", "kinetic_energy", "½ρ∫|u|²", 0, false)],
            ),
        ),
        (
            "exact_error",
            plot(
                "Error against the exact solution",
                t,
                "relative L2 velocity error (–)",
                vec![line(
                    s,
                    "t",
                    "rel_l2_error",
                    "‖u − u_exact‖/‖u_exact‖",
                    3,
                    false,
                )],
            ),
        ),
        (
            "diameter",
            plot(
                "Lumen diameter at the mid cross-section",
                t,
                "diameter (cm)",
                vec![line(s, "t", "diameter", "diameter", 0, false)],
            ),
        ),
        (
            "wall_displacement",
            plot(
                "Radial wall displacement at the mid cross-section",
                t,
                "outward displacement (cm)",
                vec![line(
                    s,
                    "t",
                    "wall_disp_mid",
                    "mean of both walls",
                    1,
                    false,
                )],
            ),
        ),
        (
            "transmural_pressure",
            plot(
                "Transmural pressure and its target (Fig. 5)",
                t,
                "pressure (mmHg)",
                vec![
                    line(s, "t", "p_transmural", "p_in − p_ex", 0, false),
                    line(s, "t", "p_target", "target p̃(t)", 3, true),
                ],
            ),
        ),
        (
            "inlet_outlet_velocity",
            plot(
                "Inlet and outlet velocity against the desired (Fig. 6)",
                t,
                "longitudinal velocity v (cm/s)",
                vec![
                    line(s, "t", "v_up", "v upstream", 0, false),
                    line(s, "t", "v_up_target", "desired upstream", 0, true),
                    line(s, "t", "v_dw", "v downstream", 1, false),
                    line(s, "t", "v_dw_target", "desired downstream", 1, true),
                ],
            ),
        ),
    ];
    candidates
        .into_iter()
        .filter_map(|(name, p)| p.map(|p| (name, p)))
        .collect()
}

/// The (p_transmural, diameter) loop over the last full cycle with its signed area (Fig. 7).
fn loop_plot(s: &Series, summary: &serde_json::Value) -> Option<(&'static str, Plot)> {
    let period = summary["period"].as_f64()?;
    let t_end = summary["t_end"].as_f64()?;
    let (start, end) = last_cycle_window(t_end, period)?;
    let (t, p, d) = (
        s.column("t")?,
        s.column("p_transmural")?,
        s.column("diameter")?,
    );
    let tol = 1e-9 * period;
    let points: Vec<(f64, f64)> = (0..t.len())
        .filter(|&k| in_window(t[k], (start, end), tol))
        .map(|k| (p[k], d[k]))
        .filter(|(p, d)| p.is_finite() && d.is_finite())
        .collect();
    if points.len() < 3 {
        return None;
    }
    let area = loop_area(points.iter().copied());
    let mut closed = points.clone();
    closed.push(points[0]);
    let title = format!(
        "Pressure–diameter loop, cycle {start:.3}–{end:.3} s: signed area {area:.4e} mmHg·cm (Fig. 7)"
    );
    Some((
        "pressure_diameter_loop",
        Plot {
            title,
            x_label: "transmural pressure (mmHg)".into(),
            y_label: "diameter (cm)".into(),
            lines: vec![Line {
                label: "last cycle (positive area: counterclockwise)".into(),
                points: closed,
                color: 4,
                dashed: false,
                markers: false,
            }],
        },
    ))
}
