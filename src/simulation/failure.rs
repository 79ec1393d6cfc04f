//! Why a run stopped: the guard that fired, where, and when. Carried by
//! [`super::RunError::Unstable`] and written into `summary.json` (docs/outputs.md).

use crate::fluid::FluidError;
use crate::ib::curve::Curve;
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
    pub const UNCONVERGED: &str = "unconverged solve";
    pub const LUMEN_CLOSED: &str = "lumen closed";
}

/// A wall point at fault.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct WallPoint {
    pub structure: String,
    pub point: usize,
    /// Its position (cm) when the guard fired; null in JSON when not finite.
    pub position: [f64; 2],
    /// The named segment of the curve the point belongs to (`null`: none covers it).
    pub segment: Option<String>,
    /// That segment's index among the curve's segments.
    pub segment_index: Option<usize>,
}

impl WallPoint {
    /// Point `k` of `curve` at `position`, with the segment that covers it.
    pub fn on(curve: &Curve, k: usize, position: [f64; 2]) -> Self {
        let seg = curve
            .segments
            .iter()
            .enumerate()
            .find(|(_, s)| s.range.contains(&k));
        WallPoint {
            structure: curve.name.clone(),
            point: k,
            position,
            segment: seg.map(|(_, s)| s.name.clone()),
            segment_index: seg.map(|(i, _)| i),
        }
    }

    /// Point `k` of the structure called `name`, which is not among `curves`.
    fn unknown(name: &str, k: usize, position: [f64; 2]) -> Self {
        WallPoint {
            structure: name.to_string(),
            point: k,
            position,
            segment: None,
            segment_index: None,
        }
    }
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

/// The guard and wall point of an IB step error; `curves` are the run's curves, which give
/// the point's segment and a position the error does not carry.
pub fn from_ib_error<'c>(
    e: &IbError,
    curves: impl Iterator<Item = &'c Curve> + Clone,
) -> (&'static str, Option<WallPoint>) {
    let point = |structure: &str, k: usize, position: Option<[f64; 2]>| match curves
        .clone()
        .find(|c| c.name == structure)
    {
        Some(c) => {
            let at = position.unwrap_or_else(|| c.x.get(k).copied().unwrap_or([f64::NAN; 2]));
            WallPoint::on(c, k, at)
        }
        None => WallPoint::unknown(structure, k, position.unwrap_or([f64::NAN; 2])),
    };
    match e {
        IbError::NonFinite {
            structure,
            point: k,
            what,
            value,
            ..
        } => {
            let position = (*what == "position").then_some(*value);
            (guard::NON_FINITE, Some(point(structure, *k, position)))
        }
        IbError::LeftDomain {
            structure,
            point: k,
            position,
            ..
        } => (
            guard::LEFT_DOMAIN,
            Some(point(structure, *k, Some(*position))),
        ),
        IbError::Stiff(_) => (guard::STIFF_SOLVE, None),
        IbError::Fluid {
            source: FluidError::NonFinite(_),
            ..
        } => (guard::NON_FINITE, None),
        IbError::Fluid { .. } => (guard::FLUID_SOLVE, None),
    }
}

/// The summary's status part: `status`, how dt was chosen (`dt_choice`) and, for a failed
/// run, `failure` and every effect's `limits`.
pub fn summary_part(model: &Model, failure: Option<&Failure>) -> serde_json::Value {
    let dt_choice = model.dt_choice.to_json();
    let Some(f) = failure else {
        return serde_json::json!({ "status": "ok", "dt_choice": dt_choice });
    };
    let limits: Vec<serde_json::Value> = model
        .effects
        .iter()
        .filter_map(|e| {
            e.dt_limit(model)
                .map(|l| serde_json::json!({ "effect": e.name(), "dt": l.dt, "reason": l.reason }))
        })
        .collect();
    serde_json::json!({ "status": "unstable", "failure": f, "limits": limits, "dt_choice": dt_choice })
}
