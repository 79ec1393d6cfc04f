//! What differs between scenes at run time, as one interface: the periodic box
//! ([`crate::periodic_box::BoxDriver`]) and the open vessel ([`crate::open_vessel::OpenDriver`])
//! fill boundary values, add forcing, update after a step and sample their diagnostics; a
//! plain flow does none of it ([`PlainFlow`], every method a no-op). The run calls these
//! methods in fixed places and never asks which scenario it runs.

use crate::diagnostics::cycle::VesselSample;
use crate::fluid::{FluidSolver, Relaxation};
use crate::grid::{BoundaryConditions, Grid};
use crate::ib::IbSystem;
use ndarray::Array2;

pub trait ScenarioDriver {
    /// Writes the scenario's boundary values for time `t` into `bc` (after
    /// `Model::update_boundary_values`). `v` is the current y-velocity, for the backflow
    /// stabilisation (`None` for the initial state).
    fn fill_boundary(
        &mut self,
        _t: f64,
        _grid: &Grid,
        _v: Option<&Array2<f64>>,
        _bc: &mut BoundaryConditions,
    ) {
    }

    /// The initial pressure field, when the scenario sets one.
    fn initial_pressure(&self, _grid: &Grid) -> Option<Array2<f64>> {
        None
    }

    /// Whether [`Self::add_driving`] lists any faces.
    fn drives(&self) -> bool {
        false
    }

    /// Lists the faces the scenario drives over the step tⁿ = `t` → tⁿ + dt (driving regions)
    /// in `out`, which the fluid's predictor relaxes towards their targets.
    fn add_driving(&self, _t: f64, _dt: f64, _out: &mut Relaxation) {}

    /// After the step that reached `t` (length `dt`): controllers and outlet models advance.
    fn after_step(&mut self, _fluid: &FluidSolver, _t: f64, _dt: f64) {}

    /// The scenario's `series.csv` column names, each preceded by a comma.
    fn columns(&self) -> String {
        String::new()
    }

    /// Appends the scenario's diagnostics at `t` to a series row, each value preceded by a
    /// comma, and keeps what the last-cycle statistics need.
    fn sample(
        &mut self,
        _fluid: &mut FluidSolver,
        _ib: Option<&IbSystem>,
        _t: f64,
        _row: &mut String,
    ) {
    }

    /// The samples the last-cycle statistics use (`None`: the scenario has no vessel).
    fn cycle_samples(&self) -> Option<&[VesselSample]> {
        None
    }

    /// What the driver carries between steps (controllers, outlet models, the samples so
    /// far), for checkpoints.
    fn save_state(&self) -> DriverState {
        DriverState::default()
    }

    /// Puts back a state of [`Self::save_state`] from a driver of the same model.
    fn restore_state(&mut self, _state: DriverState) -> Result<(), String> {
        Ok(())
    }
}

/// A driver's state as plain data: its controller and outlet values (in the driver's own
/// order) and the vessel samples kept for the last-cycle statistics.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct DriverState {
    pub values: Vec<f64>,
    pub samples: Vec<VesselSample>,
}

/// A plain flow: no scenario-specific boundary, forcing or diagnostics.
pub struct PlainFlow;

impl ScenarioDriver for PlainFlow {}
