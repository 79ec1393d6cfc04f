//! Grid transfers between a fine level and the next coarser one, as tensor products of 1D
//! stencils (x then y) stored as small per-position weight tables built once.
//!
//! - Cell axis: restriction averages the two fine cells; prolongation is linear (3/4, 1/4)
//!   reading the coarse ghost (filled from the homogeneous closure or periodic wrap).
//! - Node axis: full weighting (1/4, 1/2, 1/4); at a boundary node the missing neighbour is
//!   dropped, not mirrored (see `restrict_table`); prolongation injects at coarse nodes and averages at midpoints.

use super::level::Level;
use super::spec::AxisKind;
use ndarray::{ArrayView2, ArrayViewMut1, ArrayViewMut2, Axis};
use rayon::prelude::*;

/// For each coarse position: up to four (fine array index, weight) pairs (an uneven node axis
/// needs four; the even tables use three and leave the fourth at weight 0).
pub(crate) type RestrictTable = Vec<[(usize, f64); 4]>;
/// For each fine position: two (coarse array index, weight) pairs (ghosts allowed).
type ProlongTable = Vec<[(usize, f64); 2]>;

#[derive(Clone, Debug)]
pub(crate) struct Transfer {
    rx: RestrictTable,
    ry: RestrictTable,
    px: ProlongTable,
    py: ProlongTable,
    /// Both axes are cell axes halved exactly: use the specialised 2×2 average.
    cell_cell: bool,
    /// The x table has a fourth entry (uneven node axis), summed only then so that the even
    /// tables keep their three-term sum bit for bit.
    wide_x: bool,
}

/// How one axis goes from `n` fine to `nc` coarse positions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum AxisMap {
    /// Not coarsened (semi-coarsening of the other axis).
    Same,
    /// Halved exactly: the classic stencils.
    Even,
    /// Coarsened unevenly (an odd cell count, an odd number of node intervals): the coarse
    /// grid is uniform over the same extent with a spacing a little below 2h, and the
    /// transfers use the geometric weights (overlap averages, linear interpolation).
    Uneven,
}

impl AxisMap {
    pub fn of(kind: AxisKind, n: usize, nc: usize) -> AxisMap {
        let (f, c) = match kind {
            AxisKind::Cell => (n, nc),
            AxisKind::Node => (n - 1, nc - 1),
        };
        if c == f {
            AxisMap::Same
        } else if 2 * c == f {
            AxisMap::Even
        } else {
            AxisMap::Uneven
        }
    }
}

/// Coarse position count along an axis of `n` positions, or `None` if it cannot be coarsened
/// (fewer than 4 cells or 4 node intervals). Odd counts round up: `ceil(n/2)` cells,
/// `ceil((n − 1)/2)` intervals.
pub(crate) fn coarse_len(kind: AxisKind, n: usize) -> Option<usize> {
    match kind {
        AxisKind::Cell => (n >= 4).then(|| n.div_ceil(2)),
        AxisKind::Node => (n >= 5).then(|| (n - 1).div_ceil(2) + 1),
    }
}

/// Coarse spacing over fine spacing: exactly 2 when halved (so even hierarchies keep their
/// bits), the ratio of the counts when uneven.
pub(crate) fn spacing_ratio(kind: AxisKind, n: usize, nc: usize) -> f64 {
    match AxisMap::of(kind, n, nc) {
        AxisMap::Same => 1.0,
        AxisMap::Even => 2.0,
        AxisMap::Uneven => match kind {
            AxisKind::Cell => n as f64 / nc as f64,
            AxisKind::Node => (n - 1) as f64 / (nc - 1) as f64,
        },
    }
}

fn identity_restrict(n: usize) -> RestrictTable {
    (0..n)
        .map(|p| [(p + 1, 1.0), (p + 1, 0.0), (p + 1, 0.0), (p + 1, 0.0)])
        .collect()
}

/// Uneven cell axis: coarse cell `I` = overlap-weighted average of the fine cells it covers
/// (the even rule, 1/2 + 1/2, is the same average). Exact rational positions: fine cell `f`
/// spans `[f·nc, (f+1)·nc]` and coarse cell `I` spans `[I·n, (I+1)·n]` in units of `h/nc`.
fn uneven_cell_restrict(n: usize, nc: usize) -> RestrictTable {
    (0..nc)
        .map(|ic| {
            let (a, b) = (ic * n, (ic + 1) * n);
            let mut t = [(1, 0.0); 4];
            let mut k = 0;
            for f in (a / nc)..n.min(b.div_ceil(nc)) {
                let lo = a.max(f * nc);
                let hi = b.min((f + 1) * nc);
                if hi > lo {
                    t[k] = (f + 1, (hi - lo) as f64 / n as f64);
                    k += 1;
                }
            }
            t
        })
        .collect()
}

/// Uneven node axis: the scaled transpose `(h/h_c)·Pᵀ` of the linear interpolation, as the even
/// full weighting is.
fn uneven_node_restrict(n: usize, nc: usize) -> RestrictTable {
    let p = uneven_node_prolong(n, nc);
    let ratio = (nc - 1) as f64 / (n - 1) as f64;
    let mut t: RestrictTable = vec![[(1, 0.0); 4]; nc];
    let mut used = vec![0usize; nc];
    for (f, e) in p.iter().enumerate() {
        for &(c, w) in e {
            if w != 0.0 {
                let ic = c - 1;
                t[ic][used[ic]] = (f + 1, ratio * w);
                used[ic] += 1;
            }
        }
    }
    t
}

/// Linear interpolation at fine node `f·h` from the coarse nodes `I·h_c`, exact rationals.
fn uneven_node_prolong(n: usize, nc: usize) -> ProlongTable {
    let (m, mc) = (n - 1, nc - 1);
    (0..n)
        .map(|f| {
            let num = f * mc;
            let (i0, rem) = ((num / m).min(mc - 1), num - (num / m).min(mc - 1) * m);
            let w1 = rem as f64 / m as f64;
            [(i0 + 1, 1.0 - w1), (i0 + 2, w1)]
        })
        .collect()
}

/// Linear interpolation at fine cell centre `(f + ½)h` from the coarse centres `(I + ½)h_c`,
/// reading a coarse ghost beyond either end (filled from the closure or the periodic wrap).
/// In units of `h_c/(2n)`: `s = (2f + 1)·nc − n`, coarse centre `I` at `2n·I`.
fn uneven_cell_prolong(n: usize, nc: usize) -> ProlongTable {
    (0..n)
        .map(|f| {
            let s = ((2 * f + 1) * nc) as i64 - n as i64;
            let two_n = 2 * n as i64;
            let i0 = s.div_euclid(two_n);
            let w1 = s.rem_euclid(two_n) as f64 / two_n as f64;
            // Coarse position i0 (may be −1: the ghost) is at array index i0 + 1.
            let a = (i0 + 1) as usize;
            [(a, 1.0 - w1), (a + 1, w1)]
        })
        .collect()
}

/// The restriction weights of one axis for any [`AxisMap`].
pub(crate) fn restrict_table(kind: AxisKind, n_fine: usize, n_coarse: usize) -> RestrictTable {
    match AxisMap::of(kind, n_fine, n_coarse) {
        AxisMap::Same => identity_restrict(n_fine),
        AxisMap::Even => even_restrict_table(kind, n_fine, n_coarse),
        AxisMap::Uneven => match kind {
            AxisKind::Cell => uneven_cell_restrict(n_fine, n_coarse),
            AxisKind::Node => uneven_node_restrict(n_fine, n_coarse),
        },
    }
}

fn prolong_table(kind: AxisKind, n_fine: usize, n_coarse: usize) -> ProlongTable {
    match AxisMap::of(kind, n_fine, n_coarse) {
        AxisMap::Same => (0..n_fine).map(|p| [(p + 1, 1.0), (p + 1, 0.0)]).collect(),
        AxisMap::Even => even_prolong_table(kind, n_fine),
        AxisMap::Uneven => match kind {
            AxisKind::Cell => uneven_cell_prolong(n_fine, n_coarse),
            AxisKind::Node => uneven_node_prolong(n_fine, n_coarse),
        },
    }
}

fn even_restrict_table(kind: AxisKind, n_fine: usize, n_coarse: usize) -> RestrictTable {
    (0..n_coarse)
        .map(|ic| match kind {
            AxisKind::Cell => [(2 * ic + 1, 0.5), (2 * ic + 2, 0.5), (1, 0.0), (1, 0.0)],
            AxisKind::Node => {
                // Fine position of the coarse node. At a free boundary node the missing
                // neighbour is dropped (weights 1/2, 1/4: the scaled transpose of the linear
                // prolongation) rather than mirrored: mirroring (1/2, 1/2) makes the coarse
                // correction non-variational, and V(2,2) stalled at 0.58 per cycle with free
                // boundary nodes against 0.17 (V) / 0.08 (F) with this choice. It also keeps
                // the coarse rhs of a singular problem sum-free.
                let f = 2 * ic;
                let mut t = [(f + 1, 0.5), (f + 1, 0.0), (f + 1, 0.0), (f + 1, 0.0)];
                if f > 0 {
                    t[1] = (f, 0.25);
                }
                if f + 1 < n_fine {
                    t[2] = (f + 2, 0.25);
                }
                t
            }
        })
        .collect()
}

fn even_prolong_table(kind: AxisKind, n_fine: usize) -> ProlongTable {
    (0..n_fine)
        .map(|i| {
            let ic = i / 2;
            match kind {
                // Coarse cell ic covers fine 2ic, 2ic+1; the nearer coarse neighbour gets 1/4.
                // Array index of coarse position p is p + 1, so ic - 1 → ic (may be a ghost).
                AxisKind::Cell => {
                    if i % 2 == 0 {
                        [(ic + 1, 0.75), (ic, 0.25)]
                    } else {
                        [(ic + 1, 0.75), (ic + 2, 0.25)]
                    }
                }
                AxisKind::Node => {
                    if i % 2 == 0 {
                        [(ic + 1, 1.0), (ic + 1, 0.0)]
                    } else {
                        [(ic + 1, 0.5), (ic + 2, 0.5)]
                    }
                }
            }
        })
        .collect()
}

impl Transfer {
    pub fn new(fine: &Level, coarse: &Level) -> Transfer {
        let even = |k, n, nc| AxisMap::of(k, n, nc) == AxisMap::Even;
        Transfer {
            rx: restrict_table(fine.axis_x, fine.nx, coarse.nx),
            ry: restrict_table(fine.axis_y, fine.ny, coarse.ny),
            px: prolong_table(fine.axis_x, fine.nx, coarse.nx),
            py: prolong_table(fine.axis_y, fine.ny, coarse.ny),
            cell_cell: fine.axis_x == AxisKind::Cell
                && fine.axis_y == AxisKind::Cell
                && even(AxisKind::Cell, fine.nx, coarse.nx)
                && even(AxisKind::Cell, fine.ny, coarse.ny),
            wide_x: fine.axis_x == AxisKind::Node
                && AxisMap::of(AxisKind::Node, fine.nx, coarse.nx) == AxisMap::Uneven,
        }
    }

    /// `coarse = R fine` on every coarse position (fixed coarse positions set to 0).
    pub fn restrict(
        &self,
        coarse_lv: &Level,
        fine: ArrayView2<f64>,
        mut coarse: ArrayViewMut2<f64>,
    ) {
        let ncx = self.rx.len();
        let ncy = self.ry.len();
        let kernel = |(r, mut out): (usize, ArrayViewMut1<f64>)| {
            if r == 0 || r > ncy {
                return;
            }
            let o = &mut out.as_slice_mut().expect("contiguous rows")[1..=ncx];
            if self.cell_cell {
                // 2×2 average, the pressure case: contiguous pairs, no table lookups.
                let f0 = fine.row(2 * r - 1);
                let f1 = fine.row(2 * r);
                let f0 = &f0.as_slice().expect("contiguous rows")[1..=2 * ncx];
                let f1 = &f1.as_slice().expect("contiguous rows")[1..=2 * ncx];
                for ((o, a), b) in o.iter_mut().zip(f0.chunks_exact(2)).zip(f1.chunks_exact(2)) {
                    *o = 0.25 * ((a[0] + a[1]) + (b[0] + b[1]));
                }
                return;
            }
            o.fill(0.0);
            for &(fr, wy) in &self.ry[r - 1] {
                if wy == 0.0 {
                    continue;
                }
                let f = fine.row(fr);
                let f = f.as_slice().expect("contiguous rows");
                if self.wide_x {
                    for (o, t) in o.iter_mut().zip(&self.rx) {
                        *o += wy
                            * (t[0].1 * f[t[0].0]
                                + t[1].1 * f[t[1].0]
                                + t[2].1 * f[t[2].0]
                                + t[3].1 * f[t[3].0]);
                    }
                } else {
                    for (o, t) in o.iter_mut().zip(&self.rx) {
                        *o += wy * (t[0].1 * f[t[0].0] + t[1].1 * f[t[1].0] + t[2].1 * f[t[2].0]);
                    }
                }
            }
        };
        if coarse_lv.parallel() {
            coarse
                .axis_iter_mut(Axis(0))
                .into_par_iter()
                .enumerate()
                .with_min_len(4)
                .for_each(kernel);
        } else {
            coarse.axis_iter_mut(Axis(0)).enumerate().for_each(kernel);
        }
        coarse_lv.zero_fixed(coarse.view_mut());
    }

    /// `fine += P coarse`; the coarse ghosts must already hold the closure values.
    /// Fixed fine positions are reset to 0 afterwards.
    pub fn prolong_add(
        &self,
        fine_lv: &Level,
        coarse: ArrayView2<f64>,
        mut fine: ArrayViewMut2<f64>,
    ) {
        let nfx = self.px.len();
        let nfy = self.py.len();
        let kernel = |(r, mut out): (usize, ArrayViewMut1<f64>)| {
            if r == 0 || r > nfy {
                return;
            }
            let o = &mut out.as_slice_mut().expect("contiguous rows")[1..=nfx];
            let [(r0, w0), (r1, w1)] = self.py[r - 1];
            let c0 = coarse.row(r0);
            let c1 = coarse.row(r1);
            let c0 = c0.as_slice().expect("contiguous rows");
            let c1 = c1.as_slice().expect("contiguous rows");
            if self.cell_cell {
                // Fine pair (2I, 2I+1) reads coarse columns I-1, I, I+1 (array I, I+1, I+2).
                let ncx = nfx / 2;
                for (ic, o) in o.chunks_exact_mut(2).enumerate().take(ncx) {
                    let a = w0 * c0[ic] + w1 * c1[ic];
                    let b = w0 * c0[ic + 1] + w1 * c1[ic + 1];
                    let c = w0 * c0[ic + 2] + w1 * c1[ic + 2];
                    o[0] += 0.75 * b + 0.25 * a;
                    o[1] += 0.75 * b + 0.25 * c;
                }
                return;
            }
            for (o, t) in o.iter_mut().zip(&self.px) {
                let [(a, wa), (b, wb)] = *t;
                *o += w0 * (wa * c0[a] + wb * c0[b]) + w1 * (wa * c1[a] + wb * c1[b]);
            }
        };
        if fine_lv.parallel() {
            fine.axis_iter_mut(Axis(0))
                .into_par_iter()
                .enumerate()
                .with_min_len(4)
                .for_each(kernel);
        } else {
            fine.axis_iter_mut(Axis(0)).enumerate().for_each(kernel);
        }
        fine_lv.zero_fixed(fine.view_mut());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::multigrid::spec::{Closure, ProblemSpec};
    use ndarray::Array2;

    fn spec(ax: AxisKind, ay: AxisKind, nx: usize, ny: usize) -> ProblemSpec {
        ProblemSpec {
            nx,
            ny,
            hx: 1.0,
            hy: 1.0,
            axis_x: ax,
            axis_y: ay,
            periodic_x: false,
            periodic_y: false,
            shift: 1.0,
            scale: 1.0,
            west: vec![Closure::Neumann; ny],
            east: vec![Closure::Neumann; ny],
            south: vec![Closure::Neumann; nx],
            north: vec![Closure::Neumann; nx],
        }
    }

    #[test]
    fn restriction_of_constant_is_constant() {
        for (ax, ay, nx, ny) in [
            (AxisKind::Cell, AxisKind::Cell, 8, 12),
            (AxisKind::Node, AxisKind::Cell, 9, 8),
            (AxisKind::Node, AxisKind::Node, 9, 17),
        ] {
            let f = Level::from_spec(&spec(ax, ay, nx, ny));
            let c = f.coarsen(1).expect("coarsens");
            let t = Transfer::new(&f, &c);
            let fine = Array2::from_elem((ny + 2, nx + 2), 3.5);
            let mut coarse = Array2::zeros((c.ny + 2, c.nx + 2));
            t.restrict(&c, fine.view(), coarse.view_mut());
            // Full weighting keeps a constant, except that a boundary node of a node axis
            // gets only 3/4 of it (transpose of the prolongation, see `restrict_table`).
            let w = |kind: AxisKind, p: usize, n: usize| {
                if kind == AxisKind::Node && (p == 0 || p + 1 == n) {
                    0.75
                } else {
                    1.0
                }
            };
            for j in 1..=c.ny {
                for i in 1..=c.nx {
                    let want = 3.5 * w(ax, i - 1, c.nx) * w(ay, j - 1, c.ny);
                    assert!(
                        (coarse[[j, i]] - want).abs() < 1e-14,
                        "{ax:?} {ay:?} {i} {j}"
                    );
                }
            }
        }
    }

    #[test]
    fn prolongation_of_linear_function_is_exact_in_interior() {
        for (ax, ay, nx, ny) in [
            (AxisKind::Cell, AxisKind::Cell, 8, 16),
            (AxisKind::Node, AxisKind::Cell, 9, 8),
        ] {
            let f = Level::from_spec(&spec(ax, ay, nx, ny));
            let c = f.coarsen(1).expect("coarsens");
            let t = Transfer::new(&f, &c);
            // Position coordinate along an axis at spacing h: cell centre or node.
            let coord = |kind: AxisKind, p: usize, h: f64| match kind {
                AxisKind::Cell => (p as f64 + 0.5) * h,
                AxisKind::Node => p as f64 * h,
            };
            let lin = |x: f64, y: f64| 2.0 + 3.0 * x - 1.5 * y;
            let mut coarse = Array2::zeros((c.ny + 2, c.nx + 2));
            for j in 0..c.ny {
                for i in 0..c.nx {
                    coarse[[j + 1, i + 1]] = lin(coord(ax, i, 2.0), coord(ay, j, 2.0));
                }
            }
            c.fill_ghosts(coarse.view_mut());
            let mut fine = Array2::zeros((ny + 2, nx + 2));
            t.prolong_add(&f, coarse.view(), fine.view_mut());
            for j in 1..ny - 1 {
                for i in 1..nx - 1 {
                    let want = lin(coord(ax, i, 1.0), coord(ay, j, 1.0));
                    assert!(
                        (fine[[j + 1, i + 1]] - want).abs() < 1e-12,
                        "{ax:?} {ay:?} ({i},{j}): {} vs {want}",
                        fine[[j + 1, i + 1]]
                    );
                }
            }
        }
    }
}
