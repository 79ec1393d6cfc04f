//! The mobility the stiff filter assumes along a curve (docs/ib.md §12, "Which mobility"):
//! `[ib] stiff_mobility`.
//!
//! The filter predicts where the wall goes under its own force over the step with a mobility
//! `G/m_a` along the curve, `G = [a, 1 − 2a, a]`, `m_a = θ m_f`. How much of the saw-tooth
//! (neighbouring points moving in opposition) that mobility contains decides both stability
//! and accuracy:
//! - `smoothed` (default): the saw-tooth gets `(1 − 4a)² = 1/16` of the implicit treatment
//!   (a = 3/16) and θ = ½. Needed where the kernel *sees* the saw-tooth (walls oblique to the
//!   grid or curved, open ends): leaving it explicit there is unstable.
//! - `aligned`: a = 1/4 (the saw-tooth left to the explicit force) and θ = 1, the bound of the
//!   local model, at the points where the kernel cannot see the saw-tooth: walls along grid
//!   lines with their points half a cell apart (the alternating forces cancel on every grid
//!   node), where filtering it only changes how the wall moves. On the paper's grid at
//!   Δt = 5e-5 a = 1/4 everywhere put the first cycle's diameter change 1.7 % from the explicit
//!   run at the paper's Δt instead of 12.6 %, but it was only marginally stable: the moving
//!   wall's saw-tooth grows visible (1e-2) first at the tapers and the reservoirs' bends, and
//!   the penalty-stretch guard stopped the run there anywhere from t = 0.55 s to 2.14 s.
//!   So the weight is chosen **per point** from the point's own visibility at the start
//!   ([`StiffMobility::point_smoothing`]): 1/4 below [`POINT_VISIBILITY_LIMIT`], the smoothed
//!   weight elsewhere; and [`SAW_TOOTH_DAMPING`] of the saw-tooth is taken out of the wall
//!   velocity each step. That ran the paper's three cycles (docs/ib.md §12, "Per point").
//!   The model refuses `aligned` for a curve whose [`curve_visibility`] is not below
//!   [`SAW_TOOTH_VISIBILITY_LIMIT`].

use super::{ASSUMED_MASS_FRACTION, MOBILITY_SMOOTHING};
use crate::grid::Grid;
use crate::ib::kernels::Kernel;
use crate::ib::transfer::{SpreadStrategy, TransferGrid, TransferScratch};

/// `aligned` needs a saw-tooth visibility below this. Measured (docs/ib.md §12): the vessel's
/// walls 1.7e-4 (32×128) and 1.8e-4 (256×1024); circles of 2.5 to 32 cells' radius 5e-3 to
/// 6e-3 (4.6e-3 at 10 cells in the unit test), where leaving the saw-tooth explicit is
/// unstable at 2× the bending limit.
pub const SAW_TOOTH_VISIBILITY_LIMIT: f64 = 1e-3;

/// Under `aligned`, the fraction of the wall velocity's saw-tooth removed per step
/// ([`super::StiffWall::damp_saw_tooth`]). Measured at 256×1024, Δt = 5e-5 against the paper's
/// Δt (docs/ib.md §12, "Per point"): 0.1 with the sixth difference leaves the first 0.2 s as
/// accurate as undamped `aligned` (largest diameter difference 5.3e-3 against 5.7e-3 cm;
/// smoothed 1.9e-2), while the fourth difference at full strength costs most of that accuracy
/// (1.4e-2). Alone it does not stabilise a = 1/4 everywhere (stopped at 0.55–0.84 s in three
/// runs); with the per-point weights it lowers the third systole's peak speed (134 against
/// 151 cm/s without it) and costs 2 % of the first cycle's diameter change (4.32 against
/// 4.24 %; the explicit run at the paper's Δt: 4.05 %).
pub const SAW_TOOTH_DAMPING: f64 = 0.1;

/// A point whose own saw-tooth visibility is at or above this keeps the smoothed weight under
/// `aligned` ([`StiffMobility::point_smoothing`]). Measured on the normal artery at 256×1024
/// (docs/ib.md §12, "Per point"): at the start the artery's straight run 1.9e-6 and the
/// straight pieces beside the bridges ≤ 4e-6, against 2e-5–3.7e-4 at the tapers and 4e-5–1.8e-4
/// along the reservoirs' bends; after 25 ms of motion the tapers reach 1e-2 and the straight run
/// 2–4e-3. A quarter of the points (the reservoirs and the tapers) keep 3/16 at every grid
/// from 32×128 to 256×1024.
pub const POINT_VISIBILITY_LIMIT: f64 = 1e-5;

/// `[ib] stiff_mobility`: the stiff filter's mobility along the walls.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StiffMobility {
    /// a = 3/16, θ = ½: any wall.
    #[default]
    Smoothed,
    /// a = 1/4 where a point's saw-tooth is hidden from the kernel (3/16 elsewhere), θ = 1,
    /// and a small damping of the wall velocity's saw-tooth: walls along grid lines.
    Aligned,
}

impl StiffMobility {
    pub fn name(self) -> &'static str {
        match self {
            StiffMobility::Smoothed => "smoothed",
            StiffMobility::Aligned => "aligned",
        }
    }

    /// Weight `a` of the smoothing `G = [a, 1 − 2a, a]` along the curve.
    pub fn smoothing(self) -> f64 {
        match self {
            StiffMobility::Smoothed => MOBILITY_SMOOTHING,
            StiffMobility::Aligned => 0.25,
        }
    }

    /// Fraction of the saw-tooth taken out of the wall velocity per step
    /// ([`super::StiffWall::damp_saw_tooth`]): none where the mobility filters it.
    pub fn saw_tooth_damping(self) -> f64 {
        match self {
            StiffMobility::Smoothed => 0.0,
            StiffMobility::Aligned => SAW_TOOTH_DAMPING,
        }
    }

    /// Per point, the weight `a` of the smoothing: under `aligned`, 1/4 only where the point's
    /// own [`saw_tooth_visibility_per_point`] is below [`POINT_VISIBILITY_LIMIT`] (the wall
    /// runs along a grid line there) and the smoothed mobility's weight elsewhere (the
    /// tapers, bends and ends, where the moving wall's saw-tooth grows visible first).
    /// Empty under `smoothed` (its weight is uniform).
    pub fn point_smoothing(self, visibility: &[f64]) -> Vec<f64> {
        match self {
            StiffMobility::Smoothed => Vec::new(),
            StiffMobility::Aligned => visibility
                .iter()
                .map(|&v| {
                    if v < POINT_VISIBILITY_LIMIT {
                        self.smoothing()
                    } else {
                        MOBILITY_SMOOTHING
                    }
                })
                .collect(),
        }
    }

    /// θ in the assumed mass `m_a = θ m_f`.
    pub fn mass_fraction(self) -> f64 {
        match self {
            StiffMobility::Smoothed => ASSUMED_MASS_FRACTION,
            StiffMobility::Aligned => 1.0,
        }
    }

    /// One line for `check`: the choice and the curve's measured visibility.
    pub fn describe(self, per_point: &[f64]) -> String {
        let visibility = curve_visibility(per_point);
        let aligned = visibility < SAW_TOOTH_VISIBILITY_LIMIT;
        let verdict = match (self, aligned) {
            (_, false) => "seen by the kernel",
            (StiffMobility::Aligned, true) => "aligned with the grid",
            (StiffMobility::Smoothed, true) => {
                "aligned with the grid: `ib.stiff_mobility = \"aligned\"` would leave it explicit"
            }
        };
        let weights = match self {
            StiffMobility::Smoothed => format!("a = {}", self.smoothing()),
            StiffMobility::Aligned => {
                let points = per_point.iter().filter(|&&v| v < POINT_VISIBILITY_LIMIT);
                format!(
                    "a = {} on {} of {} points, {MOBILITY_SMOOTHING} where a point shows its \
                     saw-tooth",
                    self.smoothing(),
                    points.count(),
                    per_point.len()
                )
            }
        };
        format!(
            "stiff filter mobility {} ({weights}, θ = {}); saw-tooth visibility {visibility:.1e}: {verdict}",
            self.name(),
            self.mass_fraction()
        )
    }
}

/// A curve's visibility from its points': the largest, +∞ if any is NaN or the curve has
/// fewer than two points.
pub fn curve_visibility(per_point: &[f64]) -> f64 {
    if per_point.len() < 2 {
        return f64::INFINITY;
    }
    per_point.iter().fold(0.0, |worst: f64, &v| {
        if v.is_nan() {
            f64::INFINITY
        } else {
            worst.max(v)
        }
    })
}

/// How much of a saw-tooth force along the curve the fluid receives and hands back at each
/// point, relative to a uniform force: `|(−1)^k (JS s)_k| / |(JS 1)_k|`, the larger of the two
/// components, `J S` the interpolation of the spread force (NaN where the uniform response
/// vanishes; [`curve_visibility`] takes the curve's). 0 for a curve along a grid line with the
/// points half a cell apart (by the partition of unity the alternating forces cancel on every
/// grid node); an open curve's ends and a closed curve with an odd number of points see it.
pub fn saw_tooth_visibility_per_point(
    transfer: &TransferGrid,
    grid: &Grid,
    kernel: &dyn Kernel,
    x: &[[f64; 2]],
    ds: &[f64],
) -> Vec<f64> {
    let n = x.len();
    let (mut fu, mut fv) = (grid.u_array(), grid.v_array());
    let mut scratch = TransferScratch::new();
    let mut force = vec![[0.0; 2]; n];
    let mut back = vec![[0.0; 2]; n];
    let sign = |k: usize| if k.is_multiple_of(2) { 1.0 } else { -1.0 };
    let mut response = |c: usize, alternating: bool| -> Vec<f64> {
        for (k, f) in force.iter_mut().enumerate() {
            *f = [0.0; 2];
            f[c] = if alternating { sign(k) } else { 1.0 };
        }
        fu.fill(0.0);
        fv.fill(0.0);
        let strategy = SpreadStrategy::default();
        let (u, v) = (fu.view_mut(), fv.view_mut());
        transfer.spread_with(kernel, x, &force, ds, u, v, &mut scratch, strategy);
        transfer.interpolate(kernel, fu.view(), fv.view(), x, &mut back);
        back.iter().map(|b| b[c]).collect()
    };
    let mut per_point = vec![0.0f64; n];
    for c in 0..2 {
        let uniform = response(c, false);
        let alternating = response(c, true);
        for (k, (a, u)) in alternating.iter().zip(&uniform).enumerate() {
            let v = (sign(k) * a / u).abs();
            per_point[k] = if v.is_nan() {
                f64::NAN
            } else {
                per_point[k].max(v)
            };
        }
    }
    per_point
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ib::kernels::KernelKind;

    const N: usize = 64;

    /// The curve's visibility: [`curve_visibility`] of its points'.
    fn saw_tooth_visibility(
        transfer: &TransferGrid,
        grid: &Grid,
        kernel: &dyn Kernel,
        x: &[[f64; 2]],
        ds: &[f64],
    ) -> f64 {
        curve_visibility(&saw_tooth_visibility_per_point(
            transfer, grid, kernel, x, ds,
        ))
    }

    fn periodic_box() -> (Grid, TransferGrid) {
        let grid = Grid::new([0.0, 1.0], [0.0, 1.0], [N, N], [true, true]);
        let transfer = TransferGrid::new(&grid, [[false; 2]; 2]);
        (grid, transfer)
    }

    /// A vertical line at `x` closed through the periodic wrap, of `n` evenly spaced points.
    fn vertical_line(x: f64, n: usize) -> Vec<[f64; 2]> {
        (0..n).map(|k| [x, (k as f64 + 0.3) / n as f64]).collect()
    }

    fn visibility(kernel: KernelKind, x: &[[f64; 2]]) -> f64 {
        let (grid, transfer) = periodic_box();
        let ds = vec![1.0 / x.len() as f64; x.len()];
        saw_tooth_visibility(&transfer, &grid, kernel.kernel(), x, &ds)
    }

    #[test]
    fn a_wall_along_a_grid_line_hides_its_saw_tooth_from_every_kernel() {
        // Points half a cell apart along a grid line: by the partition of unity the
        // alternating forces cancel on every node, at any offset across the line.
        for kernel in [
            KernelKind::Cosine4,
            KernelKind::Peskin4,
            KernelKind::Roma3,
            KernelKind::Bao6,
        ] {
            for x in [0.3, 0.3 + 0.37 / N as f64] {
                let v = visibility(kernel, &vertical_line(x, 2 * N));
                assert!(v < 1e-12, "{kernel:?} at x = {x}: {v:e}");
            }
        }
    }

    #[test]
    fn curved_unevenly_spaced_or_open_walls_show_their_saw_tooth() {
        let h = 1.0 / N as f64;
        let circle = crate::ib::Curve::circle("c", [0.51, 0.49], 10.0 * h, 0.5 * h);
        let shown = [
            ("circle of 10 cells' radius", circle.x.clone()),
            ("line, 0.43 cells apart", vertical_line(0.3, 150)),
        ];
        for (what, x) in shown {
            let v = visibility(KernelKind::Cosine4, &x);
            println!("{what}: saw-tooth visibility {v:.2e}");
            assert!(v > SAW_TOOTH_VISIBILITY_LIMIT, "{what}: {v:e}");
        }
        // An open line: its ends see the saw-tooth.
        let (grid, transfer) = periodic_box();
        let x: Vec<[f64; 2]> = vertical_line(0.3, 2 * N)[..40].to_vec();
        let ds = vec![0.5 * h; x.len()];
        let v = saw_tooth_visibility(&transfer, &grid, KernelKind::Cosine4.kernel(), &x, &ds);
        assert!(v > SAW_TOOTH_VISIBILITY_LIMIT, "open line: {v:e}");
    }
}
