//! One Lagrangian structure of the coupled step: its curve, forces, penalty mass, the
//! per-point buffers, and its own part of the step (velocity history, forces at n+½).

use super::curve::Curve;
use super::forces::{build_forces, LagrangianForce, PenaltyMass};
use super::transfer::Stencil;
use std::sync::Arc;

/// One Lagrangian structure: its curve (holding Xⁿ in `curve.x`), its forces and penalty mass,
/// and the per-point buffers a step needs (allocated once).
pub struct Structure {
    pub curve: Curve,
    pub forces: Vec<Arc<dyn LagrangianForce>>,
    pub penalty: Option<PenaltyMass>,
    pub(super) x_half: Vec<[f64; 2]>,
    /// `Uⁿ = J(Xⁿ)uⁿ`.
    pub(super) u_now: Vec<[f64; 2]>,
    /// `Uⁿ⁻¹`, valid when `has_prev`.
    pub(super) u_prev: Vec<[f64; 2]>,
    pub(super) has_prev: bool,
    /// `J(X^{n+½})uⁿ` (Midpoint) — the first half of the trapezoid.
    pub(super) u_mid_old: Vec<[f64; 2]>,
    /// `J(X^{n+½})u^{n+1}` (Midpoint) or `J(X^{n+½})u^{n+½}` (PaperTwoStep).
    pub(super) u_mid_new: Vec<[f64; 2]>,
    pub(super) xdot: Vec<[f64; 2]>,
    pub(super) force: Vec<[f64; 2]>,
    /// Points that couple at their reference position (tethered segments), and the transfer
    /// positions at n and n+½ with those points replaced by `Z` (empty when nothing is
    /// tethered: the transfer then reads `X` directly).
    pub(super) tethered: Vec<usize>,
    pub(super) at_now: Vec<[f64; 2]>,
    pub(super) at_half: Vec<[f64; 2]>,
    /// The transfer stencils: at Xⁿ for the step's first interpolation, then at X^{n+½},
    /// where the step interpolates twice and spreads once.
    pub(super) stencils: Vec<[Stencil; 2]>,
}

impl Structure {
    /// A structure with the forces its segments ask for; the penalty mass is built when the
    /// curve has mass and `penalty_k` is given (> 0).
    pub fn new(curve: Curve, penalty_k: Option<f64>) -> Self {
        let forces = build_forces(&curve);
        let penalty = penalty_k.and_then(|k| PenaltyMass::from_curve(&curve, k));
        Self::with_forces(curve, forces, penalty)
    }

    /// A structure with explicitly given forces (e.g. for tests that switch one off).
    pub fn with_forces(
        curve: Curve,
        forces: Vec<Arc<dyn LagrangianForce>>,
        penalty: Option<PenaltyMass>,
    ) -> Self {
        let n = curve.len();
        let z = vec![[0.0; 2]; n];
        let tethered = curve.tethered_points();
        let at = if tethered.is_empty() {
            Vec::new()
        } else {
            curve.z.clone()
        };
        Structure {
            curve,
            forces,
            penalty,
            x_half: z.clone(),
            u_now: z.clone(),
            u_prev: z.clone(),
            has_prev: false,
            u_mid_old: z.clone(),
            u_mid_new: z.clone(),
            xdot: z.clone(),
            force: z,
            tethered,
            at_now: at.clone(),
            at_half: at,
            stencils: Vec::with_capacity(n),
        }
    }

    /// Refreshes where the points couple to the grid at tⁿ (`Xⁿ`, tethered points at `Z`);
    /// read it with [`coupling_points`]`(&s.tethered, &s.at_now, &s.curve.x)`.
    pub(super) fn refresh_at_now(&mut self) {
        if !self.tethered.is_empty() {
            substitute(
                &mut self.at_now,
                &self.curve.x,
                &self.curve.z,
                &self.tethered,
            );
        }
    }

    /// The last Lagrangian force density computed (dyn/cm², at X^{n+½} of the last step).
    pub fn last_force(&self) -> &[[f64; 2]] {
        &self.force
    }

    /// Forgets the velocity history (after the fluid state was reset from outside).
    pub fn reset_history(&mut self) {
        self.has_prev = false;
    }

    /// `X^{n+½}`, the estimate of `Ẋ^{n+½}` for velocity-dependent forces, and the force
    /// density there (elastic forces + penalty), from `u_now` already filled.
    pub(super) fn half_step_forces(&mut self, dt: f64) {
        for k in 0..self.curve.len() {
            let (x, u) = (self.curve.x[k], self.u_now[k]);
            self.x_half[k] = [x[0] + 0.5 * dt * u[0], x[1] + 0.5 * dt * u[1]];
            // Second-order extrapolation of the wall velocity to n+½ for the damping force
            // (Uⁿ alone would make the damping first order).
            self.xdot[k] = if self.has_prev {
                let p = self.u_prev[k];
                [1.5 * u[0] - 0.5 * p[0], 1.5 * u[1] - 0.5 * p[1]]
            } else {
                u
            };
        }
        self.force.iter_mut().for_each(|f| *f = [0.0; 2]);
        for f in &self.forces {
            f.accumulate(&self.curve, &self.x_half, &self.xdot, &mut self.force);
        }
        if let Some(p) = self.penalty.as_mut() {
            p.predict_half(dt);
            p.accumulate(&self.curve, &self.x_half, &self.xdot, &mut self.force);
        }
        if !self.tethered.is_empty() {
            substitute(
                &mut self.at_half,
                &self.x_half,
                &self.curve.z,
                &self.tethered,
            );
        }
    }
}

/// The positions a structure couples at: its own (`Xⁿ` or `X^{n+½}`), or the copy with the
/// tethered points at `Z` when it has any. A free function of the fields, so a caller can
/// borrow a structure's output buffers mutably beside it.
pub(super) fn coupling_points<'a>(
    tethered: &[usize],
    substituted: &'a [[f64; 2]],
    own: &'a [[f64; 2]],
) -> &'a [[f64; 2]] {
    if tethered.is_empty() {
        own
    } else {
        substituted
    }
}

/// `out = x` with the points in `fixed` taken from `z`.
pub(super) fn substitute(out: &mut [[f64; 2]], x: &[[f64; 2]], z: &[[f64; 2]], fixed: &[usize]) {
    out.copy_from_slice(x);
    for &k in fixed {
        out[k] = z[k];
    }
}
