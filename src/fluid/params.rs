//! The fluid's parameters, the solver's settings, what a step reports, and how it fails.

use super::ConvectionScheme;

/// How the viscous term is advanced.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViscousTreatment {
    Explicit,
    CrankNicolson,
}

/// Which solver the pressure Poisson problem uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PressureSolver {
    Multigrid,
    /// Periodic FFT; valid only on fully periodic grids.
    Fft,
}

impl PressureSolver {
    /// The scene's spelling (`[solver] pressure`).
    pub fn name(self) -> &'static str {
        match self {
            PressureSolver::Multigrid => "multigrid",
            PressureSolver::Fft => "fft",
        }
    }
}

/// Physical parameters and term treatments.
#[derive(Clone, Debug)]
pub struct FluidParams {
    /// ρ, g/cm³.
    pub density: f64,
    /// μ, g/(cm·s).
    pub viscosity: f64,
    /// `None` switches convection off (Stokes flow).
    pub convection: Option<ConvectionScheme>,
    pub viscous: ViscousTreatment,
}

impl FluidParams {
    /// Whether the step has a viscous term and advances it by `treatment` (μ = 0: neither).
    pub fn treats_viscosity(&self, treatment: ViscousTreatment) -> bool {
        self.viscous == treatment && self.viscosity > 0.0
    }
}

/// Linear-solver settings.
#[derive(Clone, Debug)]
pub struct SolverParams {
    pub pressure: PressureSolver,
    /// Divergence left after the projection, relative to `U/h`.
    pub tolerance: f64,
    pub max_cycles: usize,
    pub pre_sweeps: usize,
    pub post_sweeps: usize,
}

impl Default for SolverParams {
    fn default() -> Self {
        SolverParams {
            pressure: PressureSolver::Multigrid,
            tolerance: 1e-8,
            max_cycles: 30,
            pre_sweeps: 2,
            post_sweeps: 2,
        }
    }
}

/// What one step did, for logs.
#[derive(Clone, Debug, Default)]
pub struct StepStats {
    pub pressure_cycles: usize,
    pub pressure_residual: f64,
    pub pressure_converged: bool,
    pub helmholtz_cycles: [usize; 2],
    /// Final residual of each component's Helmholtz solve (0 without one).
    pub helmholtz_residual: [f64; 2],
    /// Both Helmholtz solves reached their tolerance (true without one).
    pub helmholtz_converged: bool,
    /// Mean of the Poisson right-hand side removed in a singular problem: a large value means
    /// the boundary velocities are not mass-consistent.
    pub rhs_mean_removed: f64,
    /// max |u|, |v| of the velocity at n + 1 over every stored value, ghosts included (cm/s;
    /// the step's finite check takes it in the same pass).
    pub max_velocity: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum FluidError {
    #[error("the FFT pressure solver needs a fully periodic domain")]
    FftNeedsPeriodic,
    #[error("multigrid setup failed: {0}")]
    Multigrid(String),
    #[error("the velocity became non-finite at step {0}")]
    NonFinite(usize),
}
