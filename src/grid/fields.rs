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

    /// Largest |u|, |v| over the faces, ghosts left out (both components store their faces
    /// inside one ring of ghosts), cm/s: the velocity a flow has. A moving wall's ghost holds
    /// `2U − u` and read 8/3 of a lid's speed into `max_velocity` at rest.
    pub fn max_abs_on_faces(&self) -> f64 {
        let inner = |a: &FaceField| {
            let (rows, cols) = a.dim();
            if rows < 3 || cols < 3 {
                return 0.0;
            }
            let faces = a.slice(ndarray::s![1..rows - 1, 1..cols - 1]);
            faces.iter().fold(0.0f64, |m, x| m.max(x.abs()))
        };
        inner(&self.u).max(inner(&self.v))
    }
}
