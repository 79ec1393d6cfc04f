//! The incompressible Navier–Stokes solver on the MAC grid.
//!
//! One step is an incremental pressure-correction projection (Brown, Cortez & Minion 2001,
//! the "p-m II" variant): Adams–Bashforth 2 convection, Crank–Nicolson (or AB2 explicit)
//! viscosity, the lagged pressure gradient `∇p^{n−½}` in the predictor, the tangential slip
//! correction `u*·τ = u_b·τ + (Δt/ρ)∇φⁿ·τ` at prescribed-velocity sides, a Poisson solve for
//! the increment φ, and the pressure update `p^{n+½} = p^{n−½} + φ − (νΔt/2)∇²φ`. Velocity is
//! second order in time; so is the pressure away from the first step.

pub mod bench;
mod component;
mod convection;
mod helmholtz;
mod limiter;
mod outlets;
mod params;
mod predictor;
mod projection;
mod relaxation;
mod row_blocks;
mod state;
mod viscous;

pub use component::ComponentFrame;
pub use convection::ConvectionScheme;
pub use params::{
    FluidError, FluidParams, PressureSolver, SolverParams, StepStats, ViscousTreatment,
};
pub use projection::{divergence, max_divergence};
pub use relaxation::Relaxation;
pub use state::FluidState;

use crate::grid::{BoundaryConditions, Grid, Side, StaggeredVelocity};
use crate::multigrid::{MgParams, Multigrid, SolveStats};
use crate::phase_times::{Phase, PhaseTimer};
use crate::poisson_fft::FftPoisson;
use component::{fill_ghosts, max_magnitude_outside_free};
use helmholtz::*;
use ndarray::{s, Array2, ArrayView2, ArrayViewMut2};
use row_blocks::RowBlocks;

/// Boundary pressure per face of each side, `[west, east, south, north]`.
type SideValues = [Vec<f64>; 4];

fn side_values(f: impl Fn(Side) -> Vec<f64>) -> SideValues {
    [f(Side::West), f(Side::East), f(Side::South), f(Side::North)]
}

fn as_slices(v: &SideValues) -> [&[f64]; 4] {
    [&v[0], &v[1], &v[2], &v[3]]
}

/// The fluid state and every buffer a step needs (allocated once).
pub struct FluidSolver {
    pub grid: Grid,
    pub params: FluidParams,
    solver: SolverParams,
    /// Boundary data at the current time level n.
    bc: BoundaryConditions,
    /// Velocity at time level n.
    pub vel: StaggeredVelocity,
    /// Pressure at n − ½ (dyn/cm²), with ghosts.
    pub p: Array2<f64>,
    /// Latest pressure increment (warm start and slip correction).
    phi: Array2<f64>,
    /// Boundary pressure carried by `p` (at n − ½) and the normal strain at outlets (for the
    /// time-centred traction condition).
    /// Boundary pressure at n − ½ on outlet faces, and its next value (n + ½).
    p_boundary: SideValues,
    p_new: SideValues,
    /// φ on the boundary faces, `p_new − p_boundary`.
    phi_b: SideValues,
    /// ∂u_n/∂n next to outlet faces, this step's and the last step's.
    strain_now: SideValues,
    strain_prev: SideValues,
    has_strain_prev: bool,
    /// The explicit terms' Adams–Bashforth history `E = −N + νL` (explicit viscosity) or
    /// `−N` (Crank–Nicolson) at the free faces: Eⁿ⁻¹ when a step starts, rewritten in place
    /// with Eⁿ by the predictor.
    history: StaggeredVelocity,
    /// Whether `history` holds a previous step's terms (false from rest and after
    /// [`Self::set_velocity`]: the first step is forward Euler in them).
    has_history: bool,
    // Scratch.
    star: StaggeredVelocity,
    rhs: StaggeredVelocity,
    /// The Crank–Nicolson Helmholtz solve's scratch (empty until a step needs the solve).
    res: StaggeredVelocity,
    corr: StaggeredVelocity,
    /// The predictor's blocks of memory rows, with their scratch.
    blocks: RowBlocks,
    /// Boundary data at n + 1 with the slip-corrected tangential velocities.
    bc_star: BoundaryConditions,
    /// The pressure increment's right-hand side for multigrid (empty with the FFT solve).
    rhs_p: Array2<f64>,
    mg_p: Multigrid,
    fft: Option<FftPoisson>,
    /// Crank–Nicolson Helmholtz solvers for u and v, built for `helmholtz_dt`.
    mg_uv: Option<[Multigrid; 2]>,
    helmholtz_dt: f64,
    /// The faces the next step relaxes towards a target (driving regions), set before each
    /// step by whoever drives the flow; empty otherwise.
    pub relaxation: Relaxation,
    pub steps: usize,
    /// Off except in `ibvessel bench step`.
    pub timer: PhaseTimer,
}

impl FluidSolver {
    pub fn new(
        grid: Grid,
        bc: BoundaryConditions,
        params: FluidParams,
        solver: SolverParams,
    ) -> Result<Self, FluidError> {
        let mg_p = Multigrid::new(
            &projection::pressure_spec(&grid, &bc),
            mg_params(&solver, 0.0),
        )
        .map_err(|e| FluidError::Multigrid(format!("{e:?}")))?;
        let fft = match solver.pressure {
            PressureSolver::Fft => {
                if !(grid.periodic_x && grid.periodic_y) {
                    return Err(FluidError::FftNeedsPeriodic);
                }
                Some(FftPoisson::new(grid.nx, grid.ny, grid.hx, grid.hy))
            }
            PressureSolver::Multigrid => None,
        };
        let zeros = StaggeredVelocity::zeros(&grid);
        let blocks = RowBlocks::new(
            [zeros.u.ncols(), zeros.v.ncols()],
            [zeros.u.nrows(), zeros.v.nrows()],
            params.convection == Some(ConvectionScheme::Upwind),
        );
        let p_boundary = side_values(|s| bc.side(s).pressure.clone());
        let mut solver_state = FluidSolver {
            p: grid.cell_array(),
            phi: grid.cell_array(),
            // The FFT solve takes its right-hand side row by row (`project`).
            rhs_p: if fft.is_some() {
                Array2::zeros((0, 0))
            } else {
                grid.cell_array()
            },
            vel: zeros.clone(),
            history: zeros.clone(),
            has_history: false,
            star: zeros.clone(),
            rhs: zeros.clone(),
            // Only the Crank–Nicolson solve uses them: made with its solvers.
            res: StaggeredVelocity::empty(),
            corr: StaggeredVelocity::empty(),
            blocks,
            bc_star: bc.clone(),
            p_new: p_boundary.clone(),
            phi_b: p_boundary.clone(),
            strain_now: p_boundary.clone(),
            strain_prev: p_boundary.clone(),
            has_strain_prev: false,
            p_boundary,
            mg_p,
            fft,
            mg_uv: None,
            helmholtz_dt: 0.0,
            relaxation: Relaxation::default(),
            steps: 0,
            timer: PhaseTimer::default(),
            grid,
            params,
            solver,
            bc,
        };
        // Start the pressure at the level of the outlets: a jump between the prescribed
        // boundary pressure and the interior would act as an impulse on the first step.
        let outlet: Vec<f64> = Side::ALL
            .iter()
            .flat_map(|s| {
                let side = solver_state.bc.side(*s);
                side.kinds
                    .iter()
                    .zip(&side.pressure)
                    .filter(|(k, _)| k.is_pressure())
                    .map(|(_, p)| *p)
                    .collect::<Vec<_>>()
            })
            .collect();
        if !outlet.is_empty() {
            let level = outlet.iter().sum::<f64>() / outlet.len() as f64;
            solver_state.p.fill(level);
        }
        projection::fill_cell_ghosts(
            &solver_state.grid,
            &solver_state.bc,
            as_slices(&solver_state.p_boundary),
            &mut solver_state.p.view_mut(),
        );
        solver_state.fill_velocity_ghosts();
        Ok(solver_state)
    }

    pub fn boundary(&self) -> &BoundaryConditions {
        &self.bc
    }

    /// Kinematic viscosity ν = μ/ρ (cm²/s).
    pub fn nu(&self) -> f64 {
        self.params.viscosity / self.params.density
    }

    /// Sets the velocity (e.g. an initial condition); prescribed faces and ghosts follow the
    /// current boundary data. The history of the multistep terms is cleared.
    pub fn set_velocity(&mut self, vel: &StaggeredVelocity) {
        self.vel.u.assign(&vel.u);
        self.vel.v.assign(&vel.v);
        self.fill_velocity_ghosts();
        self.clear_history();
    }

    /// Forgets the explicit terms' history: the next step is forward Euler in them.
    fn clear_history(&mut self) {
        self.history.u.fill(0.0);
        self.history.v.fill(0.0);
        self.has_history = false;
    }

    /// Sets the pressure at n − ½.
    pub fn set_pressure(&mut self, p: &Array2<f64>) {
        self.p.assign(p);
        projection::fill_cell_ghosts(
            &self.grid,
            &self.bc,
            as_slices(&self.p_boundary),
            &mut self.p.view_mut(),
        );
    }

    /// Fills ghosts and prescribed faces of the velocity from the current boundary data.
    pub fn fill_velocity_ghosts(&mut self) {
        let fu = ComponentFrame::u(&self.grid, &self.bc);
        let fv = ComponentFrame::v(&self.grid, &self.bc);
        fill_ghosts(&mut self.vel.u.view_mut(), &fu);
        fill_ghosts(&mut self.vel.v.view_mut().reversed_axes(), &fv);
    }

    fn ensure_helmholtz(&mut self, dt: f64) -> Result<(), FluidError> {
        if !self
            .params
            .treats_viscosity(ViscousTreatment::CrankNicolson)
        {
            return Ok(());
        }
        if self.mg_uv.is_some() && self.helmholtz_dt == dt {
            return Ok(());
        }
        let c = 0.5 * self.nu() * dt;
        let base = mg_params(&self.solver, 0.0);
        let fu = ComponentFrame::u(&self.grid, &self.bc);
        let fv = ComponentFrame::v(&self.grid, &self.bc);
        let build = |f: &ComponentFrame| {
            Multigrid::new(&viscous::helmholtz_spec(f, 1.0, c), base)
                .map_err(|e| FluidError::Multigrid(format!("{e:?}")))
        };
        self.mg_uv = Some([build(&fu)?, build(&fv)?]);
        self.helmholtz_dt = dt;
        if self.corr.u.is_empty() {
            self.res = StaggeredVelocity::zeros(&self.grid);
            self.corr = StaggeredVelocity::zeros(&self.grid);
        }
        Ok(())
    }

    /// Advances from tⁿ to tⁿ⁺¹ = tⁿ + dt.
    ///
    /// `force` is the body-force density at t^{n+½} on the faces (dyn/cm³), `bc_next` the
    /// boundary data at tⁿ⁺¹ (same kinds as the current ones; values may change).
    /// Advances the fluid from tⁿ to tⁿ⁺¹ with the body force `force` (dyn/cm³ at n + ½)
    /// and the boundary data `bc_next` at n + 1.
    pub fn step(
        &mut self,
        dt: f64,
        force: Option<&StaggeredVelocity>,
        bc_next: &BoundaryConditions,
    ) -> Result<StepStats, FluidError> {
        self.ensure_helmholtz(dt)?;
        let mut stats = StepStats {
            helmholtz_converged: true,
            ..StepStats::default()
        };
        self.timer.begin();
        self.explicit_terms();
        self.timer.lap(Phase::ExplicitTerms);
        self.predictor_rhs(dt, force);
        self.timer.lap(Phase::PredictorRhs);
        self.boundary_data_next(dt, bc_next);
        self.timer.lap(Phase::FluidBoundaryData);
        let umax_n = self.viscous_solve(dt, &mut stats);
        self.timer.lap(Phase::ViscousSolve);
        stats.max_velocity = self.project(dt, umax_n, &mut stats);
        self.update_pressure(dt);
        self.shift_history();
        self.steps += 1;
        self.timer.lap(Phase::PressureUpdate);
        if !stats.max_velocity.is_finite() {
            return Err(FluidError::NonFinite(self.steps));
        }
        Ok(stats)
    }

    /// The velocity's ghosts at n; the explicit terms themselves are evaluated inside the
    /// predictor, where they are consumed.
    fn explicit_terms(&mut self) {
        self.fill_velocity_ghosts();
    }

    /// The predictor's right-hand side in each component's frame, with the pressure at
    /// n − ½ and its boundary values, the explicit terms evaluated on the way and their
    /// history advanced: u and v by the same blocks of memory rows.
    fn predictor_rhs(&mut self, dt: f64, force: Option<&StaggeredVelocity>) {
        let grid = &self.grid;
        let (wu, wv, wp) = (grid.nx + 3, grid.nx + 2, grid.nx + 2);
        projection::fill_cell_ghosts(
            grid,
            &self.bc,
            as_slices(&self.p_boundary),
            &mut self.p.view_mut(),
        );
        let coef = predictor::Coefficients {
            dt,
            rho: self.params.density,
            nu: self.nu(),
            ab: if self.has_history {
                [1.5, -0.5]
            } else {
                [1.0, 0.0]
            },
            explicit_viscosity: self.params.treats_viscosity(ViscousTreatment::Explicit),
            cn_viscosity: self
                .params
                .treats_viscosity(ViscousTreatment::CrankNicolson),
        };
        let scheme = self.params.convection;
        let fu = ComponentFrame::u(grid, &self.bc);
        let fv = ComponentFrame::v(grid, &self.bc);
        let (u, v, p) = (flat(&self.vel.u), flat(&self.vel.v), flat(&self.p));
        let force_of = |comp| force.map(|q| comp_slice(q, comp));
        let predictor_u = predictor::Predictor::new(
            &fu,
            &coef,
            predictor::Inputs::<false> {
                width: wu,
                a: u,
                p,
                p_width: wp,
                convection: scheme.map(|s| convection::Convection::new(u, wu, v, wv, &fu, s)),
                force: force_of(0),
            },
        );
        let predictor_v = predictor::Predictor::new(
            &fv,
            &coef,
            predictor::Inputs::<true> {
                width: wv,
                a: v,
                p,
                p_width: wp,
                convection: scheme.map(|s| convection::Convection::new(v, wv, u, wu, &fv, s)),
                force: force_of(1),
            },
        );
        self.blocks.for_each(
            [flat_mut(&mut self.rhs.u), flat_mut(&mut self.history.u)],
            [flat_mut(&mut self.rhs.v), flat_mut(&mut self.history.v)],
            |bu, bv| {
                predictor_u.block(bu.rows, bu.out, bu.side, bu.scratch);
                predictor_v.block(bv.rows, bv.out, bv.side, bv.scratch);
            },
        );
        let rho_over_dt = coef.rho / dt;
        for (comp, frame, width) in [(0, &fu, wu), (1, &fv, wv)] {
            let un = comp_slice(&self.vel, comp);
            let rhs = flat_mut(if comp == 0 {
                &mut self.rhs.u
            } else {
                &mut self.rhs.v
            });
            self.relaxation
                .apply(comp, Some(frame), width, un, rhs, rho_over_dt);
        }
    }

    /// Boundary data at n + 1; the predictor sees the tangential wall velocity corrected by
    /// the last increment (BCM 2001) so that the projected velocity meets the wall. Fills
    /// `strain_now` and the outlet pressure at n + ½, `p_new`.
    fn boundary_data_next(&mut self, dt: f64, bc_next: &BoundaryConditions) {
        self.outlet_strain();
        self.outlet_pressure(bc_next);
        self.bc.assign_values(bc_next);
        self.bc_star.assign_values(bc_next);
        self.add_slip_correction(dt);
    }

    /// The predictor u*: the Crank–Nicolson Helmholtz solves, or the explicit update.
    /// Returns max |uⁿ|, which only the Helmholtz stopping test reads (0 without one: no pass).
    fn viscous_solve(&mut self, dt: f64, stats: &mut StepStats) -> f64 {
        let cn_visc = self
            .params
            .treats_viscosity(ViscousTreatment::CrankNicolson);
        let umax = if cn_visc {
            self.vel.max_abs().max(1e-30)
        } else {
            0.0
        };
        if cn_visc {
            self.star.u.assign(&self.vel.u);
            self.star.v.assign(&self.vel.v);
            for comp in 0..2 {
                self.helmholtz_component(comp, dt, umax, stats);
            }
        } else {
            // Explicit: u* is the right-hand side at the free faces, and `fill_ghosts` sets
            // every other position from those and the boundary data. A swap, not a copy:
            // `assemble_rhs` rewrites every position of `rhs` next step.
            std::mem::swap(&mut self.star, &mut self.rhs);
        }
        for comp in 0..2 {
            let frame = self.frame(comp, &self.bc_star);
            fill_ghosts(&mut component_view_mut(&mut self.star, comp), &frame);
        }
        umax
    }

    /// One component's Crank–Nicolson Helmholtz solve from the warm start uⁿ in `star`, the
    /// driven faces' implicit part relaxed with them.
    fn helmholtz_component(&mut self, comp: usize, dt: f64, umax: f64, stats: &mut StepStats) {
        let frame = self.frame(comp, &self.bc_star);
        let c = 0.5 * self.nu() * dt;
        let tol = self.solver.tolerance * umax;
        let mg = &mut self.mg_uv.as_mut().expect("Helmholtz solvers built")[comp];
        let max_cycles = self.solver.max_cycles;
        let solve = if comp == 0 {
            helmholtz_solve::<false>(
                [&mut self.star.u, &mut self.res.u, &mut self.corr.u],
                &self.rhs.u,
                &frame,
                mg,
                c,
                tol,
                max_cycles,
            )
        } else {
            helmholtz_solve::<true>(
                [&mut self.star.v, &mut self.res.v, &mut self.corr.v],
                &self.rhs.v,
                &frame,
                mg,
                c,
                tol,
                max_cycles,
            )
        };
        stats.helmholtz_cycles[comp] = solve.cycles;
        stats.helmholtz_residual[comp] = solve.residual;
        let (star, rhs) = if comp == 0 {
            (&mut self.star.u, &self.rhs.u)
        } else {
            (&mut self.star.v, &self.rhs.v)
        };
        let width = star.ncols();
        let rho_over_dt = self.params.density / dt;
        let (rhs, star) = (flat(rhs), flat_mut(star));
        self.relaxation
            .relax_implicit_part(comp, width, rhs, star, rho_over_dt);
    }

    /// Projection: −∇²φ = −(ρ/Δt)∇·u*, with φ = p_b^{n+½} − p_b^{n−½} at outlets, and the
    /// correction of the free faces u = u* − (Δt/ρ)∇φ. Returns max |u^{n+1}| over every stored
    /// value, +∞ if any is not finite (taken on the correction's pass).
    fn project(&mut self, dt: f64, umax_n: f64, stats: &mut StepStats) -> f64 {
        let rho = self.params.density;
        let grid = &self.grid;
        for k in 0..4 {
            for ((d, a), b) in self.phi_b[k]
                .iter_mut()
                .zip(&self.p_new[k])
                .zip(&self.p_boundary[k])
            {
                *d = a - b;
            }
        }
        // The FFT solve (a fully periodic box: no Dirichlet data) takes the divergence row by
        // row as it transforms; multigrid needs the whole right-hand side first.
        if self.fft.is_none() {
            projection::divergence_scaled(
                grid,
                &self.star.u,
                &self.star.v,
                -rho / dt,
                &mut self.rhs_p,
            );
            projection::add_dirichlet_data(grid, &self.bc, as_slices(&self.phi_b), &mut self.rhs_p);
        }
        // |u*| scales the two stopping tests; without either (the FFT solve, no Helmholtz
        // solve) the pass is skipped.
        let needs_umax = self.fft.is_none()
            || self
                .params
                .treats_viscosity(ViscousTreatment::CrankNicolson);
        let umax = if needs_umax {
            self.star.max_abs().max(1e-30)
        } else {
            0.0
        };
        let abs_tol = self.solver.tolerance * umax / grid.h() * rho / dt;
        // The Helmholtz stopping test is relative to |uⁿ|, unreachable from rest (|uⁿ| = 0):
        // judge its convergence against the larger of |uⁿ| and |u*| (no extra pass: both maxima
        // are at hand).
        let scale = self.solver.tolerance * umax.max(umax_n);
        stats.helmholtz_converged = stats.helmholtz_residual.iter().all(|r| *r <= scale);
        self.timer.lap(Phase::Projection);
        if let Some(fft) = self.fft.as_mut() {
            let (u, v) = (&self.star.u, &self.star.v);
            fft.solve_rows(
                |j, out| projection::divergence_row(grid, u, v, -rho / dt, j + 1, out),
                self.phi.view_mut(),
            );
            stats.pressure_converged = true;
        } else {
            self.mg_p.set_params(mg_params(&self.solver, abs_tol));
            let st: SolveStats = self.mg_p.solve(self.rhs_p.view(), self.phi.view_mut());
            stats.pressure_cycles = st.cycles;
            stats.pressure_residual = st.final_residual;
            stats.pressure_converged = st.converged;
            stats.rhs_mean_removed = st.rhs_mean_removed;
        }
        self.timer.lap(Phase::PressureSolve);
        projection::fill_cell_ghosts(
            grid,
            &self.bc,
            as_slices(&self.phi_b),
            &mut self.phi.view_mut(),
        );
        let (wu, wv, wp) = (grid.nx + 3, grid.nx + 2, grid.nx + 2);
        let mut max_velocity = 0.0f64;
        for comp in 0..2 {
            let frame = self.frame(comp, &self.bc);
            let c = dt / (rho * frame.h_normal);
            let phi = flat(&self.phi);
            let free_max = if comp == 0 {
                predictor::subtract_gradient::<false>(
                    flat_mut(&mut self.star.u),
                    wu,
                    phi,
                    wp,
                    c,
                    &frame,
                )
            } else {
                predictor::subtract_gradient::<true>(
                    flat_mut(&mut self.star.v),
                    wv,
                    phi,
                    wp,
                    c,
                    &frame,
                )
            };
            let mut view = component_view_mut(&mut self.star, comp);
            fill_ghosts(&mut view, &frame);
            let rest_max = max_magnitude_outside_free(&view.view(), &frame);
            max_velocity = max_velocity.max(free_max).max(rest_max);
        }
        std::mem::swap(&mut self.vel, &mut self.star);
        self.timer.lap(Phase::Projection);
        max_velocity
    }

    /// p^{n+½} = p^{n−½} + φ − (νΔt/2)∇²φ (the last term with Crank–Nicolson only), and the
    /// boundary pressure and strain become the next step's old values.
    fn update_pressure(&mut self, dt: f64) {
        let grid = &self.grid;
        let cn_visc = self
            .params
            .treats_viscosity(ViscousTreatment::CrankNicolson);
        let cvisc = if cn_visc { 0.5 * self.nu() * dt } else { 0.0 };
        projection::update_pressure(grid, &self.phi, cvisc, &mut self.p);
        // A singular problem fixes the pressure only up to a constant: keep its mean at zero.
        // The FFT's increment has no mean (its k = 0 mode is dropped) and neither has ∇²φ on
        // the periodic grid, so there p keeps the zero mean it starts with (round-off drift,
        // `tests/fluid.rs`) and the two passes are not needed; multigrid's φ has whatever
        // mean its iteration leaves.
        if self.bc.pressure_singular() && self.fft.is_none() {
            let n = (grid.nx * grid.ny) as f64;
            let mean = self.p.slice(s![1..=grid.ny, 1..=grid.nx]).sum() / n;
            self.p
                .slice_mut(s![1..=grid.ny, 1..=grid.nx])
                .mapv_inplace(|x| x - mean);
        }
        std::mem::swap(&mut self.p_boundary, &mut self.p_new);
        std::mem::swap(&mut self.strain_prev, &mut self.strain_now);
        self.has_strain_prev = true;
        projection::fill_cell_ghosts(
            grid,
            &self.bc,
            as_slices(&self.p_boundary),
            &mut self.p.view_mut(),
        );
    }

    /// The multistep (AB2) history: the predictor has written this step's explicit terms,
    /// which the next step reads as the previous ones (when there are any).
    fn shift_history(&mut self) {
        self.has_history = self.params.convection.is_some()
            || self.params.treats_viscosity(ViscousTreatment::Explicit);
    }

    fn frame<'a>(&self, comp: usize, bc: &'a BoundaryConditions) -> ComponentFrame<'a> {
        if comp == 0 {
            ComponentFrame::u(&self.grid, bc)
        } else {
            ComponentFrame::v(&self.grid, bc)
        }
    }
}
