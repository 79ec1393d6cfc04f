//! The pressure projection on the MAC grid: divergence at cells, the pressure-increment
//! Poisson problem, and the gradient that corrects the face velocities.

use crate::grid::{BoundaryConditions, Grid, SideBc};
use crate::multigrid::{AxisKind, Closure, ProblemSpec};
use ndarray::parallel::prelude::*;
use ndarray::{Array2, ArrayViewMut2, Axis};

/// `out[c] = (u_e − u_w)/hx + (v_n − v_s)/hy` at every cell (ghosts left zero).
pub fn divergence(grid: &Grid, u: &Array2<f64>, v: &Array2<f64>, out: &mut Array2<f64>) {
    divergence_rows(grid, u, v, out, 1.0);
}

/// `out[c] = scale · (∇·u)[c]` (ghosts zero): the Poisson right-hand side in one pass.
pub fn divergence_scaled(
    grid: &Grid,
    u: &Array2<f64>,
    v: &Array2<f64>,
    scale: f64,
    out: &mut Array2<f64>,
) {
    divergence_rows(grid, u, v, out, scale);
}

fn divergence_rows(
    grid: &Grid,
    u: &Array2<f64>,
    v: &Array2<f64>,
    out: &mut Array2<f64>,
    scale: f64,
) {
    let (nx, ny) = (grid.nx, grid.ny);
    out.axis_iter_mut(Axis(0))
        .into_par_iter()
        .enumerate()
        .with_min_len(crate::grid::par_min_rows(nx + 2))
        .for_each(|(jj, mut row)| {
            let row = row.as_slice_mut().expect("standard layout");
            if jj == 0 || jj > ny {
                row.fill(0.0);
                return;
            }
            row[0] = 0.0;
            row[nx + 1] = 0.0;
            divergence_row(grid, u, v, scale, jj, &mut row[1..=nx]);
        });
}

/// `out[i] = scale · (∇·u)` at the `nx` cells of memory row `jj` (1..=ny): one row of
/// [`divergence_scaled`], for a consumer that takes its right-hand side row by row (the FFT
/// solve). A scale of 1 is exact, so [`divergence`] is the same loop.
#[inline]
pub fn divergence_row(
    grid: &Grid,
    u: &Array2<f64>,
    v: &Array2<f64>,
    scale: f64,
    jj: usize,
    out: &mut [f64],
) {
    let nx = grid.nx;
    let (ihx, ihy) = (1.0 / grid.hx, 1.0 / grid.hy);
    let ur = u.row(jj).to_slice().expect("standard layout");
    let vs = v.row(jj).to_slice().expect("standard layout");
    let vn = v.row(jj + 1).to_slice().expect("standard layout");
    for ((((x, ue), uw), vn), vs) in out[..nx]
        .iter_mut()
        .zip(&ur[2..=nx + 1])
        .zip(&ur[1..=nx])
        .zip(&vn[1..=nx])
        .zip(&vs[1..=nx])
    {
        *x = scale * ((ue - uw) * ihx + (vn - vs) * ihy);
    }
}

/// Largest |∇·u| over the cells.
pub fn max_divergence(grid: &Grid, u: &Array2<f64>, v: &Array2<f64>) -> f64 {
    let (ihx, ihy) = (1.0 / grid.hx, 1.0 / grid.hy);
    (1..grid.ny + 1)
        .into_par_iter()
        .with_min_len(crate::grid::par_min_rows(grid.nx + 2))
        .map(|jj| {
            (1..=grid.nx)
                .map(|ii| {
                    ((u[[jj, ii + 1]] - u[[jj, ii]]) * ihx + (v[[jj + 1, ii]] - v[[jj, ii]]) * ihy)
                        .abs()
                })
                .fold(0.0f64, f64::max)
        })
        .reduce(|| 0.0, f64::max)
}

fn pressure_closures(side: &SideBc) -> Vec<Closure> {
    side.kinds
        .iter()
        .map(|k| {
            if k.is_pressure() {
                Closure::Dirichlet
            } else {
                Closure::Neumann
            }
        })
        .collect()
}

/// The Poisson problem `−∇²_h φ = rhs` for the pressure increment: Neumann where the velocity
/// is prescribed, Dirichlet at outlets, periodic where the sides are.
pub fn pressure_spec(grid: &Grid, bc: &BoundaryConditions) -> ProblemSpec {
    ProblemSpec {
        nx: grid.nx,
        ny: grid.ny,
        hx: grid.hx,
        hy: grid.hy,
        axis_x: AxisKind::Cell,
        axis_y: AxisKind::Cell,
        periodic_x: grid.periodic_x,
        periodic_y: grid.periodic_y,
        shift: 0.0,
        scale: 1.0,
        west: pressure_closures(&bc.west),
        east: pressure_closures(&bc.east),
        south: pressure_closures(&bc.south),
        north: pressure_closures(&bc.north),
    }
}

/// Adds the Dirichlet data `2 g / h²` of outlet faces to the right-hand side of
/// `−∇²_h φ = rhs`, with `g` the increment's boundary value per face (`[west, east, south,
/// north]`, indexed like the side's faces).
pub fn add_dirichlet_data(
    grid: &Grid,
    bc: &BoundaryConditions,
    g: [&[f64]; 4],
    rhs: &mut Array2<f64>,
) {
    let (nx, ny) = (grid.nx, grid.ny);
    let (cx, cy) = (2.0 / (grid.hx * grid.hx), 2.0 / (grid.hy * grid.hy));
    for j in 0..ny {
        if bc.west.kinds[j].is_pressure() {
            rhs[[j + 1, 1]] += cx * g[0][j];
        }
        if bc.east.kinds[j].is_pressure() {
            rhs[[j + 1, nx]] += cx * g[1][j];
        }
    }
    for i in 0..nx {
        if bc.south.kinds[i].is_pressure() {
            rhs[[1, i + 1]] += cy * g[2][i];
        }
        if bc.north.kinds[i].is_pressure() {
            rhs[[ny, i + 1]] += cy * g[3][i];
        }
    }
}

/// Fills the ghost layer of a cell-centred field: periodic wrap, `2 g − interior` at outlet
/// faces (g per face, `[west, east, south, north]`), zero normal gradient elsewhere.
pub fn fill_cell_ghosts(
    grid: &Grid,
    bc: &BoundaryConditions,
    g: [&[f64]; 4],
    p: &mut ArrayViewMut2<f64>,
) {
    let (nx, ny) = (grid.nx, grid.ny);
    for jj in 1..=ny {
        let j = jj - 1;
        if grid.periodic_x {
            p[[jj, 0]] = p[[jj, nx]];
            p[[jj, nx + 1]] = p[[jj, 1]];
        } else {
            p[[jj, 0]] = ghost(bc.west.kinds[j].is_pressure(), g[0][j], p[[jj, 1]]);
            p[[jj, nx + 1]] = ghost(bc.east.kinds[j].is_pressure(), g[1][j], p[[jj, nx]]);
        }
    }
    for ii in 0..nx + 2 {
        let i = ii.saturating_sub(1).min(nx - 1);
        if grid.periodic_y {
            p[[0, ii]] = p[[ny, ii]];
            p[[ny + 1, ii]] = p[[1, ii]];
        } else {
            p[[0, ii]] = ghost(bc.south.kinds[i].is_pressure(), g[2][i], p[[1, ii]]);
            p[[ny + 1, ii]] = ghost(bc.north.kinds[i].is_pressure(), g[3][i], p[[ny, ii]]);
        }
    }
}

#[inline]
fn ghost(dirichlet: bool, g: f64, interior: f64) -> f64 {
    if dirichlet {
        2.0 * g - interior
    } else {
        interior
    }
}

/// `p += φ − c ∇²_h φ` over the cells (the BCM pressure update; `c = νΔt/2` with
/// Crank–Nicolson viscosity, 0 otherwise). `φ` must have its ghosts filled.
pub fn update_pressure(grid: &Grid, phi: &Array2<f64>, c: f64, p: &mut Array2<f64>) {
    let (nx, ny) = (grid.nx, grid.ny);
    let (ihx2, ihy2) = (1.0 / (grid.hx * grid.hx), 1.0 / (grid.hy * grid.hy));
    p.axis_iter_mut(Axis(0))
        .into_par_iter()
        .enumerate()
        .with_min_len(crate::grid::par_min_rows(nx + 2))
        .for_each(|(jj, mut row)| {
            if jj == 0 || jj > ny {
                return;
            }
            let row = row.as_slice_mut().expect("standard layout");
            let pc = phi.row(jj).to_slice().expect("standard layout");
            if c == 0.0 {
                // Without Crank–Nicolson the increment is φ itself: `x − 0·∇²φ` is `x` for
                // every finite ∇²φ, and the Laplacian's reads are not needed.
                for (x, phi) in row[1..=nx].iter_mut().zip(&pc[1..=nx]) {
                    *x += phi;
                }
                return;
            }
            let ps = phi.row(jj - 1).to_slice().expect("standard layout");
            let pn = phi.row(jj + 1).to_slice().expect("standard layout");
            for ii in 1..=nx {
                let x = pc[ii];
                let lap =
                    (pc[ii - 1] - 2.0 * x + pc[ii + 1]) * ihx2 + (ps[ii] - 2.0 * x + pn[ii]) * ihy2;
                row[ii] += x - c * lap;
            }
        });
}
