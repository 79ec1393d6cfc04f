//! Wall damping `F = −c_r ∂X/∂t` (Eq. 7, second term): the viscoelastic lag of the wall.

use super::{max_of, nonzero, LagrangianForce};
use crate::ib::curve::Curve;
use crate::ib::stability::{damping_dt, DtLimit, StabilityContext};

/// Damping of coefficient `c_r` (dyn·s/cm³) on the wall velocity.
#[derive(Clone, Debug)]
pub struct WallDamping {
    pub c_r: Vec<f64>,
}

impl WallDamping {
    pub fn from_curve(curve: &Curve) -> Option<Self> {
        nonzero(curve.per_point(|c| c.damping)).map(|c_r| WallDamping { c_r })
    }
}

impl LagrangianForce for WallDamping {
    fn name(&self) -> &str {
        "damping"
    }

    fn describe(&self) -> String {
        format!("c_r up to {:.4e} dyn·s/cm³", super::max_of(&self.c_r))
    }

    fn accumulate(&self, _curve: &Curve, _x: &[[f64; 2]], xdot: &[[f64; 2]], out: &mut [[f64; 2]]) {
        for ((o, v), c) in out.iter_mut().zip(xdot).zip(&self.c_r) {
            o[0] -= c * v[0];
            o[1] -= c * v[1];
        }
    }

    fn dt_limit(&self, ctx: &StabilityContext) -> Option<DtLimit> {
        let c = max_of(&self.c_r);
        Some(DtLimit {
            dt: damping_dt(c, ctx),
            reason: format!(
                "wall damping c_r = {c:.3e} dyn·s/cm³ (explicit): dt < m_f/c_r, measured"
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ib::curve::SegmentCoefficients;

    #[test]
    fn opposes_velocity() {
        let c = Curve::circle("c", [0.0, 0.0], 1.0, 0.1).with_uniform(SegmentCoefficients {
            damping: 8000.0,
            ..Default::default()
        });
        let f = WallDamping::from_curve(&c).unwrap();
        let v = vec![[1.0, -2.0]; c.len()];
        let mut out = vec![[0.0; 2]; c.len()];
        f.accumulate(&c, &c.x, &v, &mut out);
        assert!(out.iter().all(|o| o == &[-8000.0, 16000.0]));
        assert_eq!(f.energy(&c, &c.x), 0.0);
    }
}
