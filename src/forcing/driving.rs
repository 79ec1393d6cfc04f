//! Driving regions (Eq. 15): `f₀ = α (u₀ − u)` on the faces inside a rectangle Ω₀.
//!
//! **Time integration.** Alone, `ρ ∂u/∂t = α (u₀(t) − u)` relaxes `u` towards `u₀` with the time
//! constant `ρ/α`. Forward Euler needs `α Δt/ρ < 2` (and `< 1` not to overshoot). We integrate
//! the term exactly instead, together with the step's other terms `a` held constant
//! (exponential Euler, `src/fluid/relaxation.rs`): a region hands the fluid, for each of its
//! faces, the target `u₀(t_eff)` and the factors
//! ```text
//! 1 − E,  φ₁ = (1 − E)/(λΔt),    E = e^{−λΔt},  λ = α/ρ,
//! t_eff = tⁿ + θ Δt,   θ = 1/(1 − E) − 1/(λΔt)   (θ ∈ [½, 1)),
//! ```
//! and the predictor sets `u* = uⁿ + (u₀ − uⁿ)(1 − E) + Δt a φ₁`: for a `u₀` linear in time
//! over the step and a constant `a` the exact solution (θ is where the exact solution
//! samples `u₀`). Properties: the deviation `u − u₀` is multiplied by `E ∈ (0, 1)` each step,
//! so the term is unconditionally stable and never overshoots (`dt_limit` is `None`); inside
//! Ω₀ the velocity sits `a/λ` from `u₀` at any Δt, as in the continuous equation; for
//! `λΔt → 0` the update tends to the time-centred `α(u₀(t^{n+½}) − u^{n+½})`.
//!
//! Until 2026-12-19 the region added the equivalent force `ρ (u₀ − uⁿ)(1 − E)/Δt` computed
//! from `uⁿ` alone. In the stiff limit that sets `u* = u₀ + Δt a`: the pumps sat `Δt|∇p|/ρ`
//! off their target, and the vessel's figures were first order in Δt (docs/ib.md §8).

use crate::analysis::exact::Womersley;
use crate::boundary::waveform::Waveform;
use crate::fluid::Relaxation;
use crate::grid::Grid;
use crate::ib::DtLimit;
use std::sync::Arc;

/// The desired velocity `u₀(x, y, t)` (cm/s). Plain data (no captured state), so a region
/// is resolved once in the model and cloned into each run.
#[derive(Clone)]
pub enum DesiredVelocity {
    /// Any field.
    Field(Arc<dyn Fn(f64, f64, f64) -> [f64; 2] + Send + Sync>),
    /// The exact 2D Womersley profile along y, `u₀ = (0, w(x, t))`.
    Womersley(Womersley),
    /// The paper's Eq. (16): `u₀ = (0, −s(t) g(x))`, `g = 1 − ((x − x_c)/R)²` clipped at 0,
    /// with `s` the downstream centre speed (the blood flows towards −y).
    ParabolicY {
        x_c: f64,
        half_width: f64,
        downstream: CenterSpeed,
    },
}

/// The downstream centre speed of a parabolic region (cm/s).
#[derive(Clone, Debug)]
pub enum CenterSpeed {
    /// Read from a waveform (Ω_up: the inlet waveform).
    Waveform(Waveform),
    /// Set between steps by a controller (Ω_dw: the pressure feedback).
    Controlled(f64),
}

impl CenterSpeed {
    pub fn at(&self, t: f64) -> f64 {
        match self {
            CenterSpeed::Waveform(w) => w.value(t),
            CenterSpeed::Controlled(s) => *s,
        }
    }
}

impl std::fmt::Debug for DesiredVelocity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DesiredVelocity::Field(_) => f.write_str("Field(..)"),
            DesiredVelocity::Womersley(w) => f.debug_tuple("Womersley").field(w).finish(),
            DesiredVelocity::ParabolicY {
                x_c,
                half_width,
                downstream,
            } => f
                .debug_struct("ParabolicY")
                .field("x_c", x_c)
                .field("half_width", half_width)
                .field("downstream", downstream)
                .finish(),
        }
    }
}

impl DesiredVelocity {
    pub fn at(&self, x: f64, y: f64, t: f64) -> [f64; 2] {
        self.at_time(t)(x, y)
    }

    /// The desired velocity at time t as a function of position: a waveform is evaluated
    /// once for all the points asked for, not per face (it was ≈ 1 % of a 32×128 step).
    pub fn at_time(&self, t: f64) -> impl Fn(f64, f64) -> [f64; 2] + '_ {
        let speed = match self {
            DesiredVelocity::ParabolicY { downstream, .. } => downstream.at(t),
            _ => 0.0,
        };
        move |x, y| match self {
            DesiredVelocity::Field(f) => f(x, y, t),
            DesiredVelocity::Womersley(w) => [0.0, w.v(x, t)],
            DesiredVelocity::ParabolicY {
                x_c, half_width, ..
            } => {
                // The downward parabolic profile of centre speed `speed`.
                let z = (x - x_c) / half_width;
                [0.0, -speed * (1.0 - z * z).max(0.0)]
            }
        }
    }
}

/// A rectangle of faces driven towards a desired velocity with strength α (g/(cm³·s)).
#[derive(Clone, Debug)]
pub struct DrivingRegion {
    pub name: String,
    /// `[[x_lo, x_hi], [y_lo, y_hi]]` (cm); a face belongs when `lo ≤ pos < hi` on both axes.
    pub rect: [[f64; 2]; 2],
    pub alpha: f64,
    pub desired: DesiredVelocity,
    /// Storage index `[row, col]` and position of each driven u-face and v-face.
    u_faces: Vec<([usize; 2], [f64; 2])>,
    v_faces: Vec<([usize; 2], [f64; 2])>,
}

impl DrivingRegion {
    pub fn new(
        name: &str,
        grid: &Grid,
        rect: [[f64; 2]; 2],
        alpha: f64,
        desired: DesiredVelocity,
    ) -> Self {
        let inside = |p: (f64, f64)| {
            p.0 >= rect[0][0] && p.0 < rect[0][1] && p.1 >= rect[1][0] && p.1 < rect[1][1]
        };
        // On a periodic axis only the canonical faces 0..n−1 are driven; the duplicate face n
        // is copied after (the solver keeps two equal copies).
        let iu = if grid.periodic_x {
            grid.nx
        } else {
            grid.nx + 1
        };
        let jv = if grid.periodic_y {
            grid.ny
        } else {
            grid.ny + 1
        };
        let mut u_faces = Vec::new();
        for j in 0..grid.ny {
            for i in 0..iu {
                let p = grid.u_face(i, j);
                if inside(p) {
                    u_faces.push(([j + 1, i + 1], [p.0, p.1]));
                }
            }
        }
        let mut v_faces = Vec::new();
        for j in 0..jv {
            for i in 0..grid.nx {
                let p = grid.v_face(i, j);
                if inside(p) {
                    v_faces.push(([j + 1, i + 1], [p.0, p.1]));
                }
            }
        }
        DrivingRegion {
            name: name.to_string(),
            rect,
            alpha,
            desired,
            u_faces,
            v_faces,
        }
    }

    /// Number of driven (u, v) faces.
    pub fn face_counts(&self) -> (usize, usize) {
        (self.u_faces.len(), self.v_faces.len())
    }

    /// `(1 − E)/Δt` and `θ` of the exact integration (see the module notes).
    pub fn factors(&self, dt: f64, density: f64) -> (f64, f64) {
        let x = self.alpha * dt / density;
        if x <= 0.0 {
            return (0.0, 0.5);
        }
        let one_minus_e = -(-x).exp_m1();
        // θ = 1/(1 − e^{−x}) − 1/x loses digits for small x: use its series there.
        let theta = if x < 1e-3 {
            0.5 + x / 12.0 - x * x * x / 720.0
        } else {
            1.0 / one_minus_e - 1.0 / x
        };
        (one_minus_e / dt, theta)
    }

    /// Lists this region's faces for the step tⁿ → tⁿ + Δt in `out`: targets at t_eff and the
    /// exact-integration factors (see the module notes).
    pub fn add_relaxation(&self, t: f64, dt: f64, density: f64, out: &mut Relaxation) {
        let x = self.alpha * dt / density;
        if x <= 0.0 {
            return;
        }
        let (rate, theta) = self.factors(dt, density);
        let (decay, te) = (rate * dt, t + theta * dt);
        let phi1 = decay / x;
        let desired = self.desired.at_time(te);
        for (comp, faces) in [&self.u_faces, &self.v_faces].into_iter().enumerate() {
            for &(at, p) in faces {
                out.push(comp, at, desired(p[0], p[1])[comp], decay, phi1);
            }
        }
    }

    /// Sets the centre speed of a controlled parabolic region (no effect on other kinds).
    pub fn set_controlled_speed(&mut self, speed: f64) {
        if let DesiredVelocity::ParabolicY {
            downstream: CenterSpeed::Controlled(s),
            ..
        } = &mut self.desired
        {
            *s = speed;
        }
    }

    /// The controlled centre speed, if this region has one.
    pub fn controlled_speed(&self) -> Option<f64> {
        match &self.desired {
            DesiredVelocity::ParabolicY {
                downstream: CenterSpeed::Controlled(s),
                ..
            } => Some(*s),
            _ => None,
        }
    }

    /// No explicit limit: the exact integration is unconditionally stable (listed by `check`
    /// so that the absence of a limit is stated, not assumed).
    pub fn dt_limit(&self) -> Option<DtLimit> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The factors make the relaxation exact for ρ u' = α (u₀(t) − u) with u₀ = a + b t
    /// (`src/fluid/relaxation.rs` tests the update with the other terms): at small and huge α
    /// the listed target and decay give the exact solution.
    #[test]
    fn exact_relaxation_with_linear_target() {
        let grid = Grid::new([0.0, 1.0], [0.0, 1.0], [4, 4], [true, true]);
        for alpha in [1e-3, 0.7, 50.0, 1e9] {
            let (a, b, rho, dt, t0, u_n) = (0.3, 2.0, 1.05, 0.1, 0.4, -1.0);
            let reg = DrivingRegion::new(
                "r",
                &grid,
                [[0.0, 1.0], [0.0, 1.0]],
                alpha,
                DesiredVelocity::Field(Arc::new(move |_, _, t| [a + b * t, 0.0])),
            );
            assert_eq!(reg.face_counts(), (16, 16));
            let (rate, theta) = reg.factors(dt, rho);
            let u0 = a + b * (t0 + theta * dt);
            let got = u_n + (u0 - u_n) * rate * dt;
            let lam = alpha / rho;
            let e = (-lam * dt).exp();
            // Exact: u(t) = u₀(t) − b/λ + C e^{−λ(t − t0)}.
            let c = u_n - (a + b * t0) + b / lam;
            let exact = a + b * (t0 + dt) - b / lam + c * e;
            assert!(
                (got - exact).abs() < 1e-9,
                "alpha {alpha}: {got} vs {exact}"
            );
        }
    }
}
