//! Target springs `F = c_s (Z − X)` (Eq. 7, first term).

use super::{max_of, nonzero, LagrangianForce};
use crate::ib::curve::Curve;
use crate::ib::stability::{target_dt, DtLimit, StabilityContext};

/// Springs of stiffness `c_s` (dyn/cm³) tying each point to its reference position.
#[derive(Clone, Debug)]
pub struct TargetSpring {
    pub c_s: Vec<f64>,
}

impl TargetSpring {
    pub fn from_curve(curve: &Curve) -> Option<Self> {
        nonzero(curve.per_point(|c| c.target)).map(|c_s| TargetSpring { c_s })
    }
}

impl LagrangianForce for TargetSpring {
    fn name(&self) -> &str {
        "target"
    }

    fn describe(&self) -> String {
        format!("c_s up to {:.4e} dyn/cm³", super::max_of(&self.c_s))
    }

    fn accumulate(&self, curve: &Curve, x: &[[f64; 2]], _xdot: &[[f64; 2]], out: &mut [[f64; 2]]) {
        for (((o, p), z), c) in out.iter_mut().zip(x).zip(&curve.z).zip(&self.c_s) {
            o[0] += c * (z[0] - p[0]);
            o[1] += c * (z[1] - p[1]);
        }
    }

    fn dt_limit(&self, ctx: &StabilityContext) -> Option<DtLimit> {
        let c = max_of(&self.c_s);
        Some(DtLimit {
            dt: target_dt(c, ctx),
            reason: format!("target springs c_s = {c:.3e} dyn/cm³: dt < 2/√(c_s/m_f)"),
        })
    }

    /// `Σ (c_s/2)|Z − X|² Δs`.
    fn energy(&self, curve: &Curve, x: &[[f64; 2]]) -> f64 {
        x.iter()
            .zip(&curve.z)
            .zip(&self.c_s)
            .zip(&curve.ds)
            .map(|(((p, z), c), d)| 0.5 * c * ((z[0] - p[0]).powi(2) + (z[1] - p[1]).powi(2)) * d)
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_util::*;
    use super::*;
    use crate::ib::curve::SegmentCoefficients;

    #[test]
    fn zero_at_reference_and_gradient_of_energy() {
        let (c, x) = wiggly(false);
        let c = c.with_uniform(SegmentCoefficients {
            target: 7e5,
            ..Default::default()
        });
        let f = TargetSpring::from_curve(&c).unwrap();
        let mut out = vec![[0.0; 2]; c.len()];
        f.accumulate(&c, &c.z, &out.clone(), &mut out);
        assert!(out.iter().all(|v| v == &[0.0, 0.0]));
        assert!(check_gradient(&f, &c, &x) < 1e-6);
        // Absent when no segment asks for it.
        assert!(TargetSpring::from_curve(&c.clone().with_uniform(Default::default())).is_none());
    }
}
