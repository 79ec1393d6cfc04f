//! The run's `summary.json`: what was run, what it cost, the solver statistics, and the
//! last-cycle figures of vessel scenes.

use super::failure::{self, Failure};
use super::recorder::{Recorder, UnconvergedSolves};
use super::step::Simulation;
use crate::model::Model;

/// The summary object (`summary.json`, keys in docs/outputs.md); `failure`: the guard that
/// stopped the run (the figures are then those of the steps done).
pub fn build(
    model: &Model,
    sim: &Simulation,
    recorder: &Recorder,
    wall: f64,
    wall_shear: Option<serde_json::Value>,
    failure: Option<&Failure>,
) -> serde_json::Value {
    let binding = model.binding_dt_limit();
    let mut summary = serde_json::json!({
        "scene": model.name,
        "steps": model.steps,
        "dt": model.dt,
        "t_end": model.t_end,
        "cells": [model.grid.nx, model.grid.ny],
        "wall_seconds": wall,
        "wall_seconds_per_simulated_second": wall / model.t_end.max(1e-300),
        "max_divergence": recorder.max_divergence,
        "final_rel_l2_error": recorder.last_error,
        "effects": model.effects.iter().map(|e| e.label()).collect::<Vec<_>>(),
        // Added for `ibvessel compare`: the cycle length its statistics use, and the largest
        // stable dt (the binding limit `ibvessel check` prints; null when nothing limits dt).
        "period": model.period,
        "dt_limit": binding.as_ref().map(|l| l.dt),
        "dt_limit_reason": binding.as_ref().map(|l| l.reason.clone()),
        "unconverged_solves": recorder.unconverged,
        "solver_statistics": recorder.solver.to_json(),
    });
    if let Some(samples) = sim.driver.cycle_samples() {
        let period = model.period;
        let cycle = crate::diagnostics::cycle::last_cycle(samples, period);
        let obj = summary.as_object_mut().expect("summary is an object");
        match cycle {
            Some(c) => {
                obj.insert(
                    "diameter_change_percent".into(),
                    c.diameter_change_percent.into(),
                );
                obj.insert(
                    "systolic_pressure_ratio".into(),
                    c.systolic_pressure_ratio.into(),
                );
                obj.insert(
                    "max_inlet_velocity_error_percent".into(),
                    c.max_inlet_velocity_error_percent.into(),
                );
                obj.insert("hysteresis_loop_area".into(), c.hysteresis_loop_area.into());
                obj.insert(
                    "last_cycle".into(),
                    serde_json::to_value(c).unwrap_or_default(),
                );
            }
            None => {
                obj.insert(
                    "note".into(),
                    "shorter than one full cycle: no cycle statistics".into(),
                );
            }
        }
    }
    if let Some(w) = wall_shear {
        let obj = summary.as_object_mut().expect("summary is an object");
        obj.insert("wall_shear_stress".into(), w);
    }
    if let (Some(obj), serde_json::Value::Object(part)) = (
        summary.as_object_mut(),
        failure::summary_part(model, failure),
    ) {
        obj.extend(part);
    }
    summary
}

/// The warning printed once when a solve stops at its cycle limit.
pub fn unconverged_warning(u: &UnconvergedSolves) -> String {
    format!(
        "warning: a linear solve did not reach its tolerance at step {} (pressure: {}, Helmholtz: {} so far); see pressure_converged/helmholtz_converged in series.csv and [solver] max_cycles",
        u.first_step.unwrap_or(0),
        u.pressure,
        u.helmholtz
    )
}
