//! The momentum predictor's right-hand side, assembled run by run together with
//! the explicit terms it consumes: the convective term and the viscous Laplacian of uⁿ are
//! evaluated where they are used and never stored, and their Adams–Bashforth history is one
//! array per component, read and rewritten in place.

use super::component::{
    max_finite_magnitude, par_free_faces, par_free_runs, row_runs, zero_run, ComponentFrame, Map,
};
use super::convection::{Convection, CrossRows, InterfaceScratch};
use super::viscous::laplacian_run;
use std::ops::Range;

/// Time-stepping weights of one step.
pub struct Coefficients {
    pub dt: f64,
    pub rho: f64,
    pub nu: f64,
    /// Adams–Bashforth weights of the explicit terms at n and n − 1 (`[1, 0]` without a
    /// history).
    pub ab: [f64; 2],
    pub explicit_viscosity: bool,
    pub cn_viscosity: bool,
}

/// The fields the right-hand side reads, flat in the component's storage (memory rows of
/// `width`, oriented as [`Map`]`<T>`), except the pressure whose rows have `p_width`.
pub struct Inputs<'a, const T: bool> {
    pub width: usize,
    /// uⁿ with its ghosts filled.
    pub a: &'a [f64],
    /// Pressure at n − ½ (cell-centred, ghosts filled).
    pub p: &'a [f64],
    pub p_width: usize,
    pub convection: Option<Convection<'a, T>>,
    pub force: Option<&'a [f64]>,
}

/// One component's predictor: `rhs = aⁿ + Δt [3/2 Eⁿ − 1/2 Eⁿ⁻¹ − ∇p^{n−½}/ρ + f/ρ]
/// (+ Δt ν/2 Lⁿ)` at the free faces, zero elsewhere, where `E = −N + νL` with the viscous term
/// explicit, `E = −N` with Crank–Nicolson (whose `ν/2 Lⁿ` is not extrapolated and whose
/// implicit half is solved afterwards). `history` holds Eⁿ⁻¹ at the free faces on entry and
/// Eⁿ on return. Assembled by blocks of memory rows ([`Self::block`]), so that the upwind
/// fluxes between rows live in a few cached rows instead of a whole array.
pub struct Predictor<'a, const T: bool> {
    f: &'a ComponentFrame<'a>,
    w: Weights,
    with_laplacian: bool,
    inp: Inputs<'a, T>,
}

impl<'a, const T: bool> Predictor<'a, T> {
    pub fn new(f: &'a ComponentFrame<'a>, c: &Coefficients, inp: Inputs<'a, T>) -> Self {
        // The viscous weights are zero where a treatment does not take the term (exact:
        // `x + 0·L` is `x`), so one loop without branches serves every treatment and
        // vectorises.
        let w = Weights {
            grad: 1.0 / (f.h_normal * c.rho),
            lap: [1.0 / (f.h_normal * f.h_normal), 1.0 / (f.h_tang * f.h_tang)],
            nu_explicit: if c.explicit_viscosity { c.nu } else { 0.0 },
            nu_half_implicit: if c.cn_viscosity { 0.5 * c.nu } else { 0.0 },
            ab: c.ab,
            dt: c.dt,
            rho: c.rho,
        };
        Predictor {
            f,
            w,
            with_laplacian: c.nu > 0.0 && (c.explicit_viscosity || c.cn_viscosity),
            inp,
        }
    }

    /// Memory rows `rows` of the right-hand side and the history (`rhs`, `history`: exactly
    /// those rows). `cross` is scratch for `rows.len() + 1` memory rows: the upwind fluxes
    /// between rows of the block and of the row before it are computed there first (the
    /// row before is recomputed by each block: the same values bit for bit).
    pub fn block(
        &self,
        rows: Range<usize>,
        rhs: &mut [f64],
        history: &mut [f64],
        cross: &mut [f64],
    ) {
        if rows.is_empty() {
            return;
        }
        let width = self.inp.width;
        let first = rows.start as isize - 1;
        if let Some(cv) = self.inp.convection.as_ref().filter(|c| c.uses_cross_rows()) {
            for r in rows.start.saturating_sub(1)..rows.end {
                let q = (r as isize - first) as usize;
                cv.cross_row(r, &mut cross[q * width..(q + 1) * width]);
            }
        }
        let cross = CrossRows::new(cross, first, width);
        let mut scratch = Scratch::new();
        let memory_rows = rhs
            .chunks_exact_mut(width)
            .zip(history.chunks_exact_mut(width));
        for (r, (row, hist)) in rows.zip(memory_rows) {
            row_runs::<T>(r, width, self.f, |range, free| {
                if free {
                    let start = r * width + range.start;
                    let (row, hist) = (&mut row[range.clone()], &mut hist[range]);
                    self.run(start, &cross, row, hist, &mut scratch);
                } else {
                    zero_run(&mut row[range]);
                }
            });
        }
    }

    /// One run of free faces starting at flat index `start`, in pieces whose explicit terms
    /// are evaluated into `s` just before they are consumed.
    #[inline(always)]
    fn run(
        &self,
        start: usize,
        cross: &CrossRows,
        run: &mut [f64],
        hist: &mut [f64],
        s: &mut Scratch,
    ) {
        let (inp, w) = (&self.inp, &self.w);
        let width = inp.width;
        let m = Map::<T> { width };
        let mp = Map::<T> { width: inp.p_width };
        // The run's first face in the frame, and its index in the pressure's layout (a run
        // is contiguous in both).
        let (row, p0) = (start / width, start % width);
        let (jj, ii) = if T { (p0, row) } else { (row, p0) };
        let kp0 = mp.at(jj, ii);
        let Scratch {
            conv,
            lap,
            interfaces,
        } = s;
        for first in (0..run.len()).step_by(PIECE) {
            let n = PIECE.min(run.len() - first);
            let (k, kp) = (start + first, kp0 + first);
            if let Some(cv) = &inp.convection {
                cv.run(cross, k, &mut conv[..n], interfaces);
            }
            if self.with_laplacian {
                laplacian_run(inp.a, k, m.sn(), m.st(), w.lap, &mut lap[..n]);
            }
            let piece = Piece {
                a: &inp.a[k..k + n],
                p_hi: &inp.p[kp..kp + n],
                p_lo: &inp.p[kp - mp.sn()..kp - mp.sn() + n],
                conv: &conv[..n],
                lap: &lap[..n],
            };
            let (out, hist) = (&mut run[first..first + n], &mut hist[first..first + n]);
            match inp.force {
                Some(q) => piece.assemble(w, Some(&q[k..k + n]), hist, out),
                None => piece.assemble(w, None, hist, out),
            }
        }
    }
}

/// Faces per piece of a run whose explicit terms are evaluated into a [`Scratch`] before
/// they are consumed (a run is a memory row, up to a few thousand faces).
const PIECE: usize = 128;

/// One block's buffers for the explicit terms of a piece, made (and zeroed) once per block,
/// not per piece or run.
struct Scratch {
    conv: [f64; PIECE],
    lap: [f64; PIECE],
    interfaces: InterfaceScratch,
}

impl Scratch {
    fn new() -> Self {
        Scratch {
            conv: [0.0; PIECE],
            lap: [0.0; PIECE],
            interfaces: InterfaceScratch::new(),
        }
    }
}

/// The constants of [`Predictor`]'s loop.
struct Weights {
    grad: f64,
    lap: [f64; 2],
    nu_explicit: f64,
    nu_half_implicit: f64,
    ab: [f64; 2],
    dt: f64,
    rho: f64,
}

/// One piece of a run: equal-length slices, so the loop has no bounds checks.
struct Piece<'a> {
    a: &'a [f64],
    p_hi: &'a [f64],
    p_lo: &'a [f64],
    conv: &'a [f64],
    lap: &'a [f64],
}

impl Piece<'_> {
    #[inline(always)]
    fn assemble(&self, w: &Weights, force: Option<&[f64]>, hist: &mut [f64], out: &mut [f64]) {
        let n = out.len();
        let (a, p_hi, p_lo) = (&self.a[..n], &self.p_hi[..n], &self.p_lo[..n]);
        let (conv, lap, hist) = (&self.conv[..n], &self.lap[..n], &mut hist[..n]);
        let [ab_now, ab_prev] = w.ab;
        for q in 0..n {
            let e = -conv[q] + w.nu_explicit * lap[q];
            let mut r = -(p_hi[q] - p_lo[q]) * w.grad;
            r += ab_now * e + ab_prev * hist[q];
            r += w.nu_half_implicit * lap[q];
            if let Some(fq) = force {
                r += fq[q] / w.rho;
            }
            out[q] = a[q] + w.dt * r;
            hist[q] = e;
        }
    }
}

/// `a += w·e` at the free faces (memory rows in parallel; `a`, `e` flat with rows of `width`).
pub fn add_free_scaled<const T: bool>(
    a: &mut [f64],
    e: &[f64],
    width: usize,
    w: f64,
    f: &ComponentFrame,
) {
    let m = Map::<T> { width };
    par_free_faces::<T, false, _>(a, width, f, |jj, ii, x| (x + w * e[m.at(jj, ii)], 0.0));
}

/// `a −= c (φ[ii] − φ[ii − 1])` at the free faces: the projection's gradient correction
/// (`phi` cell-centred with ghosts, rows of `p_width`). Returns the largest |a| over the free
/// faces after the correction, +∞ if any is not finite: the step's finite check and the
/// guards' max |u| ride on this pass instead of reading the velocity again.
pub fn subtract_gradient<const T: bool>(
    a: &mut [f64],
    width: usize,
    phi: &[f64],
    p_width: usize,
    c: f64,
    f: &ComponentFrame,
) -> f64 {
    let mp = Map::<T> { width: p_width };
    let spn = mp.sn();
    par_free_runs::<T, false, _>(a, width, f, |start, run| {
        // A run is contiguous in the pressure's layout too (see `Predictor::run`).
        let (row, p0) = (start / width, start % width);
        let (jj, ii) = if T { (p0, row) } else { (row, p0) };
        let (k, n) = (mp.at(jj, ii), run.len());
        let (hi, lo) = (&phi[k..k + n], &phi[k - spn..k - spn + n]);
        for ((x, h), l) in run.iter_mut().zip(hi).zip(lo) {
            *x -= c * (h - l);
        }
        max_finite_magnitude(run)
    })
}
