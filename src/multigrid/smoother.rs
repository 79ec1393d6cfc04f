//! Red-black Gauss–Seidel, parallel over rows without `unsafe`.
//!
//! A red position's four neighbours are black, so all red positions can be updated at once,
//! then all black ones. Rows are split into contiguous chunks owned by one task each; the
//! rows just outside a chunk are copied into a small halo first (only their other-colour
//! values are read, and this colour pass does not change them). Every update sees exactly the
//! values of a sequential red-black sweep, so the result does not depend on the threads.

use super::level::Level;
use ndarray::{s, Array2, ArrayView1, ArrayView2, ArrayViewMut1, ArrayViewMut2, Axis};
use rayon::prelude::*;

/// Update positions `first, first + 2, …` (array columns) `< end` of one row.
///
/// A plain stride-2 loop. An earlier version evaluated every position of a block into a
/// stack buffer (contiguous, so it vectorised) and stored only this colour's; on this
/// SSE2-only build target the two-wide SIMD did twice the arithmetic for the same number of
/// instructions plus the copy-out, and measured 5–10 % slower over the pressure solve
/// (docs/benchmarks.md, 2026-12-19). Same expression per position: identical results.
#[inline]
#[allow(clippy::too_many_arguments)]
fn gs_row(
    x: &mut [f64],
    dn: &[f64],
    up: &[f64],
    b: &[f64],
    first: usize,
    end: usize,
    cx: f64,
    cy: f64,
    inv_d: f64,
) {
    // The update reads only the other colour, which this pass leaves unchanged.
    let mut k = first;
    while k < end {
        x[k] = (b[k] + cx * (x[k - 1] + x[k + 1]) + cy * (dn[k] + up[k])) * inv_d;
        k += 2;
    }
}

/// Row chunks per parallel colour sweep (a few per core, for load balance).
pub(crate) const CHUNKS: usize = 8;

/// Halo buffer for [`smooth`]: two rows per chunk.
pub(crate) fn halo_buffer(lv: &Level) -> Array2<f64> {
    Array2::zeros((2 * CHUNKS, lv.nx + 2))
}

/// One colour of the interior rows `r_lo..r_hi` (array rows, `x` covering array rows
/// `base..`), reading the row below the chunk from `below` and the one above from `above`.
#[allow(clippy::too_many_arguments)]
fn sweep_rows(
    lv: &Level,
    mut x: ArrayViewMut2<f64>,
    base: usize,
    below: ArrayView1<f64>,
    above: ArrayView1<f64>,
    rhs: ArrayView2<f64>,
    colour: usize,
) {
    let (nx, ny) = (lv.nx, lv.ny);
    let rows = x.nrows();
    // Interior array rows are 2..=ny-1 (positions 1..=ny-2).
    fn sl(v: ArrayViewMut1<'_, f64>) -> &mut [f64] {
        v.into_slice().expect("contiguous rows")
    }
    let below_s = below.to_slice().expect("contiguous rows");
    let above_s = above.to_slice().expect("contiguous rows");
    let r_lo = base.max(2);
    let r_hi = (base + rows).min(ny);
    let w = nx + 2;
    let (cx, cy, inv_d) = (lv.cx, lv.cy, lv.inv_d0);
    // First interior position i ≥ 1 with (i + j) % 2 == colour, as an array column.
    let first_col = |r: usize| if r % 2 == colour { 2 } else { 3 };
    if let Some(all) = x.as_slice_mut() {
        // Standard layout: split one slice instead of slicing views per row (measured
        // ~20% of the sweep time in ndarray's slice machinery).
        for r in r_lo..r_hi {
            let l = r - base;
            let (before, rest) = all.split_at_mut(l * w);
            let (row, after) = rest.split_at_mut(w);
            let dn = if l == 0 {
                below_s
            } else {
                &before[(l - 1) * w..]
            };
            let up = if l + 1 == rows { above_s } else { &after[..w] };
            let b = rhs.row(r);
            let b = b.as_slice().expect("contiguous rows");
            // Vertical neighbours hold the other colour, which this pass does not change.
            gs_row(row, &dn[..w], up, b, first_col(r), nx, cx, cy, inv_d);
        }
        return;
    }
    for r in r_lo..r_hi {
        let l = r - base;
        let b = rhs.row(r);
        let b = b.as_slice().expect("contiguous rows");
        let (dn, row, up): (&[f64], &mut [f64], &[f64]) = match (l == 0, l + 1 == rows) {
            (false, false) => {
                let (d, m, u) = x.multi_slice_mut((s![l - 1, ..], s![l, ..], s![l + 1, ..]));
                (sl(d), sl(m), sl(u))
            }
            (true, false) => {
                let (m, u) = x.multi_slice_mut((s![l, ..], s![l + 1, ..]));
                (below_s, sl(m), sl(u))
            }
            (false, true) => {
                let (d, m) = x.multi_slice_mut((s![l - 1, ..], s![l, ..]));
                (sl(d), sl(m), above_s)
            }
            (true, true) => (below_s, sl(x.row_mut(l)), above_s),
        };
        gs_row(row, dn, up, b, first_col(r), nx, cx, cy, inv_d);
    }
}

/// One colour of the interior (non-boundary) positions.
///
/// Parallel version: the rows are cut into contiguous chunks, one task each. A chunk's
/// first and last rows need the rows just outside it, whose other-colour values are not
/// changed by this pass; they are copied into `halo` first, so every task owns its rows
/// outright (one parallel region per colour, no `unsafe`).
fn sweep_interior(
    lv: &Level,
    mut x: ArrayViewMut2<f64>,
    rhs: ArrayView2<f64>,
    colour: usize,
    halo: &mut Array2<f64>,
) {
    let (nx, ny) = (lv.nx, lv.ny);
    if nx < 3 || ny < 3 {
        return;
    }
    let nrows = ny + 2;
    if !lv.parallel() {
        // One chunk holding every row: the rows outside it are never needed, so the halo
        // rows passed are placeholders.
        sweep_rows(lv, x, 0, halo.row(0), halo.row(1), rhs, colour);
        return;
    }
    let len = nrows.div_ceil(CHUNKS);
    for k in 0..nrows.div_ceil(len) {
        let start = k * len;
        let end = (start + len).min(nrows);
        if start > 0 {
            halo.row_mut(2 * k).assign(&x.row(start - 1));
        }
        if end < nrows {
            halo.row_mut(2 * k + 1).assign(&x.row(end));
        }
    }
    let halo = halo.view();
    x.axis_chunks_iter_mut(Axis(0), len)
        .into_par_iter()
        .enumerate()
        .for_each(|(k, chunk)| {
            sweep_rows(
                lv,
                chunk,
                k * len,
                halo.row(2 * k),
                halo.row(2 * k + 1),
                rhs,
                colour,
            );
        });
}

/// One colour of the boundary positions (general stencil; fixed positions are set to 0).
fn sweep_boundary(lv: &Level, mut x: ArrayViewMut2<f64>, rhs: ArrayView2<f64>, colour: usize) {
    if let (Some(rs), true) = (rhs.as_slice(), x.is_standard_layout()) {
        // Flat indices: no 2D index arithmetic per neighbour (this path was ~7% of a cycle).
        let xs = x.as_slice_mut().expect("standard layout");
        for b in &lv.bnd[colour] {
            let s: f64 = b.nbp.iter().map(|&(q, w)| w * xs[q]).sum();
            xs[b.p] = (rs[b.p] + s) * b.inv_d;
        }
        return;
    }
    for b in &lv.bnd[colour] {
        let s: f64 = b.nb.iter().map(|&(r, c, w)| w * x[[r, c]]).sum();
        x[[b.r, b.c]] = (rhs[[b.r, b.c]] + s) * b.inv_d;
    }
}

/// Update one interior colour of local row `l` of a standard-layout chunk `all` (`rows`
/// rows of width `w`); rows outside the chunk are read from `below` / `above`.
#[allow(clippy::too_many_arguments)]
#[inline]
fn update_row(
    lv: &Level,
    all: &mut [f64],
    l: usize,
    rows: usize,
    below: &[f64],
    above: &[f64],
    b: &[f64],
    first: usize,
) {
    let w = lv.nx + 2;
    let (before, rest) = all.split_at_mut(l * w);
    let (row, after) = rest.split_at_mut(w);
    let dn = if l == 0 {
        below
    } else {
        &before[(l - 1) * w..]
    };
    let up = if l + 1 == rows { above } else { &after[..w] };
    gs_row(row, &dn[..w], up, b, first, lv.nx, lv.cx, lv.cy, lv.inv_d0);
}

/// Both colours of the interior rows of one chunk in a single pass: red of row `r`, then
/// black of row `r − 1` (whose red neighbours are all done by then), so x and rhs stream
/// through memory once per sweep instead of twice. Black on the chunk's first and last rows
/// needs red from the neighbouring chunks and is left to [`fused_sweep`]'s second phase.
/// Returns nothing; the result is exactly that of a sequential red-black sweep.
fn fused_chunk(
    lv: &Level,
    all: &mut [f64],
    base: usize,
    below: &[f64],
    above: &[f64],
    rhs: ArrayView2<f64>,
) {
    let w = lv.nx + 2;
    let rows = all.len() / w;
    let r_lo = base.max(2);
    let r_hi = (base + rows).min(lv.ny);
    let first = |r: usize, colour: usize| if r % 2 == colour { 2 } else { 3 };
    let last = base + rows - 1;
    // Updates the points of `colour` on row `r`.
    let update = |all: &mut [f64], r: usize, colour: usize| {
        let b = rhs.row(r);
        let b = b.as_slice().expect("contiguous rows");
        update_row(lv, all, r - base, rows, below, above, b, first(r, colour));
    };
    for r in r_lo..r_hi {
        update(all, r, 0);
        let rb = r - 1;
        if rb >= r_lo && rb != base {
            update(all, rb, 1);
        }
    }
    if r_hi > r_lo {
        let rb = r_hi - 1;
        if rb != base && rb != last {
            update(all, rb, 1);
        }
    }
}

/// One fused red-black sweep of the interior of a standard-layout array: phase 1 runs
/// [`fused_chunk`] on every chunk in parallel (halo rows copied first; they are read only
/// for their black values, which phase 1 does not change on chunk-edge rows); phase 2 does
/// black on the chunk-edge rows, reading only red values, all final by then.
fn fused_sweep(lv: &Level, all: &mut [f64], rhs: ArrayView2<f64>, halo: &mut Array2<f64>) {
    let (nx, ny) = (lv.nx, lv.ny);
    let w = nx + 2;
    let nrows = ny + 2;
    let chunks = if lv.parallel() { CHUNKS } else { 1 };
    let len = nrows.div_ceil(chunks);
    let nchunks = nrows.div_ceil(len);
    {
        let mut halo_rows = halo.rows_mut().into_iter();
        for k in 0..nchunks {
            let start = k * len;
            let end = (start + len).min(nrows);
            let mut lo = halo_rows.next().expect("halo sized for CHUNKS");
            let mut hi = halo_rows.next().expect("halo sized for CHUNKS");
            if start > 0 {
                lo.as_slice_mut()
                    .expect("contiguous")
                    .copy_from_slice(&all[(start - 1) * w..start * w]);
            }
            if end < nrows {
                hi.as_slice_mut()
                    .expect("contiguous")
                    .copy_from_slice(&all[end * w..(end + 1) * w]);
            }
        }
    }
    let halo_v = halo.view();
    let run = |(k, chunk): (usize, &mut [f64])| {
        let lo = halo_v.row(2 * k);
        let hi = halo_v.row(2 * k + 1);
        fused_chunk(
            lv,
            chunk,
            k * len,
            lo.as_slice().expect("contiguous"),
            hi.as_slice().expect("contiguous"),
            rhs,
        );
    };
    if nchunks > 1 {
        all.par_chunks_mut(len * w).enumerate().for_each(run);
    } else {
        run((0, all));
    }
    // Phase 2: black on the chunk-edge interior rows (few rows: sequential).
    let first_black = |r: usize| if r % 2 == 1 { 2 } else { 3 };
    for k in 0..nchunks {
        let start = k * len;
        let end = (start + len).min(nrows);
        for (n, r) in [start, end - 1].into_iter().enumerate() {
            // A one-row chunk lists its row twice: do it once.
            if (2..ny).contains(&r) && !(n == 1 && r == start) {
                let b = rhs.row(r);
                let b = b.as_slice().expect("contiguous rows");
                update_row(lv, all, r, nrows, &[], &[], b, first_black(r));
            }
        }
    }
}

/// `sweeps` red-black Gauss–Seidel sweeps (red = `(i + j)` even first).
pub(crate) fn smooth(
    lv: &Level,
    mut x: ArrayViewMut2<f64>,
    rhs: ArrayView2<f64>,
    sweeps: usize,
    halo: &mut Array2<f64>,
) {
    let fused = lv.nx >= 3 && lv.ny >= 3 && x.is_standard_layout();
    for _ in 0..sweeps {
        if fused {
            // All red boundary positions first: they read only black values.
            sweep_boundary(lv, x.view_mut(), rhs, 0);
            fused_sweep(lv, x.as_slice_mut().expect("standard layout"), rhs, halo);
            sweep_boundary(lv, x.view_mut(), rhs, 1);
        } else {
            for colour in 0..2 {
                sweep_interior(lv, x.view_mut(), rhs, colour, halo);
                sweep_boundary(lv, x.view_mut(), rhs, colour);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::multigrid::spec::{Closure, ProblemSpec};

    /// The fused parallel sweep must reproduce the plain colour-by-colour sweep exactly.
    #[test]
    fn fused_sweep_matches_colour_sweeps() {
        for (nx, ny, per) in [(128, 130, false), (96, 200, true), (5, 7, false)] {
            let mut spec = ProblemSpec::cell_uniform(
                nx,
                ny,
                0.1,
                0.13,
                0.0,
                1.0,
                [per, per],
                [Closure::Neumann; 4],
            );
            spec.north[nx / 3] = Closure::Dirichlet;
            let lv = Level::from_spec(&spec);
            let mut a = Array2::zeros((ny + 2, nx + 2));
            let mut rhs = Array2::zeros((ny + 2, nx + 2));
            for ((j, i), v) in a.indexed_iter_mut() {
                *v = ((i * 31 + j * 17) % 13) as f64 * 0.1;
                rhs[[j, i]] = ((i * 7 + j * 5) % 11) as f64 - 5.0;
            }
            // Same values in a view that is not in standard layout (wider parent array).
            let mut wide = Array2::zeros((ny + 2, nx + 5));
            wide.slice_mut(s![.., 1..nx + 3]).assign(&a);
            let mut halo = halo_buffer(&lv);
            smooth(&lv, a.view_mut(), rhs.view(), 2, &mut halo);
            let mut v = wide.slice_mut(s![.., 1..nx + 3]);
            assert!(!v.is_standard_layout());
            smooth(&lv, v.view_mut(), rhs.view(), 2, &mut halo);
            for j in 1..=ny {
                for i in 1..=nx {
                    assert_eq!(a[[j, i]], v[[j, i]], "{nx}x{ny} at ({i},{j})");
                }
            }
        }
    }
}
