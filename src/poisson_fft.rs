//! Periodic FFT Poisson solver, the baseline the multigrid pressure solve is held against.
//!
//! Solves the same discrete problem as the multigrid driver, `−∇²_h x = rhs` with the 5-point
//! operator on a fully periodic cell grid, exactly: in Fourier space the operator is diagonal
//! with eigenvalues `(2 − 2cos(2πk/n))/h²` per axis. The zero mode is dropped (the rhs mean is
//! removed implicitly) and the solution has zero mean. Real-to-complex FFTs along x
//! (realfft), complex FFTs along y (rustfft) on a transposed copy so each transform is
//! contiguous, the transposes done inside the passes that consume them; plans and all
//! scratch are made in [`FftPoisson::new`].

use ndarray::parallel::prelude::*;
use ndarray::{ArrayView2, ArrayViewMut2};
use num_complex::Complex;
use rayon::prelude::*;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use rustfft::{Fft, FftPlanner};
use std::f64::consts::PI;
use std::sync::Arc;

type C = Complex<f64>;

/// Work is split into this many chunks, each with its own scratch, for rayon.
const CHUNKS: usize = 16;

pub struct FftPoisson {
    nx: usize,
    ny: usize,
    nxc: usize,
    r2c: Arc<dyn RealToComplex<f64>>,
    c2r: Arc<dyn ComplexToReal<f64>>,
    fwd_y: Arc<dyn Fft<f64>>,
    inv_y: Arc<dyn Fft<f64>>,
    /// Rows of real data, `ny × nx`.
    real: Vec<f64>,
    /// Half spectra of the rows, `ny × nxc`.
    spec: Vec<C>,
    /// The same transposed, `nxc × ny`, for the transforms along y.
    spec_t: Vec<C>,
    /// `1 / (λ nx ny)` in the layout of `spec_t` (0 for the zero mode).
    inv_eig: Vec<f64>,
    scratch: Vec<Vec<C>>,
}

fn chunk_len(n: usize) -> usize {
    n.div_ceil(CHUNKS).max(1)
}

impl FftPoisson {
    pub fn new(nx: usize, ny: usize, hx: f64, hy: f64) -> Self {
        let mut rp = RealFftPlanner::<f64>::new();
        let mut cp = FftPlanner::<f64>::new();
        let r2c = rp.plan_fft_forward(nx);
        let c2r = rp.plan_fft_inverse(nx);
        let fwd_y = cp.plan_fft_forward(ny);
        let inv_y = cp.plan_fft_inverse(ny);
        let nxc = nx / 2 + 1;
        let lam = |k: usize, n: usize, h: f64| {
            (2.0 - 2.0 * (2.0 * PI * k as f64 / n as f64).cos()) / (h * h)
        };
        let norm = 1.0 / (nx * ny) as f64;
        let mut inv_eig = vec![0.0; nxc * ny];
        for k in 0..nxc {
            for l in 0..ny {
                let e = lam(k, nx, hx) + lam(l, ny, hy);
                inv_eig[k * ny + l] = if k == 0 && l == 0 { 0.0 } else { norm / e };
            }
        }
        let slen = [
            r2c.get_scratch_len(),
            c2r.get_scratch_len(),
            fwd_y.get_inplace_scratch_len(),
            inv_y.get_inplace_scratch_len(),
        ]
        .into_iter()
        .max()
        .unwrap_or(0);
        FftPoisson {
            nx,
            ny,
            nxc,
            r2c,
            c2r,
            fwd_y,
            inv_y,
            real: vec![0.0; nx * ny],
            spec: vec![C::default(); nxc * ny],
            spec_t: vec![C::default(); nxc * ny],
            inv_eig,
            scratch: vec![vec![C::default(); slen]; CHUNKS],
        }
    }

    /// `x = (−∇²_h)⁻¹ rhs` with zero mean; arrays of shape `(ny + 2, nx + 2)`, ghosts of `rhs`
    /// ignored, ghosts of `x` filled periodically.
    pub fn solve(&mut self, rhs: ArrayView2<f64>, x: ArrayViewMut2<f64>) {
        let nx = self.nx;
        assert_eq!(rhs.shape(), &[self.ny + 2, nx + 2]);
        self.solve_rows(
            |j, out| {
                let src = rhs.row(j + 1);
                for (r, v) in out.iter_mut().zip(src.iter().skip(1)) {
                    *r = *v;
                }
            },
            x,
        );
    }

    /// [`Self::solve`] with the right-hand side made row by row: `fill_row(j, out)` writes
    /// the `nx` interior values of cell row `j` (0-based, without ghosts) into `out`. A
    /// right-hand side computed from other fields (the projection's divergence) is then
    /// consumed while in cache, never stored as an array of its own.
    pub fn solve_rows<F>(&mut self, fill_row: F, mut x: ArrayViewMut2<f64>)
    where
        F: Fn(usize, &mut [f64]) + Sync,
    {
        let (nx, ny, nxc) = (self.nx, self.ny, self.nxc);
        assert_eq!(x.shape(), &[ny + 2, nx + 2]);
        // Along x: one real transform per row, each row made just before (while it is in
        // cache), chunks of rows in parallel.
        let (r2c, c2r) = (&self.r2c, &self.c2r);
        let rc = chunk_len(ny);
        self.real
            .par_chunks_mut(nx * rc)
            .zip(self.spec.par_chunks_mut(nxc * rc))
            .zip(self.scratch.par_iter_mut())
            .enumerate()
            .for_each(|(k, ((re, sp), scr))| {
                let rows = re.chunks_exact_mut(nx).zip(sp.chunks_exact_mut(nxc));
                for (l, (a, b)) in rows.enumerate() {
                    fill_row(k * rc + l, a);
                    r2c.process_with_scratch(a, b, scr)
                        .expect("buffer lengths fixed at construction");
                }
            });
        // Along y, divide by the eigenvalues, and back: each chunk of columns of the half
        // spectra is gathered into its contiguous columns of `spec_t` (the transpose, done
        // where the data is consumed: the chunk stays in cache through both transforms).
        let (fwd, inv, ie) = (&self.fwd_y, &self.inv_y, &self.inv_eig);
        let spec = &self.spec;
        let kc = chunk_len(nxc);
        self.spec_t
            .par_chunks_mut(ny * kc)
            .zip(ie.par_chunks(ny * kc))
            .zip(self.scratch.par_iter_mut())
            .enumerate()
            .for_each(|(c, ((s, e), scr))| {
                let (k0, cols) = (c * kc, s.len() / ny);
                for (j, row) in spec.chunks_exact(nxc).enumerate() {
                    for (dk, v) in row[k0..k0 + cols].iter().enumerate() {
                        s[dk * ny + j] = *v;
                    }
                }
                fwd.process_with_scratch(s, scr);
                for (v, w) in s.iter_mut().zip(e) {
                    *v *= *w;
                }
                inv.process_with_scratch(s, scr);
            });
        // Back along x: each row's half spectrum gathered from the columns of `spec_t`, and
        // the row written out with its periodic ghosts while in cache.
        let spec_t = &self.spec_t;
        let mut interior = x.slice_mut(ndarray::s![1..=ny, ..]);
        let x_rows = interior
            .axis_chunks_iter_mut(ndarray::Axis(0), rc)
            .into_par_iter();
        self.real
            .par_chunks_mut(nx * rc)
            .zip(self.spec.par_chunks_mut(nxc * rc))
            .zip(self.scratch.par_iter_mut())
            .zip(x_rows)
            .enumerate()
            .for_each(|(c, (((re, sp), scr), mut xs))| {
                // The chunk's half spectra gathered column by column: each column's values for
                // the chunk's rows are contiguous in `spec_t`. Gathered row by row, each row
                // read `nxc` values 16·ny bytes apart, one page each (3–7 % of the paper-grid
                // step in the profile; the yardstick solve became 17 % faster).
                let j0 = c * rc;
                for k in 0..nxc {
                    let column = &spec_t[k * ny + j0..k * ny + j0 + sp.len() / nxc];
                    for (l, v) in column.iter().enumerate() {
                        sp[l * nxc + k] = *v;
                    }
                }
                let rows = re.chunks_exact_mut(nx).zip(sp.chunks_exact_mut(nxc));
                for ((a, b), mut dst) in rows.zip(xs.rows_mut()) {
                    // The spectrum is Hermitian up to round-off; c2r wants these exactly real.
                    b[0].im = 0.0;
                    if nx % 2 == 0 {
                        b[nxc - 1].im = 0.0;
                    }
                    c2r.process_with_scratch(b, a, scr)
                        .expect("buffer lengths fixed at construction");
                    for (v, r) in dst.iter_mut().skip(1).zip(a.iter()) {
                        *v = *r;
                    }
                    dst[0] = a[nx - 1];
                    dst[nx + 1] = a[0];
                }
            });
        for c in 0..nx + 2 {
            x[[0, c]] = x[[ny, c]];
            x[[ny + 1, c]] = x[[1, c]];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::FftPoisson;
    use ndarray::Array2;

    /// `−∇²_h x` at the interior cells, from `x`'s periodic ghosts.
    fn minus_laplacian(x: &Array2<f64>, hx: f64, hy: f64) -> Array2<f64> {
        let (ny, nx) = (x.nrows() - 2, x.ncols() - 2);
        Array2::from_shape_fn((ny, nx), |(j, i)| {
            let (jj, ii) = (j + 1, i + 1);
            let c = x[[jj, ii]];
            -((x[[jj, ii - 1]] - 2.0 * c + x[[jj, ii + 1]]) / (hx * hx)
                + (x[[jj - 1, ii]] - 2.0 * c + x[[jj + 1, ii]]) / (hy * hy))
        })
    }

    /// The solve inverts the 5-point operator exactly (to round-off) on grids whose sizes
    /// exercise the transforms' chunking: odd and even `nx` (with and without a Nyquist
    /// column), row and column counts that the chunks do not divide, and a right-hand side
    /// made row by row gives the same solution bit for bit.
    #[test]
    fn inverts_the_five_point_laplacian_on_uneven_grids() {
        for (nx, ny) in [(7, 33), (30, 17), (64, 48), (5, 3)] {
            let (hx, hy) = (1.0 / nx as f64, 0.7 / ny as f64);
            let mut rhs = Array2::<f64>::zeros((ny + 2, nx + 2));
            for j in 1..=ny {
                for i in 1..=nx {
                    let (x, y) = (i as f64 * 0.37, j as f64 * 0.53);
                    rhs[[j, i]] = (x * 1.3 + y).sin() + 0.5 * (3.0 * y - x).cos();
                }
            }
            let mean = rhs.sum() / (nx * ny) as f64;
            let mut fft = FftPoisson::new(nx, ny, hx, hy);
            let mut x = Array2::<f64>::zeros((ny + 2, nx + 2));
            fft.solve(rhs.view(), x.view_mut());
            let lap = minus_laplacian(&x, hx, hy);
            let scale = rhs.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for j in 0..ny {
                for i in 0..nx {
                    let err = (lap[[j, i]] - (rhs[[j + 1, i + 1]] - mean)).abs();
                    assert!(err < 1e-10 * scale, "{nx}×{ny} at ({i}, {j}): {err:e}");
                }
            }
            let interior_mean = x.slice(ndarray::s![1..=ny, 1..=nx]).sum() / (nx * ny) as f64;
            assert!(interior_mean.abs() < 1e-12 * x.iter().fold(0.0f64, |m, v| m.max(v.abs())));
            let mut by_rows = Array2::<f64>::zeros((ny + 2, nx + 2));
            fft.solve_rows(
                |j, out| {
                    for (i, o) in out.iter_mut().enumerate() {
                        *o = rhs[[j + 1, i + 1]];
                    }
                },
                by_rows.view_mut(),
            );
            assert_eq!(by_rows, x, "{nx}×{ny}: solve_rows differs from solve");
        }
    }
}
