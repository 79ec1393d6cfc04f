//! Why a run stopped: the guard that fired, where, and when. Carried by
//! [`super::RunError::Unstable`] and written into `summary.json` (docs/outputs.md).

use crate::fluid::FluidError;
use crate::ib::IbError;
use crate::model::Model;

/// The guard names `summary.json` reports (`failure.guard`).
pub mod guard {
    pub const NON_FINITE: &str = "non-finite";
    pub const LEFT_DOMAIN: &str = "left domain";
    pub const STIFF_SOLVE: &str = "stiff solve";
    pub const FLUID_SOLVE: &str = "fluid solve";
    pub const BLOW_UP: &str = "blow-up";
    pub const CFL: &str = "cfl";
    pub const PENALTY_STRETCH: &str = "penalty stretch";
}

/// A wall point at fault.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct WallPoint {
    pub structure: String,
    pub point: usize,
    /// Its position (cm) when the guard fired; null in JSON when not finite.
    pub position: [f64; 2],
}

/// The guard that stopped a run.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Failure {
    pub guard: &'static str,
    pub message: String,
    /// The step that failed (the state before it is step − 1).
    pub step: usize,
    /// The time the failing step was advancing to (s).
    pub t: f64,
    pub dt: f64,
    #[serde(rename = "where", skip_serializing_if = "Option::is_none")]
    pub at: Option<WallPoint>,
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl Failure {
    /// A failure at `step` of `model` (t = step · dt) with `message`.
    pub fn new(model: &Model, guard: &'static str, step: usize, message: String) -> Self {
        Failure {
            guard,
            message,
            step,
            t: step as f64 * model.dt,
            dt: model.dt,
            at: None,
        }
    }

    pub fn at(mut self, point: WallPoint) -> Self {
        self.at = Some(point);
        self
    }
}

/// The guard and wall point of an IB step error; `position_of(structure, point)` supplies a
/// position the error does not carry.
pub fn from_ib_error(
    e: &IbError,
    position_of: impl Fn(&str, usize) -> [f64; 2],
) -> (&'static str, Option<WallPoint>) {
    let point = |structure: &str, point: usize, position: [f64; 2]| WallPoint {
        structure: structure.to_string(),
        point,
        position,
    };
    match e {
        IbError::NonFinite {
            structure,
            point: k,
            what,
            value,
            ..
        } => {
            let position = if *what == "position" {
                *value
            } else {
                position_of(structure, *k)
            };
            (guard::NON_FINITE, Some(point(structure, *k, position)))
        }
        IbError::LeftDomain {
            structure,
            point: k,
            position,
            ..
        } => (guard::LEFT_DOMAIN, Some(point(structure, *k, *position))),
        IbError::Stiff(_) => (guard::STIFF_SOLVE, None),
        IbError::Fluid {
            source: FluidError::NonFinite(_),
            ..
        } => (guard::NON_FINITE, None),
        IbError::Fluid { .. } => (guard::FLUID_SOLVE, None),
    }
}

/// The summary's failure part: `status`, `failure` and every effect's `limits`.
pub fn summary_part(model: &Model, failure: Option<&Failure>) -> serde_json::Value {
    let Some(f) = failure else {
        return serde_json::json!({ "status": "ok" });
    };
    let limits: Vec<serde_json::Value> = model
        .effects
        .iter()
        .filter_map(|e| {
            e.dt_limit(model)
                .map(|l| serde_json::json!({ "effect": e.name(), "dt": l.dt, "reason": l.reason }))
        })
        .collect();
    serde_json::json!({ "status": "unstable", "failure": f, "limits": limits })
}
