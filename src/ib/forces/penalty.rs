//! The penalty mass (Eqs. 12–14): massive points `Y` carry the wall mass `M` and are tied to
//! the massless IB points `X` by stiff zero-length springs, `F_pen = K (Y − X)` (added to the
//! force spread to the fluid), `M Ÿ = −F_pen`.
//!
//! Time stepping, consistent with a midpoint rule for the structure (one fluid solve per step)
//! and with the paper's preliminary/final substeps alike: drift–kick–drift (position Verlet),
//! ```text
//! Y^{n+½} = Yⁿ + (dt/2) Vⁿ                        (predict_half)
//! F_pen^{n+½} = K (Y^{n+½} − X^{n+½})             (accumulate, spread to the fluid)
//! V^{n+1} = Vⁿ − dt F_pen^{n+½} / M               (advance)
//! Y^{n+1} = Y^{n+½} + (dt/2) V^{n+1}
//! ```
//! The fluid receives exactly the impulse the massive points lose, so momentum is exchanged
//! consistently; the scheme is second order and symplectic, stable for `√(K/M) dt < 2`.

use super::LagrangianForce;
use crate::ib::curve::Curve;
use crate::ib::stability::{penalty_dt, DtLimit, StabilityContext};

#[derive(Clone, Debug)]
pub struct PenaltyMass {
    /// Penalty stiffness `K` (dyn/cm³).
    pub k: f64,
    /// Wall mass per point (g/cm²); points with zero mass carry no penalty spring.
    pub mass: Vec<f64>,
    /// Massive positions `Yⁿ` (cm).
    pub y: Vec<[f64; 2]>,
    /// Massive velocities `Vⁿ` (cm/s).
    pub vy: Vec<[f64; 2]>,
    /// The positions the springs pull towards in `accumulate`: `Yⁿ`, or `Y^{n+½}` after
    /// [`PenaltyMass::predict_half`].
    pub y_eval: Vec<[f64; 2]>,
}

impl PenaltyMass {
    /// Massive points at the curve's current positions, at rest; `None` without wall mass.
    pub fn from_curve(curve: &Curve, k: f64) -> Option<Self> {
        let mass = curve.mass.clone()?;
        if k <= 0.0 || mass.iter().all(|&m| m <= 0.0) {
            return None;
        }
        Some(PenaltyMass {
            k,
            mass,
            y: curve.x.clone(),
            vy: vec![[0.0; 2]; curve.len()],
            y_eval: curve.x.clone(),
        })
    }

    /// Sets `y_eval = Yⁿ + (dt/2) Vⁿ` (the half-step massive positions for the n+½ force).
    pub fn predict_half(&mut self, dt: f64) {
        for ((e, y), v) in self.y_eval.iter_mut().zip(&self.y).zip(&self.vy) {
            *e = [y[0] + 0.5 * dt * v[0], y[1] + 0.5 * dt * v[1]];
        }
    }

    /// Advances `(Y, V)` from n to n+1 given the massless positions at n+½; afterwards
    /// `y_eval = Y^{n+1}`.
    // One index runs over five parallel arrays; zipping them would hide the update.
    #[allow(clippy::needless_range_loop)]
    pub fn advance(&mut self, x_half: &[[f64; 2]], dt: f64) {
        for k in 0..self.y.len() {
            let m = self.mass[k];
            let y = &mut self.y[k];
            let v = &mut self.vy[k];
            let yh = [y[0] + 0.5 * dt * v[0], y[1] + 0.5 * dt * v[1]];
            if m > 0.0 {
                for c in 0..2 {
                    v[c] -= dt * self.k * (yh[c] - x_half[k][c]) / m;
                }
            }
            *y = [yh[0] + 0.5 * dt * v[0], yh[1] + 0.5 * dt * v[1]];
            self.y_eval[k] = *y;
        }
    }

    /// Kinetic energy of the massive points `Σ (M/2)|V|² Δs` (erg/cm).
    pub fn kinetic_energy(&self, curve: &Curve) -> f64 {
        self.vy
            .iter()
            .zip(&self.mass)
            .zip(&curve.ds)
            .map(|((v, m), d)| 0.5 * m * (v[0] * v[0] + v[1] * v[1]) * d)
            .sum()
    }

    /// Largest `|Y − X|` (cm): should stay ≪ h.
    pub fn max_separation(&self, x: &[[f64; 2]]) -> f64 {
        self.max_separation_at(x).0
    }

    /// Largest `|Y − X|` (cm) and the point attaining it (0 when no point has mass).
    pub fn max_separation_at(&self, x: &[[f64; 2]]) -> (f64, usize) {
        self.y_eval
            .iter()
            .zip(x)
            .zip(&self.mass)
            .enumerate()
            .filter(|(_, (_, &m))| m > 0.0)
            .map(|(k, ((y, p), _))| (k, (y[0] - p[0]).hypot(y[1] - p[1])))
            // NaN must propagate (f64::max would drop it): a blown-up wall has to show.
            .fold(
                (0.0, 0),
                |acc: (f64, usize), (k, d)| {
                    if d.is_nan() || d > acc.0 {
                        (d, k)
                    } else {
                        acc
                    }
                },
            )
    }
}

impl LagrangianForce for PenaltyMass {
    fn name(&self) -> &str {
        "penalty"
    }

    fn describe(&self) -> String {
        format!(
            "K = {:.3e} dyn/cm³, M up to {:.4e} g/cm²",
            self.k,
            super::max_of(&self.mass)
        )
    }

    fn accumulate(&self, _curve: &Curve, x: &[[f64; 2]], _xdot: &[[f64; 2]], out: &mut [[f64; 2]]) {
        for ((o, (y, p)), &m) in out
            .iter_mut()
            .zip(self.y_eval.iter().zip(x))
            .zip(&self.mass)
        {
            if m > 0.0 {
                o[0] += self.k * (y[0] - p[0]);
                o[1] += self.k * (y[1] - p[1]);
            }
        }
    }

    fn dt_limit(&self, ctx: &StabilityContext) -> Option<DtLimit> {
        let m = self
            .mass
            .iter()
            .copied()
            .filter(|&m| m > 0.0)
            .fold(f64::INFINITY, f64::min);
        Some(DtLimit {
            dt: penalty_dt(self.k, m, ctx),
            reason: format!(
                "penalty K = {:.3e} dyn/cm³, M = {m:.3e} g/cm², m_f = {:.3e} g/cm²: \
                 dt < 2√(m_red/K), m_red = M m_f/(M + m_f)",
                self.k,
                ctx.fluid_mass()
            ),
        })
    }

    /// Spring energy `Σ (K/2)|Y − X|² Δs`.
    fn energy(&self, curve: &Curve, x: &[[f64; 2]]) -> f64 {
        self.y_eval
            .iter()
            .zip(x)
            .zip(&self.mass)
            .zip(&curve.ds)
            .filter(|((_, &m), _)| m > 0.0)
            .map(|(((y, p), _), d)| {
                0.5 * self.k * ((y[0] - p[0]).powi(2) + (y[1] - p[1]).powi(2)) * d
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ib::curve::SegmentCoefficients;

    fn massive_curve(m: f64) -> Curve {
        Curve::circle("c", [0.0, 0.0], 1.0, 0.5).with_uniform(SegmentCoefficients {
            mass: m,
            ..Default::default()
        })
    }

    /// Oscillator with X fixed: returns the phase error after `periods` exact periods.
    fn phase_error(k: f64, m: f64, dt_frac: f64) -> f64 {
        let c = massive_curve(m);
        let mut p = PenaltyMass::from_curve(&c, k).unwrap();
        let amp = 1e-3;
        p.y[0][0] += amp;
        let omega = (k / m).sqrt();
        let period = std::f64::consts::TAU / omega;
        let dt = dt_frac * period;
        let steps = (3.0 / dt_frac).round() as usize; // three periods
        let mut prev = p.y[0][0] - c.x[0][0];
        let mut crossings = vec![];
        for s in 0..steps + 50 {
            p.predict_half(dt);
            p.advance(&c.x, dt);
            let cur = p.y[0][0] - c.x[0][0];
            if prev > 0.0 && cur <= 0.0 {
                // Linear interpolation of the downward zero crossing.
                crossings.push((s as f64 + prev / (prev - cur)) * dt);
            }
            prev = cur;
        }
        let measured = (crossings[3] - crossings[0]) / 3.0;
        (measured - period).abs() / period
    }

    #[test]
    fn oscillates_at_sqrt_k_over_m_to_second_order() {
        let (k, m) = (1e6, 1.06);
        let e1 = phase_error(k, m, 1.0 / 50.0);
        let e2 = phase_error(k, m, 1.0 / 100.0);
        let e3 = phase_error(k, m, 1.0 / 200.0);
        println!("penalty oscillator period errors {e1:.3e} {e2:.3e} {e3:.3e}");
        assert!(e1 < 2e-3);
        assert!((e1 / e2 - 4.0).abs() < 0.4, "{}", e1 / e2);
        assert!((e2 / e3 - 4.0).abs() < 0.4, "{}", e2 / e3);
    }

    #[test]
    fn force_and_energy_and_absence() {
        let c = massive_curve(1.06);
        let mut p = PenaltyMass::from_curve(&c, 2e5).unwrap();
        p.y_eval[1] = [p.y_eval[1][0] + 0.01, p.y_eval[1][1]];
        let mut out = vec![[0.0; 2]; c.len()];
        p.accumulate(&c, &c.x, &c.x.clone(), &mut out);
        assert!((out[1][0] - 2e3).abs() < 1e-9 && out[0] == [0.0, 0.0]);
        assert!((p.energy(&c, &c.x) - 0.5 * 2e5 * 1e-4 * c.ds[1]).abs() < 1e-9);
        assert!(PenaltyMass::from_curve(&massive_curve(0.0), 2e5).is_none());
        // Stable just below the leapfrog limit 2√(M/K), unstable just above.
        for (frac, stable) in [(0.95, true), (1.05, false)] {
            let mut p = PenaltyMass::from_curve(&c, 1e6).unwrap();
            p.y[0][0] += 1e-3;
            let dt = frac * 2.0 * (1.06f64 / 1e6).sqrt();
            for _ in 0..200 {
                p.predict_half(dt);
                p.advance(&c.x, dt);
            }
            let sep = p.max_separation(&c.x);
            assert_eq!(sep < 1e-2, stable, "frac {frac}: separation {sep}");
        }
    }
}
