//! The viscous term on the faces of one component, and the boundary data that the
//! Crank–Nicolson Helmholtz problem moves into its right-hand side.

use super::component::{par_free_faces, par_free_runs, ComponentFrame, Map};
use crate::multigrid::{AxisKind, Closure, ProblemSpec};

/// `out[q] = ∇²_h a` at the faces `start + q` of one run (ghosts of `a` filled), with
/// `c = [1/h_n², 1/h_t²]` and the flat strides `sn`, `st` of the component's frame: the
/// predictor evaluates it where it consumes it.
#[inline(always)]
pub fn laplacian_run(a: &[f64], start: usize, sn: usize, st: usize, c: [f64; 2], out: &mut [f64]) {
    let n = out.len();
    let [x, lo_n, hi_n, lo_t, hi_t] = five_point(a, start, n, sn, st);
    for q in 0..n {
        let xq = x[q];
        out[q] = (lo_n[q] - 2.0 * xq + hi_n[q]) * c[0] + (lo_t[q] - 2.0 * xq + hi_t[q]) * c[1];
    }
}

/// The run `a[start..start + n]` and its four neighbour runs: `[centre, −normal, +normal,
/// −tangential, +tangential]` (strides `sn`, `st`), so a kernel over a run reads five slices
/// without index arithmetic per face.
#[inline(always)]
fn five_point(a: &[f64], start: usize, n: usize, sn: usize, st: usize) -> [&[f64]; 5] {
    let run = |from: usize| &a[from..from + n];
    [
        run(start),
        run(start - sn),
        run(start + sn),
        run(start - st),
        run(start + st),
    ]
}

/// The Helmholtz residual `rhs − (a − c ∇²_h a)` at face `k`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn residual_at(a: &[f64], rhs: &[f64], k: usize, sn: usize, st: usize, cn: f64, ct: f64) -> f64 {
    let x = a[k];
    let ax = x - (a[k - sn] - 2.0 * x + a[k + sn]) * cn - (a[k - st] - 2.0 * x + a[k + st]) * ct;
    rhs[k] - ax
}

/// `res = rhs − (a − c ∇²_h a)` at the free faces of `a` (ghosts of `a` filled with the real,
/// inhomogeneous boundary data), zero elsewhere; returns max |res|.
///
/// The Crank–Nicolson solve iterates on this true residual with multigrid V-cycles on the
/// homogeneous problem (defect correction), so the boundary closures of the multigrid levels
/// need only approximate the real ones (the wall ghost is quadratic here, a mirror there).
pub fn helmholtz_residual<const T: bool>(
    a: &[f64],
    rhs: &[f64],
    width: usize,
    f: &ComponentFrame,
    c: f64,
    res: &mut [f64],
) -> f64 {
    let cn = c / (f.h_normal * f.h_normal);
    let ct = c / (f.h_tang * f.h_tang);
    let m = Map::<T> { width };
    let (sn, st) = (m.sn(), m.st());
    par_free_faces::<T, true, _>(res, width, f, |jj, ii, _| {
        let r = residual_at(a, rhs, m.at(jj, ii), sn, st, cn, ct);
        (r, r.abs())
    })
}

/// One point-Jacobi sweep fused with the residual: `next = a + w·res` at the free faces (zero
/// elsewhere; the caller refills prescribed faces and ghosts), with `res` the residual of
/// [`helmholtz_residual`]; returns max |res| of `a`, so the caller keeps `a` when it already
/// meets the tolerance. Bit for bit the residual pass followed by the update.
///
/// Written over runs of free faces ([`par_free_runs`]): the residuals of a run are stored in
/// the run first and their maximum taken in a separate, vectorised loop (a maximum folded
/// into the update loop is a serial chain), then the run is updated in place.
pub fn helmholtz_jacobi<const T: bool>(
    a: &[f64],
    rhs: &[f64],
    width: usize,
    f: &ComponentFrame,
    c: f64,
    w: f64,
    next: &mut [f64],
) -> f64 {
    let cn = c / (f.h_normal * f.h_normal);
    let ct = c / (f.h_tang * f.h_tang);
    let m = Map::<T> { width };
    let (sn, st) = (m.sn(), m.st());
    par_free_runs::<T, true, _>(next, width, f, |start, run| {
        let n = run.len();
        let [x, lo_n, hi_n, lo_t, hi_t] = five_point(a, start, n, sn, st);
        let b = &rhs[start..start + n];
        // The residuals first, in `run` itself; then their maximum and the update.
        for q in 0..n {
            let xq = x[q];
            let ax = xq - (lo_n[q] - 2.0 * xq + hi_n[q]) * cn - (lo_t[q] - 2.0 * xq + hi_t[q]) * ct;
            run[q] = b[q] - ax;
        }
        let mag = crate::grid::max_abs(run);
        for (o, xq) in run.iter_mut().zip(x) {
            *o = xq + w * *o;
        }
        mag
    })
}

/// The multigrid problem `(shift − scale ∇²_h)` for one component, in its own frame
/// (normal axis along x of the spec). The caller passes arrays in the same frame.
pub fn helmholtz_spec(f: &ComponentFrame, shift: f64, scale: f64) -> ProblemSpec {
    let positions = f.face_positions();
    let normal_closure = |side: &crate::grid::SideBc, j: usize| {
        if side.kinds[j].is_pressure() {
            Closure::Neumann
        } else {
            Closure::Dirichlet
        }
    };
    let tang_closure = |side: &crate::grid::SideBc, i: usize| {
        if side.tangential_prescribed(i) {
            Closure::Dirichlet
        } else {
            Closure::Neumann
        }
    };
    ProblemSpec {
        nx: positions,
        ny: f.n_tang,
        hx: f.h_normal,
        hy: f.h_tang,
        axis_x: if f.periodic_normal {
            AxisKind::Cell
        } else {
            AxisKind::Node
        },
        axis_y: AxisKind::Cell,
        periodic_x: f.periodic_normal,
        periodic_y: f.periodic_tang,
        shift,
        scale,
        west: (0..f.n_tang)
            .map(|j| {
                if f.periodic_normal {
                    Closure::Neumann
                } else {
                    normal_closure(f.normal_lo, j)
                }
            })
            .collect(),
        east: (0..f.n_tang)
            .map(|j| {
                if f.periodic_normal {
                    Closure::Neumann
                } else {
                    normal_closure(f.normal_hi, j)
                }
            })
            .collect(),
        south: (0..positions)
            .map(|i| {
                if f.periodic_tang {
                    Closure::Neumann
                } else {
                    tang_closure(f.tang_lo, i)
                }
            })
            .collect(),
        north: (0..positions)
            .map(|i| {
                if f.periodic_tang {
                    Closure::Neumann
                } else {
                    tang_closure(f.tang_hi, i)
                }
            })
            .collect(),
    }
}
