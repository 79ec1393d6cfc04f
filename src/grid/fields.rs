//! Staggered velocity storage.

use super::Grid;
use ndarray::Array2;
use rayon::prelude::*;

/// Largest |x| of one array, chunks of its contiguous storage in parallel (the maximum is exact,
/// so the reduction order does not matter).
fn max_abs(a: &FaceField) -> f64 {
    let fold = |m: f64, x: &f64| m.max(x.abs());
    match a.as_slice_memory_order() {
        Some(s) => s
            .par_chunks(4096)
            .with_min_len(crate::grid::PAR_MIN_CELLS / 4096)
            .map(|c| c.iter().fold(0.0f64, fold))
            .reduce(|| 0.0, f64::max),
        None => a.iter().fold(0.0f64, fold),
    }
}

/// One face-centred velocity component with its ghost layer.
pub type FaceField = Array2<f64>;

/// `u` on x-faces and `v` on y-faces (see the layout notes in `grid`).
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct StaggeredVelocity {
    pub u: FaceField,
    pub v: FaceField,
}

impl StaggeredVelocity {
    pub fn zeros(grid: &Grid) -> Self {
        StaggeredVelocity {
            u: grid.u_array(),
            v: grid.v_array(),
        }
    }

    /// No values: scratch that a scene may never need, allocated when it does.
    pub fn empty() -> Self {
        StaggeredVelocity {
            u: FaceField::zeros((0, 0)),
            v: FaceField::zeros((0, 0)),
        }
    }

    /// Largest |u|, |v| over all stored values (ghosts included), cm/s.
    pub fn max_abs(&self) -> f64 {
        max_abs(&self.u).max(max_abs(&self.v))
    }
}
