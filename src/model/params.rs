//! The scene's numerical settings mapped to the solvers' runtime types, in one place: the
//! `From` impls from scene enums, and the parameter structs the run builds its solvers from.

use crate::analysis::exact::{ExactFlow, Poiseuille, TaylorGreen, Womersley};
use crate::boundary::{AveragedProfile, SampledShape};
use crate::fluid::{ConvectionScheme, FluidParams, PressureSolver, SolverParams, ViscousTreatment};
use crate::grid::Grid;
use crate::ib::{IbScheme, KernelKind};
use crate::scene::{
    Axis, ConvectionSpec, ExactSpec, FieldsSpec, IbSchemeSpec, InitialSpec, InletProfile,
    OpenInletProfile, PressureSolverKind, Scene, ViscousSpec,
};

/// The explicit (AB2) viscous limit `ρh²/(10μ)`: AB2 is stable for `λΔt ∈ [−1, 0]`, and the
/// largest eigenvalue of `ν∇²_h` is bounded by `(4 + 16/3)ν/h²` (Gershgorin, with the quadratic
/// wall ghost).
pub fn explicit_viscous_limit(density: f64, viscosity: f64, h: f64) -> f64 {
    h * h * density / (10.0 * viscosity)
}

/// The Courant number `UΔt/h` up to which the explicit (AB2) convection is stable: ½.
/// AB2 with first-order upwind fluxes is linearly stable for `(|u| + |v|)Δt/h ≤ ½` (the
/// upwind symbol's circle `|z + c| = c` leaves AB2's stability region at c = ½; a flow along
/// a diagonal is bound at a speed of 0.354 h/Δt). The van Leer fluxes of the normal artery at
/// 256×1024 were measured stable at 0.40 and unstable at 0.54 (docs/validation.md, "The
/// `stiff` scheme at large Δt"); the centred form has no damping of its own and leans on the
/// viscosity (docs/model.md). The earlier limit h/U (a Courant number of 1) let scenes pass
/// `check` at twice the Δt they could run.
pub const CONVECTIVE_COURANT: f64 = 0.5;

/// The explicit convection's time-step limit `½·h/U` for a velocity scale `U` (cm/s) on
/// cells of width `h` (cm): see [`CONVECTIVE_COURANT`].
pub fn convective_limit(h: f64, velocity_scale: f64) -> f64 {
    CONVECTIVE_COURANT * h / velocity_scale
}

/// `viscous = "auto"` takes the explicit term while dt is at most this fraction of its limit
/// (the half at which `check`'s limits are measured to stay bounded).
pub const AUTO_EXPLICIT_VISCOUS_FRACTION: f64 = 0.5;

/// The scene's `[fluid] viscous` at this step and grid: `auto` is explicit where
/// `dt ≤ ½ ρh²/(10μ)` — no Helmholtz solve, a scene that needs none does not pay for one —
/// and Crank–Nicolson otherwise.
pub fn viscous_treatment(scene: &Scene, h: f64, dt: f64) -> ViscousTreatment {
    let f = &scene.fluid;
    match f.viscous {
        ViscousSpec::Explicit => ViscousTreatment::Explicit,
        ViscousSpec::CrankNicolson => ViscousTreatment::CrankNicolson,
        ViscousSpec::Auto => {
            let limit = explicit_viscous_limit(f.density, f.viscosity, h);
            if f.viscosity > 0.0 && dt <= AUTO_EXPLICIT_VISCOUS_FRACTION * limit {
                ViscousTreatment::Explicit
            } else {
                ViscousTreatment::CrankNicolson
            }
        }
    }
}

/// The scene's `[solver] pressure` on this grid: `auto` takes the periodic FFT solve where
/// the grid is periodic on both axes (one transform pair instead of 2–6 multigrid cycles, the
/// same discrete Poisson problem solved exactly; docs/multigrid.md), multigrid otherwise.
pub fn pressure_solver(kind: PressureSolverKind, grid: &Grid) -> PressureSolver {
    match kind {
        PressureSolverKind::Auto if grid.periodic_x && grid.periodic_y => PressureSolver::Fft,
        PressureSolverKind::Auto | PressureSolverKind::Multigrid => PressureSolver::Multigrid,
        PressureSolverKind::Fft => PressureSolver::Fft,
    }
}

impl From<InletProfile> for SampledShape {
    fn from(p: InletProfile) -> Self {
        match p {
            InletProfile::Parabolic => SampledShape::Parabolic,
            InletProfile::Uniform => SampledShape::Uniform,
        }
    }
}

impl From<OpenInletProfile> for AveragedProfile {
    fn from(p: OpenInletProfile) -> Self {
        match p {
            OpenInletProfile::Parabolic => AveragedProfile::Parabolic,
            OpenInletProfile::Womersley => AveragedProfile::Womersley,
        }
    }
}

impl From<IbSchemeSpec> for IbScheme {
    fn from(s: IbSchemeSpec) -> Self {
        match s {
            IbSchemeSpec::Midpoint => IbScheme::Midpoint,
            IbSchemeSpec::PaperTwoStep => IbScheme::PaperTwoStep,
            IbSchemeSpec::Stiff => IbScheme::Stiff,
        }
    }
}

/// `None` when convection is off.
pub fn convection_scheme(c: ConvectionSpec) -> Option<ConvectionScheme> {
    match c {
        ConvectionSpec::Off => None,
        ConvectionSpec::Upwind => Some(ConvectionScheme::Upwind),
        ConvectionSpec::Centered => Some(ConvectionScheme::Centered),
    }
}

pub fn fluid_params(scene: &Scene, viscous: ViscousTreatment) -> FluidParams {
    let f = &scene.fluid;
    FluidParams {
        density: f.density,
        viscosity: f.viscosity,
        convection: convection_scheme(f.convection),
        viscous,
    }
}

pub fn solver_params(scene: &Scene, grid: &Grid) -> SolverParams {
    let s = &scene.solver;
    SolverParams {
        pressure: pressure_solver(s.pressure, grid),
        tolerance: s.tolerance,
        max_cycles: s.max_cycles,
        pre_sweeps: s.pre_sweeps,
        post_sweeps: s.post_sweeps,
    }
}

/// How the immersed curves couple to the fluid.
#[derive(Clone, Debug)]
pub struct IbParams {
    pub kernel: KernelKind,
    pub scheme: IbScheme,
    /// The penalty stiffness K of massive points (dyn/cm³).
    pub penalty_stiffness: f64,
    /// The penalty-stretch guard's bound on |Y − X| (cm): `[ib] max_stretch` · h.
    pub max_stretch: f64,
    /// The stiff filter's mobility along the walls (`[ib] stiff_mobility`).
    pub stiff_mobility: crate::ib::stiff::StiffMobility,
}

impl IbParams {
    /// `h`: the grid spacing the stretch bound scales with.
    /// `dt`: the run's step, which the default penalty stiffness scales with.
    pub fn from_scene(scene: &Scene, h: f64, dt: f64) -> Self {
        let spec = scene.ib.clone().unwrap_or_default();
        IbParams {
            kernel: spec.kernel,
            scheme: spec.scheme.into(),
            penalty_stiffness: penalty_stiffness(scene, dt),
            max_stretch: spec
                .max_stretch
                .unwrap_or(crate::scene::schema::DEFAULT_MAX_STRETCH)
                * h,
            stiff_mobility: spec.stiff_mobility,
        }
    }
}

/// The penalty stiffness K: the scene's, or `0.01 g/cm² / dt²` (docs/model.md A5).
pub fn penalty_stiffness(scene: &Scene, dt: f64) -> f64 {
    scene
        .ib
        .as_ref()
        .and_then(|ib| ib.penalty_stiffness)
        .unwrap_or(0.01 / (dt * dt))
}

/// What a run writes, and how often.
#[derive(Clone, Debug)]
pub struct OutputPlan {
    /// Which arrays the VTK frames hold (none: no frames).
    pub fields: FieldsSpec,
    /// Simulated seconds between frames; ≤ 0: only the final state.
    pub fields_every: f64,
    /// Steps between `series.csv` rows.
    pub series_every: usize,
    /// Draw `plots/` after the run.
    pub plots: bool,
    /// Simulated seconds between checkpoints; 0: none.
    pub checkpoint_every: f64,
}

impl OutputPlan {
    pub fn from_scene(scene: &Scene) -> Self {
        let o = &scene.output;
        OutputPlan {
            fields: o.fields.clone(),
            fields_every: o.fields_every,
            series_every: o.series_every,
            plots: o.plots,
            checkpoint_every: o.checkpoint_every,
        }
    }
}

/// The exact solution a verification scene names, built once; `mask` says where its error
/// is measured (Womersley: inside the channel only).
#[derive(Clone, Debug)]
pub enum ExactSolution {
    TaylorGreen(TaylorGreen),
    Poiseuille(Poiseuille),
    Womersley(Womersley),
}

impl ExactSolution {
    pub fn from_scene(scene: &Scene, g: &Grid) -> Option<Self> {
        let (rho, mu) = (scene.fluid.density, scene.fluid.viscosity);
        scene.exact.as_ref().map(|e| match e {
            ExactSpec::TaylorGreen { amplitude, waves } => {
                ExactSolution::TaylorGreen(TaylorGreen::new(
                    *amplitude,
                    *waves,
                    [g.x0, g.x1()],
                    [g.y0, g.y1()],
                    mu / rho,
                    rho,
                ))
            }
            ExactSpec::Poiseuille {
                centerline_velocity,
                across,
            } => {
                let (lo, hi) = match across {
                    Axis::X => (g.x0, g.x1()),
                    Axis::Y => (g.y0, g.y1()),
                };
                ExactSolution::Poiseuille(Poiseuille {
                    lo,
                    hi,
                    centerline: *centerline_velocity,
                    walls_across_x: *across == Axis::X,
                    mu,
                })
            }
            ExactSpec::Womersley {
                radius,
                amplitude,
                frequency,
            } => ExactSolution::Womersley(Womersley {
                radius: *radius,
                center: 0.5 * (g.x0 + g.x1()),
                amplitude: *amplitude,
                omega: 2.0 * std::f64::consts::PI * frequency,
                rho,
                mu,
            }),
        })
    }

    pub fn flow(&self) -> &dyn ExactFlow {
        match self {
            ExactSolution::TaylorGreen(f) => f,
            ExactSolution::Poiseuille(f) => f,
            ExactSolution::Womersley(f) => f,
        }
    }

    /// Whether the error is measured at (x, y).
    pub fn measured_at(&self, x: f64, _y: f64) -> bool {
        match self {
            ExactSolution::Womersley(w) => (x - w.center).abs() <= w.radius,
            _ => true,
        }
    }
}

/// The initial velocity field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InitialCondition {
    Rest,
    /// The exact solution at t = 0.
    Exact,
}

impl From<InitialSpec> for InitialCondition {
    fn from(i: InitialSpec) -> Self {
        match i {
            InitialSpec::Rest {} => InitialCondition::Rest,
            InitialSpec::Exact {} => InitialCondition::Exact,
        }
    }
}
