//! Spreading `S`: each point's force over its stencil, serially or in coloured strips of rows
//! that threads fill without atomics (the strips of one colour never share a row).

use super::{Component, SpreadStrategy, Stencil, TransferGrid, TransferScratch};
use crate::ib::kernels::Kernel;
use ndarray::ArrayViewMut2;
use rayon::prelude::*;

/// What one spreading call spreads: each point's stencils, force density and arclength weight.
#[derive(Clone, Copy)]
struct Spread<'a> {
    stencils: &'a [[Stencil; 2]],
    forces: &'a [[f64; 2]],
    weights_ds: &'a [f64],
}

impl<'a> Spread<'a> {
    fn new(stencils: &'a [[Stencil; 2]], forces: &'a [[f64; 2]], weights_ds: &'a [f64]) -> Self {
        assert_eq!(stencils.len(), forces.len());
        assert_eq!(stencils.len(), weights_ds.len());
        Spread {
            stencils,
            forces,
            weights_ds,
        }
    }
}

/// Shared write access to a face array for the coloured strips. Soundness rests on the
/// colouring: strips of one colour write disjoint rows (see `spread_coloured`).
struct RawField {
    ptr: *mut f64,
    rows: usize,
    cols: usize,
    rs: isize,
    cs: isize,
}

// SAFETY: the pointer is only dereferenced through `add`, whose callers (the coloured strips)
// guarantee that concurrent calls never touch the same row.
unsafe impl Send for RawField {}
unsafe impl Sync for RawField {}

impl RawField {
    #[inline]
    fn add(&self, j: usize, i: usize, val: f64) {
        assert!(j < self.rows && i < self.cols);
        // SAFETY: in bounds (checked above); no other thread writes row `j` at the same time
        // (strip colouring), and the view outlives this struct.
        unsafe {
            *self.ptr.offset(j as isize * self.rs + i as isize * self.cs) += val;
        }
    }
}

impl RawField {
    /// `f[row a, col b] += (val·wy[a])·wx[b]` over a stencil of support `w`.
    #[inline(always)]
    fn add_stencil(&self, st: &Stencil, val: f64, w: usize) {
        for a in 0..w {
            let row = st.rows[a] as usize;
            let ca = val * st.wy[a];
            for b in 0..w {
                self.add(row, st.cols[b] as usize, ca * st.wx[b]);
            }
        }
    }
}

impl TransferGrid {
    /// `fu, fv += S F`: spread force densities `F_k` (dyn/cm²) with arclength weights `Δs_k`
    /// onto the face arrays (dyn/cm³). Allocates its own scratch; use [`Self::spread_with`] in
    /// a time loop.
    pub fn spread(
        &self,
        kernel: &dyn Kernel,
        points: &[[f64; 2]],
        forces: &[[f64; 2]],
        weights_ds: &[f64],
        fu: ArrayViewMut2<f64>,
        fv: ArrayViewMut2<f64>,
    ) {
        let mut scratch = TransferScratch::new();
        self.spread_with(
            kernel,
            points,
            forces,
            weights_ds,
            fu,
            fv,
            &mut scratch,
            SpreadStrategy::default(),
        );
    }

    /// As [`Self::spread`], reusing `scratch` (allocation-free once it has seen as many points).
    #[allow(clippy::too_many_arguments)]
    pub fn spread_with(
        &self,
        kernel: &dyn Kernel,
        points: &[[f64; 2]],
        forces: &[[f64; 2]],
        weights_ds: &[f64],
        fu: ArrayViewMut2<f64>,
        fv: ArrayViewMut2<f64>,
        scratch: &mut TransferScratch,
        strategy: SpreadStrategy,
    ) {
        // The stencils live in the scratch between calls; taken out while it is lent below.
        let mut stencils = std::mem::take(&mut scratch.stencils);
        self.stencils_into(kernel, points, &mut stencils);
        self.spread_with_stencils(
            kernel, &stencils, forces, weights_ds, fu, fv, scratch, strategy,
        );
        scratch.stencils = stencils;
    }

    /// [`Self::spread_with`] at points whose stencils [`Self::stencils_into`] made.
    #[allow(clippy::too_many_arguments)]
    pub fn spread_with_stencils(
        &self,
        kernel: &dyn Kernel,
        stencils: &[[Stencil; 2]],
        forces: &[[f64; 2]],
        weights_ds: &[f64],
        fu: ArrayViewMut2<f64>,
        fv: ArrayViewMut2<f64>,
        scratch: &mut TransferScratch,
        strategy: SpreadStrategy,
    ) {
        let spread = Spread::new(stencils, forces, weights_ds);
        self.spread_stencils(kernel.support(), spread, fu, fv, scratch, strategy);
    }

    fn spread_stencils(
        &self,
        w: usize,
        spread: Spread,
        mut fu: ArrayViewMut2<f64>,
        mut fv: ArrayViewMut2<f64>,
        scratch: &mut TransferScratch,
        strategy: SpreadStrategy,
    ) {
        assert_eq!(fu.dim(), self.shape(Component::U), "fu array shape");
        assert_eq!(fv.dim(), self.shape(Component::V), "fv array shape");
        self.spread_component(w, Component::U, &spread, &mut fu, scratch, strategy);
        self.spread_component(w, Component::V, &spread, &mut fv, scratch, strategy);
        // Keep the duplicate periodic face equal to its canonical copy.
        if self.periodic_x {
            for j in 1..=self.ny {
                fu[[j, self.nx + 1]] = fu[[j, 1]];
            }
        }
        if self.periodic_y {
            for i in 1..=self.nx {
                fv[[self.ny + 1, i]] = fv[[1, i]];
            }
        }
    }

    fn spread_component(
        &self,
        w: usize,
        c: Component,
        spread: &Spread,
        f: &mut ArrayViewMut2<f64>,
        scratch: &mut TransferScratch,
        strategy: SpreadStrategy,
    ) {
        let Spread {
            stencils,
            forces,
            weights_ds,
        } = *spread;
        let n = stencils.len();
        let comp = match c {
            Component::U => 0,
            Component::V => 1,
        };
        let inv_area = 1.0 / (self.hx * self.hy);
        let (_, ay) = self.axes(c);
        let n_rows = if ay.periodic { ay.n } else { ay.hi - ay.lo + 1 } as usize;
        // Strip width ≥ support − 1 keeps same-colour strips apart (see below); the support
        // itself leaves a margin.
        let width = w.max(1);
        let mut n_strips = n_rows / width;
        if ay.periodic && n_strips % 2 == 1 {
            // The last strip wraps onto strip 0: they must have different colours.
            n_strips -= 1;
        }
        let raw = RawField {
            ptr: f.as_mut_ptr(),
            rows: f.nrows(),
            cols: f.ncols(),
            rs: f.strides()[0],
            cs: f.strides()[1],
        };
        let add_point = |k: usize| {
            let st = &stencils[k][comp];
            let val = forces[k][comp] * weights_ds[k] * inv_area;
            if val == 0.0 {
                return;
            }
            // The 4-point kernels (the scenes' default) with the support a constant, so the
            // loops unroll; same products in the same order.
            if w == 4 {
                raw.add_stencil(st, val, 4);
            } else {
                raw.add_stencil(st, val, w);
            }
        };
        if strategy == SpreadStrategy::Serial || n_strips < 2 {
            for k in 0..n {
                if let Some(ahead) = stencils.get(k + super::PREFETCH_AHEAD) {
                    super::prefetch_stencil(&ahead[comp], raw.ptr, raw.rs, raw.cs, w);
                }
                add_point(k);
            }
            return;
        }
        // Counting sort of the points by strip. A point with key `q` (lowest canonical row it
        // writes) in strip `b = min(q / W, n_strips − 1)` writes rows `[bW, (b+1)W + w − 2]`
        // (the last strip reaches further); strip `b + 2` starts at `(b+2)W > (b+1)W + w − 2`
        // because `W ≥ w − 1`, so strips of one parity never share a row. On a periodic axis
        // only the last strip wraps, onto rows `< w − 1` of strip 0, which has the other colour
        // because `n_strips` is even.
        let strip_of = |k: usize| ((stencils[k][comp].key as usize) / width).min(n_strips - 1);
        scratch.strip_offsets.clear();
        scratch.strip_offsets.resize(n_strips + 1, 0);
        for k in 0..n {
            scratch.strip_offsets[strip_of(k) + 1] += 1;
        }
        for b in 0..n_strips {
            scratch.strip_offsets[b + 1] += scratch.strip_offsets[b];
        }
        scratch.order.resize(n, 0);
        scratch.cursors.clear();
        scratch
            .cursors
            .extend_from_slice(&scratch.strip_offsets[..n_strips]);
        for k in 0..n {
            let b = strip_of(k);
            scratch.order[scratch.cursors[b]] = k as u32;
            scratch.cursors[b] += 1;
        }
        let offsets = &scratch.strip_offsets;
        let order = &scratch.order;
        for colour in 0..2 {
            (colour..n_strips).into_par_iter().step_by(2).for_each(|b| {
                for &k in &order[offsets[b]..offsets[b + 1]] {
                    add_point(k as usize);
                }
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use crate::ib::kernels::KernelKind;

    #[test]
    fn strips_match_serial() {
        // 37 rows: several strips; 13 and 5: an odd strip count trimmed, or too few strips
        // (serial fallback), and a periodic axis shorter than the 6-point support.
        for (periodic, ny) in [(false, 37), (true, 37), (true, 13), (true, 5), (false, 5)] {
            let grid = Grid::new([0.0, 1.0], [0.0, 2.0], [16, ny], [periodic, periodic]);
            let tg = TransferGrid::new(&grid, [[false, true], [true, false]]);
            for kind in KernelKind::ALL {
                let k = kind.kernel();
                let pts: Vec<[f64; 2]> = (0..300)
                    .map(|i| {
                        let t = i as f64 / 300.0;
                        [0.5 + 0.45 * (40.0 * t).sin(), 2.0 * t]
                    })
                    .collect();
                let fs: Vec<[f64; 2]> = pts.iter().map(|p| [p[1], -p[0]]).collect();
                let ds = vec![0.01; pts.len()];
                let mut res = vec![];
                for s in [SpreadStrategy::Serial, SpreadStrategy::ColouredStrips] {
                    let (mut fu, mut fv) = (grid.u_array(), grid.v_array());
                    let mut sc = TransferScratch::new();
                    tg.spread_with(k, &pts, &fs, &ds, fu.view_mut(), fv.view_mut(), &mut sc, s);
                    res.push((fu, fv));
                }
                let d = (&res[0].0 - &res[1].0)
                    .iter()
                    .chain((&res[0].1 - &res[1].1).iter())
                    .fold(0.0f64, |a, b| a.max(b.abs()));
                assert!(d < 1e-10, "{} periodic={periodic}: {d}", k.name());
            }
        }
    }
}
