//! The part of a [`FluidSolver`] that a step carries to the next one, as plain data: what a
//! checkpoint stores (docs/outputs.md, "Checkpoints"). Everything else in the solver is built
//! from the model (grids, multigrid hierarchies) or is scratch a step overwrites before reading.

use super::{FluidSolver, SideValues};
use crate::grid::{BoundaryConditions, StaggeredVelocity};
use ndarray::Array2;
use serde::{Deserialize, Serialize};

/// Velocity at n, pressure at n − ½ and the pressure increment (the next solve's warm start),
/// the boundary data at n, the outlet boundary pressure and strain history, and the multistep
/// history of the explicit terms.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FluidState {
    bc: BoundaryConditions,
    vel: StaggeredVelocity,
    p: Array2<f64>,
    phi: Array2<f64>,
    p_boundary: SideValues,
    strain_prev: SideValues,
    has_strain_prev: bool,
    /// The explicit terms' Adams–Bashforth history, when there is one.
    history: Option<StaggeredVelocity>,
    steps: usize,
}

impl FluidSolver {
    /// A copy of the state the next step reads.
    pub fn save_state(&self) -> FluidState {
        FluidState {
            bc: self.bc.clone(),
            vel: self.vel.clone(),
            p: self.p.clone(),
            phi: self.phi.clone(),
            p_boundary: self.p_boundary.clone(),
            strain_prev: self.strain_prev.clone(),
            has_strain_prev: self.has_strain_prev,
            history: self.has_history.then(|| self.history.clone()),
            steps: self.steps,
        }
    }

    /// Puts back a state saved by [`Self::save_state`] from a solver of the same model; a
    /// state of another grid is refused (the caller names the checkpoint).
    pub fn restore_state(&mut self, s: FluidState) -> Result<(), String> {
        let same = |a: &Array2<f64>, b: &Array2<f64>| a.dim() == b.dim();
        if !same(&s.vel.u, &self.vel.u) || !same(&s.vel.v, &self.vel.v) || !same(&s.p, &self.p) {
            return Err(format!(
                "the fluid state is for another grid ({:?} pressure cells, this run has {:?})",
                s.p.dim(),
                self.p.dim()
            ));
        }
        self.bc = s.bc;
        self.vel = s.vel;
        self.p = s.p;
        self.phi = s.phi;
        self.p_boundary = s.p_boundary;
        self.strain_prev = s.strain_prev;
        self.has_strain_prev = s.has_strain_prev;
        match s.history {
            Some(h) => {
                self.history = h;
                self.has_history = true;
            }
            None => self.clear_history(),
        }
        self.steps = s.steps;
        Ok(())
    }
}
