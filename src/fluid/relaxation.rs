//! Faces whose velocity relaxes towards a target inside the predictor: the fluid's side of
//! the driving regions (`src/forcing/driving.rs` sets the targets each step).
//!
//! The predictor's explicit right-hand side at a face is `r = uⁿ + Δt a`, with `a` every
//! other term of the step (lagged pressure gradient, convection, explicit viscosity, the IB
//! and body forces). A relaxed face obeys `u' = λ(u₀ − u) + a`, `λ = α/ρ`, and is integrated
//! exactly over the step for a constant `a` (exponential Euler, with `u₀` sampled where the
//! exact solution for a linear-in-time `u₀` samples it):
//!
//! ```text
//! u* = uⁿ + (u₀ − uⁿ)(1 − E) + Δt a φ₁,    E = e^{−λΔt},  φ₁ = (1 − E)/(λΔt).
//! ```
//!
//! **Why inside the predictor, and not as a force computed from `uⁿ` alone** (the scheme
//! before, measured in docs/ib.md §8): that force gives `u* = u₀ + Δt a` once λΔt ≫ 1, so a
//! pump holding a flow against a pressure gradient sits `Δt |∇p|/ρ` from its target. Its
//! effective strength is then ρ/Δt instead of α, every figure downstream inherits an error
//! first order in Δt, and refining Δt changes the pumps rather than converging. Here the
//! deviation is `a/λ` at any Δt, the same as the continuous equation's quasi-steady `a/λ`;
//! for λΔt → 0, `φ₁ → 1 − λΔt/2` and the update is the time-centred relaxation.
//!
//! The implicit half of a Crank–Nicolson viscosity is solved after this; its contribution at a
//! relaxed face is scaled by φ₁ afterwards ([`Relaxation::relax_implicit_part`]; left alone it
//! kept the face `Δt ν ∇²u/2` off its target, first order in Δt: the IB Womersley channel's
//! order was 0.96 with it, 2.2 without). What stays first order, with a small constant, is
//! the neighbours' view of that part, and the projection's correction of the relaxed faces
//! (docs/ib.md §8: the slow pressure mode, λΔt² seconds).

use super::component::ComponentFrame;
use crate::grid::{Grid, StaggeredVelocity};

/// One relaxed face: its `[row, column]` in the component's storage, the target at the
/// step's effective time, `1 − E` and `φ₁`, and whether the step solves for it (set by
/// [`Relaxation::apply`]: a face the boundary prescribes is left to the boundary).
#[derive(Clone, Copy, Debug)]
struct RelaxedFace {
    at: [usize; 2],
    target: f64,
    decay: f64,
    phi1: f64,
    free: bool,
}

impl RelaxedFace {
    /// Index in the component's flat storage (rows of `width`).
    fn index(&self, width: usize) -> usize {
        self.at[0] * width + self.at[1]
    }
}

/// The relaxed faces of the next step, per velocity component (filled by the scenario before
/// every step, applied by the predictor), and the equivalent force they exerted.
#[derive(Clone, Debug, Default)]
pub struct Relaxation {
    faces: [Vec<RelaxedFace>; 2],
    /// `ρ (u*_relaxed − r)/Δt` per face, written by the last step.
    force: [Vec<f64>; 2],
}

impl Relaxation {
    /// Drops the faces (keeps the buffers).
    pub fn clear(&mut self) {
        for comp in 0..2 {
            self.faces[comp].clear();
            self.force[comp].clear();
        }
    }

    /// Adds the face `at` of component `comp` (0: u, 1: v), relaxing towards `target` with
    /// `decay = 1 − e^{−λΔt}` and `phi1 = (1 − e^{−λΔt})/(λΔt)`.
    pub fn push(&mut self, comp: usize, at: [usize; 2], target: f64, decay: f64, phi1: f64) {
        self.faces[comp].push(RelaxedFace {
            at,
            target,
            decay,
            phi1,
            free: true,
        });
    }

    /// Replaces the explicit right-hand side `rhs = uⁿ + Δt a` of component `comp` (flat, rows
    /// of `width`) at the relaxed faces by the exact relaxation of the module notes, and
    /// records the equivalent force density (`rho_over_dt` = ρ/Δt turns the velocity change
    /// into it). Faces the frame prescribes (a
    /// region reaching an inflow or wall side) keep their value: the boundary sets them.
    pub(super) fn apply(
        &mut self,
        comp: usize,
        frame: Option<&ComponentFrame>,
        width: usize,
        un: &[f64],
        rhs: &mut [f64],
        rho_over_dt: f64,
    ) {
        let force = &mut self.force[comp];
        force.clear();
        for face in &mut self.faces[comp] {
            let [r, q] = face.at;
            // Storage [r, q] is the frame's face q − 1 of row r − 1 for u, transposed for v.
            let (i, j) = if comp == 0 { (q, r) } else { (r, q) };
            face.free = frame.is_none_or(|f| f.is_free(i - 1, j - 1));
            let k = face.index(width);
            if !face.free {
                force.push(0.0);
                continue;
            }
            let explicit = rhs[k];
            let relaxed =
                un[k] + (face.target - un[k]) * face.decay + (explicit - un[k]) * face.phi1;
            rhs[k] = relaxed;
            force.push(rho_over_dt * (relaxed - explicit));
        }
    }

    /// After the implicit viscous solve: its contribution at a relaxed face, `u* − rhs`, is
    /// one more of the step's other terms and relaxes with them (scaled by φ₁), so that in
    /// the stiff limit the face does not sit `Δt ν ∇²u/2` off its target (first order in Δt).
    /// The neighbours solved against the unscaled value: an O(Δt²) change per step next to
    /// the region, times νΔt/h². Faces the boundary prescribes (as `apply` found) are kept.
    pub(super) fn relax_implicit_part(
        &mut self,
        comp: usize,
        width: usize,
        rhs: &[f64],
        star: &mut [f64],
        rho_over_dt: f64,
    ) {
        // One force per face, prescribed ones included: pair them before skipping those.
        let pairs = self.faces[comp].iter().zip(self.force[comp].iter_mut());
        for (face, f) in pairs.filter(|(face, _)| face.free) {
            let k = face.index(width);
            let implicit = star[k] - rhs[k];
            let relaxed = rhs[k] + implicit * face.phi1;
            *f += rho_over_dt * (relaxed - star[k]);
            star[k] = relaxed;
        }
    }

    /// Adds the equivalent force of the last step into `out` (for the `forcing` output
    /// field), keeping the duplicate faces of periodic axes equal to their canonical copies.
    pub fn add_equivalent_force(&self, grid: &Grid, out: &mut StaggeredVelocity) {
        for comp in 0..2 {
            let field = if comp == 0 { &mut out.u } else { &mut out.v };
            for (face, f) in self.faces[comp].iter().zip(&self.force[comp]) {
                field[face.at] += f;
            }
        }
        if grid.periodic_x {
            for j in 1..=grid.ny {
                out.u[[j, grid.nx + 1]] = out.u[[j, 1]];
            }
        }
        if grid.periodic_y {
            for i in 1..=grid.nx {
                out.v[[grid.ny + 1, i]] = out.v[[1, i]];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One face under `u' = λ(u₀(t) − u) + a`, u₀ = A + Bt, a constant: the relaxed predictor
    /// equals the exact solution at every λΔt, from the non-stiff to the stiff limit.
    #[test]
    fn relaxed_face_is_exact_for_a_linear_target_and_a_constant_acceleration() {
        let (a0, b, acc, dt, t0, u_n) = (0.3, 2.0, -40.0, 0.1, 0.4, -1.0);
        for lambda in [1e-3f64, 0.7, 50.0, 1e9] {
            let x = lambda * dt;
            let decay = -(-x).exp_m1();
            let theta = 1.0 / decay - 1.0 / x;
            let target = a0 + b * (t0 + theta * dt);
            let mut relax = Relaxation::default();
            relax.push(0, [1, 1], target, decay, decay / x);
            let un = [0.0, 0.0, 0.0, u_n];
            let mut rhs = [0.0, 0.0, 0.0, u_n + dt * acc];
            relax.apply(0, None, 2, &un, &mut rhs, 1.0 / dt);
            // u(t) = u₀(t) − (B − a)/λ + C e^{−λ(t − t0)}.
            let c = u_n - (a0 + b * t0) + (b - acc) / lambda;
            let exact = a0 + b * (t0 + dt) - (b - acc) / lambda + c * (-x).exp();
            assert!(
                (rhs[3] - exact).abs() < 1e-9 * (1.0 + exact.abs()),
                "λ {lambda}: {} vs {exact}",
                rhs[3]
            );
            assert_eq!(rhs[..3], [0.0; 3], "only the listed face changes");
        }
    }

    /// In the stiff limit the face lands within `a/λ` of its target whatever the other terms
    /// are: the pressure gradient a pump works against no longer leaks into its velocity
    /// (a force computed from uⁿ alone would leave it Δt·a = 3 cm/s off here).
    #[test]
    fn a_stiff_face_sits_a_over_lambda_from_its_target() {
        let (dt, acc, x) = (1e-4, 3e4, 1e3f64);
        let lambda = x / dt;
        let mut relax = Relaxation::default();
        relax.push(1, [1, 1], 5.0, -(-x).exp_m1(), -(-x).exp_m1() / x);
        let mut rhs = [0.0, 0.0, 0.0, 1.0 + dt * acc];
        relax.apply(1, None, 2, &[0.0, 0.0, 0.0, 1.0], &mut rhs, 1.05 / dt);
        assert!((rhs[3] - (5.0 + acc / lambda)).abs() < 1e-12, "{}", rhs[3]);
    }

    /// A face the boundary prescribes keeps its value through both passes (a region reaching
    /// a wall side): here the west side's u-face of a walled box.
    #[test]
    fn a_prescribed_face_is_left_to_the_boundary() {
        let grid = Grid::new([0.0, 1.0], [0.0, 1.0], [4, 4], [false, false]);
        let bc = crate::grid::BoundaryConditions::all_walls(4, 4);
        let frame = ComponentFrame::u(&grid, &bc);
        let width = grid.nx + 3;
        let mut relax = Relaxation::default();
        // u-face i = 0 (column 1) of row j = 1 (row 2): on the west wall; i = 2 is interior.
        relax.push(0, [2, 1], 5.0, 1.0, 0.0);
        relax.push(0, [2, 3], 5.0, 1.0, 0.0);
        let un = vec![0.0; width * (grid.ny + 2)];
        let mut rhs = vec![0.25; un.len()];
        relax.apply(0, Some(&frame), width, &un, &mut rhs, 1.0);
        assert_eq!((rhs[2 * width + 1], rhs[2 * width + 3]), (0.25, 5.0));
        let mut star = vec![0.75; un.len()];
        relax.relax_implicit_part(0, width, &rhs, &mut star, 1.0);
        assert_eq!((star[2 * width + 1], star[2 * width + 3]), (0.75, 5.0));
    }
}
