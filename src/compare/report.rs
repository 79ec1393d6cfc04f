//! `comparison.csv` and `comparison.md` from the rows of [`super::table`].
//!
//! Both files have the same columns, listed once in [`COLUMNS`] with unit and definition so
//! that the Markdown's definitions and `docs/compare.md` cannot drift from the CSV header.

use std::fmt::Write as _;

use super::table::{DtLimit, Metrics};
use crate::output::csv::push_record;

/// A column: its name in the CSV header (units in the name), unit, and definition.
pub struct Column {
    pub name: &'static str,
    pub unit: &'static str,
    pub definition: &'static str,
    value: fn(&Metrics) -> Cell,
}

/// One cell, formatted differently for the CSV (full precision) and the Markdown.
enum Cell {
    Number(Option<f64>),
    Integer(Option<u64>),
    Text(String),
}

/// The columns of both files, in order.
pub const COLUMNS: [Column; 19] = [
    Column {
        name: "treatment",
        unit: "",
        definition: "the scene name (`scene` in summary.json, else the folder name)",
        value: |m| Cell::Text(m.label.clone()),
    },
    Column {
        name: "diameter_change_percent",
        unit: "%",
        definition: "(D_max − D_min)/D_min · 100 of the mid-section diameter `diameter` over the cycle",
        value: |m| Cell::Number(Some(m.diameter_change_percent)),
    },
    Column {
        name: "p_systolic_mmhg",
        unit: "mmHg",
        definition: "systolic transmural pressure: the largest `p_transmural` in the cycle",
        value: |m| Cell::Number(Some(m.p_systolic)),
    },
    Column {
        name: "p_diastolic_mmhg",
        unit: "mmHg",
        definition: "diastolic transmural pressure: the smallest `p_transmural` in the cycle",
        value: |m| Cell::Number(Some(m.p_diastolic)),
    },
    Column {
        name: "p_rms_error_mmhg",
        unit: "mmHg",
        definition: "error against the target: √(mean over the cycle of (p_transmural − p_target)²), time-weighted (trapezoidal rule)",
        value: |m| Cell::Number(Some(m.p_rms_error)),
    },
    Column {
        name: "systolic_pressure_ratio",
        unit: "–",
        definition: "max p_transmural / max p_target in the cycle (1 = systolic peak on target; empty when p_target is never positive)",
        value: |m| Cell::Number(m.systolic_pressure_ratio),
    },
    Column {
        name: "loop_area_mmhg_cm",
        unit: "mmHg·cm",
        definition: "signed area of the closed (p_transmural, diameter) loop over the cycle (shoelace, closing edge included), positive counterclockwise, i.e. when the diameter lags the pressure",
        value: |m| Cell::Number(Some(m.loop_area)),
    },
    Column {
        name: "q_mean_cm2_s",
        unit: "cm²/s",
        definition: "mean outlet flow: time average of `q_dw` (flux per unit depth, positive downstream) over the cycle",
        value: |m| Cell::Number(Some(m.q_mean)),
    },
    Column {
        name: "q_peak_cm2_s",
        unit: "cm²/s",
        definition: "peak outlet flow: the largest `q_dw` in the cycle",
        value: |m| Cell::Number(Some(m.q_peak)),
    },
    Column {
        name: "v_mid_mean_cm_s",
        unit: "cm/s",
        definition: "time average of `v_mid`, the longitudinal velocity at the middle of the mid cross-section (negative = downstream)",
        value: |m| Cell::Number(Some(m.v_mid_mean)),
    },
    Column {
        name: "v_mid_rms_diff_cm_s",
        unit: "cm/s",
        definition: "RMS difference of `v_mid` from the first treatment's: the other run's v_mid interpolated linearly onto the first run's sample times at the same phase of its own cycle (t − cycle start), time-weighted RMS over the first run's cycle; 0 for the first row; empty without two common samples",
        value: |m| Cell::Number(m.v_mid_rms_diff),
    },
    Column {
        name: "cells",
        unit: "",
        definition: "grid cells nx·ny (`cells` in summary.json)",
        value: |m| Cell::Integer(m.cells()),
    },
    Column {
        name: "steps",
        unit: "",
        definition: "time steps of the run (`steps`)",
        value: |m| Cell::Integer(m.steps),
    },
    Column {
        name: "wall_seconds_per_simulated_second",
        unit: "s/s",
        definition: "wall-clock seconds per simulated second of the whole run (`wall_seconds_per_simulated_second`, else wall_seconds / t_end)",
        value: |m| Cell::Number(m.wall_per_simulated),
    },
    Column {
        name: "dt_s",
        unit: "s",
        definition: "the time step the run used (`dt`)",
        value: |m| Cell::Number(m.dt),
    },
    Column {
        name: "dt_limit_s",
        unit: "s",
        definition: "largest stable dt: the binding time-step limit of the model's effects, as `ibvessel check` prints it (`dt_limit`); `inf` when no effect limits dt; empty when summary.json predates the key",
        value: |m| match &m.dt_limit {
            DtLimit::Limit(l, _) => Cell::Number(Some(*l)),
            DtLimit::Unlimited => Cell::Text("inf".into()),
            DtLimit::Unknown => Cell::Number(None),
        },
    },
    Column {
        name: "cycle_start_s",
        unit: "s",
        definition: "start of the window the cycle figures cover: the last full cycle [kT, (k+1)T] of period T, or the run's first sample when it is shorter than T",
        value: |m| Cell::Number(Some(m.window.0)),
    },
    Column {
        name: "cycle_end_s",
        unit: "s",
        definition: "end of that window",
        value: |m| Cell::Number(Some(m.window.1)),
    },
    Column {
        name: "full_cycle",
        unit: "",
        definition: "`true` when the window is a full cycle, `false` when the run is shorter than one period",
        value: |m| Cell::Text(m.full_cycle.to_string()),
    },
];

/// The text of `comparison.csv`: a header, one row per treatment, then `dir` (the run folder).
pub fn csv(rows: &[Metrics]) -> String {
    let mut out = String::new();
    push_record(
        &mut out,
        COLUMNS
            .iter()
            .map(|c| c.name.to_string())
            .chain(["dir".to_string()]),
    );
    for m in rows {
        let cells = COLUMNS.iter().map(|c| match (c.value)(m) {
            // Shortest text that reads back to the same f64; empty for a missing or NaN value.
            Cell::Number(Some(x)) if x.is_finite() => x.to_string(),
            Cell::Number(Some(x)) if x.is_infinite() => {
                if x > 0.0 { "inf" } else { "-inf" }.to_string()
            }
            Cell::Number(_) => String::new(),
            Cell::Integer(i) => i.map(|i| i.to_string()).unwrap_or_default(),
            Cell::Text(t) => t,
        });
        push_record(&mut out, cells.chain([m.dir.display().to_string()]));
    }
    out
}

/// Four significant digits, for people.
fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let magnitude = x.abs().log10().floor();
    if !(-3.0..6.0).contains(&magnitude) {
        return format!("{x:.3e}");
    }
    let decimals = (3.0 - magnitude).max(0.0) as usize;
    format!("{x:.decimals$}")
}

/// Text for a Markdown table cell (no pipes or line breaks).
fn md_escape(text: &str) -> String {
    text.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// The text of `comparison.md`: the table, notes per treatment, inputs and definitions.
/// `inputs[i]` says where row i came from (a scene that was run, or a folder that was read).
pub fn markdown(rows: &[Metrics], inputs: &[String]) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# Comparison of {} treatments\n", rows.len());
    let _ = writeln!(
        md,
        "Written by `ibvessel compare` (ibvessel {}). Each row is one run; the cycle figures \
         cover its last full cycle (columns `cycle_start_s`–`cycle_end_s`). Pressures in mmHg, \
         flows per unit depth in cm²/s, velocities in cm/s. The same table with full precision \
         is `comparison.csv`; the plots are `diameter.png`, `pressure.png`, \
         `outlet_flow.png` and `mid_velocity.png`.\n",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        md,
        "| {} |",
        COLUMNS
            .iter()
            .map(|c| c.name)
            .collect::<Vec<_>>()
            .join(" | ")
    );
    let _ = writeln!(md, "|{}", "---|".repeat(COLUMNS.len()));
    for m in rows {
        let cells: Vec<String> = COLUMNS
            .iter()
            .map(|c| match (c.value)(m) {
                Cell::Number(Some(x)) if !x.is_nan() => short(x),
                Cell::Number(_) => "—".into(),
                Cell::Integer(i) => i.map_or("—".into(), |i| i.to_string()),
                Cell::Text(t) => md_escape(&t),
            })
            .collect();
        let _ = writeln!(md, "| {} |", cells.join(" | "));
    }
    let flagged: Vec<&Metrics> = rows.iter().filter(|m| !m.notes.is_empty()).collect();
    if !flagged.is_empty() {
        let _ = writeln!(md, "\n## Notes\n");
        for m in flagged {
            for n in &m.notes {
                let _ = writeln!(md, "- **{}**: {}", md_escape(&m.label), n);
            }
        }
    }
    let _ = writeln!(md, "\n## Inputs\n");
    for (k, (m, source)) in rows.iter().zip(inputs).enumerate() {
        let limit = match &m.dt_limit {
            DtLimit::Limit(l, reason) if !reason.is_empty() => {
                format!("; binding dt limit {} s ({reason})", short(*l))
            }
            _ => String::new(),
        };
        let _ = writeln!(
            md,
            "{}. **{}**: {source}; period {} s{limit}",
            k + 1,
            md_escape(&m.label),
            m.period
        );
    }
    let _ = writeln!(md, "\n## Definitions\n");
    let _ = writeln!(md, "| column | unit | definition |\n|---|---|---|");
    for c in &COLUMNS {
        let _ = writeln!(md, "| `{}` | {} | {} |", c.name, c.unit, c.definition);
    }
    let _ = writeln!(
        md,
        "| `dir` | | the run folder (CSV only; the inputs above list it) |"
    );
    md
}

#[cfg(test)]
mod tests {
    use super::short;

    #[test]
    fn short_numbers() {
        assert_eq!(short(12.3456), "12.35");
        assert_eq!(short(0.012345), "0.01235");
        assert_eq!(short(1234.4), "1234");
        assert_eq!(short(2.5e-5), "2.500e-5");
        assert_eq!(short(0.0), "0");
    }
}
