//! Multigrid settings, component views of the staggered velocity, and the Crank–Nicolson
//! Helmholtz solve of one component.

use super::*;

pub(super) fn mg_params(solver: &SolverParams, abs_tol: f64) -> MgParams {
    MgParams {
        pre_sweeps: solver.pre_sweeps,
        post_sweeps: solver.post_sweeps,
        max_cycles: solver.max_cycles,
        rel_tol: 0.0,
        abs_tol,
        fmg_first: false,
    }
}

pub(super) fn component_view_mut(v: &mut StaggeredVelocity, comp: usize) -> ArrayViewMut2<'_, f64> {
    if comp == 0 {
        v.u.view_mut()
    } else {
        v.v.view_mut().reversed_axes()
    }
}

pub(super) fn flat(a: &Array2<f64>) -> &[f64] {
    a.as_slice()
        .expect("velocity and pressure arrays are in standard layout")
}

pub(super) fn flat_mut(a: &mut Array2<f64>) -> &mut [f64] {
    a.as_slice_mut()
        .expect("velocity and pressure arrays are in standard layout")
}

/// A component array seen in its frame (transposed for `T`, see [`component::Map`]).
pub(super) fn frame_view<const T: bool>(a: &Array2<f64>) -> ArrayView2<'_, f64> {
    if T {
        a.t()
    } else {
        a.view()
    }
}

pub(super) fn frame_view_mut<const T: bool>(a: &mut Array2<f64>) -> ArrayViewMut2<'_, f64> {
    if T {
        a.view_mut().reversed_axes()
    } else {
        a.view_mut()
    }
}

/// The Crank–Nicolson Helmholtz solve `(1 − c∇²_h) a = rhs` of one component on its own
/// arrays `[a, res, corr]` (`a` holds the initial guess; `res` and `corr` are scratch and may
/// be swapped with `a`); returns the sweeps or cycles used and the final residual.
pub(super) fn helmholtz_solve<const T: bool>(
    [star, res, corr]: [&mut Array2<f64>; 3],
    rhs: &Array2<f64>,
    frame: &ComponentFrame,
    mg: &mut Multigrid,
    c: f64,
    tol: f64,
    max_cycles: usize,
) -> HelmholtzSolve {
    let width = star.ncols();
    let cols = frame.face_positions() + 2;
    // With c/h² small the operator is nearly the identity and point Jacobi converges by
    // 4c'/(1 + 4c') per sweep; a V-cycle would cost ten sweeps.
    let cd = c * (2.0 / (frame.h_normal * frame.h_normal) + 2.0 / (frame.h_tang * frame.h_tang));
    let jacobi = cd < 0.2;
    let limit = max_cycles.max(if jacobi { 50 } else { 0 });
    let mut cycles = 0;
    let residual = loop {
        fill_ghosts(&mut frame_view_mut::<T>(star), frame);
        if jacobi {
            // Residual and sweep in one pass into `res`; taken only if still needed.
            let w = 1.0 / (1.0 + cd);
            let r = viscous::helmholtz_jacobi::<T>(
                flat(star),
                flat(rhs),
                width,
                frame,
                c,
                w,
                flat_mut(res),
            );
            if r <= tol || cycles >= limit {
                break r;
            }
            cycles += 1;
            std::mem::swap(star, res);
        } else {
            let r = viscous::helmholtz_residual::<T>(
                flat(star),
                flat(rhs),
                width,
                frame,
                c,
                flat_mut(res),
            );
            if r <= tol || cycles >= limit {
                break r;
            }
            cycles += 1;
            corr.fill(0.0);
            mg.v_cycle(
                frame_view::<T>(res).slice(s![.., ..cols]),
                frame_view_mut::<T>(corr).slice_mut(s![.., ..cols]),
            );
            predictor::add_free_scaled::<T>(flat_mut(star), flat(corr), width, 1.0, frame);
        }
    };
    HelmholtzSolve { cycles, residual }
}

/// What one Helmholtz solve did.
pub(super) struct HelmholtzSolve {
    pub(super) cycles: usize,
    pub(super) residual: f64,
}

pub(super) fn comp_slice(v: &StaggeredVelocity, comp: usize) -> &[f64] {
    flat(if comp == 0 { &v.u } else { &v.v })
}
