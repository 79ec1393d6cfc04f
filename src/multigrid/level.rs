//! One grid level: geometry, folded closures, the 5-point operator and its residual.
//!
//! Arrays have shape `(ny + 2, nx + 2)` with position `(i, j)` at `[[j + 1, i + 1]]`. The
//! kernels never read ghosts: boundary closures are folded into per-position diagonals
//! (never lagged), periodic neighbours are read from the opposite side directly. Ghosts are
//! written only before prolongation (which interpolates across the boundary) and on exit.

use super::spec::{AxisKind, Closure, ProblemSpec};
use super::tables::{coarse_len, restrict_table, spacing_ratio};
use ndarray::{ArrayView2, ArrayViewMut2, Axis};
use rayon::prelude::*;

/// Rows shorter than this are processed sequentially: rayon's fork/join costs more than the
/// work of a short row.
pub(crate) const PAR_MIN_COLS: usize = 64;
/// Levels with fewer positions than this are processed sequentially.
pub(crate) use crate::grid::PAR_MIN_CELLS;

pub(crate) use crate::grid::max_abs;

/// Rows per leaf of [`fixed_tree_sum`].
const SUM_LEAF_ROWS: usize = 16;

/// `Σ f(r)` over `lo..hi`, halves summed in parallel down to leaves of [`SUM_LEAF_ROWS`]
/// rows. The split points depend only on the range, so the rounding (and the result, bit
/// for bit) does not depend on the number of threads or on work stealing, unlike rayon's
/// adaptive `sum`.
fn fixed_tree_sum(lo: usize, hi: usize, f: &(impl Fn(usize) -> f64 + Sync)) -> f64 {
    if hi - lo <= SUM_LEAF_ROWS {
        return (lo..hi).map(f).sum();
    }
    let mid = lo + (hi - lo) / 2;
    let (a, b) = rayon::join(|| fixed_tree_sum(lo, mid, f), || fixed_tree_sum(mid, hi, f));
    a + b
}

/// A position touching the boundary, handled by the general (slow) path.
#[derive(Clone, Debug)]
pub(crate) struct BPos {
    /// Array indices (row, column).
    pub r: usize,
    pub c: usize,
    /// Diagonal with folded closures; 0 inverse for fixed positions.
    pub d: f64,
    pub inv_d: f64,
    pub active: bool,
    /// Neighbour array indices and coupling weights (weight 0: folded into `d`).
    pub nb: [(usize, usize, f64); 4],
    /// The same as flat indices into a standard-layout `(ny + 2, nx + 2)` array.
    pub p: usize,
    pub nbp: [(usize, f64); 4],
}

#[derive(Clone, Debug)]
pub(crate) struct Level {
    pub nx: usize,
    pub ny: usize,
    pub hx: f64,
    pub hy: f64,
    pub axis_x: AxisKind,
    pub axis_y: AxisKind,
    pub periodic_x: bool,
    pub periodic_y: bool,
    pub shift: f64,
    pub scale: f64,
    pub cx: f64,
    pub cy: f64,
    /// Interior diagonal `shift + 2cx + 2cy` and its inverse.
    pub d0: f64,
    pub inv_d0: f64,
    pub west: Vec<Closure>,
    pub east: Vec<Closure>,
    pub south: Vec<Closure>,
    pub north: Vec<Closure>,
    pub singular: bool,
    /// Boundary positions split by red-black colour `(i + j) % 2`.
    pub bnd: [Vec<BPos>; 2],
    /// Array indices of fixed (node-axis Dirichlet) positions.
    pub fixed: Vec<(usize, usize)>,
}

fn sign(c: Closure) -> f64 {
    match c {
        Closure::Dirichlet => -1.0,
        Closure::Neumann => 1.0,
    }
}

impl Level {
    pub fn from_spec(s: &ProblemSpec) -> Level {
        let fix_len = |v: &Vec<Closure>, n: usize| {
            if v.len() == n {
                v.clone()
            } else {
                // Only reachable on periodic axes, where the closures are unused.
                vec![Closure::Neumann; n]
            }
        };
        let mut lv = Level {
            nx: s.nx,
            ny: s.ny,
            hx: s.hx,
            hy: s.hy,
            axis_x: s.axis_x,
            axis_y: s.axis_y,
            periodic_x: s.periodic_x,
            periodic_y: s.periodic_y,
            shift: s.shift,
            scale: s.scale,
            cx: 0.0,
            cy: 0.0,
            d0: 0.0,
            inv_d0: 0.0,
            west: fix_len(&s.west, s.ny),
            east: fix_len(&s.east, s.ny),
            south: fix_len(&s.south, s.nx),
            north: fix_len(&s.north, s.nx),
            singular: false,
            bnd: [Vec::new(), Vec::new()],
            fixed: Vec::new(),
        };
        lv.finish();
        lv
    }

    /// Derived coefficients and the boundary lists.
    fn finish(&mut self) {
        self.cx = self.scale / (self.hx * self.hx);
        self.cy = self.scale / (self.hy * self.hy);
        self.d0 = self.shift + 2.0 * self.cx + 2.0 * self.cy;
        self.inv_d0 = 1.0 / self.d0;
        let any_dir = |v: &Vec<Closure>| v.contains(&Closure::Dirichlet);
        let dir_x = !self.periodic_x && (any_dir(&self.west) || any_dir(&self.east));
        let dir_y = !self.periodic_y && (any_dir(&self.south) || any_dir(&self.north));
        self.singular = self.shift == 0.0 && !dir_x && !dir_y;
        self.bnd = [Vec::new(), Vec::new()];
        self.fixed.clear();
        for j in 0..self.ny {
            for i in 0..self.nx {
                if !self.is_boundary(i, j) {
                    continue;
                }
                let b = self.make_bpos(i, j);
                if !b.active {
                    self.fixed.push((b.r, b.c));
                }
                self.bnd[(i + j) % 2].push(b);
            }
        }
    }

    pub fn unknowns(&self) -> usize {
        self.nx * self.ny
    }

    /// Whether position `(i, j)` needs the general path (it touches a side).
    pub fn is_boundary(&self, i: usize, j: usize) -> bool {
        i == 0 || j == 0 || i + 1 == self.nx || j + 1 == self.ny
    }

    pub fn is_fixed(&self, i: usize, j: usize) -> bool {
        let fx = !self.periodic_x
            && self.axis_x == AxisKind::Node
            && ((i == 0 && self.west[j] == Closure::Dirichlet)
                || (i + 1 == self.nx && self.east[j] == Closure::Dirichlet));
        let fy = !self.periodic_y
            && self.axis_y == AxisKind::Node
            && ((j == 0 && self.south[i] == Closure::Dirichlet)
                || (j + 1 == self.ny && self.north[i] == Closure::Dirichlet));
        fx || fy
    }

    /// Diagonal and neighbours of any position, closures folded in.
    pub fn stencil(&self, i: usize, j: usize) -> (f64, [(usize, usize, f64); 4]) {
        let (r, c) = (j + 1, i + 1);
        let mut d = self.d0;
        let mut nb = [(r, c, 0.0); 4];
        // West / east.
        for (k, (at_edge, wrap, closure)) in [
            (i == 0, self.nx, self.west[j]),
            (i + 1 == self.nx, 1, self.east[j]),
        ]
        .into_iter()
        .enumerate()
        {
            let step: isize = if k == 0 { -1 } else { 1 };
            if !at_edge {
                nb[k] = (r, (c as isize + step) as usize, self.cx);
            } else if self.periodic_x {
                nb[k] = (r, wrap, self.cx);
            } else {
                // Ghost = s·e_c: fold into the diagonal. On a node axis only Neumann reaches
                // here with effect (a Dirichlet node is fixed and never updated).
                d -= self.cx * sign(closure);
            }
        }
        for (k, (at_edge, wrap, closure)) in [
            (j == 0, self.ny, self.south[i]),
            (j + 1 == self.ny, 1, self.north[i]),
        ]
        .into_iter()
        .enumerate()
        {
            let step: isize = if k == 0 { -1 } else { 1 };
            if !at_edge {
                nb[2 + k] = ((r as isize + step) as usize, c, self.cy);
            } else if self.periodic_y {
                nb[2 + k] = (wrap, c, self.cy);
            } else {
                d -= self.cy * sign(closure);
            }
        }
        (d, nb)
    }

    fn make_bpos(&self, i: usize, j: usize) -> BPos {
        let (d, nb) = self.stencil(i, j);
        let active = !self.is_fixed(i, j);
        let w = self.nx + 2;
        BPos {
            r: j + 1,
            c: i + 1,
            d,
            inv_d: if active { 1.0 / d } else { 0.0 },
            active,
            nb,
            p: (j + 1) * w + i + 1,
            nbp: nb.map(|(r, c, wt)| (r * w + c, wt)),
        }
    }

    /// Closures along a side whose positions run along an axis of `kind`: a coarse position
    /// is Dirichlet if any fine position it covers (nonzero restriction weight) is. For a cell
    /// axis that resolves a mixed pair to Dirichlet, which keeps the coarse problem
    /// non-singular and is what a mixed coarse cell mostly is (an outlet edge next to a wall);
    /// for a node axis a coarse node touching a fixed fine node must itself stay fixed so the
    /// prolonged correction is 0 there.
    fn coarsen_side(kind: AxisKind, v: &[Closure], nc: usize) -> Vec<Closure> {
        restrict_table(kind, v.len(), nc)
            .iter()
            .map(|t| {
                let dirichlet = t
                    .iter()
                    .any(|&(a, w)| w != 0.0 && v[a - 1] == Closure::Dirichlet);
                if dirichlet {
                    Closure::Dirichlet
                } else {
                    Closure::Neumann
                }
            })
            .collect()
    }

    /// The coarse position counts `(ncx, ncy)` after this level, or `None` when coarsening
    /// stops: the level is small enough for the direct solver, or neither axis can be
    /// coarsened. Each axis is halved (rounding odd counts up, see [`coarse_len`]) while it
    /// can; an axis that cannot is kept (semi-coarsening of the other).
    pub fn coarse_shape(
        axis: [AxisKind; 2],
        n: [usize; 2],
        min_unknowns: usize,
    ) -> Option<(usize, usize)> {
        if n[0] * n[1] <= min_unknowns {
            return None;
        }
        let cx = coarse_len(axis[0], n[0]);
        let cy = coarse_len(axis[1], n[1]);
        if cx.is_none() && cy.is_none() {
            return None;
        }
        Some((cx.unwrap_or(n[0]), cy.unwrap_or(n[1])))
    }

    /// The next coarser level (see [`Level::coarse_shape`]).
    pub fn coarsen(&self, min_unknowns: usize) -> Option<Level> {
        let (ncx, ncy) =
            Self::coarse_shape([self.axis_x, self.axis_y], [self.nx, self.ny], min_unknowns)?;
        let mut lv = Level {
            nx: ncx,
            ny: ncy,
            hx: spacing_ratio(self.axis_x, self.nx, ncx) * self.hx,
            hy: spacing_ratio(self.axis_y, self.ny, ncy) * self.hy,
            west: Self::coarsen_side(self.axis_y, &self.west, ncy),
            east: Self::coarsen_side(self.axis_y, &self.east, ncy),
            south: Self::coarsen_side(self.axis_x, &self.south, ncx),
            north: Self::coarsen_side(self.axis_x, &self.north, ncx),
            bnd: [Vec::new(), Vec::new()],
            fixed: Vec::new(),
            ..self.clone()
        };
        lv.finish();
        Some(lv)
    }

    pub fn parallel(&self) -> bool {
        self.nx >= PAR_MIN_COLS && self.unknowns() >= PAR_MIN_CELLS
    }

    /// `res = rhs − A x` on active positions (0 on fixed ones); returns `‖res‖∞` if
    /// `want_norm` (else 0). Rows of all three arrays must be contiguous.
    pub fn residual(
        &self,
        x: ArrayView2<f64>,
        rhs: ArrayView2<f64>,
        mut res: ArrayViewMut2<f64>,
        want_norm: bool,
    ) -> f64 {
        let (nx, ny) = (self.nx, self.ny);
        let (cx, cy, d0) = (self.cx, self.cy, self.d0);
        let row_kernel = |(r, mut out): (usize, ndarray::ArrayViewMut1<f64>)| -> f64 {
            if r < 2 || r + 1 > ny || nx < 3 {
                return 0.0;
            }
            let o = out.as_slice_mut().expect("contiguous rows");
            let xm = x.row(r);
            let xs = xm.as_slice().expect("contiguous rows");
            let dn = x.row(r - 1);
            let up = x.row(r + 1);
            let b = rhs.row(r);
            let (dn, up, b) = (
                &dn.as_slice().expect("contiguous rows")[2..nx],
                &up.as_slice().expect("contiguous rows")[2..nx],
                &b.as_slice().expect("contiguous rows")[2..nx],
            );
            // Equal-length slices and the coefficients as the closure's own copies: with
            // `windows(3)` and the captured references the loop stayed scalar and reloaded
            // the coefficients per position. Same expression, so the same values.
            let (d0, cx, cy) = (d0, cx, cy);
            let n = nx - 2;
            // `o` is the row's interior from here on.
            let (o, xl, xc, xr) = (&mut o[2..nx], &xs[1..nx - 1], &xs[2..nx], &xs[3..nx + 1]);
            let (dn, up, b) = (&dn[..n], &up[..n], &b[..n]);
            for k in 0..n {
                o[k] = b[k] - (d0 * xc[k] - cx * (xl[k] + xr[k]) - cy * (dn[k] + up[k]));
            }
            // Separate pass over the (cached) row: a max folded into the loop above is a
            // serial dependency chain that keeps it from vectorising.
            if want_norm {
                max_abs(o)
            } else {
                0.0
            }
        };
        let mut m = if self.parallel() {
            res.axis_iter_mut(Axis(0))
                .into_par_iter()
                .enumerate()
                .with_min_len(8)
                .map(row_kernel)
                .reduce(|| 0.0, f64::max)
        } else {
            res.axis_iter_mut(Axis(0))
                .enumerate()
                .map(row_kernel)
                .fold(0.0, f64::max)
        };
        m = m.max(self.boundary_residual(x, rhs, res));
        if want_norm {
            m
        } else {
            0.0
        }
    }

    /// `res = rhs − A x` at the boundary positions (0 on fixed ones); returns their max |res|.
    fn boundary_residual(
        &self,
        x: ArrayView2<f64>,
        rhs: ArrayView2<f64>,
        mut res: ArrayViewMut2<f64>,
    ) -> f64 {
        let mut m = 0.0f64;
        let flat = (x.as_slice(), rhs.as_slice());
        if let ((Some(xs), Some(rs)), true) = (flat, res.is_standard_layout()) {
            // Flat indices, as in the smoother's boundary sweep: the 2-D indexing per
            // neighbour was a third of the residual's time at 32×128. Same sums, same order.
            let os = res.as_slice_mut().expect("standard layout");
            for b in self.bnd.iter().flatten() {
                let v = if b.active {
                    let s: f64 = b.nbp.iter().map(|&(q, w)| w * xs[q]).sum();
                    rs[b.p] - (b.d * xs[b.p] - s)
                } else {
                    0.0
                };
                os[b.p] = v;
                m = m.max(v.abs());
            }
        } else {
            for b in self.bnd.iter().flatten() {
                let v = if b.active {
                    let s: f64 = b.nb.iter().map(|&(r, c, w)| w * x[[r, c]]).sum();
                    rhs[[b.r, b.c]] - (b.d * x[[b.r, b.c]] - s)
                } else {
                    0.0
                };
                res[[b.r, b.c]] = v;
                m = m.max(v.abs());
            }
        }
        m
    }

    /// `out = A x` (0 on fixed positions), any layout; not a hot path.
    pub fn apply(&self, x: ArrayView2<f64>, mut out: ArrayViewMut2<f64>) {
        for j in 0..self.ny {
            for i in 0..self.nx {
                let (r, c) = (j + 1, i + 1);
                out[[r, c]] = if self.is_fixed(i, j) {
                    0.0
                } else {
                    let (d, nb) = self.stencil(i, j);
                    let s: f64 = nb.iter().map(|&(r, c, w)| w * x[[r, c]]).sum();
                    d * x[[r, c]] - s
                };
            }
        }
    }

    pub fn zero_fixed(&self, mut x: ArrayViewMut2<f64>) {
        for &(r, c) in &self.fixed {
            x[[r, c]] = 0.0;
        }
    }

    /// Mean over the positions (parallel over rows on big levels).
    pub fn mean(&self, x: ArrayView2<f64>) -> f64 {
        let inner = x.slice(ndarray::s![1..=self.ny, 1..=self.nx]);
        let row_sum = |r: usize| inner.row(r).sum();
        let s: f64 = if self.parallel() {
            fixed_tree_sum(0, self.ny, &row_sum)
        } else {
            (0..self.ny).map(row_sum).sum()
        };
        s / self.unknowns() as f64
    }

    pub fn add_constant(&self, mut x: ArrayViewMut2<f64>, c: f64) {
        let mut inner = x.slice_mut(ndarray::s![1..=self.ny, 1..=self.nx]);
        if self.parallel() {
            inner.par_mapv_inplace(|v| v + c);
        } else {
            inner.mapv_inplace(|v| v + c);
        }
    }

    /// `dst = src − c` on the positions (used for the mean-free copy of a singular rhs).
    pub fn copy_shifted(&self, src: ArrayView2<f64>, mut dst: ArrayViewMut2<f64>, c: f64) {
        let s = src.slice(ndarray::s![1..=self.ny, 1..=self.nx]);
        let d = dst.slice_mut(ndarray::s![1..=self.ny, 1..=self.nx]);
        let z = ndarray::Zip::from(d).and(s);
        if self.parallel() {
            z.par_for_each(|d, &s| *d = s - c);
        } else {
            z.for_each(|d, &s| *d = s - c);
        }
    }

    /// Zero a whole array, ghosts included.
    pub fn zero(&self, mut x: ArrayViewMut2<f64>) {
        if self.parallel() {
            x.par_mapv_inplace(|_| 0.0);
        } else {
            x.fill(0.0);
        }
    }

    /// Fill the ghost layer from the homogeneous closures (ghost = s·adjacent; a fixed node's
    /// ghost is 0) or periodic copies, corners included.
    pub fn fill_ghosts(&self, mut x: ArrayViewMut2<f64>) {
        let (nx, ny) = (self.nx, self.ny);
        let ghost = |kind: AxisKind, cl: Closure, adj: f64| match (kind, cl) {
            (AxisKind::Node, Closure::Dirichlet) => 0.0,
            (_, cl) => sign(cl) * adj,
        };
        for r in 1..=ny {
            if self.periodic_x {
                x[[r, 0]] = x[[r, nx]];
                x[[r, nx + 1]] = x[[r, 1]];
            } else {
                x[[r, 0]] = ghost(self.axis_x, self.west[r - 1], x[[r, 1]]);
                x[[r, nx + 1]] = ghost(self.axis_x, self.east[r - 1], x[[r, nx]]);
            }
        }
        for c in 0..nx + 2 {
            let i = c.clamp(1, nx) - 1;
            if self.periodic_y {
                x[[0, c]] = x[[ny, c]];
                x[[ny + 1, c]] = x[[1, c]];
            } else {
                x[[0, c]] = ghost(self.axis_y, self.south[i], x[[1, c]]);
                x[[ny + 1, c]] = ghost(self.axis_y, self.north[i], x[[ny, c]]);
            }
        }
    }
}

impl Level {
    /// `‖v‖∞` over the active (non-fixed) positions.
    pub fn residual_norm_of(&self, v: ArrayView2<f64>) -> f64 {
        let inner = v.slice(ndarray::s![1..=self.ny, 1..=self.nx]);
        let row_max = |r: ndarray::ArrayView1<f64>| match r.as_slice() {
            Some(sl) => max_abs(sl),
            None => r.iter().fold(0.0f64, |m, &a| m.max(a.abs())),
        };
        let mut m = if self.parallel() {
            inner
                .axis_iter(Axis(0))
                .into_par_iter()
                .with_min_len(8)
                .map(row_max)
                .reduce(|| 0.0, f64::max)
        } else {
            inner.axis_iter(Axis(0)).map(row_max).fold(0.0, f64::max)
        };
        if !self.fixed.is_empty() {
            // Fixed positions carry no equation; recompute without them.
            m = 0.0;
            for j in 0..self.ny {
                for i in 0..self.nx {
                    if !self.is_fixed(i, j) {
                        m = m.max(v[[j + 1, i + 1]].abs());
                    }
                }
            }
        }
        m
    }
}
