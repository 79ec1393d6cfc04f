//! The scene file schema (TOML). Every length is in cm, time in s, mass in g, force in dyn;
//! pressures in the file are in dyn/cm² unless the key says `_mmhg`.
//!
//! Every struct denies unknown keys so that a typo is an error, never a silently ignored value.

use serde::{Deserialize, Serialize};

mod boundary;
pub mod exact_array;
mod immersed;
mod output;
mod solver;
pub use boundary::*;
pub use immersed::*;
pub use output::*;
pub use solver::*;

fn default_density() -> f64 {
    1.05
}
fn default_viscosity() -> f64 {
    0.04
}
fn default_period() -> f64 {
    1.0
}
fn default_true() -> bool {
    true
}

/// One simulation.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Name of the scene; output goes to `out/<name>/`. Defaults to the file stem.
    #[serde(default)]
    pub name: Option<String>,
    /// One line saying what the scene shows.
    #[serde(default)]
    pub description: String,
    pub domain: DomainSpec,
    #[serde(default)]
    pub fluid: FluidSpec,
    pub time: TimeSpec,
    #[serde(default)]
    pub boundary: BoundarySpec,
    /// A body force over the whole domain (dyn/cm³), e.g. the Womersley driving.
    #[serde(default)]
    pub body_force: Option<BodyForceSpec>,
    /// Initial velocity field.
    #[serde(default)]
    pub initial: InitialSpec,
    /// An exact solution to compare against while running (verification scenes).
    #[serde(default)]
    pub exact: Option<ExactSpec>,
    #[serde(default)]
    pub solver: SolverSpec,
    #[serde(default)]
    pub output: OutputSpec,
    /// Immersed-boundary settings (kernel, time stepping, penalty stiffness).
    #[serde(default)]
    pub ib: Option<IbSpec>,
    /// Free-standing immersed curves (membranes, channels), each with its own coefficients.
    #[serde(default)]
    pub structures: Vec<StructureSpec>,
    /// The paper's vessel (Fig. 2): two walls of five segments each through the periodic wrap.
    #[serde(default)]
    pub vessel: Option<crate::vessel::VesselSpec>,
    /// Coefficients of the vessel's wall segments.
    #[serde(default)]
    pub wall: Option<WallSpec>,
    /// Placement of the vessel's driving regions and pressure probes.
    #[serde(default)]
    pub regions: Option<crate::vessel::RegionSpec>,
    /// Driving regions Ω_up, Ω_dw (Eq. 15–16).
    #[serde(default)]
    pub driving: Option<DrivingSpec>,
    /// Pressure feedback of the downstream driving region (Eq. 18).
    #[serde(default)]
    pub feedback: Option<FeedbackSpec>,
    /// Open vessel: the velocity inlet across the lumen (upstream side).
    #[serde(default)]
    pub inlet: Option<super::open::OpenInletSpec>,
    /// Open vessel: the outlet models on the downstream side.
    #[serde(default)]
    pub outlets: Vec<super::open::OutletModelSpec>,
    /// Open vessel: the upstream and downstream sides outside the lumen.
    #[serde(default)]
    pub exterior: Option<super::open::ExteriorSpec>,
}

/// The rectangle and its cells.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    /// `[x0, x1]` in cm.
    #[serde(deserialize_with = "exact_array::array")]
    pub x: [f64; 2],
    /// `[y0, y1]` in cm.
    #[serde(deserialize_with = "exact_array::array")]
    pub y: [f64; 2],
    /// `[nx, ny]` cells.
    #[serde(deserialize_with = "exact_array::array")]
    pub cells: [usize; 2],
}

/// Fluid properties and how each term of the momentum equation is treated.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FluidSpec {
    /// ρ in g/cm³ (blood: 1.05).
    #[serde(default = "default_density")]
    pub density: f64,
    /// μ in g/(cm·s) (blood: 0.04). Zero turns viscosity off.
    #[serde(default = "default_viscosity")]
    pub viscosity: f64,
    /// Convection scheme; `off` gives Stokes flow.
    #[serde(default)]
    pub convection: ConvectionSpec,
    /// How the viscous term is advanced in time.
    #[serde(default)]
    pub viscous: ViscousSpec,
}

impl Default for FluidSpec {
    fn default() -> Self {
        FluidSpec {
            density: default_density(),
            viscosity: default_viscosity(),
            convection: ConvectionSpec::default(),
            viscous: ViscousSpec::default(),
        }
    }
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ConvectionSpec {
    /// No convection (Stokes flow).
    Off,
    /// Centred, skew-symmetric form; second order; wiggles when the grid Reynolds number is large.
    #[default]
    Centered,
    /// Upwind-biased (second-order upwind, limited); for high grid Reynolds numbers.
    Upwind,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ViscousSpec {
    /// Adams–Bashforth 2; stable for dt < h²ρ/(10μ).
    Explicit,
    /// Crank–Nicolson, implicit Helmholtz solves by multigrid; no viscous limit.
    CrankNicolson,
    /// The cheaper of the two the step allows: explicit where dt is at most half the explicit
    /// limit h²ρ/(10μ) (no Helmholtz solve), Crank–Nicolson otherwise.
    #[default]
    Auto,
}

/// Time stepping.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// Time step in s, or `"auto"`: `safety` × the binding limit of the scene's effects.
    pub dt: super::time_step::TimeStep,
    /// The safety factor of `dt = "auto"`, in (0, 1] (default
    /// [`super::time_step::DEFAULT_DT_SAFETY`]); ignored beside a fixed dt.
    #[serde(default)]
    pub safety: Option<f64>,
    /// End time in s. Give `end` or `cycles`.
    #[serde(default)]
    pub end: Option<f64>,
    /// Number of cardiac (or forcing) cycles of length `period`.
    #[serde(default)]
    pub cycles: Option<f64>,
    /// Period of one cycle in s (1 s by default).
    #[serde(default = "default_period")]
    pub period: f64,
}

/// A body force `f = value · cos(2π frequency t + phase)` (steady when `frequency` is 0).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BodyForceSpec {
    /// `[fx, fy]` in dyn/cm³.
    #[serde(deserialize_with = "exact_array::array")]
    pub value: [f64; 2],
    /// Hz; 0 for a steady force.
    #[serde(default)]
    pub frequency: f64,
    /// rad.
    #[serde(default)]
    pub phase: f64,
}

/// The initial velocity.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum InitialSpec {
    /// Fluid at rest.
    /// (An empty struct variant, not a unit one: serde lets an internally tagged unit variant
    /// take any other key silently; an empty struct variant refuses them.)
    Rest {},
    /// The exact solution named in `[exact]` at t = 0.
    Exact {},
}

impl Default for InitialSpec {
    fn default() -> Self {
        InitialSpec::Rest {}
    }
}

/// Exact solutions used by verification scenes.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(tag = "solution", rename_all = "snake_case", deny_unknown_fields)]
pub enum ExactSpec {
    /// Decaying Taylor–Green vortex on a periodic box, `u = U sin(kx) cos(ky) e^{−2νk²t}`.
    TaylorGreen {
        /// U in cm/s.
        amplitude: f64,
        /// Number of vortex pairs across the box (k = 2π·waves/L).
        #[serde(default = "one")]
        waves: f64,
    },
    /// Plane Poiseuille flow between walls at the two sides normal to `across`.
    Poiseuille {
        /// Centreline speed in cm/s.
        centerline_velocity: f64,
        /// `"x"`: walls at x0, x1, flow along y; `"y"`: walls at y0, y1, flow along x.
        #[serde(default)]
        across: Axis,
    },
    /// 2D Womersley flow (paper Eq. 23) between walls at x = ±R driven by fy = A cos ωt.
    Womersley {
        /// Half-width R of the channel (cm).
        radius: f64,
        /// Amplitude A of the driving body force (dyn/cm³).
        amplitude: f64,
        /// Frequency in Hz (ω = 2π f).
        #[serde(default = "one")]
        frequency: f64,
    },
}

fn one() -> f64 {
    1.0
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    #[default]
    X,
    Y,
}
