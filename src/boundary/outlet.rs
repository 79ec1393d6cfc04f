//! One open outlet at run time: what pressure it prescribes, and the backflow stabilisation.
//!
//! Coupling is explicit: the pressure for the step tⁿ → tⁿ⁺¹ is computed from the outlet flux
//! measured at tⁿ (the lumped models are advanced with it after each step). For a resistance
//! outlet this is stable while the lag is short against the fluid column's response time
//! ρ ℓ/(R w) (ℓ the column length, w the outlet width): dt R w/(ρ ℓ) < 2 (docs/boundaries.md).

use super::{ResistanceOutlet, Waveform, Windkessel};

/// The pressure law of one outlet (CGS: dyn/cm², fluxes cm²/s).
#[derive(Clone, Debug)]
pub enum OutletModel {
    /// p = p̃(t).
    Pressure(Waveform),
    /// p − μ ∂u_n/∂n = p̃(t): the same waveform, the traction form of the condition.
    Traction(Waveform),
    /// p = p_ref + R Q, with the last flux.
    Resistance { law: ResistanceOutlet, q: f64 },
    /// RCR, advanced exactly with the flux linear over the step.
    Windkessel(Windkessel),
}

impl OutletModel {
    /// The pressure to prescribe at time `t`.
    pub fn pressure(&self, t: f64) -> f64 {
        match self {
            OutletModel::Pressure(w) | OutletModel::Traction(w) => w.value(t),
            OutletModel::Resistance { law, q } => law.pressure(*q),
            OutletModel::Windkessel(wk) => wk.pressure(),
        }
    }

    /// After a step of length `dt` that ended with outlet flux `q` (positive out).
    pub fn advance(&mut self, q: f64, dt: f64) {
        match self {
            OutletModel::Pressure(_) | OutletModel::Traction(_) => {}
            OutletModel::Resistance { q: last, .. } => *last = q,
            OutletModel::Windkessel(wk) => {
                wk.advance(q, dt);
            }
        }
    }

    /// P_d of a Windkessel.
    pub fn distal_pressure(&self) -> Option<f64> {
        match self {
            OutletModel::Windkessel(wk) => Some(wk.distal_pressure()),
            _ => None,
        }
    }

    /// Whether the faces take the traction form of the pressure condition.
    pub fn is_traction(&self) -> bool {
        matches!(self, OutletModel::Traction(_))
    }
}

/// The normal part of the backflow-stabilised open condition
/// σn = −P n + β ρ min(u·n, 0) u: on a face where fluid enters (u·n < 0) the prescribed pressure
/// is lowered by β ρ (u·n)², which removes kinetic energy at the rate β ρ |u·n|³ per unit
/// length; β = ½ cancels the inflow of kinetic energy exactly. Unchanged where u·n ≥ 0.
pub fn backflow_pressure(p: f64, u_n: f64, rho: f64, beta: f64) -> f64 {
    if u_n < 0.0 {
        p - beta * rho * u_n * u_n
    } else {
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn backflow_acts_only_on_inflow() {
        assert_eq!(backflow_pressure(100.0, 3.0, 1.05, 0.2), 100.0);
        assert!((backflow_pressure(100.0, -10.0, 1.0, 0.2) - 80.0).abs() < 1e-12);
    }

    #[test]
    fn resistance_follows_the_last_flux() {
        let mut m = OutletModel::Resistance {
            law: ResistanceOutlet::new(100.0, 5.0).unwrap(),
            q: 0.0,
        };
        m.advance(2.0, 1e-3);
        assert_eq!(m.pressure(0.0), 205.0);
        assert!(m.distal_pressure().is_none());
    }
}
