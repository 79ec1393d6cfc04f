//! The run's time step: the scene's fixed `dt`, or `dt = "auto"` — the safety factor times the
//! binding limit of the scene's effects — and the guard that refuses a fixed step far above
//! that limit (docs/scenes.md, "Time step").

use super::{combined_limits, DtLimit, Effect, Model, WallForce};
use crate::scene::{TimeStep, DEFAULT_DT_SAFETY};

/// A fixed dt above this multiple of the binding limit is refused without `--force`.
pub const REFUSE_ABOVE: f64 = 2.0;

/// How the run's dt was chosen: `check` prints it and `summary.json` records it.
#[derive(Clone, Debug, PartialEq)]
pub struct DtChoice {
    /// s
    pub dt: f64,
    /// `Some(safety)` when `dt = "auto"`.
    pub safety: Option<f64>,
    /// The limit the choice was made from (auto), or the binding limit (fixed); `None` when
    /// nothing in the scene limits dt.
    pub limit: Option<DtLimit>,
}

impl DtChoice {
    /// One line: `dt = … s (auto: 0.5 × … s, the binding limit: …)` or `dt = … s (fixed)`.
    pub fn describe(&self) -> String {
        match (self.safety, &self.limit) {
            (Some(s), Some(l)) => format!(
                "dt = {:.4e} s (auto: safety {s} × {:.4e} s, bound by {})",
                self.dt, l.dt, l.reason
            ),
            _ => format!("dt = {} s (fixed)", self.dt),
        }
    }

    /// The `dt_choice` object of `summary.json`.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "dt": self.dt,
            "mode": if self.safety.is_some() { "auto" } else { "fixed" },
            "safety": self.safety,
            "limit": self.limit.as_ref().map(|l| l.dt),
            "bound_by": self.limit.as_ref().map(|l| l.reason.clone()),
        })
    }
}

/// The limit `dt = "auto"` scales: the smallest of every effect's limit and every curve's
/// combined oscillatory limit (docs/model.md A10), leaving out a penalty mass whose stiffness
/// is the default `0.01/dt²` — its limit `2√(m_red/K) = 20√m_red · dt` is a fixed multiple of
/// dt whatever dt is chosen, so it cannot bound the choice (`check` still lists it).
pub fn auto_limit(model: &Model) -> Option<DtLimit> {
    let default_k = model
        .scene
        .ib
        .as_ref()
        .and_then(|ib| ib.penalty_stiffness)
        .is_none();
    let scales_with_dt = |e: &&Effect| {
        default_k
            && matches!(e, Effect::Structure(s) if matches!(s.force, WallForce::PenaltyMass(_)))
    };
    let effects: Vec<Effect> = model
        .effects
        .iter()
        .filter(|e| !scales_with_dt(e))
        .cloned()
        .collect();
    effects
        .iter()
        .filter_map(|e| e.dt_limit(model))
        .chain(combined_limits(&effects))
        .min_by(|a, b| a.dt.total_cmp(&b.dt))
}

/// `dt = "auto"` resolved on a provisional model (built with any dt: the limits `auto_limit`
/// reads do not depend on it): `safety × auto_limit`, at most the run's length.
pub fn choose_auto(provisional: &Model) -> Result<DtChoice, String> {
    let safety = provisional.scene.time.safety.unwrap_or(DEFAULT_DT_SAFETY);
    let limit = auto_limit(provisional).ok_or_else(|| {
        "\"auto\": nothing in this scene limits the time step (no explicit effect); give \
         time.dt in s"
            .to_string()
    })?;
    let dt = (safety * limit.dt).min(provisional.t_end);
    if !(dt.is_finite() && dt > 0.0) || provisional.t_end / dt > crate::scene::validate::MAX_STEPS {
        return Err(format!(
            "\"auto\" gives dt = {dt:e} s ({safety} × {:e} s, {}): not a usable step for a run of {} s; give time.dt in s",
            limit.dt, limit.reason, provisional.t_end
        ));
    }
    Ok(DtChoice {
        dt,
        safety: Some(safety),
        limit: Some(limit),
    })
}

/// `Err((effect, message))` when an effect's time-step limit is not a positive number (NaN
/// from a degenerate input the validation missed): such a limit would neither bind nor be
/// printed meaningfully, so the scene is refused rather than run unguarded.
pub fn limits_are_numbers(model: &Model) -> Result<(), (String, String)> {
    let limits = model
        .effects
        .iter()
        .filter_map(|e| e.dt_limit(model).map(|l| (e.label(), l)));
    for (label, l) in limits.chain(
        combined_limits(&model.effects)
            .into_iter()
            .map(|l| ("wall force".to_string(), l)),
    ) {
        if l.dt.is_nan() || l.dt <= 0.0 {
            return Err((
                label,
                format!(
                    "the time-step limit is dt ≤ {} s ({}): not a positive number, so some scene value is degenerate (a zero-size curve, a zero or non-finite coefficient)",
                    l.dt, l.reason
                ),
            ));
        }
    }
    Ok(())
}

/// The choice of a fixed step: the binding limit beside it.
pub fn fixed_choice(model: &Model) -> DtChoice {
    DtChoice {
        dt: model.dt,
        safety: None,
        limit: model.binding_dt_limit(),
    }
}

/// Whether the scene asks for `dt = "auto"`.
pub fn is_auto(model: &Model) -> bool {
    model.scene.time.dt == TimeStep::Auto
}

/// A ratio to two decimals, or in exponent form when huge (a coefficient of 1e300 gives a
/// ratio of 145 digits otherwise).
fn ratio(r: f64) -> String {
    if r < 1e6 {
        format!("{r:.2}")
    } else {
        format!("{r:.2e}")
    }
}

/// `check` and `run` refuse a fixed dt above [`REFUSE_ABOVE`] × the binding limit unless
/// `force` (it is bound to go unstable; a study of instability passes `--force`). The message
/// names the key; the caller locates it in the file ([`crate::scene::locate_key`]).
pub fn guard(model: &Model, force: bool) -> Result<(), String> {
    if force || is_auto(model) {
        return Ok(());
    }
    match model.binding_dt_limit() {
        Some(l) if model.dt > REFUSE_ABOVE * l.dt => Err(format!(
            "time.dt = {} s is {}× the binding limit {:.4e} s ({}): more than {REFUSE_ABOVE}× is refused; use dt = \"auto\", a smaller dt, or pass --force",
            crate::units::compact(model.dt),
            ratio(model.dt / l.dt),
            l.dt,
            l.reason
        )),
        _ => Ok(()),
    }
}
