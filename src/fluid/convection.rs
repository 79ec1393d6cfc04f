//! The convective term `(u·∇)u` at the faces of one component (in its own frame).
//!
//! - `Centered`: Morinishi's skew-symmetric form, the mean of the divergence and the
//!   advective forms built from second-order face averages. It conserves kinetic energy
//!   discretely whatever the divergence, so it adds no numerical dissipation; it wiggles when
//!   the grid Reynolds number `U h / ν` is much above 2.
//! - `Upwind`: flux (divergence) form whose transported value is the upwind-biased
//!   second-order extrapolation limited by van Leer's limiter (TVD); first-order upwind where
//!   the far upwind value lies beyond the ghost layer. Dissipative where the solution is rough.

use super::component::{par_free_faces, ComponentFrame, Map};
use crate::grid::SideBc;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConvectionScheme {
    Centered,
    Upwind,
}

/// `out = (u·∇)a` at every free face of `a`; zero at prescribed faces and ghosts.
///
/// `a` is the component (flat, memory rows of `wa`), `b` the other component (rows of `wb`),
/// both read in `a`'s frame through [`Map`]`<T>`; `out` has `a`'s layout.
pub fn convection<const T: bool>(
    a: &[f64],
    wa: usize,
    b: &[f64],
    wb: usize,
    f: &ComponentFrame,
    scheme: ConvectionScheme,
    out: &mut [f64],
) {
    let nt = f.n_tang;
    // Stored face columns of the frame (the last ghost column included).
    let ncols = f.n_normal + 3;
    let ihn = 1.0 / f.h_normal;
    let iht = 1.0 / f.h_tang;
    let ma = Map::<T> { width: wa };
    let mb = Map::<T> { width: wb };
    let (sn, st) = (ma.sn(), ma.st());
    let (bn, bt) = (mb.sn(), mb.st());
    par_free_faces::<T, true, _>(out, wa, f, |jj, ii, _| {
        let k = ma.at(jj, ii);
        let kb = mb.at(jj, ii);
        let a0 = a[k];
        let ae = a[k + sn];
        let aw = a[k - sn];
        let an = a[k + st];
        let as_ = a[k - st];
        // Transporting velocities at the four flux points around the face.
        let ua_r = 0.5 * (a0 + ae);
        let ua_l = 0.5 * (aw + a0);
        let vb_t = 0.5 * (b[kb + bt - bn] + b[kb + bt]);
        let vb_b = 0.5 * (b[kb - bn] + b[kb]);
        // Through a side where `a` is prescribed (wall, inlet) the flux carries the side's
        // value, not the ghost's: the quadratic ghost (8g/3 − 2a₁ + a₂/3) is a mirror image,
        // and an inflow carrying it damps the first row at three times the rate |v|/h — beyond
        // AB2's reach once |v|Δt/h > 1/3 (a Womersley inlet at CFL 0.5 blew up in 70 steps).
        let (side_t, side_b) = if f.periodic_tang {
            (None, None)
        } else {
            let node = ii.saturating_sub(1).min(f.n_normal);
            (
                (jj == nt).then(|| side_value(f.tang_hi, node)).flatten(),
                (jj == 1).then(|| side_value(f.tang_lo, node)).flatten(),
            )
        };
        let value = match scheme {
            ConvectionScheme::Centered => {
                let at = side_t.unwrap_or(0.5 * (a0 + an));
                let ab = side_b.unwrap_or(0.5 * (as_ + a0));
                let div = (ua_r * ua_r - ua_l * ua_l) * ihn + (vb_t * at - vb_b * ab) * iht;
                let adv = 0.5 * (ua_r * (ae - a0) + ua_l * (a0 - aw)) * ihn
                    + 0.5 * (vb_t * (an - a0) + vb_b * (a0 - as_)) * iht;
                0.5 * (div + adv)
            }
            ConvectionScheme::Upwind => {
                // The far upwind values exist unless they fall beyond the ghost layer.
                let e2 = (ii + 2 < ncols).then(|| a[k + 2 * sn]);
                let w2 = (ii >= 2).then(|| a[k - 2 * sn]);
                let n2 = (jj + 2 < nt + 2).then(|| a[k + 2 * st]);
                let s2 = (jj >= 2).then(|| a[k - 2 * st]);
                let fx_r = ua_r * limited(Some(aw), a0, ae, e2, ua_r);
                let fx_l = ua_l * limited(w2, aw, a0, Some(ae), ua_l);
                let fy_t = vb_t * side_t.unwrap_or_else(|| limited(Some(as_), a0, an, n2, vb_t));
                let fy_b = vb_b * side_b.unwrap_or_else(|| limited(s2, as_, a0, Some(an), vb_b));
                (fx_r - fx_l) * ihn + (fy_t - fy_b) * iht
            }
        };
        (value, 0.0)
    });
}

/// The prescribed tangential value of `side` at `node`, if it is prescribed there.
#[inline]
fn side_value(side: &SideBc, node: usize) -> Option<f64> {
    side.tangential_prescribed(node)
        .then(|| side.tangential_velocity[node])
}

/// The value transported through the interface between `q0` and `q1` by velocity `vel`:
/// upwind value plus a van Leer–limited half slope.
#[inline]
fn limited(qm: Option<f64>, q0: f64, q1: f64, q2: Option<f64>, vel: f64) -> f64 {
    let (up, down, far) = if vel >= 0.0 {
        (q0, q1, qm)
    } else {
        (q1, q0, q2)
    };
    let Some(far) = far else { return up };
    let jump = down - up;
    if jump == 0.0 {
        return up;
    }
    let r = (up - far) / jump;
    let psi = (r + r.abs()) / (1.0 + r.abs());
    up + 0.5 * psi * jump
}

#[cfg(test)]
mod tests {
    use super::limited;

    #[test]
    fn limiter_is_exact_on_linear_data_and_upwind_at_extrema() {
        // Linear data: r = 1, psi = 1 -> the midpoint value.
        assert!((limited(Some(0.0), 1.0, 2.0, Some(3.0), 1.0) - 1.5).abs() < 1e-15);
        assert!((limited(Some(0.0), 1.0, 2.0, Some(3.0), -1.0) - 1.5).abs() < 1e-15);
        // A local extremum upwind: first order.
        assert_eq!(limited(Some(2.0), 3.0, 2.0, None, 1.0), 3.0);
        // Missing far value: first order.
        assert_eq!(limited(None, 1.0, 2.0, None, 1.0), 1.0);
    }
}
