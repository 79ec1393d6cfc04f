//! The faces one spreading wrote, so that the next step clears those and nothing else.
//!
//! The spread IB force is zero except within a support of the walls: a few faces per row and
//! wall. Zeroing both face arrays every step stored 4 MB at 256×1024 (the largest `memset` of
//! the step) to clear those few; clearing the recorded faces leaves every value the same,
//! because no face outside them was written.

#[cfg(test)]
use super::SpreadStrategy;
use super::{Stencil, TransferGrid};
use ndarray::{s, ArrayViewMut2};

/// Per component and storage row, the inclusive column range one structure's stencils wrote
/// (`lo > hi`: none).
#[derive(Clone, Debug, Default)]
pub struct SpreadFootprint {
    rows: [Vec<(u32, u32)>; 2],
}

const NONE: (u32, u32) = (u32::MAX, 0);

impl SpreadFootprint {
    /// Records the faces the stencils `stencils` (support `w`) write in arrays of `n_rows`
    /// storage rows per component (u, v). Allocation-free once it has seen the grid.
    pub fn record(&mut self, stencils: &[[Stencil; 2]], w: usize, n_rows: [usize; 2]) {
        for (comp, rows) in self.rows.iter_mut().enumerate() {
            rows.clear();
            rows.resize(n_rows[comp], NONE);
            for st in stencils.iter().map(|pair| &pair[comp]) {
                let cols = &st.cols[..w];
                let lo = cols.iter().copied().min().unwrap_or(u32::MAX);
                let hi = cols.iter().copied().max().unwrap_or(0);
                for &r in &st.rows[..w] {
                    let range = &mut rows[r as usize];
                    *range = (range.0.min(lo), range.1.max(hi));
                }
            }
        }
    }

    /// Sets the recorded faces of component `comp` (0: u, 1: v) of `f` to zero.
    fn clear(&self, comp: usize, f: &mut ArrayViewMut2<f64>) {
        let written = self.rows[comp]
            .iter()
            .enumerate()
            .filter(|(_, x)| x.0 <= x.1);
        let width = f.ncols();
        // Flat rows where the layout allows (the solver's arrays): ndarray's `slice_mut` per
        // row took 5 % of the step.
        if let Some(flat) = f.as_slice_mut() {
            for (r, &(lo, hi)) in written {
                flat[r * width + lo as usize..=r * width + hi as usize].fill(0.0);
            }
        } else {
            for (r, &(lo, hi)) in written {
                f.slice_mut(s![r, lo as usize..=hi as usize]).fill(0.0);
            }
        }
    }
}

impl TransferGrid {
    /// Zeroes what spreads with these footprints wrote, the duplicate faces of periodic axes
    /// (copies of the canonical ones, made after spreading) included: the arrays are then
    /// zero everywhere if they held only those spreads.
    pub fn clear_footprints(
        &self,
        footprints: &[SpreadFootprint],
        mut fu: ArrayViewMut2<f64>,
        mut fv: ArrayViewMut2<f64>,
    ) {
        for fp in footprints {
            fp.clear(0, &mut fu);
            fp.clear(1, &mut fv);
        }
        if self.periodic_x {
            fu.column_mut(self.nx + 1).fill(0.0);
        }
        if self.periodic_y {
            fv.row_mut(self.ny + 1).fill(0.0);
        }
    }

    /// Storage rows of the u and v arrays.
    pub fn storage_rows(&self) -> [usize; 2] {
        [
            self.shape(super::Component::U).0,
            self.shape(super::Component::V).0,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use crate::ib::kernels::KernelKind;
    use crate::ib::transfer::TransferScratch;

    /// Two curves spread, their footprints recorded and cleared: both arrays are zero again,
    /// for every kernel and with periodic axes (whose duplicate faces are copies) or walls
    /// (where stencils fold). Fails if a written face is missed, e.g. with the range's upper
    /// end exclusive or the duplicate faces left.
    #[test]
    fn clearing_the_footprints_zeroes_what_the_spreads_wrote() {
        for periodic in [false, true] {
            let grid = Grid::new([0.0, 1.0], [0.0, 2.0], [16, 37], [periodic, periodic]);
            let tg = TransferGrid::new(&grid, [[false, true], [true, false]]);
            for kind in KernelKind::ALL {
                let k = kind.kernel();
                let (mut fu, mut fv) = (grid.u_array(), grid.v_array());
                let mut footprints = vec![SpreadFootprint::default(); 2];
                let mut scratch = TransferScratch::new();
                // A wavy curve reaching both x sides and a horizontal one across y = 0.
                let curves: [Vec<[f64; 2]>; 2] = [
                    (0..300)
                        .map(|i| i as f64 / 300.0)
                        .map(|t| [0.5 + 0.5 * (40.0 * t).sin(), 2.0 * t])
                        .collect(),
                    (0..80).map(|i| [i as f64 / 80.0, 0.01]).collect(),
                ];
                for (pts, fp) in curves.iter().zip(&mut footprints) {
                    let fs: Vec<[f64; 2]> = pts.iter().map(|p| [1.0 + p[1], 1.0 - p[0]]).collect();
                    let ds = vec![0.01; pts.len()];
                    let (u, v) = (fu.view_mut(), fv.view_mut());
                    let serial = SpreadStrategy::Serial;
                    tg.spread_with(k, pts, &fs, &ds, u, v, &mut scratch, serial);
                    fp.record(&scratch.stencils, k.support(), tg.storage_rows());
                }
                assert!(fu.iter().chain(fv.iter()).any(|&x| x != 0.0));
                tg.clear_footprints(&footprints, fu.view_mut(), fv.view_mut());
                let left = fu.iter().chain(fv.iter()).filter(|&&x| x != 0.0).count();
                assert_eq!(left, 0, "{} periodic={periodic}", k.name());
            }
        }
    }
}
