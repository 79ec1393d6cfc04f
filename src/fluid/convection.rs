//! The convective term `(u·∇)u` at the faces of one component (in its own frame).
//!
//! - `Centered`: Morinishi's skew-symmetric form, the mean of the divergence and the
//!   advective forms built from second-order face averages. It conserves kinetic energy
//!   discretely whatever the divergence, so it adds no numerical dissipation; it wiggles when
//!   the grid Reynolds number `U h / ν` is much above 2.
//! - `Upwind`: flux (divergence) form whose transported value is the upwind-biased
//!   second-order extrapolation limited by van Leer's limiter (TVD); first-order upwind where
//!   the far upwind value lies beyond the ghost layer. Dissipative where the solution is rough.

use super::component::{row_runs, zero_run, ComponentFrame, Map};
use super::limiter::interior_fluxes;
use crate::grid::SideBc;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConvectionScheme {
    Centered,
    Upwind,
}

/// The convective term `(u·∇)a` of one component, evaluated run by run where it is consumed
/// (the predictor's right-hand side), so that it is never stored as a whole array.
///
/// `a` is the component (flat, memory rows of `wa`), `b` the other component (rows of `wb`),
/// both read in `a`'s frame through [`Map`]`<T>`. The upwind form shares the fluxes between
/// memory rows through a [`CrossRows`] window, filled beforehand row by row by
/// [`Convection::cross_row`]; the centred form does not read it.
pub struct Convection<'a, const T: bool> {
    fluxes: Fluxes<'a, T>,
    scheme: ConvectionScheme,
}

/// The upwind form's fluxes through the interfaces between memory rows for a few consecutive
/// memory rows (a block of the predictor and the row before it): `data` holds memory rows
/// `first_row, first_row + 1, …` of a component's layout, so the flux above (u) or right of
/// (v) the face of flat index `k` is `data[k − first_row·width]`.
pub struct CrossRows<'a> {
    data: &'a [f64],
    first_flat: isize,
}

impl<'a> CrossRows<'a> {
    /// `first_row` may be −1: a block starting at memory row 0 keeps a slot for the row
    /// before it, which no free face reads (row 0 is a ghost row).
    pub fn new(data: &'a [f64], first_row: isize, width: usize) -> Self {
        CrossRows {
            data,
            first_flat: first_row * width as isize,
        }
    }

    #[inline(always)]
    fn slice(&self, k: usize, n: usize) -> &[f64] {
        let i = (k as isize - self.first_flat) as usize;
        &self.data[i..i + n]
    }
}

impl<'a, const T: bool> Convection<'a, T> {
    pub fn new(
        a: &'a [f64],
        wa: usize,
        b: &'a [f64],
        wb: usize,
        f: &'a ComponentFrame<'a>,
        scheme: ConvectionScheme,
    ) -> Self {
        Convection {
            fluxes: Fluxes::new(a, wa, b, wb, f),
            scheme,
        }
    }

    /// Whether [`Self::run`] reads the fluxes between memory rows (the upwind form).
    pub fn uses_cross_rows(&self) -> bool {
        self.scheme == ConvectionScheme::Upwind
    }

    /// `out[q] = (u·∇)a` at the free faces `start..start + out.len()`, a run of one memory
    /// row (or part of one) as [`super::component::row_runs`] splits them, the fluxes
    /// between memory rows from `cross` (its rows `r − 1` and `r` for a run of row `r`). A
    /// run cut in pieces gives the same values bit for bit: the interface at a cut is
    /// recomputed from the same data.
    #[inline(always)]
    pub fn run(&self, cross: &CrossRows, start: usize, out: &mut [f64], s: &mut InterfaceScratch) {
        match self.scheme {
            ConvectionScheme::Centered => self.fluxes.centered_run(start, out),
            ConvectionScheme::Upwind => self.fluxes.upwind_run(cross, start, out, s),
        }
    }

    /// The upwind fluxes through the interfaces between memory rows `r` and `r + 1`, above
    /// (u) or right of (v) each free face of memory row `r`, into `out` (one memory row; the
    /// positions that are not free faces are zeroed): each is shared by the faces on either
    /// side of its interface, so [`Self::run`] makes 2 limiter calls per face instead of 3.
    pub fn cross_row(&self, r: usize, out: &mut [f64]) {
        let fl = &self.fluxes;
        let width = fl.ma.width;
        row_runs::<T>(r, width, fl.f, |range, free| {
            if !free {
                return zero_run(&mut out[range]);
            }
            let (start, run) = (r * width + range.start, &mut out[range]);
            let p0 = start % width;
            let interior = if !T {
                fl.above_is_interior(r)
            } else {
                fl.right_is_interior(r)
            };
            if interior {
                // Every interface of the run has both far values (a row property here).
                let (q, t) = if !T {
                    fl.above_stencils(start, fl.mb.at(r + 1, p0), run.len())
                } else {
                    fl.right_stencils(start, run.len())
                };
                return interior_fluxes(t, q, run);
            }
            for (q, o) in run.iter_mut().enumerate() {
                *o = if !T {
                    fl.upwind_above(r, p0 + q, start + q)
                } else {
                    fl.upwind_right(r, start + q)
                };
            }
        });
    }
}

/// Faces per piece of a run in [`Convection::run`]'s upwind form, whose interfaces are
/// computed into an [`InterfaceScratch`] first.
const PIECE: usize = 128;

/// The upwind form's interfaces of one piece of a run, made once by the caller for many
/// pieces: zeroing 2 KiB of stack for every piece of 128 faces cost ≈ 5 % of the step
/// (`memset` in the profile, docs/benchmarks.md, fifteenth session).
pub struct InterfaceScratch {
    /// `along[q]`: the interface before face q of the piece along the memory row (q = 0..=n).
    along: [f64; PIECE + 1],
    /// `across[q]`: the interface before face q across memory rows.
    across: [f64; PIECE],
}

impl InterfaceScratch {
    pub fn new() -> Self {
        InterfaceScratch {
            along: [0.0; PIECE + 1],
            across: [0.0; PIECE],
        }
    }
}

/// What the convective fluxes of one component read, in its frame.
struct Fluxes<'a, const T: bool> {
    a: &'a [f64],
    b: &'a [f64],
    f: &'a ComponentFrame<'a>,
    ma: Map<T>,
    mb: Map<T>,
}

impl<'a, const T: bool> Fluxes<'a, T> {
    fn new(a: &'a [f64], wa: usize, b: &'a [f64], wb: usize, f: &'a ComponentFrame<'a>) -> Self {
        Fluxes {
            a,
            b,
            f,
            ma: Map::<T> { width: wa },
            mb: Map::<T> { width: wb },
        }
    }

    /// The transporting velocity `b` at the flux point above tangential row `m` (between
    /// rows `m` and `m + 1`) of normal column `ii`.
    #[inline(always)]
    fn v_above(&self, m: usize, ii: usize) -> f64 {
        let kb = self.mb.at(m + 1, ii);
        0.5 * (self.b[kb - self.mb.sn()] + self.b[kb])
    }

    /// Through a side where `a` is prescribed (wall, inlet) the flux carries the side's
    /// value, not the ghost's: the quadratic ghost (8g/3 − 2a₁ + a₂/3) is a mirror image, and
    /// an inflow carrying it damps the first row at three times the rate |v|/h — beyond AB2's
    /// reach once |v|Δt/h > 1/3 (a Womersley inlet at CFL 0.5 blew up in 70 steps). The
    /// interface above row `m`: row 0 is below the low side, row `n_tang` the high one.
    #[inline(always)]
    fn side_above(&self, m: usize, ii: usize) -> Option<f64> {
        let f = self.f;
        if f.periodic_tang || (m != 0 && m != f.n_tang) {
            return None;
        }
        let node = ii.saturating_sub(1).min(f.n_normal);
        side_value(if m == 0 { f.tang_lo } else { f.tang_hi }, node)
    }

    /// Upwind flux through the interface right of normal column `m` (flat index `k` of
    /// `(jj, m)`): the far upwind values exist unless they fall beyond the ghost layer.
    #[inline(always)]
    fn upwind_right(&self, m: usize, k: usize) -> f64 {
        let (a, sn) = (self.a, self.ma.sn());
        let (q0, q1) = (a[k], a[k + sn]);
        let u = 0.5 * (q0 + q1);
        let qm = (m >= 1).then(|| a[k - sn]);
        let q2 = (m + 2 < self.f.n_normal + 3).then(|| a[k + 2 * sn]);
        u * limited(qm, q0, q1, q2, u)
    }

    /// Upwind flux through the interface above tangential row `m` of column `ii` (flat
    /// index `k` of `(m, ii)`).
    #[inline(always)]
    fn upwind_above(&self, m: usize, ii: usize, k: usize) -> f64 {
        let (a, st) = (self.a, self.ma.st());
        let v = self.v_above(m, ii);
        let value = match self.side_above(m, ii) {
            Some(side) => side,
            None => {
                let qm = (m >= 1).then(|| a[k - st]);
                let q2 = (m + 2 < self.f.n_tang + 2).then(|| a[k + 2 * st]);
                limited(qm, a[k], a[k + st], q2, v)
            }
        };
        v * value
    }

    /// Whether the interface right of normal column `m` has both far values.
    #[inline(always)]
    fn right_is_interior(&self, m: usize) -> bool {
        m >= 1 && m < self.f.n_normal + 1
    }

    /// Whether the interface above tangential row `m` has both far values and no side value.
    #[inline(always)]
    fn above_is_interior(&self, m: usize) -> bool {
        m >= 1 && m < self.f.n_tang
    }

    /// The slices [`interior_fluxes`] reads for `n` interfaces right of the faces
    /// `k, k + 1, …` (consecutive flat indices, interior interfaces only).
    #[inline(always)]
    fn right_stencils(&self, k: usize, n: usize) -> ([&[f64]; 4], [&[f64]; 2]) {
        let (a, sn) = (self.a, self.ma.sn());
        let at = |from: usize| &a[from..from + n];
        let q = [at(k - sn), at(k), at(k + sn), at(k + 2 * sn)];
        (q, [q[1], q[2]])
    }

    /// The same for the interfaces above the faces `k, k + 1, …`, whose transporting
    /// velocities are `b` at `kb, kb + 1, …` and one normal step below ([`Self::v_above`]).
    #[inline(always)]
    fn above_stencils(&self, k: usize, kb: usize, n: usize) -> ([&[f64]; 4], [&[f64]; 2]) {
        let (a, st) = (self.a, self.ma.st());
        let at = |from: usize| &a[from..from + n];
        let q = [at(k - st), at(k), at(k + st), at(k + 2 * st)];
        let sb = self.mb.sn();
        (q, [&self.b[kb - sb..kb - sb + n], &self.b[kb..kb + n]])
    }
}

impl<const T: bool> Fluxes<'_, T> {
    /// The upwind form over a run of free faces, in pieces of [`PIECE`] faces: the
    /// interfaces along the memory row are computed into a stack buffer first (vectorised
    /// where both far values exist) and shared by the faces on either side, those between
    /// memory rows read from `cross` ([`Convection::cross_row`]). An edge column (the first or last
    /// face of a non-periodic normal axis) may be free in one tangential row and prescribed
    /// in the next (outlet segments): its interfaces with the previous memory row are
    /// computed here, not looked up.
    #[inline(always)]
    fn upwind_run(
        &self,
        cross: &CrossRows,
        start: usize,
        out: &mut [f64],
        s: &mut InterfaceScratch,
    ) {
        for first in (0..out.len()).step_by(PIECE) {
            let n = PIECE.min(out.len() - first);
            self.upwind_piece(cross, start + first, &mut out[first..first + n], s);
        }
    }

    #[inline(always)]
    fn upwind_piece(
        &self,
        cross: &CrossRows,
        start: usize,
        out: &mut [f64],
        s: &mut InterfaceScratch,
    ) {
        let f = self.f;
        let n = out.len();
        let (sn, st) = (self.ma.sn(), self.ma.st());
        let width = self.ma.width;
        let (ihn, iht) = (1.0 / f.h_normal, 1.0 / f.h_tang);
        let edge = |ii: usize| !f.periodic_normal && (ii == 1 || ii == f.n_normal + 1);
        let (r, p0) = (start / width, start % width);
        // `along[q]` is at position m = p0 − 1 + q along the memory row.
        let along = &mut s.along[..n + 1];
        let across = &mut s.across[..n];
        let interior = |m: usize| {
            if !T {
                self.right_is_interior(m)
            } else {
                self.above_is_interior(m)
            }
        };
        // The interior interfaces form one range of m; the rest (at most the two ends) are
        // computed one by one.
        let lo = (0..=n).find(|&q| interior(p0 - 1 + q)).unwrap_or(n + 1);
        let hi = (lo..=n)
            .rev()
            .find(|&q| interior(p0 - 1 + q))
            .map_or(lo, |q| q + 1);
        if lo < hi {
            let k = start - 1 + lo;
            let (q, t) = if !T {
                self.right_stencils(k, hi - lo)
            } else {
                self.above_stencils(k, self.mb.at(p0 + lo, r), hi - lo)
            };
            interior_fluxes(t, q, &mut along[lo..hi]);
        }
        for q in (0..lo).chain(hi..=n) {
            let (m, k) = (p0 - 1 + q, start - 1 + q);
            along[q] = if !T {
                self.upwind_right(m, k)
            } else {
                self.upwind_above(m, r, k)
            };
        }
        // Across: the stored flux of the face one memory row back, unless that row is the
        // first (its interface is a side's) or the face an edge column (computed).
        let back = if T { sn } else { st };
        across.copy_from_slice(cross.slice(start - back, n));
        if T {
            // The memory row is a normal column of v: first or edge for the whole run.
            if r == 1 || edge(r - 1) {
                for (q, x) in across.iter_mut().enumerate() {
                    *x = self.upwind_right(r - 1, start + q - sn);
                }
            }
        } else if r == 1 {
            for (q, x) in across.iter_mut().enumerate() {
                *x = self.upwind_above(0, p0 + q, start + q - st);
            }
        } else {
            // Only the (at most two) edge columns of the run, not a test per face.
            for ii in [1, f.n_normal + 1].into_iter().filter(|&ii| edge(ii)) {
                if let Some(q) = ii.checked_sub(p0).filter(|&q| q < n) {
                    across[q] = self.upwind_above(r - 1, ii, start + q - st);
                }
            }
        }
        let here = cross.slice(start, n);
        for q in 0..n {
            let (d_along, d_across) = (along[q + 1] - along[q], here[q] - across[q]);
            out[q] = if !T {
                d_along * ihn + d_across * iht
            } else {
                d_across * ihn + d_along * iht
            };
        }
    }

    /// Morinishi's skew-symmetric form over a run of free faces.
    #[inline(always)]
    fn centered_run(&self, start: usize, out: &mut [f64]) {
        let f = self.f;
        let a = self.a;
        let ihn = 1.0 / f.h_normal;
        let iht = 1.0 / f.h_tang;
        let (sn, st) = (self.ma.sn(), self.ma.st());
        let width = self.ma.width;
        let (r, p0) = (start / width, start % width);
        for (q, o) in out.iter_mut().enumerate() {
            let (jj, ii) = if T { (p0 + q, r) } else { (r, p0 + q) };
            let k = start + q;
            let a0 = a[k];
            let ae = a[k + sn];
            let aw = a[k - sn];
            let an = a[k + st];
            let as_ = a[k - st];
            let ua_r = 0.5 * (a0 + ae);
            let ua_l = 0.5 * (aw + a0);
            let vb_t = self.v_above(jj, ii);
            let vb_b = self.v_above(jj - 1, ii);
            let at = self.side_above(jj, ii).unwrap_or(0.5 * (a0 + an));
            let ab = self.side_above(jj - 1, ii).unwrap_or(0.5 * (as_ + a0));
            let div = (ua_r * ua_r - ua_l * ua_l) * ihn + (vb_t * at - vb_b * ab) * iht;
            let adv = 0.5 * (ua_r * (ae - a0) + ua_l * (a0 - aw)) * ihn
                + 0.5 * (vb_t * (an - a0) + vb_b * (a0 - as_)) * iht;
            *o = 0.5 * (div + adv);
        }
    }
}

/// The prescribed tangential value of `side` at `node`, if it is prescribed there.
#[inline(always)]
fn side_value(side: &SideBc, node: usize) -> Option<f64> {
    side.tangential_prescribed(node)
        .then(|| side.tangential_velocity[node])
}

/// The value transported through the interface between `q0` and `q1` by velocity `vel`:
/// upwind value plus a van Leer–limited half slope.
#[inline(always)]
fn limited(qm: Option<f64>, q0: f64, q1: f64, q2: Option<f64>, vel: f64) -> f64 {
    let (up, down, far) = if vel >= 0.0 {
        (q0, q1, qm)
    } else {
        (q1, q0, q2)
    };
    let Some(far) = far else { return up };
    // van Leer: ψ(r) = (r + |r|)/(1 + |r|) with r = (up − far)/jump, and the half slope
    // ½ψ·jump is then the harmonic form below: zero unless the two differences share a sign
    // (an extremum, or a flat side), one division instead of two.
    let (back, jump) = (up - far, down - up);
    if back * jump <= 0.0 {
        return up;
    }
    up + back * jump / (back + jump)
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
