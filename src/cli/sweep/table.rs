//! `sweep.csv`: one row per variant (its values, its status, the numeric figures of its
//! `summary.json`, its folder), written once all runs are done, by `ibvessel sweep` and by
//! `--collect` alike, and the exit code the statuses make.

use std::collections::{BTreeSet, HashMap, HashSet};
use std::path::Path;

use super::super::batch::Status;
use super::super::{CliError, EXIT_FAILED};
use crate::output::csv::push_record;

/// The summary figures put first in `sweep.csv` when present (issue 5); every other numeric
/// top-level key of `summary.json` follows in alphabetical order.
const PREFERRED_FIGURES: [&str; 6] = [
    "diameter_change_percent",
    "systolic_pressure_ratio",
    "max_inlet_velocity_error_percent",
    "hysteresis_loop_area",
    "steps",
    "wall_seconds",
];

/// One row of `sweep.csv`.
pub(super) struct Row {
    pub(super) values: Vec<String>,
    pub(super) status: Status,
    /// The run's `summary.json` (only when `status` is ok).
    pub(super) summary: Option<serde_json::Value>,
    /// The run's folder, relative to the folder of `sweep.csv`.
    pub(super) dir: String,
}

/// Writes `sweep.csv` and maps the statuses to the exit code: 1 when a variant failed (or,
/// collecting, has no result or was interrupted), else 0; unstable variants are results, not
/// failures.
pub(super) fn finish(
    path: &Path,
    keys: &[String],
    rows: &[Row],
    quiet: bool,
) -> Result<u8, CliError> {
    let csv = table(keys, rows);
    crate::output::write_atomic(path, csv.as_bytes())
        .map_err(|e| CliError::failed(format!("cannot write {}: {e}", path.display())))?;
    let count = |s: Status| rows.iter().filter(|r| r.status == s).count();
    let (ok, unstable, failed, missing, interrupted) = (
        count(Status::Ok),
        count(Status::Unstable),
        count(Status::Failed),
        count(Status::Missing),
        count(Status::Interrupted),
    );
    if !quiet || failed + missing > 0 {
        let mut parts = vec![format!("{ok} ok")];
        if unstable > 0 {
            parts.push(format!("{unstable} unstable"));
        }
        if failed > 0 {
            parts.push(format!("{failed} failed"));
        }
        if missing > 0 {
            parts.push(format!("{missing} missing"));
        }
        if interrupted > 0 {
            parts.push(format!("{interrupted} interrupted"));
        }
        crate::say_stderr!(
            "ibvessel sweep: {} of {} variants; table in {}",
            parts.join(", "),
            rows.len(),
            path.display()
        );
    }
    if failed + missing + interrupted > 0 {
        Ok(EXIT_FAILED)
    } else {
        Ok(0)
    }
}

/// The numeric top-level keys of a summary.
fn figures(summary: &serde_json::Value) -> impl Iterator<Item = (&String, &serde_json::Number)> {
    summary
        .as_object()
        .into_iter()
        .flatten()
        .filter_map(|(k, v)| v.as_number().map(|n| (k, n)))
}

/// The text of `sweep.csv`: the varied keys, `status`, the figures, `dir`.
pub(super) fn table(keys: &[String], rows: &[Row]) -> String {
    let reserved: HashSet<&str> = keys
        .iter()
        .map(String::as_str)
        .chain(["status", "dir"])
        .collect();
    let present: BTreeSet<&str> = rows
        .iter()
        .filter_map(|r| r.summary.as_ref())
        .flat_map(figures)
        .map(|(k, _)| k.as_str())
        .filter(|k| !reserved.contains(k))
        .collect();
    let mut columns: Vec<&str> = PREFERRED_FIGURES
        .iter()
        .copied()
        .filter(|k| present.contains(k))
        .collect();
    columns.extend(present.iter().filter(|k| !PREFERRED_FIGURES.contains(k)));

    let mut out = String::new();
    let header: Vec<&str> = keys
        .iter()
        .map(String::as_str)
        .chain(["status"])
        .chain(columns.iter().copied())
        .chain(["dir"])
        .collect();
    push_record(&mut out, header.iter().map(|s| s.to_string()));
    for r in rows {
        let figures: HashMap<&str, String> = r
            .summary
            .iter()
            .flat_map(figures)
            .map(|(k, n)| (k.as_str(), n.to_string()))
            .collect();
        let cells = r
            .values
            .iter()
            .cloned()
            .chain([r.status.as_str().to_string()])
            .chain(
                columns
                    .iter()
                    .map(|c| figures.get(c).cloned().unwrap_or_default()),
            )
            .chain([r.dir.clone()]);
        push_record(&mut out, cells);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_has_keys_status_figures_dir() {
        let rows = vec![
            Row {
                values: vec!["1".into()],
                status: Status::Ok,
                summary: Some(serde_json::json!({
                    "steps": 10, "wall_seconds": 0.5, "b": 1.5, "cells": [1, 2], "scene": "x"
                })),
                dir: "k=1".into(),
            },
            Row {
                values: vec!["a,b".into()],
                status: Status::Unstable,
                summary: None,
                dir: "k=a_b".into(),
            },
        ];
        assert_eq!(
            table(&["k".into()], &rows),
            "k,status,steps,wall_seconds,b,dir\n1,ok,10,0.5,1.5,k=1\n\"a,b\",unstable,,,,k=a_b\n"
        );
    }
}
