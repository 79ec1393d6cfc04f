//! Bending `F = −c_b ∂⁴X/∂s⁴` (Eq. 7, third term; Eqs. 8–10), as the exact variational
//! derivative of the discrete energy
//! `E = Σ_{k interior} (c_b,k/2) |D_k|² Δs_k`, `D_k = (X_{k+1} − 2X_k + X_{k−1})/Δs_k²`.
//!
//! On a closed curve every point is interior; on an open curve the ends have no second
//! difference (free ends: zero moment and zero shear at the tips, which the discrete energy
//! gives automatically). With `G_k = c_b,k D_k/Δs_k`, `∂E/∂X_j = G_{j−1} − 2G_j + G_{j+1}`
//! (terms of non-interior `k` dropped) and `F_j = −(∂E/∂X_j)/Δs_j`, which is `−c_b D⁴X` at
//! uniform spacing away from the ends. Being a gradient of a translation- and rotation-invariant
//! energy, it conserves total force and torque exactly, ends included.

use super::{max_of, nonzero, LagrangianForce};
use crate::ib::curve::Curve;
use crate::ib::stability::{bending_dt, DtLimit, StabilityContext};

/// Bending rigidity `c_b` (dyn·cm) per point.
#[derive(Clone, Debug)]
pub struct Bending {
    pub c_b: Vec<f64>,
}

impl Bending {
    pub fn from_curve(curve: &Curve) -> Option<Self> {
        nonzero(curve.per_point(|c| c.bending)).map(|c_b| Bending { c_b })
    }

    /// Interior points and their neighbours `(k−1, k, k+1)`.
    fn triples(curve: &Curve, n: usize) -> impl Iterator<Item = (usize, usize, usize)> {
        let closed = curve.closed;
        let range = if n < 3 {
            0..0
        } else if closed {
            0..n
        } else {
            1..n - 1
        };
        range.map(move |k| ((k + n - 1) % n, k, (k + 1) % n))
    }
}

/// `X_{k+1} − 2X_k + X_{k−1}` as the difference of the two links around `k` (so a curve
/// closed through a periodic boundary sees its wrap shift).
#[inline]
fn second_difference(curve: &Curve, x: &[[f64; 2]], a: usize, k: usize) -> [f64; 2] {
    let fwd = curve.link(x, k);
    let back = curve.link(x, a);
    [fwd[0] - back[0], fwd[1] - back[1]]
}

impl LagrangianForce for Bending {
    fn name(&self) -> &str {
        "bending"
    }

    fn describe(&self) -> String {
        format!("c_b up to {:.4e} dyn·cm", super::max_of(&self.c_b))
    }

    fn accumulate(&self, curve: &Curve, x: &[[f64; 2]], _xdot: &[[f64; 2]], out: &mut [[f64; 2]]) {
        let ds = &curve.ds;
        for (a, k, b) in Self::triples(curve, x.len()) {
            let c = self.c_b[k];
            if c == 0.0 {
                continue;
            }
            let s = c / (ds[k] * ds[k] * ds[k]);
            let d2 = second_difference(curve, x, a, k);
            let g = [s * d2[0], s * d2[1]];
            for d in 0..2 {
                out[a][d] -= g[d] / ds[a];
                out[k][d] += 2.0 * g[d] / ds[k];
                out[b][d] -= g[d] / ds[b];
            }
        }
    }

    fn dt_limit(&self, ctx: &StabilityContext) -> Option<DtLimit> {
        let c = max_of(&self.c_b);
        Some(DtLimit {
            dt: bending_dt(c, ctx),
            reason: format!(
                "bending c_b = {c:.3e} dyn·cm at ds = {:.3e} cm: dt < 2/√(c_b(2−2cos θ)²/(ds⁴ m_f)), θ = 2π ds/λ for the shortest mode the kernel couples (λ = support·h)",
                ctx.ds_min
            ),
        })
    }

    fn energy(&self, curve: &Curve, x: &[[f64; 2]]) -> f64 {
        let ds = &curve.ds;
        Self::triples(curve, x.len())
            .map(|(a, k, _)| {
                let d2 = second_difference(curve, x, a, k);
                let dx = d2[0] / (ds[k] * ds[k]);
                let dy = d2[1] / (ds[k] * ds[k]);
                0.5 * self.c_b[k] * (dx * dx + dy * dy) * ds[k]
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_util::*;
    use super::*;
    use crate::ib::curve::SegmentCoefficients;

    fn with_cb(c: Curve, cb: f64) -> Curve {
        c.with_uniform(SegmentCoefficients {
            bending: cb,
            ..Default::default()
        })
    }

    #[test]
    fn a_line_closed_through_the_periodic_wrap_feels_no_force() {
        // A vertical wall running down a periodic domain of length 4 and closing through it.
        let (l, n) = (4.0, 64);
        let pts: Vec<[f64; 2]> = (0..n).map(|k| [0.5, l - k as f64 * l / n as f64]).collect();
        let c = Curve::from_points("wall", pts, true)
            .with_wrap_shift([0.0, -l])
            .with_uniform(SegmentCoefficients {
                bending: 40.0,
                stretching: 10.0,
                ..Default::default()
            });
        assert!(
            c.ds.iter().all(|d| (d - l / n as f64).abs() < 1e-12),
            "uniform weights"
        );
        let mut out = vec![[0.0; 2]; c.len()];
        for f in crate::ib::forces::build_forces(&c) {
            f.accumulate(&c, &c.x, &c.x.clone(), &mut out);
        }
        let worst = out.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max);
        assert!(worst < 1e-6, "{worst}");
        // Bending a point of it pulls back, consistently across the wrap.
        let mut x = c.x.clone();
        x[0][0] += 1e-3;
        let mut out = vec![[0.0; 2]; c.len()];
        Bending::from_curve(&c)
            .unwrap()
            .accumulate(&c, &x, &x.clone(), &mut out);
        assert!(out[0][0] < 0.0 && out[n - 1][0] > 0.0 && out[1][0] > 0.0);
        let total: f64 = out.iter().zip(&c.ds).map(|(f, d)| f[0] * d).sum();
        assert!(
            total.abs() < 1e-9 * out[0][0].abs(),
            "force conserved: {total}"
        );
    }

    #[test]
    fn zero_on_a_straight_line() {
        let c = with_cb(
            Curve::from_polyline("l", &[[0.1, 0.2], [0.7, 1.9]], 0.02, false),
            40.0,
        );
        let f = Bending::from_curve(&c).unwrap();
        let mut out = vec![[0.0; 2]; c.len()];
        f.accumulate(&c, &c.x, &c.x.clone(), &mut out);
        let worst = out.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max);
        // A nonzero D² from round-off is divided by ds⁴ ≈ 1.6e-7: allow for that.
        assert!(worst < 1e-4, "{worst}");
    }

    #[test]
    fn circle_force_is_radial_inward_and_exact() {
        // With the chord c = 2R sin(θ/2) as spacing, the discrete D⁴ acting on a regular polygon
        // has eigenvalue (2 − 2cos θ)²/c⁴ = 1/R⁴ exactly, the continuum −c_b X/R⁴: the O(ds²)
        // curvature error of the difference formula is cancelled by the chord spacing.
        let (r, cb) = (0.5, 40.0);
        for ds in [0.04, 0.02, 0.01] {
            let c = with_cb(Curve::circle("c", [0.3, 0.1], r, ds), cb);
            let f = Bending::from_curve(&c).unwrap();
            let mut out = vec![[0.0; 2]; c.len()];
            f.accumulate(&c, &c.x, &c.x.clone(), &mut out);
            let mut err = 0.0f64;
            for (p, o) in c.x.iter().zip(&out) {
                let n = [(p[0] - 0.3) / r, (p[1] - 0.1) / r];
                let radial = o[0] * n[0] + o[1] * n[1];
                let tangential = -o[0] * n[1] + o[1] * n[0];
                assert!(radial < 0.0, "bending on a circle must point inward");
                assert!(tangential.abs() < 1e-7 * radial.abs());
                err = err.max((radial.abs() - cb / r.powi(3)).abs() / (cb / r.powi(3)));
            }
            println!("bending on circle ds={ds}: relative error {err:.2e}");
            assert!(err < 1e-6, "{err}");
        }
    }

    #[test]
    fn ellipse_force_converges_at_second_order() {
        // Away from the circle the difference formula has O(ds²) error: the force at the
        // vertex (a, 0) must converge with successive differences shrinking by ≈ 4 per halving.
        let (a, b, cb) = (1.0, 0.6, 1.0);
        let fx = |ds: f64| {
            let c = with_cb(Curve::ellipse("e", [0.0, 0.0], a, b, ds), cb);
            let f = Bending::from_curve(&c).unwrap();
            let mut out = vec![[0.0; 2]; c.len()];
            f.accumulate(&c, &c.x, &c.x.clone(), &mut out);
            out[0][0]
        };
        let (f1, f2, f3) = (fx(0.04), fx(0.02), fx(0.01));
        let ratio = (f1 - f2) / (f2 - f3);
        println!("ellipse vertex bending {f1} {f2} {f3}, ratio {ratio}");
        assert!((ratio - 4.0).abs() < 0.5, "not second order: {ratio}");
        assert!(f3 < 0.0);
    }

    #[test]
    fn conserves_force_torque_and_is_energy_gradient() {
        for closed in [false, true] {
            let (c, x) = wiggly(closed);
            let c = with_cb(c, 40.0);
            let f = Bending::from_curve(&c).unwrap();
            let mut out = vec![[0.0; 2]; c.len()];
            f.accumulate(&c, &x, &x.clone(), &mut out);
            let (tot, torque) = totals(&c, &x, &out);
            let scale: f64 = out
                .iter()
                .zip(&c.ds)
                .map(|(v, d)| v[0].hypot(v[1]) * d)
                .sum();
            assert!(scale > 0.0);
            assert!(tot[0].abs() < 1e-12 * scale && tot[1].abs() < 1e-12 * scale);
            assert!(torque.abs() < 1e-12 * scale, "torque {torque} vs {scale}");
            let g = check_gradient(&f, &c, &x);
            assert!(g < 1e-5, "closed={closed}: gradient mismatch {g}");
        }
    }

    #[test]
    fn per_segment_coefficients_are_still_conservative() {
        let (c, x) = wiggly(false);
        let n = c.len();
        let c = c
            .with_segments(vec![
                crate::ib::CurveSegment {
                    name: "soft".into(),
                    range: 0..n / 2,
                    coeffs: SegmentCoefficients {
                        bending: 20.0,
                        ..Default::default()
                    },
                },
                crate::ib::CurveSegment {
                    name: "stiff".into(),
                    range: n / 2..n,
                    coeffs: SegmentCoefficients {
                        bending: 100.0,
                        ..Default::default()
                    },
                },
            ])
            .unwrap();
        let f = Bending::from_curve(&c).unwrap();
        let mut out = vec![[0.0; 2]; n];
        f.accumulate(&c, &x, &x.clone(), &mut out);
        let (tot, torque) = totals(&c, &x, &out);
        let scale: f64 = out.iter().map(|v| v[0].hypot(v[1])).sum::<f64>() * c.ds[1];
        assert!(tot[0].abs().max(tot[1].abs()).max(torque.abs()) < 1e-12 * scale);
        assert!(check_gradient(&f, &c, &x) < 1e-5);
    }
}
