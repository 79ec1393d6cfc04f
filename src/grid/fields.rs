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

/// [`max_abs`] and the finite check in one pass: the largest |x| when every value is finite,
/// NaN otherwise (`x − x` is 0 for a finite x and NaN for ±∞ or NaN).
fn max_abs_checked(a: &FaceField) -> f64 {
    fn fold<'a>(values: impl Iterator<Item = &'a f64>) -> f64 {
        let (mut m, mut poison) = (0.0f64, 0.0f64);
        for x in values {
            m = m.max(x.abs());
            // Deliberately x − x: the test for ±∞ and NaN that stays in the vector loop.
            #[allow(clippy::eq_op)]
            {
                poison += x - x;
            }
        }
        if poison == 0.0 {
            m
        } else {
            f64::NAN
        }
    }
    let join = |a: f64, b: f64| {
        if a.is_nan() || b.is_nan() {
            f64::NAN
        } else {
            a.max(b)
        }
    };
    match a.as_slice_memory_order() {
        Some(s) => s
            .par_chunks(4096)
            .with_min_len(crate::grid::PAR_MIN_CELLS / 4096)
            .map(|c| fold(c.iter()))
            .reduce(|| 0.0, join),
        None => fold(a.iter()),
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

    /// Largest |u|, |v| over all stored values (ghosts included), cm/s.
    pub fn max_abs(&self) -> f64 {
        max_abs(&self.u).max(max_abs(&self.v))
    }

    /// [`Self::max_abs`] when every stored value is finite, NaN otherwise: one pass for the
    /// step's finite check and the run's blow-up guards.
    pub fn max_abs_checked(&self) -> f64 {
        let (u, v) = (max_abs_checked(&self.u), max_abs_checked(&self.v));
        if u.is_nan() || v.is_nan() {
            f64::NAN
        } else {
            u.max(v)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_checked_maximum_is_the_maximum_or_nan_for_any_non_finite_value() {
        let grid = Grid::new([0.0, 1.0], [0.0, 2.0], [70, 140], [false, true]);
        let mut vel = StaggeredVelocity::zeros(&grid);
        for (k, x) in vel.u.iter_mut().enumerate() {
            *x = ((k * 37) % 101) as f64 - 50.0;
        }
        vel.v[[3, 5]] = -123.5;
        assert_eq!(vel.max_abs_checked(), vel.max_abs());
        assert_eq!(vel.max_abs_checked(), 123.5);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut w = vel.clone();
            w.u[[100, 7]] = bad;
            assert!(w.max_abs_checked().is_nan(), "{bad}");
        }
    }
}
