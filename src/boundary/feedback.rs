//! The paper's pressure feedback (Eq. 18): the downstream driving region removes
//! Q_dw = Q_up − β (p̃(t) − (p_in − p_ex)).
//!
//! Why it works: Q_up − Q_dw is the rate of change of the lumen area between the driving
//! regions, and the artery's transmural pressure rises with that area (compliance C = dA/dp).
//! So the loop is C dΔp/dt ≈ β (p̃ − Δp): a first-order lag with time constant τ = C/β.
//!
//! **Stability bound.** The measured pressure is not the instantaneous "area" pressure: the fluid
//! column's inertia and the wall waves delay it. Modelling that delay as a second-order lag with
//! natural frequency ω_n and damping ratio ζ, Δp_m'' + 2ζω_n Δp_m' + ω_n² Δp_m = ω_n² Δp, the
//! closed loop has the characteristic polynomial s³ + 2ζω_n s² + ω_n² s + (β/C) ω_n², which by
//! the Routh–Hurwitz criterion is stable iff β/C < 2ζω_n, i.e.
//!
//! ```text
//! β < β_max = 2 ζ ω_n C   (equivalently τ = C/β > 1/(2ζω_n)).
//! ```
//!
//! At β = β_max the loop oscillates at ω_n without decay. For the normal artery (docs/model.md
//! A6: C ≈ 2.9 × 10⁻⁵ cm²/(dyn/cm²), sloshing period ≈ 27 ms so ω_n ≈ 230 s⁻¹) a light damping
//! ζ = 0.1 gives β_max ≈ 1.3 × 10⁻³, which is why the default β = 10⁻³ is "moderate".
//! All pressures here are in dyn/cm², fluxes in cm²/s (2D, per unit depth).

use super::ParameterError;

/// Eq. 18 with its gain β [cm²/(s·(dyn/cm²))] and the downstream lumen half-width.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PressureFeedback {
    /// Gain β in cm²/s per dyn/cm².
    pub beta: f64,
    /// Half-width R_Ω of the lumen in Ω_dw [cm], to turn the flux into a centre velocity.
    pub half_width_dw: f64,
}

impl PressureFeedback {
    /// Checks that β ≥ 0 and R > 0 are finite (β = 0 switches the feedback off).
    pub fn new(beta: f64, half_width_dw: f64) -> Result<Self, ParameterError> {
        ParameterError::check("feedback.beta", beta, beta >= 0.0, "must be ≥ 0")?;
        ParameterError::check(
            "feedback.half_width_dw",
            half_width_dw,
            half_width_dw > 0.0,
            "must be > 0",
        )?;
        Ok(Self {
            beta,
            half_width_dw,
        })
    }

    /// Q_dw = Q_up − β (p_target − (p_in − p_ex)); pressures in dyn/cm², fluxes in cm²/s.
    pub fn outflow(&self, q_up: f64, p_target: f64, p_in: f64, p_ex: f64) -> f64 {
        q_up - self.beta * (p_target - (p_in - p_ex))
    }

    /// Centre velocity of the downstream parabolic profile carrying `q`.
    pub fn outflow_center_velocity(&self, q_up: f64, p_target: f64, p_in: f64, p_ex: f64) -> f64 {
        center_velocity(self.outflow(q_up, p_target, p_in, p_ex), self.half_width_dw)
    }

    /// One step of Ω_dw's flux towards Eq. 18's value `q_feedback` from its current `q_now`:
    /// dQ/dt = (Q_fb − Q)/τ_q by backward Euler, so τ_q = 0 applies Eq. 18 at once.
    ///
    /// **Why relax.** The probe pressure includes the column's inertial response
    /// −I dQ_dw/dt (I ≈ ρL/(2R): the fluid loop of length L that Ω_dw accelerates). Applied at once,
    /// a step change δQ shows next step as −I δQ/dt and Eq. 18 answers with β I/dt times it:
    /// the discrete loop Q^{n+1} = … − (βI/dt)(Qⁿ − Qⁿ⁻¹) diverges once βI/dt > ½ — at the
    /// paper's β = 10⁻³ and dt = 5 × 10⁻⁶ s, βI/dt ≈ 2000. With τ_q = βI the step is the
    /// implicit (backward-Euler) treatment of that inertial term, stable for every dt.
    pub fn relaxed_outflow(q_now: f64, q_feedback: f64, dt: f64, response_time: f64) -> f64 {
        q_now + dt / (dt + response_time) * (q_feedback - q_now)
    }

    /// τ_q = β ρ L / (2R): the inertial response time of the column of length `column` (cm)
    /// and half-width `half_width` (cm) for this gain and density ρ (g/cm³).
    pub fn inertial_response_time(&self, density: f64, column: f64) -> f64 {
        self.beta * density * column / (2.0 * self.half_width_dw)
    }

    /// The loop's first-order time constant τ = C/β for a compliance C [cm²/(dyn/cm²)].
    pub fn time_constant(&self, compliance: f64) -> f64 {
        compliance / self.beta
    }

    /// The stability bound β_max = 2ζω_n C derived in the module docs.
    pub fn max_stable_beta(compliance: f64, omega_n: f64, zeta: f64) -> f64 {
        2.0 * zeta * omega_n * compliance
    }
}

/// Flux of the 2D parabolic profile v_c (1 − (x/R)²) across |x| < R: Q = (4/3) R v_c.
pub fn flux_from_center_velocity(v_center: f64, half_width: f64) -> f64 {
    4.0 / 3.0 * half_width * v_center
}

/// Inverse of [`flux_from_center_velocity`]: v_c = 3Q/(4R).
pub fn center_velocity(flux: f64, half_width: f64) -> f64 {
    0.75 * flux / half_width
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const C: f64 = 2.86e-5;

    /// The compliance plant dA/dt = Q_up − Q_dw, p = (A − A0)/C, closed by the controller,
    /// integrated by RK4. Returns the pressure history sampled every step.
    fn run_first_order(
        fb: &PressureFeedback,
        target: impl Fn(f64) -> f64,
        t_end: f64,
    ) -> Vec<(f64, f64)> {
        let dt = 1e-4;
        let a0 = 17.0;
        let q_up = |t: f64| 16.0 + 100.0 * (2.0 * PI * t).sin();
        let rate = |t: f64, a: f64| {
            let p = (a - a0) / C;
            q_up(t) - fb.outflow(q_up(t), target(t), p, 0.0)
        };
        let mut a = a0;
        let mut t = 0.0;
        let mut out = Vec::new();
        while t < t_end {
            let k1 = rate(t, a);
            let k2 = rate(t + dt / 2.0, a + dt / 2.0 * k1);
            let k3 = rate(t + dt / 2.0, a + dt / 2.0 * k2);
            let k4 = rate(t + dt, a + dt * k3);
            a += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            t += dt;
            out.push((t, (a - a0) / C));
        }
        out
    }

    #[test]
    fn drives_pressure_to_a_steady_target() {
        let fb = PressureFeedback::new(1e-3, 0.78).unwrap();
        let target = 43.5 * 1333.22;
        let hist = run_first_order(&fb, |_| target, 0.5);
        let tau = fb.time_constant(C);
        // After t, the error is e^{−t/τ} of the initial one.
        for &(t, p) in hist.iter().step_by(97) {
            let expected = target * (1.0 - (-t / tau).exp());
            assert!(
                (p - expected).abs() < 1e-6 * target,
                "t={t} p={p} expected={expected}"
            );
        }
        assert!((hist.last().unwrap().1 - target).abs() < 1e-6 * target);
    }

    #[test]
    fn tracks_a_slow_sinusoid_with_the_predicted_lag() {
        let fb = PressureFeedback::new(1e-3, 0.78).unwrap();
        let tau = fb.time_constant(C);
        let (p0, p1, omega) = (5.8e4, 1.6e4, 2.0 * PI * 1.0);
        let hist = run_first_order(&fb, |t| p0 + p1 * (omega * t).sin(), 3.0);
        // Periodic response of a first-order lag: amplitude 1/√(1+ω²τ²), phase lag atan(ωτ).
        let gain = 1.0 / (1.0 + (omega * tau).powi(2)).sqrt();
        let phase = (omega * tau).atan();
        let mut max_err: f64 = 0.0;
        for &(t, p) in hist.iter().filter(|(t, _)| *t > 1.0) {
            let expected = p0 + p1 * gain * (omega * t - phase).sin();
            max_err = max_err.max((p - expected).abs());
        }
        assert!(max_err < 1e-6 * p1, "max_err {max_err}");
        // For a slow target the phase lag is (almost) a time delay of τ.
        assert!((phase / omega - tau).abs() < 0.05 * tau);
    }

    /// Second-order (inertial) lag between the true and the measured pressure; returns the
    /// envelope ratio of the error between the second and the last tenth of the run.
    fn run_second_order(beta: f64, omega_n: f64, zeta: f64) -> f64 {
        let fb = PressureFeedback::new(beta, 0.78).unwrap();
        let target = 5.8e4;
        let dt = 2e-5;
        // state: area excess (as pressure C·p) , measured pressure, its rate.
        let (mut p_true, mut pm, mut dpm) = (0.0f64, 0.0f64, 0.0f64);
        let n = 100_000;
        let mut early: f64 = 0.0;
        let mut late: f64 = 0.0;
        for step in 0..n {
            // Semi-implicit Euler is enough: dt ω_n ≪ 1 and we only compare growth vs decay.
            let q_diff = 0.0 - (fb.outflow(0.0, target, pm, 0.0));
            p_true += dt * q_diff / C;
            let acc = omega_n * omega_n * (p_true - pm) - 2.0 * zeta * omega_n * dpm;
            dpm += dt * acc;
            pm += dt * dpm;
            let err = (pm - target).abs();
            if (n / 10..2 * n / 10).contains(&step) {
                early = early.max(err);
            }
            if step >= 9 * n / 10 {
                late = late.max(err);
            }
        }
        late / early
    }

    #[test]
    fn too_large_a_gain_with_inertia_oscillates() {
        let (omega_n, zeta) = (230.0, 0.1);
        let bmax = PressureFeedback::max_stable_beta(C, omega_n, zeta);
        assert!((bmax - 1.3e-3).abs() < 0.05e-3, "{bmax}");
        let stable = run_second_order(0.5 * bmax, omega_n, zeta);
        let unstable = run_second_order(1.5 * bmax, omega_n, zeta);
        assert!(stable < 1e-3, "below the bound the error decays: {stable}");
        assert!(
            unstable > 10.0,
            "above the bound the error grows: {unstable}"
        );
    }

    /// The compliance plant with the probe's inertial term p_m = p − I (Qⁿ − Qⁿ⁻¹)/dt, the
    /// controller evaluated once per step as in the run; returns |p − target| at the end.
    fn run_inertial(beta: f64, response_time: impl Fn(&PressureFeedback) -> f64) -> f64 {
        let fb = PressureFeedback::new(beta, 0.78).unwrap();
        let (dt, inertance, target) = (5e-6, 3.4, 5.8e4);
        let tau = response_time(&fb);
        let (mut p, mut q, mut q_prev) = (0.0f64, 0.0f64, 0.0f64);
        for _ in 0..40_000 {
            let measured = p - inertance * (q - q_prev) / dt;
            let q_fb = fb.outflow(0.0, target, measured, 0.0);
            q_prev = q;
            q = PressureFeedback::relaxed_outflow(q, q_fb, dt, tau);
            p += dt * (0.0 - q) / C;
            if !p.is_finite() || p.abs() > 1e12 {
                return f64::INFINITY;
            }
        }
        (p - target).abs()
    }

    #[test]
    fn instantaneous_feedback_diverges_with_inertia_and_relaxation_cures_it() {
        // β I/dt = 1e-3 × 3.4 / 5e-6 ≈ 680: applied at once, the discrete loop diverges.
        assert!(run_inertial(1e-3, |_| 0.0).is_infinite());
        // Relaxed over τ_q = β ρ L/(2R) (here I = ρL/(2R) = 3.4 g/cm⁴), it settles on the target
        // within 0.2 s = 7 loop time constants C/β.
        let settled = run_inertial(1e-3, |fb| {
            fb.inertial_response_time(1.05, 3.4 * 2.0 * 0.78 / 1.05)
        });
        assert!(settled < 1e-2 * 5.8e4, "{settled}");
        // Below β I/dt = ½ (the root z = −1 of z² + az − a) it is stable even without relaxation.
        assert!(run_inertial(5e-7, |_| 0.0).is_finite());
        assert!(run_inertial(1e-6, |_| 0.0).is_infinite());
    }

    #[test]
    fn parabolic_flux_round_trip() {
        let q = flux_from_center_velocity(100.0, 0.925);
        assert!((q - 123.333_333_333_333_33).abs() < 1e-9);
        assert!((center_velocity(q, 0.925) - 100.0).abs() < 1e-12);
        assert!(PressureFeedback::new(-1.0, 1.0).is_err());
        assert!(PressureFeedback::new(1.0, f64::NAN).is_err());
    }
}
