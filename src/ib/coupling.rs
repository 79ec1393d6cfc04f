//! The immersed-boundary time integrator: couples Lagrangian structures to the fluid step.
//!
//! Two formally second-order schemes (docs/ib.md §7):
//! - [`IbScheme::Midpoint`] (default, one fluid solve per step):
//!   `Uⁿ = J(Xⁿ)uⁿ`, `X^{n+½} = Xⁿ + (Δt/2)Uⁿ`, forces at `X^{n+½}`, fluid n → n+1 with
//!   `S(X^{n+½})F^{n+½}`, then `X^{n+1} = Xⁿ + Δt J(X^{n+½})(uⁿ + u^{n+1})/2`.
//! - [`IbScheme::PaperTwoStep`] (Peskin–McQueen / Lai–Peskin, the paper's steps A–F):
//!   the same force at n+½, but a preliminary fluid half step (first order, on a scratch
//!   solver that is reset to the main state each step) gives `u^{n+½}`, and
//!   `X^{n+1} = Xⁿ + Δt J(X^{n+½})u^{n+½}`. Two fluid solves per step.
//!
//! Massive points advance by drift–kick–drift around `X^{n+½}` in both schemes
//! ([`PenaltyMass::predict_half`] / [`PenaltyMass::advance`]).

use super::curve::Curve;
use super::forces::LagrangianForce;
use super::kernels::KernelKind;
use super::stability::{binding, DtLimit, StabilityContext};
use super::transfer::{SpreadFootprint, SpreadStrategy, TransferGrid, TransferScratch};
use crate::fluid::{FluidError, FluidSolver, SolverParams, StepStats};
use crate::grid::{BoundaryConditions, Side, StaggeredVelocity};
use crate::phase_times::{Phase, PhaseTimer};

mod state;
pub use super::scheme::IbScheme;
use super::stiff::StiffMobility;
use super::structure::coupling_points;
pub use super::structure::Structure;
pub use state::IbState;

/// Why a coupled step failed. Each variant names the structure, point and step so a long run
/// stops with a message that says where to look.
#[derive(Debug, thiserror::Error)]
pub enum IbError {
    #[error(
        "structure \"{structure}\" point {point}: non-finite {what} ({value:?}) at step {step}"
    )]
    NonFinite {
        structure: String,
        point: usize,
        what: &'static str,
        value: [f64; 2],
        step: usize,
    },
    #[error(
        "structure \"{structure}\" point {point} left the domain at step {step}: \
         position ({:.6}, {:.6}) outside [{:.6}, {:.6}] × [{:.6}, {:.6}]",
        position[0], position[1], bounds[0], bounds[1], bounds[2], bounds[3]
    )]
    LeftDomain {
        structure: String,
        point: usize,
        position: [f64; 2],
        bounds: [f64; 4],
        step: usize,
    },
    #[error(transparent)]
    Stiff(#[from] super::stiff::StiffError),
    #[error("fluid step failed at IB step {step}: {source}")]
    Fluid {
        step: usize,
        #[source]
        source: FluidError,
    },
}

/// What one coupled step did.
#[derive(Clone, Debug, Default)]
pub struct IbStepStats {
    /// Statistics of the (final) fluid solve.
    pub fluid: StepStats,
    /// Fluid solves used (1 for Midpoint, 2 for PaperTwoStep).
    pub fluid_solves: usize,
    /// Largest |dX/dt| over all points this step (cm/s).
    pub max_point_speed: f64,
    /// Largest |Y − X| over all massive points after the step (cm).
    pub max_penalty_separation: f64,
    /// Where it is attained: (structure index, point index); `None` without massive points.
    pub max_penalty_separation_at: Option<(usize, usize)>,
}

/// The immersed structures, the kernel and transfer geometry, and every buffer a coupled step
/// needs (allocated once in [`IbSystem::new`]).
pub struct IbSystem {
    pub structures: Vec<Structure>,
    pub kernel: KernelKind,
    pub transfer: TransferGrid,
    pub scheme: IbScheme,
    pub spread_strategy: SpreadStrategy,
    scratch: TransferScratch,
    /// `S(X^{n+½})F^{n+½}` (+ the extra Eulerian force), dyn/cm³.
    force: StaggeredVelocity,
    /// Per structure, the faces its last spread wrote; `force_is_spreads`: `force` holds
    /// nothing else (no extra force), so clearing those faces clears it.
    footprints: Vec<SpreadFootprint>,
    force_is_spreads: bool,
    /// The fluid used for the preliminary half step of `PaperTwoStep`.
    half_fluid: Option<FluidSolver>,
    /// Boundary data at n+½ for the half step (mean of n and n+1).
    bc_half: Option<BoundaryConditions>,
    /// Completed coupled steps.
    pub steps: usize,
    /// One implicit-bending filter per structure under [`IbScheme::Stiff`] (else empty).
    pub stiff: Vec<super::stiff::StiffWall>,
    /// Off except in `ibvessel bench step`; the fluid solves time themselves.
    pub timer: PhaseTimer,
}

/// Whether the normal faces on each side carry unknowns for the transfer operators: a side
/// counts as an outlet only when *every* face on it is a pressure face. A side mixing outlet
/// and wall faces is treated as a wall, so force near it folds onto interior faces instead of
/// landing on prescribed faces the fluid ignores (no force is lost either way it is folded).
pub fn normal_faces_active(bc: &BoundaryConditions) -> [[bool; 2]; 2] {
    let all_out = |s: Side| {
        let side = bc.side(s);
        !side.kinds.is_empty() && side.kinds.iter().all(|k| k.is_pressure())
    };
    [
        [all_out(Side::West), all_out(Side::East)],
        [all_out(Side::South), all_out(Side::North)],
    ]
}

impl IbSystem {
    /// Structures coupled to `fluid` (its grid and boundary kinds fix the transfer geometry).
    /// `solver` is used only by `PaperTwoStep`, for the scratch fluid of the half step (the
    /// fluid solver does not expose its own settings).
    pub fn new(
        structures: Vec<Structure>,
        kernel: KernelKind,
        scheme: IbScheme,
        fluid: &FluidSolver,
        solver: &SolverParams,
    ) -> Result<Self, IbError> {
        let transfer = TransferGrid::new(&fluid.grid, normal_faces_active(fluid.boundary()));
        let (half_fluid, bc_half) = match scheme {
            IbScheme::Midpoint | IbScheme::Stiff => (None, None),
            IbScheme::PaperTwoStep => {
                let f = FluidSolver::new(
                    fluid.grid.clone(),
                    fluid.boundary().clone(),
                    fluid.params.clone(),
                    solver.clone(),
                )
                .map_err(|source| IbError::Fluid { step: 0, source })?;
                (Some(f), Some(fluid.boundary().clone()))
            }
        };
        let mut scratch = TransferScratch::new();
        // Warm the stencil buffer to the largest structure so the loop never allocates.
        let n_max = structures.iter().map(|s| s.curve.len()).max().unwrap_or(0);
        if n_max > 0 {
            let (mut fu, mut fv) = (fluid.grid.u_array(), fluid.grid.v_array());
            let pts = vec![[fluid.grid.x0, fluid.grid.y0]; n_max];
            let zero = vec![[0.0; 2]; n_max];
            let ds = vec![0.0; n_max];
            transfer.spread_with(
                kernel.kernel(),
                &pts,
                &zero,
                &ds,
                fu.view_mut(),
                fv.view_mut(),
                &mut scratch,
                SpreadStrategy::default(),
            );
        }
        Ok(IbSystem {
            stiff: super::stiff::walls_for(
                scheme,
                StiffMobility::default(),
                &structures,
                kernel,
                fluid,
                &[],
            ),
            structures,
            kernel,
            transfer,
            scheme,
            spread_strategy: SpreadStrategy::default(),
            scratch,
            force: StaggeredVelocity::zeros(&fluid.grid),
            footprints: Vec::new(),
            force_is_spreads: true,
            half_fluid,
            bc_half,
            steps: 0,
            timer: PhaseTimer::default(),
        })
    }

    /// The stiff filter with `mobility` along the walls (`[ib] stiff_mobility`; [`Self::new`]
    /// takes the default) and, per curve, the weights of its smoothing point by point
    /// (`point_smoothing`, the model's resolved ones; empty: the mobility's uniform weight).
    /// Nothing changes under the other schemes.
    pub fn with_stiff_mobility(
        mut self,
        mobility: StiffMobility,
        point_smoothing: &[Vec<f64>],
        fluid: &FluidSolver,
    ) -> Self {
        let (scheme, kernel) = (self.scheme, self.kernel);
        self.stiff = super::stiff::walls_for(
            scheme,
            mobility,
            &self.structures,
            kernel,
            fluid,
            point_smoothing,
        );
        self
    }

    /// Convenience: one [`Structure::new`] per curve, all with the same penalty stiffness.
    pub fn from_curves(
        curves: Vec<Curve>,
        kernel: KernelKind,
        scheme: IbScheme,
        penalty_k: Option<f64>,
        fluid: &FluidSolver,
        solver: &SolverParams,
    ) -> Result<Self, IbError> {
        let structures = curves
            .into_iter()
            .map(|c| Structure::new(c, penalty_k))
            .collect();
        Self::new(structures, kernel, scheme, fluid, solver)
    }

    /// The Eulerian force of the last step (spread IB force + extra force), dyn/cm³.
    pub fn eulerian_force(&self) -> &StaggeredVelocity {
        &self.force
    }

    /// Advances structures and fluid from tⁿ to tⁿ⁺¹. `extra_force` (dyn/cm³ at n+½, e.g. a
    /// body force or the driving regions) is added to the spread IB force.
    pub fn step(
        &mut self,
        fluid: &mut FluidSolver,
        dt: f64,
        bc_next: &BoundaryConditions,
        extra_force: Option<&StaggeredVelocity>,
    ) -> Result<IbStepStats, IbError> {
        let step = self.steps + 1;
        let mut stats = IbStepStats::default();
        self.timer.begin();
        self.forces_at_half(fluid, dt)?;
        self.spread_forces(extra_force);
        self.timer.lap(Phase::Spreading);
        let fluid_step = match self.scheme {
            IbScheme::Midpoint | IbScheme::Stiff => self.midpoint_fluid(fluid, dt, bc_next),
            IbScheme::PaperTwoStep => self.two_step_fluid(fluid, dt, bc_next),
        };
        (stats.fluid, stats.fluid_solves) =
            fluid_step.map_err(|source| IbError::Fluid { step, source })?;
        self.advance_structures(fluid, dt, step, &mut stats)?;
        self.timer.lap(Phase::Structures);
        self.steps = step;
        Ok(stats)
    }

    /// `Uⁿ = J(Xⁿ)uⁿ`, `X^{n+½}` and the force density `F^{n+½}` of every structure (under
    /// the stiff scheme, filtered through its implicit bending).
    fn forces_at_half(&mut self, fluid: &FluidSolver, dt: f64) -> Result<(), IbError> {
        let kernel = self.kernel.kernel();
        for (i, s) in self.structures.iter_mut().enumerate() {
            s.refresh_at_now();
            // The stencils at Xⁿ first (the slot is rewritten at X^{n+½} below): gathering from
            // stored stencils lets the interpolation prefetch the rows of the points ahead.
            let at_now = coupling_points(&s.tethered, &s.at_now, &s.curve.x);
            self.transfer.stencils_into(kernel, at_now, &mut s.stencils);
            let (u, v) = (fluid.vel.u.view(), fluid.vel.v.view());
            self.transfer
                .interpolate_with(kernel, &s.stencils, u, v, &mut s.u_now);
            self.timer.lap(Phase::Interpolation);
            s.half_step_forces(dt);
            let at_half = coupling_points(&s.tethered, &s.at_half, &s.x_half);
            self.transfer
                .stencils_into(kernel, at_half, &mut s.stencils);
            if let Some(w) = self.stiff.get_mut(i) {
                let (p, x, u) = (s.penalty.as_ref(), &s.x_half, &s.xdot);
                w.correct_forces(&s.curve, p, x, u, &mut s.force, dt)?;
            }
            self.timer.lap(Phase::IbForces);
        }
        Ok(())
    }

    /// Midpoint: one fluid solve n → n+1 with the n+½ force; the wall velocity is the mean
    /// of `J(X^{n+½})uⁿ` and `J(X^{n+½})u^{n+1}`.
    fn midpoint_fluid(
        &mut self,
        fluid: &mut FluidSolver,
        dt: f64,
        bc_next: &BoundaryConditions,
    ) -> Result<(StepStats, usize), FluidError> {
        let kernel = self.kernel.kernel();
        let old = HalfSlot::Old;
        interpolate_at_half(
            &self.transfer,
            kernel,
            &fluid.vel,
            &mut self.structures,
            old,
        );
        self.timer.lap(Phase::Interpolation);
        let stats = fluid.step(dt, Some(&self.force), bc_next)?;
        self.timer.begin();
        let new = HalfSlot::New;
        interpolate_at_half(
            &self.transfer,
            kernel,
            &fluid.vel,
            &mut self.structures,
            new,
        );
        for s in &mut self.structures {
            for k in 0..s.curve.len() {
                let (a, b) = (s.u_mid_old[k], s.u_mid_new[k]);
                s.u_mid_new[k] = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
            }
        }
        self.timer.lap(Phase::Interpolation);
        Ok((stats, 1))
    }

    /// The paper's two substeps: a preliminary first-order fluid solve n → n+½ from the
    /// current state (`set_velocity` clears the multistep history, so the scratch takes an
    /// Euler convection step, as the paper's preliminary substep does) gives `u^{n+½}` for
    /// the wall velocity; then the final substep n → n+1 with the n+½ force.
    fn two_step_fluid(
        &mut self,
        fluid: &mut FluidSolver,
        dt: f64,
        bc_next: &BoundaryConditions,
    ) -> Result<(StepStats, usize), FluidError> {
        let kernel = self.kernel.kernel();
        let half = self.half_fluid.as_mut().expect("half-step fluid built");
        let bc_half = self.bc_half.as_mut().expect("half-step boundary built");
        average_bc(bc_half, fluid.boundary(), bc_next);
        half.set_velocity(&fluid.vel);
        half.set_pressure(&fluid.p);
        half.step(0.5 * dt, Some(&self.force), bc_half)?;
        self.timer.lap(Phase::HalfStepFluid);
        let new = HalfSlot::New;
        interpolate_at_half(&self.transfer, kernel, &half.vel, &mut self.structures, new);
        self.timer.lap(Phase::Interpolation);
        let stats = fluid.step(dt, Some(&self.force), bc_next)?;
        self.timer.begin();
        Ok((stats, 2))
    }

    /// `X^{n+1} = Xⁿ + Δt U^{n+½}`, the massive points, the velocity history, and the checks
    /// that every point is finite and inside the domain.
    fn advance_structures(
        &mut self,
        fluid: &FluidSolver,
        dt: f64,
        step: usize,
        stats: &mut IbStepStats,
    ) -> Result<(), IbError> {
        let g = &fluid.grid;
        let bounds = [g.x0, g.x1(), g.y0, g.y1()];
        let (px, py) = (g.periodic_x, g.periodic_y);
        for (i, s) in self.structures.iter_mut().enumerate() {
            // The fastest point by |U|² and one `hypot` for it: a `hypot` per point was 1 % of
            // a 32×128 step.
            if let Some(w) = self.stiff.get_mut(i) {
                w.damp_saw_tooth(&mut s.u_mid_new);
            }
            let mut fastest = [0.0, 0.0];
            let mut fastest_sq = 0.0;
            for k in 0..s.curve.len() {
                let u = s.u_mid_new[k];
                let x = &mut s.curve.x[k];
                *x = [x[0] + dt * u[0], x[1] + dt * u[1]];
                let sq = u[0] * u[0] + u[1] * u[1];
                if sq > fastest_sq {
                    (fastest, fastest_sq) = (u, sq);
                }
            }
            stats.max_point_speed = stats.max_point_speed.max(fastest[0].hypot(fastest[1]));
            if let Some(p) = s.penalty.as_mut() {
                match self.stiff.get(i) {
                    Some(w) => super::stiff::advance_penalty(p, w, &s.x_half, dt),
                    None => p.advance(&s.x_half, dt),
                }
                let (sep, k) = p.max_separation_at(&s.curve.x);
                let worst = stats.max_penalty_separation;
                if stats.max_penalty_separation_at.is_none() || sep.is_nan() || sep > worst {
                    stats.max_penalty_separation = sep;
                    stats.max_penalty_separation_at = Some((i, k));
                }
            }
            std::mem::swap(&mut s.u_prev, &mut s.u_now);
            s.has_prev = true;
            check_structure(s, bounds, px, py, step)?;
        }
        Ok(())
    }

    /// `force = S(X^{n+½})F^{n+½} + extra`.
    fn spread_forces(&mut self, extra: Option<&StaggeredVelocity>) {
        let n = self.structures.len();
        match extra {
            Some(e) => {
                self.force.u.assign(&e.u);
                self.force.v.assign(&e.v);
            }
            // Only the last spreads' faces are non-zero: clear those (a few per row and wall).
            None if self.force_is_spreads && self.footprints.len() == n => {
                let (fu, fv) = (self.force.u.view_mut(), self.force.v.view_mut());
                self.transfer.clear_footprints(&self.footprints, fu, fv);
            }
            None => {
                self.force.u.fill(0.0);
                self.force.v.fill(0.0);
            }
        }
        self.force_is_spreads = extra.is_none();
        self.footprints.resize_with(n, SpreadFootprint::default);
        let kernel = self.kernel.kernel();
        let n_rows = self.transfer.storage_rows();
        for (s, footprint) in self.structures.iter().zip(&mut self.footprints) {
            self.transfer.spread_with_stencils(
                kernel,
                &s.stencils,
                &s.force,
                &s.curve.ds,
                self.force.u.view_mut(),
                self.force.v.view_mut(),
                &mut self.scratch,
                self.spread_strategy,
            );
            footprint.record(&s.stencils, kernel.support(), n_rows);
        }
    }

    /// Explicit time-step limits of every force on every structure (reasons prefixed with the
    /// structure's name), plus, per structure with more than one oscillatory force, the
    /// combined limit `2/√(Σ ωᵢ²)`: forces acting on the same points add their stiffnesses
    /// (docs/model.md A10). See [`Self::binding_dt_limit`] for the smallest.
    pub fn dt_limits(&self, density: f64, h: f64) -> Vec<DtLimit> {
        let mut out = Vec::new();
        for s in &self.structures {
            let ctx = StabilityContext {
                density,
                h,
                kernel: self.kernel,
                ds_min: s.curve.ds_min(),
            };
            let mut own: Vec<(bool, DtLimit)> = s
                .forces
                .iter()
                .filter_map(|f| f.dt_limit(&ctx).map(|l| (f.name() != "damping", l)))
                .collect();
            if let Some(p) = &s.penalty {
                if let Some(l) = p.dt_limit(&ctx) {
                    own.push((true, l));
                }
            }
            let osc: Vec<f64> = own.iter().filter(|(o, _)| *o).map(|(_, l)| l.dt).collect();
            for (_, l) in &own {
                out.push(DtLimit {
                    dt: l.dt,
                    reason: format!("{}: {}", s.curve.name, l.reason),
                });
            }
            if osc.len() > 1 {
                let w2: f64 = osc.iter().map(|dt| (2.0 / dt).powi(2)).sum();
                out.push(DtLimit {
                    dt: 2.0 / w2.sqrt(),
                    reason: format!(
                        "{}: combined oscillatory forces, dt < 2/√(Σ ωᵢ²)",
                        s.curve.name
                    ),
                });
            }
        }
        out
    }

    /// The smallest of [`Self::dt_limits`].
    pub fn binding_dt_limit(&self, density: f64, h: f64) -> Option<DtLimit> {
        binding(&self.dt_limits(density, h)).cloned()
    }
}

/// `out = (a + b)/2` on every boundary value (no allocation).
fn average_bc(out: &mut BoundaryConditions, a: &BoundaryConditions, b: &BoundaryConditions) {
    for side in Side::ALL {
        let (o, sa, sb) = (out.side_mut(side), a.side(side), b.side(side));
        let avg = |o: &mut [f64], x: &[f64], y: &[f64]| {
            for ((o, x), y) in o.iter_mut().zip(x).zip(y) {
                *o = 0.5 * (x + y);
            }
        };
        avg(
            &mut o.normal_velocity,
            &sa.normal_velocity,
            &sb.normal_velocity,
        );
        avg(
            &mut o.tangential_velocity,
            &sa.tangential_velocity,
            &sb.tangential_velocity,
        );
        avg(&mut o.pressure, &sa.pressure, &sb.pressure);
        avg(
            &mut o.tangential_ghost_ratio,
            &sa.tangential_ghost_ratio,
            &sb.tangential_ghost_ratio,
        );
    }
}

fn check_structure(
    s: &Structure,
    bounds: [f64; 4],
    periodic_x: bool,
    periodic_y: bool,
    step: usize,
) -> Result<(), IbError> {
    let name = || s.curve.name.clone();
    for (k, (x, u)) in s.curve.x.iter().zip(&s.u_mid_new).enumerate() {
        if !(u[0].is_finite() && u[1].is_finite()) {
            return Err(IbError::NonFinite {
                structure: name(),
                point: k,
                what: "velocity",
                value: *u,
                step,
            });
        }
        if !(x[0].is_finite() && x[1].is_finite()) {
            return Err(IbError::NonFinite {
                structure: name(),
                point: k,
                what: "position",
                value: *x,
                step,
            });
        }
        let out_x = !periodic_x && (x[0] < bounds[0] || x[0] > bounds[1]);
        let out_y = !periodic_y && (x[1] < bounds[2] || x[1] > bounds[3]);
        if out_x || out_y {
            return Err(IbError::LeftDomain {
                structure: name(),
                point: k,
                position: *x,
                bounds,
                step,
            });
        }
    }
    if let Some(p) = &s.penalty {
        for (k, y) in p.y.iter().enumerate() {
            if !(y[0].is_finite() && y[1].is_finite()) {
                return Err(IbError::NonFinite {
                    structure: name(),
                    point: k,
                    what: "massive position",
                    value: *y,
                    step,
                });
            }
        }
    }
    Ok(())
}

/// Which midpoint-velocity buffer of a structure receives an interpolation.
#[derive(Clone, Copy)]
enum HalfSlot {
    Old,
    New,
}

/// `J(X^{n+½}) u` for every structure, into its `u_mid_old` or `u_mid_new`.
fn interpolate_at_half(
    transfer: &TransferGrid,
    kernel: &dyn crate::ib::kernels::Kernel,
    vel: &StaggeredVelocity,
    structures: &mut [Structure],
    slot: HalfSlot,
) {
    for s in structures {
        let out = match slot {
            HalfSlot::Old => &mut s.u_mid_old,
            HalfSlot::New => &mut s.u_mid_new,
        };
        transfer.interpolate_with(kernel, &s.stencils, vel.u.view(), vel.v.view(), out);
    }
}
