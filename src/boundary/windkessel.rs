//! Lumped outlet models: a pure resistance and the three-element (RCR) Windkessel
//!
//! ```text
//! C dP_d/dt = Q − (P_d − P_ref)/R_d,      P = P_d + R_p Q,
//! ```
//!
//! with Q the outlet flux [cm²/s], P the outlet pressure [dyn/cm²], in 2D units (per unit
//! depth: R in dyn·s/cm⁴, C in cm²/(dyn/cm²)); docs/model.md §11 gives the 2D-to-3D conversion.
//!
//! Integration: the ODE is linear, so with Q linear over the step (slope s) it has the exact
//! solution P_d^{n+1} = P_ref + R_d (Q^{n+1} − sτ) + (P_d^n − P_ref − R_d (Q^n − sτ)) e^{−dt/τ},
//! τ = R_d C. This is unconditionally stable (|e^{−dt/τ}| < 1 for any dt) and exact for
//! piecewise-linear flow, so its only error is the linear interpolation of Q: second order.

use super::{ParameterError, Waveform};
use num_complex::Complex64;
use std::f64::consts::PI;

/// P = P_ref + R Q.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResistanceOutlet {
    pub r: f64,
    pub p_ref: f64,
}

impl ResistanceOutlet {
    pub fn new(r: f64, p_ref: f64) -> Result<Self, ParameterError> {
        ParameterError::check("outlet.resistance", r, r >= 0.0, "must be ≥ 0")?;
        ParameterError::check("outlet.p_ref", p_ref, true, "")?;
        Ok(Self { r, p_ref })
    }
    pub fn pressure(&self, q: f64) -> f64 {
        self.p_ref + self.r * q
    }
}

/// Three-element Windkessel with its state (distal pressure and the last flux).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Windkessel {
    r_p: f64,
    c: f64,
    r_d: f64,
    p_ref: f64,
    p_d: f64,
    q: f64,
}

impl Windkessel {
    /// R_p ≥ 0, C > 0, R_d > 0, all finite. Starts at rest (Q = 0, P_d = P_ref).
    pub fn new(r_p: f64, c: f64, r_d: f64, p_ref: f64) -> Result<Self, ParameterError> {
        ParameterError::check("windkessel.r_p", r_p, r_p >= 0.0, "must be ≥ 0")?;
        ParameterError::check("windkessel.c", c, c > 0.0, "must be > 0")?;
        ParameterError::check("windkessel.r_d", r_d, r_d > 0.0, "must be > 0")?;
        ParameterError::check("windkessel.p_ref", p_ref, true, "")?;
        Ok(Self {
            r_p,
            c,
            r_d,
            p_ref,
            p_d: p_ref,
            q: 0.0,
        })
    }

    pub fn r_p(&self) -> f64 {
        self.r_p
    }
    pub fn c(&self) -> f64 {
        self.c
    }
    pub fn r_d(&self) -> f64 {
        self.r_d
    }
    pub fn p_ref(&self) -> f64 {
        self.p_ref
    }
    /// τ = R_d C, the distal decay time.
    pub fn tau(&self) -> f64 {
        self.r_d * self.c
    }

    /// Sets P_d so that dP_d/dt = 0 at the first flux q0 (P_d = P_ref + R_d q0): the model
    /// starts on its steady state for that flux instead of charging C from P_ref.
    pub fn initialise_from_flow(&mut self, q0: f64) {
        self.q = q0;
        self.p_d = self.p_ref + self.r_d * q0;
    }

    /// Sets P_d to its value on the *periodic* solution for the periodic flux `flow` at time
    /// `t0`, from the impedance of each harmonic (P̂_d,k = R_d Q̂_k/(1 + ikωτ)), so a periodic
    /// run has no start-up transient at all. Uses `k_max` harmonics of the spline.
    pub fn initialise_periodic(&mut self, flow: &Waveform, t0: f64, k_max: usize) {
        let c = flow.fourier(k_max);
        let omega = 2.0 * PI / flow.period();
        let tau = self.tau();
        let mut p_d = self.p_ref + self.r_d * c[0].re;
        for (k, ck) in c.iter().enumerate().skip(1) {
            let w = k as f64 * omega;
            let z = self.r_d / Complex64::new(1.0, w * tau);
            p_d += 2.0 * (z * ck * Complex64::from_polar(1.0, w * t0)).re;
        }
        self.p_d = p_d;
        self.q = flow.value(t0);
    }

    /// Advances over `dt` with the flux varying linearly from the last one to `q_new`; returns
    /// the new outlet pressure. A non-positive or non-finite `dt` only updates Q (no time passes).
    pub fn advance(&mut self, q_new: f64, dt: f64) -> f64 {
        if dt > 0.0 && dt.is_finite() {
            let tau = self.tau();
            let slope = (q_new - self.q) / dt;
            let decay = (-dt / tau).exp();
            let equilibrium_old = self.p_ref + self.r_d * (self.q - slope * tau);
            let equilibrium_new = self.p_ref + self.r_d * (q_new - slope * tau);
            self.p_d = equilibrium_new + (self.p_d - equilibrium_old) * decay;
        }
        self.q = q_new;
        self.pressure()
    }

    /// P = P_d + R_p Q at the current state.
    pub fn pressure(&self) -> f64 {
        self.p_d + self.r_p * self.q
    }
    pub fn distal_pressure(&self) -> f64 {
        self.p_d
    }
    pub fn flow(&self) -> f64 {
        self.q
    }
    /// Sets the state (P_d, the last flux Q), e.g. from a checkpoint.
    pub fn set_state(&mut self, p_d: f64, q: f64) {
        (self.p_d, self.q) = (p_d, q);
    }

    /// Input impedance Z(ω) = R_p + R_d/(1 + iωτ).
    pub fn impedance(&self, omega: f64) -> Complex64 {
        self.r_p + self.r_d / Complex64::new(1.0, omega * self.tau())
    }

    /// The periodic pressure P(t) for a periodic flux, from the impedance of each harmonic.
    pub fn periodic_pressure(&self, flow_modes: &[Complex64], period: f64, t: f64) -> f64 {
        let omega = 2.0 * PI / period;
        let mut p = self.p_ref + (self.r_p + self.r_d) * flow_modes[0].re;
        for (k, ck) in flow_modes.iter().enumerate().skip(1) {
            let w = k as f64 * omega;
            p += 2.0 * (self.impedance(w) * ck * Complex64::from_polar(1.0, w * t)).re;
        }
        p
    }
}

/// Result of [`fit_to_waveform`]: parameters and how well they reproduce the target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RcrFit {
    pub r_p: f64,
    pub c: f64,
    pub r_d: f64,
    pub p_ref: f64,
    /// Mean, systolic (max) and diastolic (min) of the fitted model's periodic pressure.
    pub mean: f64,
    pub systolic: f64,
    pub diastolic: f64,
    /// RMS difference between the model's and the target pressure over a cycle.
    pub rms_error: f64,
}

impl RcrFit {
    pub fn windkessel(&self) -> Result<Windkessel, ParameterError> {
        Windkessel::new(self.r_p, self.c, self.r_d, self.p_ref)
    }
}

/// Harmonics used to represent the periodic flux in the fit (the waveforms' spectra have
/// fallen by > 10⁻³ of the fundamental by k = 30).
const FIT_HARMONICS: usize = 40;
/// Samples per cycle at which the fit evaluates max, min and RMS.
const FIT_SAMPLES: usize = 500;

/// Picks R_p, C, R_d so that the periodic outlet pressure for the flux `flow` [cm²/s] has the
/// mean and the pulse (max − min) of `pressure` [dyn/cm²] exactly, and otherwise its shape as
/// closely as possible. Method:
/// 1. the mean fixes the total resistance: R_p + R_d = (P̄ − P_ref)/Q̄ (Z(0) = R_p + R_d);
/// 2. for each split f = R_p/(R_p + R_d) on a grid 0 … 0.3, C is found by bisection (in log C)
///    so that the model's pulse equals the target pulse — the pulse falls from
///    (R_p + R_d)·pulse(Q) at C → 0 to R_p·pulse(Q) at C → ∞;
/// 3. of those, the split with the smallest RMS waveform error wins.
///
/// The periodic pressure is evaluated exactly from the flux harmonics and Z(ω).
pub fn fit_to_waveform(
    pressure: &Waveform,
    flow: &Waveform,
    p_ref: f64,
) -> Result<RcrFit, ParameterError> {
    let period = flow.period();
    ParameterError::check(
        "pressure.period",
        pressure.period(),
        (pressure.period() - period).abs() <= 1e-9 * period,
        &format!("must equal the flow waveform's period {period} s"),
    )?;
    let q_mean = flow.mean();
    let p_mean = pressure.mean();
    ParameterError::check("flow.mean", q_mean, q_mean > 0.0, "mean flux must be > 0")?;
    ParameterError::check(
        "pressure.mean",
        p_mean,
        p_mean > p_ref,
        "mean pressure must exceed p_ref",
    )?;
    let r_total = (p_mean - p_ref) / q_mean;
    let target_pulse = pressure.max().1 - pressure.min().1;
    let modes = flow.fourier(FIT_HARMONICS);
    let times: Vec<f64> = (0..FIT_SAMPLES)
        .map(|j| j as f64 * period / FIT_SAMPLES as f64)
        .collect();
    let target: Vec<f64> = times.iter().map(|&t| pressure.value(t)).collect();
    let evaluate = |r_p: f64, c: f64| -> (f64, f64, f64, f64) {
        let wk = Windkessel {
            r_p,
            c,
            r_d: r_total - r_p,
            p_ref,
            p_d: p_ref,
            q: 0.0,
        };
        let (mut hi, mut lo, mut sq) = (f64::NEG_INFINITY, f64::INFINITY, 0.0);
        for (t, p_target) in times.iter().zip(&target) {
            let p = wk.periodic_pressure(&modes, period, *t);
            hi = hi.max(p);
            lo = lo.min(p);
            sq += (p - p_target).powi(2);
        }
        (hi - lo, hi, lo, (sq / FIT_SAMPLES as f64).sqrt())
    };
    let mut best: Option<RcrFit> = None;
    for step in 0..=120 {
        let r_p = r_total * 0.3 * step as f64 / 120.0;
        let (mut lo, mut hi) = ((1e-12f64).ln(), (1e3f64).ln());
        let pulse_lo = evaluate(r_p, lo.exp()).0;
        let pulse_hi = evaluate(r_p, hi.exp()).0;
        if !(pulse_hi < target_pulse && target_pulse < pulse_lo) {
            continue;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if evaluate(r_p, mid.exp()).0 > target_pulse {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let c = (0.5 * (lo + hi)).exp();
        let (_, systolic, diastolic, rms_error) = evaluate(r_p, c);
        if best.is_none_or(|b| rms_error < b.rms_error) {
            best = Some(RcrFit {
                r_p,
                c,
                r_d: r_total - r_p,
                p_ref,
                mean: p_ref + r_total * q_mean,
                systolic,
                diastolic,
                rms_error,
            });
        }
    }
    best.ok_or_else(|| ParameterError {
        // Not a scene key: the caller names the outlet's `fit`, this says which value failed.
        name: "the target's pulse pressure".into(),
        value: target_pulse,
        reason: "no RCR model reproduces this pulse pressure for the given flow".into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steady_flow_gives_the_resistance_pressure() {
        let mut wk = Windkessel::new(120.0, 3.8e-4, 3480.0, 0.0).unwrap();
        wk.initialise_from_flow(16.0);
        for _ in 0..1000 {
            wk.advance(16.0, 1e-3);
        }
        assert!((wk.pressure() - 3600.0 * 16.0).abs() < 1e-8);
        let r = ResistanceOutlet::new(100.0, 5.0).unwrap();
        assert_eq!(r.pressure(2.0), 205.0);
        assert!(Windkessel::new(1.0, 0.0, 1.0, 0.0).is_err());
        assert!(Windkessel::new(1.0, 1.0, f64::INFINITY, 0.0).is_err());
    }

    #[test]
    fn huge_steps_stay_bounded() {
        // Unconditional stability: dt ≫ τ relaxes straight onto the equilibrium.
        let mut wk = Windkessel::new(10.0, 1e-4, 1000.0, 0.0).unwrap();
        for n in 0..100 {
            let p = wk.advance(if n % 2 == 0 { 50.0 } else { -50.0 }, 10.0);
            // Bounded by (R_p + R_d)|Q| plus R_d|s|τ from the in-step slope.
            assert!(p.abs() <= 1010.0 * 50.0 + 1000.0 * 10.0 * 0.1 + 1e-6, "{p}");
        }
    }
}
