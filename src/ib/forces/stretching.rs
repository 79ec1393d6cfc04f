//! Stretching springs between neighbours (not in the paper; gives the wall a tension).
//!
//! Link `l` joins points `a = l` and `b = l + 1` (mod n when closed) with modulus `T_l`
//! (tension per unit strain, dyn/cm) and rest length `L_l`. Energy
//! `E = Σ_l (T_l/2) L_l (|X_b − X_a|/L_l − 1)²`; the link tension `τ = T_l (|ΔX|/L_l − 1)`
//! pulls its ends together along `ê = ΔX/|ΔX|`, and `F_j = −(∂E/∂X_j)/Δs_j`. Central forces:
//! total force and torque are conserved exactly.

use super::{max_of, nonzero, LagrangianForce};
use crate::ib::curve::Curve;
use crate::ib::stability::{stretching_dt, DtLimit, StabilityContext};

#[derive(Clone, Debug)]
pub struct Stretching {
    /// Per-link modulus (the mean of its end points' segment values).
    pub modulus: Vec<f64>,
    /// Per-link rest length (cm): reference chord times the mean rest ratio.
    pub rest: Vec<f64>,
}

impl Stretching {
    pub fn from_curve(curve: &Curve) -> Option<Self> {
        let t = nonzero(curve.per_point(|c| c.stretching))?;
        let ratio = curve.per_point(|c| c.rest_ratio);
        let n = curve.len();
        let links = if curve.closed { n } else { n - 1 };
        let mut modulus = Vec::with_capacity(links);
        let mut rest = Vec::with_capacity(links);
        for a in 0..links {
            let b = (a + 1) % n;
            let dz = curve.link(&curve.z, a);
            modulus.push(0.5 * (t[a] + t[b]));
            rest.push(dz[0].hypot(dz[1]) * 0.5 * (ratio[a] + ratio[b]));
        }
        Some(Stretching { modulus, rest })
    }
}

impl LagrangianForce for Stretching {
    fn name(&self) -> &str {
        "stretching"
    }

    fn describe(&self) -> String {
        format!(
            "stretching modulus up to {:.4e} dyn",
            super::max_of(&self.modulus)
        )
    }

    fn accumulate(&self, curve: &Curve, x: &[[f64; 2]], _xdot: &[[f64; 2]], out: &mut [[f64; 2]]) {
        let n = x.len();
        for (a, (&t, &l0)) in self.modulus.iter().zip(&self.rest).enumerate() {
            if t == 0.0 {
                continue;
            }
            let b = (a + 1) % n;
            let d = curve.link(x, a);
            let len = d[0].hypot(d[1]);
            if len == 0.0 {
                continue;
            }
            let tau = t * (len / l0 - 1.0) / len;
            for c in 0..2 {
                out[a][c] += tau * d[c] / curve.ds[a];
                out[b][c] -= tau * d[c] / curve.ds[b];
            }
        }
    }

    fn dt_limit(&self, ctx: &StabilityContext) -> Option<DtLimit> {
        let t = max_of(&self.modulus);
        Some(DtLimit {
            dt: stretching_dt(t, ctx),
            reason: format!("stretching T = {t:.3e} dyn/cm: dt < 2/√(4T/(ds² m_f))"),
        })
    }

    fn energy(&self, curve: &Curve, x: &[[f64; 2]]) -> f64 {
        self.modulus
            .iter()
            .zip(&self.rest)
            .enumerate()
            .map(|(a, (&t, &l0))| {
                let d = curve.link(x, a);
                let len = d[0].hypot(d[1]);
                0.5 * t * l0 * (len / l0 - 1.0).powi(2)
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_util::*;
    use super::*;
    use crate::ib::curve::SegmentCoefficients;

    #[test]
    fn conserves_and_is_gradient_and_rests() {
        for closed in [false, true] {
            let (c, x) = wiggly(closed);
            let c = c.with_uniform(SegmentCoefficients {
                stretching: 1e3,
                rest_ratio: 0.9,
                ..Default::default()
            });
            let f = Stretching::from_curve(&c).unwrap();
            let mut out = vec![[0.0; 2]; c.len()];
            f.accumulate(&c, &x, &x.clone(), &mut out);
            let (tot, torque) = totals(&c, &x, &out);
            let scale: f64 = out
                .iter()
                .zip(&c.ds)
                .map(|(v, d)| v[0].hypot(v[1]) * d)
                .sum();
            assert!(tot[0].abs().max(tot[1].abs()).max(torque.abs()) < 1e-12 * scale);
            assert!(check_gradient(&f, &c, &x) < 1e-6);
            // At its rest lengths the force vanishes.
            let rest = c.clone().with_uniform(SegmentCoefficients {
                stretching: 1e3,
                ..Default::default()
            });
            let f = Stretching::from_curve(&rest).unwrap();
            let mut out = vec![[0.0; 2]; c.len()];
            f.accumulate(&rest, &rest.z, &x, &mut out);
            assert!(out.iter().all(|v| v[0].abs() + v[1].abs() < 1e-9));
        }
    }

    #[test]
    fn tension_pulls_a_stretched_circle_inward() {
        let c = Curve::circle("c", [0.0, 0.0], 1.0, 0.05).with_uniform(SegmentCoefficients {
            stretching: 100.0,
            rest_ratio: 0.5,
            ..Default::default()
        });
        let f = Stretching::from_curve(&c).unwrap();
        let mut out = vec![[0.0; 2]; c.len()];
        f.accumulate(&c, &c.x, &c.x.clone(), &mut out);
        for (p, o) in c.x.iter().zip(&out) {
            assert!(p[0] * o[0] + p[1] * o[1] < 0.0);
        }
    }
}
