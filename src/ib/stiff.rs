//! The `stiff` IB scheme (issue 13, docs/ib.md §12): the midpoint scheme of
//! [`super::coupling`] with the wall terms whose explicit limits bind the paper's case
//! treated implicitly, each at the cost of a local solve.
//!
//! - **Massive points and the wall's damping** (`M Ÿ = −K (Y − X) − c_r Ẏ`) by the implicit
//!   midpoint rule with `X` held at `X^{n+½}`: `M(V^{n+1} − Vⁿ) = −Δt (K (Ȳ − X^{n+½}) + c_r V̄)`,
//!   `Ȳ = (Yⁿ + Y^{n+1})/2`, `V̄ = (Vⁿ + V^{n+1})/2` ([`midpoint_kick`]). Undamped, this is the
//!   drift–kick–drift of [`PenaltyMass`] with `K` replaced by `K_eff = K/(1 + K Δt²/(4M))`
//!   per point: the oscillator conserves its energy at any `Δt` (no limit through `M`), the
//!   phase error is second order, and the fluid gets exactly the impulse the massive points
//!   lose. The damping `c_r ∂X/∂t` of Eq. 7 moves from the massless wall points (explicit,
//!   limited by `m_f/c_r`) onto the massive points that carry the wall's mass: the same model
//!   as `K → ∞` (the pIB limit, `Y = X`), and the same force on the fluid for the wall's slow
//!   motion (`K(Y − X) = −M Ÿ − c_r Ẏ`), but now inside a linear, A-stable update, so the
//!   damping sets no limit either ([`carried_damping`]; docs/ib.md §12). Points without mass
//!   keep the explicit damping and its limit.
//! - **Bending** semi-implicitly with a local mobility: a massless wall point moves with the
//!   fluid the kernel couples it to, whose mass per unit length is `m_f = ρ h/Σφ²`
//!   ([`super::stability`]). Taking that as the response of the wall to its own force over the
//!   step (`X̄ = X^{n+½} + β F`, `β = Δt²/(4 m_a)`, `m_a = θ m_f`) and evaluating the bending
//!   force at `X̄` gives `(I + β B) F = F_explicit` with `B = c_b D⁴` the (linear) bending
//!   operator: one banded solve per curve and step (cyclic for a closed curve), factored once
//!   per `Δt`. The mobility is smoothed along the curve ([`MOBILITY_SMOOTHING`]) so that the
//!   saw-tooth, which the fluid barely sees, is hardly filtered: the matrix is 9-diagonal. In the local model this is the trapezoidal (energy-conserving) rule,
//!   stable when the assumed mass does not exceed the true one, hence `θ < 1`.
//!   `B` annihilates smooth loads (it is a fourth difference), so the pressure a wall carries
//!   is not changed by the filter.
//! - **Holders' target springs** (bridges, anchors, tethered points:
//!   [`implicit_target_point`]) in the same solve, `W + β(W C_s + K)`: a local spring treated
//!   so has its force scaled by `1/(1 + β c_s)`, i.e. its static displacement multiplied by
//!   `1 + β c_s` — harmless for a holder whose displacement is not a result, a load bias on
//!   the load-bearing wall, whose springs (and damping) stay explicit (docs/ib.md §12).
//!
//! The filter keeps the total force `Σ F Δs` exactly (`B` is `W⁻¹K` with `K` symmetric and
//! `K 1 = 0`), so momentum is still exchanged exactly; torque only to O(β).

use super::curve::{Curve, SegmentCoefficients};
use super::forces::PenaltyMass;
use super::kernels::KernelKind;
use super::scheme::IbScheme;
use super::stability::{
    damping_dt, oscillator_dt, stretching_dt, target_dt, DtLimit, StabilityContext,
};
use super::structure::Structure;
use crate::fluid::FluidSolver;
use crate::sparse_lu::SparseLu;
pub use mobility::StiffMobility;
use sprs::TriMat;

/// The assumed wall mass as a fraction θ of the kernel's fluid mass `m_f` under the default
/// `stiff_mobility = "smoothed"` ([`mobility`]): the local model is stable for θ ≤ 1 (the true
/// added mass of every mode is at least `m_f`), the margin covers the modes the kernel couples
/// more strongly than a straight line of points (measured: docs/ib.md §12).
pub const ASSUMED_MASS_FRACTION: f64 = 0.5;

/// Weight `a` of the mobility's smoothing along the curve under the default
/// `stiff_mobility = "smoothed"` ([`mobility`]), `G = [a, 1 − 2a, a]`: the saw-tooth gets
/// `(1 − 4a)² = 1/16` of the implicit treatment.
/// Measured (docs/ib.md §12): a = 0 (purely local) makes the wall leak more and the
/// convergence first order at practical Δt; a = 1/4 (saw-tooth fully explicit) is unstable
/// beyond 8× the explicit bending limit; a = 3/16 is stable to 64× and second order.
pub const MOBILITY_SMOOTHING: f64 = 0.1875;

/// Why the stiff wall's solve could not be set up.
#[derive(Debug, thiserror::Error)]
#[error("curve \"{curve}\": implicit bending matrix at dt = {dt:e} s: {reason}")]
pub struct StiffError {
    pub curve: String,
    pub dt: f64,
    pub reason: String,
}

/// A factorisation of `W + β K` for one `Δt`.
struct Factored {
    dt: f64,
    lu: SparseLu,
}

/// The implicit-bending filter of one curve: `F ← (I + β B)⁻¹ F`.
pub struct StiffWall {
    /// Bending rigidity per point (dyn·cm); empty when the curve has no bending.
    c_b: Vec<f64>,
    ds: Vec<f64>,
    closed: bool,
    /// Assumed wall mass per unit length `m_a = θ m_f` (g/cm²).
    pub assumed_mass: f64,
    /// Treat *every* target spring implicitly (`W + β(W C_s + K)`), the load-bearing wall's
    /// too. Off in the scheme; kept to measure the bias it causes on a loaded wall
    /// (docs/ib.md §12).
    pub implicit_target: bool,
    /// Treat the holders' target springs implicitly ([`implicit_target_point`]: bridges,
    /// anchors, tethered points). On in the scheme; off reproduces the scheme before holders
    /// were implicit, for measurement.
    pub implicit_holders: bool,
    /// Treat the damping implicitly in its own part, `F_d = −c_r U/(1 + γc_r)`,
    /// `γ = Δt/(2m_a)`. Off in the scheme: stable at any Δt, but the local mobility scales
    /// the damping of every mode by `1/(1 + γc_r)`, the slow dilation the hysteresis comes
    /// from included (docs/ib.md §12); kept for measurement.
    pub implicit_damping: bool,
    /// Weight `a` of the mobility's smoothing `G = [a, 1 − 2a, a]` along the curve (symbol
    /// `1 − 4a sin²(θ/2)`: 1 for long modes, `1 − 4a` on the saw-tooth); 0 = the local
    /// mobility. See [`Self::matrix`] and docs/ib.md §12.
    pub mobility_smoothing: f64,
    /// Per point, the weight `a` instead of [`Self::mobility_smoothing`] (empty: uniform).
    pub point_smoothing: Vec<f64>,
    /// Fraction ε of the saw-tooth taken out of the wall points' velocity each step
    /// ([`Self::damp_saw_tooth`]); 0 leaves the velocity as interpolated.
    pub saw_tooth_damping: f64,
    c_s: Vec<f64>,
    /// Damping `c_r` per point (dyn·s/cm³) that stays explicit on the massless wall point.
    c_r: Vec<f64>,
    /// Damping per point carried by the massive point instead ([`carried_damping`]); the
    /// explicit force added for these points is taken back in [`Self::correct_forces`].
    mass_damping: Vec<f64>,
    /// Per point: its target spring is a holder's ([`implicit_target_point`]).
    holder: Vec<bool>,
    factored: Option<Factored>,
    /// Right-hand side / solution, x components then y components.
    buf: Vec<f64>,
    /// The velocity before [`Self::damp_saw_tooth`] (allocated once).
    undamped: Vec<[f64; 2]>,
}

impl StiffWall {
    /// The filter for `curve` with assumed mass `m_a` (g/cm²); the damping of points that
    /// `penalty` gives mass moves onto their massive points ([`carried_damping`]).
    pub fn new(curve: &Curve, penalty: Option<&PenaltyMass>, assumed_mass: f64) -> Self {
        let c_b = curve.per_point(|c| c.bending);
        let c_b = if c_b.iter().any(|&c| c != 0.0) {
            c_b
        } else {
            Vec::new()
        };
        StiffWall {
            c_b,
            ds: curve.ds.clone(),
            closed: curve.closed,
            assumed_mass,
            implicit_target: false,
            implicit_holders: true,
            implicit_damping: false,
            mobility_smoothing: MOBILITY_SMOOTHING,
            point_smoothing: Vec::new(),
            saw_tooth_damping: 0.0,
            c_s: curve.per_point(|c| c.target),
            c_r: explicit_damping(curve, penalty),
            mass_damping: carried_damping(curve, penalty),
            holder: holder_points(curve),
            factored: None,
            buf: vec![0.0; 2 * curve.len()],
            undamped: vec![[0.0; 2]; curve.len()],
        }
    }

    /// `U ← U + (ε/64) δ⁶U` on the wall points' velocity before they move: the symbol
    /// `1 − ε sin⁶(θ/2)` takes the fraction ε out of the saw-tooth (θ = π) and leaves long
    /// modes alone (θ = π/8: 1.4e-6 ε); polynomials of degree ≤ 5 pass unchanged. The
    /// `aligned` mobility leaves the saw-tooth to the explicit force, which the kernel hardly
    /// sees on a wall along grid lines, so nothing else damps it once the walls move off the
    /// lines (docs/ib.md §12, "Per point"). A closed curve keeps `ΣU` exactly; an
    /// open one is damped only where the full stencil fits (its three end points on each
    /// side are left as they are). Indices, not arc length: the walls' points are uniform.
    pub fn damp_saw_tooth(&mut self, u: &mut [[f64; 2]]) {
        let n = u.len();
        let weight = self.saw_tooth_damping / 64.0;
        if weight == 0.0 || n < 7 || self.undamped.len() != n {
            return;
        }
        self.undamped.copy_from_slice(u);
        let old = &self.undamped;
        let (first, last) = if self.closed { (0, n) } else { (3, n - 3) };
        for (k, uk) in u.iter_mut().enumerate().take(last).skip(first) {
            let at = |j: usize| old[(k + n + j - 3) % n];
            for (c, value) in uk.iter_mut().enumerate() {
                let d6 = at(0)[c] + at(6)[c] - 6.0 * (at(1)[c] + at(5)[c])
                    + 15.0 * (at(2)[c] + at(4)[c])
                    - 20.0 * at(3)[c];
                *value += weight * d6;
            }
        }
    }

    /// `m_f = ρ h/Σφ²`, the fluid mass per unit length the kernel couples a point to.
    pub fn fluid_mass(density: f64, h: f64, kernel: KernelKind) -> f64 {
        let ctx = StabilityContext {
            density,
            h,
            kernel,
            ds_min: h,
        };
        ctx.fluid_mass()
    }

    /// The target stiffness point `k` contributes to the implicit matrix (0 if explicit).
    fn implicit_cs(&self, k: usize) -> f64 {
        let implicit = self.implicit_target || (self.implicit_holders && self.holder[k]);
        if implicit {
            self.c_s[k]
        } else {
            0.0
        }
    }

    fn is_identity(&self) -> bool {
        self.c_b.is_empty() && (0..self.c_s.len()).all(|k| self.implicit_cs(k) == 0.0)
    }

    /// The damping point `k`'s massive point carries (0 if none).
    fn carried(&self, k: usize) -> f64 {
        self.mass_damping.get(k).copied().unwrap_or(0.0)
    }

    /// `γ = Δt/(2 m_a)`: the local mobility's velocity response to a force over the step.
    pub fn gamma(&self, dt: f64) -> f64 {
        dt / (2.0 * self.assumed_mass)
    }

    /// `β = Δt²/(4 m_a)`.
    pub fn beta(&self, dt: f64) -> f64 {
        dt * dt / (4.0 * self.assumed_mass)
    }

    /// `W + β(W C + K)` in triplets: `W = diag(Δs)`, `C = diag(c_s)` on the implicit target
    /// springs (holders), `K = Σ_k (c_b,k/Δs_k³) v_k v_kᵀ` with
    /// `v_k = e_{k−1} − 2e_k + e_{k+1}` over the interior points (the Hessian of the bending
    /// energy of [`super::forces::Bending`]).
    fn matrix(&self, dt: f64) -> sprs::CsMat<f64> {
        let n = self.ds.len();
        let beta = self.beta(dt);
        let mut tri = TriMat::<f64>::with_capacity((n, n), 26 * n);
        for (k, &d) in self.ds.iter().enumerate() {
            tri.add_triplet(k, k, d + beta * d * self.implicit_cs(k));
        }
        if !self.c_b.is_empty() && n >= 3 {
            let interior = if self.closed { 0..n } else { 1..n - 1 };
            for k in interior {
                let s = beta * self.c_b[k] / self.ds[k].powi(3);
                // With the smoothed mobility G (row j: [a_j, 1 − 2a_j, a_j]) the operator is
                // GᵀKG, whose vectors Gᵀv_k at k−2 … k+2 are [a₋, 1 − 2a₋ − 2a₀,
                // a₋ + 4a₀ + a₊ − 2, 1 − 2a₊ − 2a₀, a₊] (a₋, a₀, a₊ the weights at k−1, k,
                // k+1; uniform: [a, 1 − 4a, 6a − 2, 1 − 4a, a]); near open ends v_k.
                let i = |o: usize| (k + n + o - 2) % n;
                let a = |o: usize| {
                    self.point_smoothing
                        .get(i(o))
                        .copied()
                        .unwrap_or(self.mobility_smoothing)
                };
                let (am, a0, ap) = (a(1), a(2), a(3));
                let smoothed = am != 0.0 || a0 != 0.0 || ap != 0.0;
                let wide = smoothed && n >= 5 && (self.closed || (k >= 2 && k + 2 < n));
                let (idx, v): ([usize; 5], [f64; 5]) = if wide {
                    (
                        [i(0), i(1), i(2), i(3), i(4)],
                        [
                            am,
                            1.0 - 2.0 * am - 2.0 * a0,
                            am + 4.0 * a0 + ap - 2.0,
                            1.0 - 2.0 * ap - 2.0 * a0,
                            ap,
                        ],
                    )
                } else {
                    let i = |o: usize| (k + n + o - 1) % n;
                    ([i(0), i(1), i(2), i(0), i(0)], [1.0, -2.0, 1.0, 0.0, 0.0])
                };
                for (i, vi) in idx.iter().zip(v) {
                    for (j, vj) in idx.iter().zip(v) {
                        tri.add_triplet(*i, *j, s * vi * vj);
                    }
                }
            }
        }
        // Duplicates (a closed curve of three points) are summed, which is the operator.
        tri.to_csc()
    }

    fn factor(&mut self, dt: f64) -> Result<(), String> {
        let lu = SparseLu::factor(&self.matrix(dt), 2)?;
        self.factored = Some(Factored { dt, lu });
        Ok(())
    }

    /// `force ← (I + β B)⁻¹ force`, i.e. `(W + βK) F_new = W F` per component. Factors on
    /// the first call and whenever `dt` changes; no allocation otherwise.
    pub fn filter(
        &mut self,
        name: &str,
        force: &mut [[f64; 2]],
        dt: f64,
    ) -> Result<(), StiffError> {
        if self.is_identity() {
            return Ok(());
        }
        if self.factored.as_ref().is_none_or(|f| f.dt != dt) {
            self.factor(dt).map_err(|reason| StiffError {
                curve: name.to_string(),
                dt,
                reason,
            })?;
        }
        let n = self.ds.len();
        for (k, (f, d)) in force.iter().zip(&self.ds).enumerate() {
            self.buf[k] = f[0] * d;
            self.buf[n + k] = f[1] * d;
        }
        let fac = self.factored.as_mut().expect("factored above");
        fac.lu.solve_in_place(&mut self.buf[..2 * n]);
        for (k, f) in force.iter_mut().enumerate() {
            *f = [self.buf[k], self.buf[n + k]];
        }
        Ok(())
    }

    /// The stiff scheme's correction of a structure's force density at n+½, computed
    /// explicitly by the midpoint scheme (penalty with `K`, bending at `X^{n+½}`): the
    /// penalty springs take `K_eff`, then the bending filter. `y_half` are the massive
    /// positions the explicit force used (`PenaltyMass::y_eval` after `predict_half`), `xdot`
    /// the wall velocity the explicit damping used.
    pub fn correct_forces(
        &mut self,
        curve: &Curve,
        penalty: Option<&PenaltyMass>,
        x_half: &[[f64; 2]],
        xdot: &[[f64; 2]],
        force: &mut [[f64; 2]],
        dt: f64,
    ) -> Result<(), StiffError> {
        if self.implicit_damping {
            let g = self.gamma(dt);
            for ((f, u), &c) in force.iter_mut().zip(xdot).zip(&self.c_r) {
                // −c_r U was added; −c_r U/(1 + γc_r) is wanted.
                let back = c * g * c / (1.0 + g * c);
                f[0] += back * u[0];
                f[1] += back * u[1];
            }
        }
        if let Some(p) = penalty {
            for (k, f) in force.iter_mut().enumerate() {
                let m = p.mass[k];
                if m <= 0.0 {
                    continue;
                }
                let c_r = self.carried(k);
                // `K (yh − X)` was added; the implicit midpoint's `K (Ȳ − X)` is wanted, with
                // `Ȳ = yh + (Δt/4) ΔV`; and the explicit `−c_r U` the massive point now carries.
                let dv = midpoint_kick(p.k, m, c_r, dt, p.y_eval[k], x_half[k], p.vy[k]);
                let q = 0.25 * p.k * dt;
                f[0] += q * dv[0] + c_r * xdot[k][0];
                f[1] += q * dv[1] + c_r * xdot[k][1];
            }
        }
        self.filter(&curve.name, force, dt)
    }
}

/// Whether the stiff scheme treats a point's target spring implicitly: a holder's (bridges,
/// anchors) or a tethered point's — springs meant to keep points in place, whose displacement
/// the implicit local mobility multiplies by `1 + βc_s` without consequence (docs/ib.md §12).
/// The load-bearing wall's springs stay explicit: there that factor would be a load bias.
pub fn implicit_target_point(c: &SegmentCoefficients) -> bool {
    c.holder || c.tethered
}

/// Per point of `curve`: whether it is an [`implicit_target_point`].
fn holder_points(curve: &Curve) -> Vec<bool> {
    let mut holder = vec![false; curve.len()];
    for s in curve
        .segments
        .iter()
        .filter(|s| implicit_target_point(&s.coeffs))
    {
        holder[s.range.clone()].fill(true);
    }
    holder
}

/// The target-spring limit left under the stiff scheme: that of the explicit springs (the
/// largest c_s on points that are not [`implicit_target_point`]s); `None` when all are
/// implicit.
pub fn explicit_target_limit(curve: &Curve, ctx: &StabilityContext) -> Option<DtLimit> {
    let cs = curve
        .per_point(|q| {
            if implicit_target_point(q) {
                0.0
            } else {
                q.target
            }
        })
        .into_iter()
        .fold(0.0, f64::max);
    (cs > 0.0).then(|| DtLimit {
        dt: target_dt(cs, ctx),
        reason: format!(
            "explicit target springs (holders' implicit) c_s = {cs:.3e} dyn/cm³: dt < 2/√(c_s/m_f)"
        ),
    })
}

/// The velocity change `ΔV = V^{n+1} − Vⁿ` of a massive point (mass `m`, spring `k`, damping
/// `c_r`) by the implicit midpoint rule with `X` held at `x`, from `yh = Yⁿ + (Δt/2)Vⁿ`:
/// `m ΔV = −Δt (k (yh + (Δt/4)ΔV − x) + c_r (Vⁿ + ΔV/2))`, solved for `ΔV`. Undamped, the
/// fluid's `k (Ȳ − x)` is `K_eff (yh − x)` with `K_eff = k/(1 + k Δt²/(4m))`.
pub fn midpoint_kick(
    k: f64,
    m: f64,
    c_r: f64,
    dt: f64,
    yh: [f64; 2],
    x: [f64; 2],
    v: [f64; 2],
) -> [f64; 2] {
    let inv = dt / (m + 0.25 * k * dt * dt + 0.5 * c_r * dt);
    [
        -inv * (k * (yh[0] - x[0]) + c_r * v[0]),
        -inv * (k * (yh[1] - x[1]) + c_r * v[1]),
    ]
}

/// Advances the massive points from n to n+1 by the implicit midpoint rule with `X` held at
/// `x_half` ([`midpoint_kick`], with the damping `wall` moved onto them); afterwards
/// `y_eval = Y^{n+1}`.
// One index runs over parallel arrays, as in `PenaltyMass::advance`.
#[allow(clippy::needless_range_loop)]
pub fn advance_penalty(p: &mut PenaltyMass, wall: &StiffWall, x_half: &[[f64; 2]], dt: f64) {
    for k in 0..p.y.len() {
        let m = p.mass[k];
        let (y, v) = (&mut p.y[k], &mut p.vy[k]);
        let yh = [y[0] + 0.5 * dt * v[0], y[1] + 0.5 * dt * v[1]];
        if m > 0.0 {
            let c_r = wall.carried(k);
            let dv = midpoint_kick(p.k, m, c_r, dt, yh, x_half[k], *v);
            *v = [v[0] + dv[0], v[1] + dv[1]];
        }
        *y = [yh[0] + 0.5 * dt * v[0], yh[1] + 0.5 * dt * v[1]];
        p.y_eval[k] = *y;
    }
}

/// Per point, the damping `c_r` the stiff scheme moves onto the massive point: a point with
/// mass (under `penalty`) carries its own; empty when none does.
pub fn carried_damping(curve: &Curve, penalty: Option<&PenaltyMass>) -> Vec<f64> {
    let Some(p) = penalty else {
        return Vec::new();
    };
    let c_r = curve.per_point(|c| c.damping);
    let carried: Vec<f64> = c_r
        .iter()
        .zip(&p.mass)
        .map(|(&c, &m)| if m > 0.0 { c } else { 0.0 })
        .collect();
    if carried.iter().any(|&c| c > 0.0) {
        carried
    } else {
        Vec::new()
    }
}

/// Per point, the damping the stiff scheme leaves explicit on the massless wall point (where
/// no massive point carries it).
fn explicit_damping(curve: &Curve, penalty: Option<&PenaltyMass>) -> Vec<f64> {
    let has_mass = |k: usize| penalty.is_some_and(|p| p.mass[k] > 0.0);
    let c_r = curve.per_point(|c| c.damping);
    c_r.iter()
        .enumerate()
        .map(|(k, &c)| if has_mass(k) { 0.0 } else { c })
        .collect()
}

/// The damping limit `m_f/c_r` that remains under the stiff scheme: that of the points
/// without mass (`None` when every damped point has a massive point to carry it).
pub fn explicit_damping_limit(
    curve: &Curve,
    penalty: Option<&PenaltyMass>,
    ctx: &StabilityContext,
) -> Option<DtLimit> {
    let cr = explicit_damping(curve, penalty)
        .into_iter()
        .fold(0.0, f64::max);
    (cr > 0.0).then(|| DtLimit {
        dt: damping_dt(cr, ctx),
        reason: format!(
            "wall damping c_r = {cr:.3e} dyn·s/cm³ on points without mass (explicit): dt < m_f/c_r"
        ),
    })
}

/// The penalty spring's limit under the stiff scheme: the massive end is implicit; the
/// massless end still oscillates against the fluid mass m_f, `dt < 2√(m_f/K)`.
pub fn penalty_fluid_side_limit(k: f64, ctx: &StabilityContext) -> DtLimit {
    let mf = ctx.fluid_mass();
    DtLimit {
        dt: oscillator_dt(k, mf),
        reason: format!(
            "penalty K = {k:.3e} dyn/cm³, fluid side m_f = {mf:.3e} g/cm²: dt < 2√(m_f/K)"
        ),
    }
}

/// The explicit limits that remain under the stiff scheme, in the form of
/// [`super::IbSystem::dt_limits`]: bending is gone, the penalty keeps only its fluid side
/// (`2√(m_f/K)`, the massless end of the spring), target springs, stretching and damping are
/// as before; per structure the combined oscillatory limit `2/√(Σ ωᵢ²)`.
pub fn stiff_dt_limits(
    structures: &[Structure],
    kernel: KernelKind,
    density: f64,
    h: f64,
) -> Vec<DtLimit> {
    let mut out = Vec::new();
    for s in structures {
        let c = &s.curve;
        let ctx = StabilityContext {
            density,
            h,
            kernel,
            ds_min: c.ds_min(),
        };
        let max = |v: Vec<f64>| v.into_iter().fold(0.0, f64::max);
        let mut osc = Vec::new();
        let mut push = |dt: f64, reason: String, oscillatory: bool, osc: &mut Vec<f64>| {
            if oscillatory {
                osc.push(dt);
            }
            out.push(DtLimit {
                dt,
                reason: format!("{}: {reason} (stiff scheme)", c.name),
            });
        };
        if let Some(l) = explicit_target_limit(c, &ctx) {
            push(l.dt, l.reason, true, &mut osc);
        }
        let t = max(c.per_point(|q| q.stretching));
        if t > 0.0 {
            let r = format!("stretching T = {t:.3e} dyn/cm: dt < ds √(m_f/T)");
            push(stretching_dt(t, &ctx), r, true, &mut osc);
        }
        if let Some(l) = explicit_damping_limit(c, s.penalty.as_ref(), &ctx) {
            push(l.dt, l.reason, false, &mut osc);
        }
        if let Some(p) = &s.penalty {
            let l = penalty_fluid_side_limit(p.k, &ctx);
            push(l.dt, l.reason, true, &mut osc);
        }
        if osc.len() > 1 {
            let w2: f64 = osc.iter().map(|dt| (2.0 / dt).powi(2)).sum();
            out.push(DtLimit {
                dt: 2.0 / w2.sqrt(),
                reason: format!(
                    "{}: combined oscillatory forces, dt < 2/√(Σ ωᵢ²) (stiff scheme)",
                    c.name
                ),
            });
        }
    }
    out
}

/// One [`StiffWall`] per structure under [`IbScheme::Stiff`], none otherwise; the assumed
/// mass `θ m_f` from the fluid's density, the mesh width and the kernel, θ and the smoothing
/// from `mobility` (`[ib] stiff_mobility`).
pub fn walls_for(
    scheme: IbScheme,
    mobility: StiffMobility,
    structures: &[Structure],
    kernel: KernelKind,
    fluid: &FluidSolver,
    point_smoothing: &[Vec<f64>],
) -> Vec<StiffWall> {
    if scheme != IbScheme::Stiff {
        return Vec::new();
    }
    let m_f = StiffWall::fluid_mass(fluid.params.density, fluid.grid.h(), kernel);
    structures
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let m_a = mobility.mass_fraction() * m_f;
            let mut wall = StiffWall::new(&s.curve, s.penalty.as_ref(), m_a);
            wall.mobility_smoothing = mobility.smoothing();
            if let Some(a) = point_smoothing.get(i).filter(|a| a.len() == s.curve.len()) {
                wall.point_smoothing = a.clone();
            }
            wall.saw_tooth_damping = mobility.saw_tooth_damping();
            wall
        })
        .collect()
}

pub mod mobility;
#[cfg(test)]
mod tests;
