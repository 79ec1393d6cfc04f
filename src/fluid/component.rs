//! One velocity component seen in its own frame.
//!
//! `u` on x-faces and `v` on y-faces are the same kind of object with the axes swapped: the
//! array of `v`, transposed, has exactly the layout of a `u` array on the transposed grid. Every
//! face operator is therefore written once, for a "u-like" component whose faces are normal to
//! the first (column) axis, and applied to `v` through transposed views.

use crate::grid::{BoundaryConditions, FaceBc, Grid, SideBc};
use ndarray::{ArrayView2, ArrayViewMut2};

/// The geometry and boundary data one component needs, in the component's frame:
/// "normal" is the axis its faces are normal to (columns), "tangential" the other (rows).
#[derive(Clone, Copy)]
pub struct ComponentFrame<'a> {
    /// Cells along the normal axis (faces `0..=n_normal`).
    pub n_normal: usize,
    /// Cells along the tangential axis.
    pub n_tang: usize,
    pub h_normal: f64,
    pub h_tang: f64,
    pub periodic_normal: bool,
    pub periodic_tang: bool,
    /// The sides normal to this component (west/east for u, south/north for v).
    pub normal_lo: &'a SideBc,
    pub normal_hi: &'a SideBc,
    /// The sides along which this component is tangential (south/north for u, west/east for v).
    pub tang_lo: &'a SideBc,
    pub tang_hi: &'a SideBc,
}

impl<'a> ComponentFrame<'a> {
    pub fn u(grid: &Grid, bc: &'a BoundaryConditions) -> Self {
        ComponentFrame {
            n_normal: grid.nx,
            n_tang: grid.ny,
            h_normal: grid.hx,
            h_tang: grid.hy,
            periodic_normal: grid.periodic_x,
            periodic_tang: grid.periodic_y,
            normal_lo: &bc.west,
            normal_hi: &bc.east,
            tang_lo: &bc.south,
            tang_hi: &bc.north,
        }
    }

    pub fn v(grid: &Grid, bc: &'a BoundaryConditions) -> Self {
        ComponentFrame {
            n_normal: grid.ny,
            n_tang: grid.nx,
            h_normal: grid.hy,
            h_tang: grid.hx,
            periodic_normal: grid.periodic_y,
            periodic_tang: grid.periodic_x,
            normal_lo: &bc.south,
            normal_hi: &bc.north,
            tang_lo: &bc.west,
            tang_hi: &bc.east,
        }
    }

    /// Number of stored face columns that are distinct unknowns or boundary faces:
    /// `n` on a periodic axis (face n ≡ face 0), `n + 1` otherwise.
    pub fn face_positions(&self) -> usize {
        if self.periodic_normal {
            self.n_normal
        } else {
            self.n_normal + 1
        }
    }

    /// Whether face column `i` (0-based face index) in tangential row `j` is an unknown of the
    /// momentum equation (false for faces whose velocity is prescribed).
    #[inline]
    pub fn is_free(&self, i: usize, j: usize) -> bool {
        if self.periodic_normal {
            return i < self.n_normal;
        }
        if i == 0 {
            self.normal_lo.kinds[j].is_pressure()
        } else if i == self.n_normal {
            self.normal_hi.kinds[j].is_pressure()
        } else {
            true
        }
    }

    /// The prescribed pressure on the low/high normal side at row `j`, if that face is an outlet.
    pub fn outlet(&self, hi: bool, j: usize) -> Option<(f64, bool)> {
        let side = if hi { self.normal_hi } else { self.normal_lo };
        match side.kinds[j] {
            FaceBc::Pressure { traction } => Some((side.pressure[j], traction)),
            _ => None,
        }
    }
}

/// Sets prescribed boundary faces and fills the ghost layer of one component.
///
/// Normal direction: prescribed faces get their value; a ghost beyond an outlet face copies the
/// face (zero normal gradient); periodic axes wrap. Tangential direction: where the velocity is
/// prescribed the ghost extrapolates quadratically through the wall value (see
/// [`tangential_ghost`]), elsewhere it copies the interior (zero normal derivative).
pub fn fill_ghosts(a: &mut ArrayViewMut2<f64>, f: &ComponentFrame) {
    let nn = f.n_normal;
    let nt = f.n_tang;
    if f.periodic_normal {
        // Rows first over the distinct faces, then wrap whole columns (ghost rows included).
        fill_tangential(a, f, 1..nn + 1);
        for jj in 0..nt + 2 {
            a[[jj, nn + 1]] = a[[jj, 1]];
            a[[jj, 0]] = a[[jj, nn]];
            a[[jj, nn + 2]] = a[[jj, 2]];
        }
        return;
    }
    for jj in 1..=nt {
        let j = jj - 1;
        if f.normal_lo.kinds[j].is_pressure() {
            a[[jj, 0]] = a[[jj, 1]];
        } else {
            let g = f.normal_lo.normal_velocity[j];
            a[[jj, 1]] = g;
            a[[jj, 0]] = 2.0 * g - a[[jj, 2]];
        }
        if f.normal_hi.kinds[j].is_pressure() {
            a[[jj, nn + 2]] = a[[jj, nn + 1]];
        } else {
            let g = f.normal_hi.normal_velocity[j];
            a[[jj, nn + 1]] = g;
            a[[jj, nn + 2]] = 2.0 * g - a[[jj, nn]];
        }
    }
    fill_tangential(a, f, 0..nn + 3);
}

/// |x|, or +∞ when x is not finite: a magnitude whose maximum (which ignores NaN) still
/// reports a non-finite value.
#[inline]
pub fn finite_magnitude(x: f64) -> f64 {
    if x.is_finite() {
        x.abs()
    } else {
        f64::INFINITY
    }
}

/// The largest [`finite_magnitude`] of `values`, with four independent maxima so that the
/// loop vectorises: no magnitude is NaN, so the maximum is exact in any order.
#[inline(always)]
pub fn max_finite_magnitude(values: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let mut chunks = values.chunks_exact(4);
    for c in &mut chunks {
        for (a, x) in acc.iter_mut().zip(c) {
            let m = finite_magnitude(*x);
            *a = if m > *a { m } else { *a };
        }
    }
    let tail = chunks.remainder().iter().map(|x| finite_magnitude(*x));
    tail.chain(acc).fold(0.0, f64::max)
}

/// The largest [`finite_magnitude`] over the prescribed faces (one column at each normal
/// end), +∞ if any of those or of the ghosts around them (the outer ring) is not finite: with
/// the free faces' maximum from the pass that wrote them, the maximum over all faces and the
/// finite check of the whole array. It scans that perimeter band, O(n).
pub fn max_magnitude_outside_free(a: &ArrayView2<f64>, f: &ComponentFrame) -> f64 {
    let (rows, cols) = (f.n_tang + 2, f.n_normal + 3);
    debug_assert_eq!(a.dim(), (rows, cols));
    let magnitude = |jj: usize, ii: usize| finite_magnitude(a[[jj, ii]]);
    // The outer ring is ghosts: checked finite, but no velocity of the flow (a moving wall's
    // ghost holds 2U − u, which tripped the CFL guard at a Δt `check` accepts).
    let ghost = |jj: usize, ii: usize| {
        if a[[jj, ii]].is_finite() {
            0.0
        } else {
            f64::INFINITY
        }
    };
    let mut m = 0.0f64;
    for ii in 0..cols {
        m = m.max(ghost(0, ii)).max(ghost(rows - 1, ii));
    }
    for jj in 1..rows - 1 {
        m = m.max(ghost(jj, 0)).max(ghost(jj, cols - 1));
        m = m.max(magnitude(jj, 1)).max(magnitude(jj, cols - 2));
    }
    m
}

/// Ghost rows along the tangential axis for the stored columns in `cols`.
fn fill_tangential(a: &mut ArrayViewMut2<f64>, f: &ComponentFrame, cols: std::ops::Range<usize>) {
    let nn = f.n_normal;
    let nt = f.n_tang;
    for ii in cols {
        if f.periodic_tang {
            a[[0, ii]] = a[[nt, ii]];
            a[[nt + 1, ii]] = a[[1, ii]];
        } else {
            // Column ii holds face i = ii − 1; ghost columns take the nearest node's rule.
            let node = ii.saturating_sub(1).min(nn);
            let far_lo = if nt > 1 { a[[2, ii]] } else { a[[1, ii]] };
            let far_hi = if nt > 1 { a[[nt - 1, ii]] } else { a[[nt, ii]] };
            a[[0, ii]] = tangential_ghost(f.tang_lo, node, a[[1, ii]], far_lo);
            a[[nt + 1, ii]] = tangential_ghost(f.tang_hi, node, a[[nt, ii]], far_hi);
        }
    }
}

/// The ghost value of a tangential component half a cell beyond the side.
///
/// Where the velocity is prescribed, the quadratic through the wall value `g` and the two
/// nearest interior values (`8g/3 − 2a₁ + a₂/3`): third-order accurate, so the 3-point
/// Laplacian is exact for a parabolic profile and plane Poiseuille flow is reproduced to
/// round-off. Elsewhere (outlets) the side's ghost ratio times the interior value: a copy
/// (zero normal derivative) unless backflow stabilisation set a Robin traction there.
#[inline]
fn tangential_ghost(side: &SideBc, node: usize, interior: f64, far: f64) -> f64 {
    if side.tangential_prescribed(node) {
        8.0 / 3.0 * side.tangential_velocity[node] - 2.0 * interior + far / 3.0
    } else {
        side.tangential_ghost_ratio[node] * interior
    }
}

/// Flat index map of a stored component array seen in the component's frame (tangential row
/// `jj`, normal column `ii`), the fast counterpart of the transposed views above.
///
/// `T = false`: the array is stored in the frame (u, or a cell array for u), so the normal
/// axis is the contiguous one; `T = true`: it is stored transposed (v, or a cell array for
/// v), so the frame's columns are memory rows and the tangential axis is contiguous. `width`
/// is the length of a memory row. The unit stride is a constant after monomorphisation.
#[derive(Clone, Copy)]
pub struct Map<const T: bool> {
    pub width: usize,
}

impl<const T: bool> Map<T> {
    /// Flat step of one face along the normal axis.
    #[inline(always)]
    pub fn sn(self) -> usize {
        if T {
            self.width
        } else {
            1
        }
    }

    /// Flat step of one row along the tangential axis.
    #[inline(always)]
    pub fn st(self) -> usize {
        if T {
            1
        } else {
            self.width
        }
    }

    #[inline(always)]
    pub fn at(self, jj: usize, ii: usize) -> usize {
        jj * self.st() + ii * self.sn()
    }
}

/// Visits every free face of a component stored in `out` (flat, memory rows of `width`, in
/// the orientation `T` of [`Map`]) with memory rows in parallel: `kernel(jj, ii, old)` returns
/// the new value and a magnitude whose maximum is returned. With `ZERO` every other stored
/// value (prescribed faces, ghosts) is set to zero, otherwise left alone.
///
/// Only the first and last face of a frame row can be prescribed, so the interior of a row is
/// visited without the `is_free` test; in the transposed orientation those faces are whole
/// memory rows.
pub fn par_free_faces<const T: bool, const ZERO: bool, K>(
    out: &mut [f64],
    width: usize,
    f: &ComponentFrame,
    kernel: K,
) -> f64
where
    K: Fn(usize, usize, f64) -> (f64, f64) + Sync,
{
    use rayon::prelude::*;
    let nn = f.n_normal;
    let nt = f.n_tang;
    let positions = f.face_positions();
    let zero_slice = |s: &mut [f64]| {
        if ZERO {
            s.fill(0.0);
        }
    };
    out.par_chunks_mut(width)
        .enumerate()
        .with_min_len(crate::grid::par_min_rows(width))
        .map(|(r, row)| {
            let mut m = 0.0f64;
            if !T {
                // Memory row = frame row jj = r.
                let jj = r;
                if jj == 0 || jj > nt {
                    zero_slice(row);
                    return 0.0;
                }
                let lo = if f.is_free(0, jj - 1) { 1 } else { 2 };
                let hi = if f.periodic_normal || f.is_free(nn, jj - 1) {
                    positions
                } else {
                    nn
                };
                zero_slice(&mut row[..lo]);
                zero_slice(&mut row[hi + 1..]);
                for (ii, x) in row.iter_mut().enumerate().take(hi + 1).skip(lo) {
                    let (v, mag) = kernel(jj, ii, *x);
                    *x = v;
                    m = m.max(mag);
                }
            } else {
                // Memory row = frame column ii = r (face i = r − 1).
                let ii = r;
                if ii == 0 || ii > positions {
                    zero_slice(row);
                    return 0.0;
                }
                let i = ii - 1;
                zero_slice(&mut row[..1]);
                zero_slice(&mut row[nt + 1..]);
                let edge = !f.periodic_normal && (i == 0 || i == nn);
                for (jj, x) in row.iter_mut().enumerate().take(nt + 1).skip(1) {
                    if edge && !f.is_free(i, jj - 1) {
                        if ZERO {
                            *x = 0.0;
                        }
                        continue;
                    }
                    let (v, mag) = kernel(jj, ii, *x);
                    *x = v;
                    m = m.max(mag);
                }
            }
            m
        })
        .reduce(|| 0.0, f64::max)
}

/// Like [`par_free_faces`], for kernels written over contiguous runs of free faces:
/// `kernel(start, run)` fills `run`, the stored values at flat indices
/// `start..start + run.len()` of one memory row, and returns a magnitude whose maximum is
/// returned; with `ZERO` every other stored value is set to zero, otherwise left alone. A loop
/// over a run has no per-face tests and no closure call per face, so it vectorises; the faces
/// and the arithmetic are those of [`par_free_faces`].
///
/// In the transposed orientation the two edge memory rows (faces 0 and n of a non-periodic
/// normal axis) may mix free and prescribed faces (outlet segments): they are visited one
/// face at a time.
pub fn par_free_runs<const T: bool, const ZERO: bool, K>(
    out: &mut [f64],
    width: usize,
    f: &ComponentFrame,
    kernel: K,
) -> f64
where
    K: Fn(usize, &mut [f64]) -> f64 + Sync,
{
    use rayon::prelude::*;
    out.par_chunks_mut(width)
        .enumerate()
        .with_min_len(crate::grid::par_min_rows(width))
        .map(|(r, row)| {
            let mut m = 0.0f64;
            row_runs::<T>(r, width, f, |range, free| {
                if free {
                    m = m.max(kernel(r * width + range.start, &mut row[range]));
                } else if ZERO {
                    zero_run(&mut row[range]);
                }
            });
            m
        })
        .reduce(|| 0.0, f64::max)
}

/// Zeroes a run of faces that are not free: at most a few at each end of a memory row (whole
/// rows only in the ghost layers), where `fill` was a call to `memset` per run — ≈ 1.6 % of
/// the paper-grid step, for one to three stores.
#[inline(always)]
pub(super) fn zero_run(run: &mut [f64]) {
    match run {
        [] => {}
        [a] => *a = 0.0,
        [a, b] => (*a, *b) = (0.0, 0.0),
        [a, b, c] => (*a, *b, *c) = (0.0, 0.0, 0.0),
        _ => run.fill(0.0),
    }
}

/// Splits memory row `r` (of `width` stored values, orientation `T`) into ranges that are
/// visited in order: `visit(range, true)` for each run of free faces, `visit(range, false)`
/// for the stored positions between them (prescribed faces, ghosts). In the transposed
/// orientation an edge memory row that may mix free and prescribed faces is split face by
/// face.
#[inline(always)]
pub(super) fn row_runs<const T: bool>(
    r: usize,
    width: usize,
    f: &ComponentFrame,
    mut visit: impl FnMut(std::ops::Range<usize>, bool),
) {
    let nn = f.n_normal;
    let nt = f.n_tang;
    let positions = f.face_positions();
    if !T {
        let jj = r;
        if jj == 0 || jj > nt {
            return visit(0..width, false);
        }
        let lo = if f.is_free(0, jj - 1) { 1 } else { 2 };
        let hi = if f.periodic_normal || f.is_free(nn, jj - 1) {
            positions
        } else {
            nn
        };
        visit(0..lo, false);
        visit(hi + 1..width, false);
        return visit(lo..hi + 1, true);
    }
    let ii = r;
    if ii == 0 || ii > positions {
        return visit(0..width, false);
    }
    let i = ii - 1;
    visit(0..1, false);
    visit(nt + 1..width, false);
    if f.periodic_normal || (i != 0 && i != nn) {
        return visit(1..nt + 1, true);
    }
    for jj in 1..=nt {
        visit(jj..jj + 1, f.is_free(i, jj - 1));
    }
}
