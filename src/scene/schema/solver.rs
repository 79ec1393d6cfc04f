//! `[solver]`: the pressure and Helmholtz solves' settings.

use serde::{Deserialize, Serialize};

/// Pressure and Helmholtz solver settings.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    /// `auto` (the default: `fft` on a grid periodic on both axes, `multigrid` otherwise),
    /// `multigrid` (any boundaries) or `fft` (fully periodic grids only).
    #[serde(default)]
    pub pressure: PressureSolverKind,
    /// Stop when the divergence left in the velocity is below `tolerance · U/h`, with U the
    /// largest velocity (dimensionless).
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Most multigrid cycles per solve.
    #[serde(default = "default_max_cycles")]
    pub max_cycles: usize,
    /// Gauss–Seidel sweeps before and after each coarse-grid correction.
    #[serde(default = "default_sweeps")]
    pub pre_sweeps: usize,
    #[serde(default = "default_sweeps")]
    pub post_sweeps: usize,
    /// The unconverged-solve guard: the run stops after this many consecutive steps in which
    /// a pressure or Helmholtz solve ended at `max_cycles` above its tolerance (0: never).
    #[serde(default = "default_max_unconverged_steps")]
    pub max_unconverged_steps: usize,
}

/// Default `[solver] max_unconverged_steps`: one unconverged solve (a start-up transient)
/// leaves a divergence error the next projection removes; ten in a row is a solver that has
/// stopped keeping up (docs/ib.md, "Guards").
pub const DEFAULT_MAX_UNCONVERGED_STEPS: usize = 10;

fn default_max_unconverged_steps() -> usize {
    DEFAULT_MAX_UNCONVERGED_STEPS
}

fn default_tolerance() -> f64 {
    1e-8
}
fn default_max_cycles() -> usize {
    30
}
fn default_sweeps() -> usize {
    2
}

impl Default for SolverSpec {
    fn default() -> Self {
        SolverSpec {
            pressure: PressureSolverKind::default(),
            tolerance: default_tolerance(),
            max_cycles: default_max_cycles(),
            pre_sweeps: default_sweeps(),
            post_sweeps: default_sweeps(),
            max_unconverged_steps: default_max_unconverged_steps(),
        }
    }
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum PressureSolverKind {
    /// The cheapest exact path: the FFT solve on a fully periodic grid (it solves the same
    /// discrete problem as multigrid, exactly), multigrid otherwise.
    #[default]
    Auto,
    Multigrid,
    Fft,
}
