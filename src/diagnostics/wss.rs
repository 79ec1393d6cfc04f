//! Wall shear stress (WSS) on one immersed wall, by two independent routes (docs/model.md §12).
//!
//! **Sign convention.** τ is the tangential traction the lumen fluid exerts on the wall, taken
//! along the *downstream* unit tangent t (for the paper's vessel −y, the direction the blood
//! flows): τ > 0 when the near-wall lumen flow drags the wall downstream. With n the unit normal
//! pointing into the lumen and no slip, τ = μ ∂(u·t)/∂n at the wall (dyn/cm²). The term
//! μ ∂u_n/∂t of the viscous traction is left out: it vanishes on a straight rigid wall and is
//! second order in the wall's slope and motion elsewhere.
//!
//! **Force route.** Integrating the momentum equation over a thin pillbox across the wall
//! gives F = −[σ·n] (F the Lagrangian force density on the fluid, [·] exterior minus lumen),
//! so the fluid's total tangential pull on the wall, lumen plus exterior, is −F·t. The lumen
//! part is τ = −F·t − τ_ext, with τ_ext the exterior WSS estimated by the gradient route on the
//! exterior side (small in the paper's vessel, whose exterior fluid is nearly at rest, but
//! equal to the lumen's in a symmetric channel driven everywhere). F is per unit *reference*
//! length (the curve's Δs weights), so it is rescaled to the current length.
//!
//! **Gradient route.** The IB velocity is smeared over the kernel's support (±2h for the
//! 4-point kernels) around the wall, so the gradient is not read at the wall: the tangential
//! velocity f(s) = u(X + s n)·t is sampled at three distances s = d₁, d₂, d₃ (default 3h, 4h,
//! 5h) and the quadratic through the three samples is differentiated at s = 0 (the Lagrange
//! weights −(d_j + d_k)/((d_i − d_j)(d_i − d_k))). That is exact for quadratics (Poiseuille)
//! and second order in the distances otherwise (error f'''(d₁d₂ + d₁d₃ + d₂d₃)/6). The wall
//! velocity U = J(X)u is *not* used as the value at s = 0: the kernel average of the kinked
//! IB profile is biased by the lumen slope times the kernel's half-moment (≈ 0.3h), and the
//! whole near-wall solution carries the opposite offset so that J(X)u equals the wall's
//! velocity; anchoring the fit at U therefore underestimates τ by a resolution-independent
//! fraction (docs/model.md §12). The optional `anchor_wall_velocity` setting keeps that
//! variant for the comparison. The samples use bilinear interpolation on the MAC faces rather
//! than the IB kernel: bilinear reaches one cell around the sample, so a sample at 3h reads
//! only nodes at least 2h from the wall, outside the band the kernel smears, while a 4-point
//! kernel would need samples beyond 4h.

use super::probes::{u_at, v_at};
use crate::grid::{Grid, StaggeredVelocity};
use crate::ib::curve::Curve;
use crate::ib::kernels::Kernel;
use crate::ib::transfer::TransferGrid;
use std::ops::Range;

/// Which route the primary `wss` array reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WssRoute {
    Force,
    Gradient,
}

impl WssRoute {
    pub fn name(self) -> &'static str {
        match self {
            WssRoute::Force => "force",
            WssRoute::Gradient => "gradient",
        }
    }
}

/// Settings shared by the walls of a run.
#[derive(Clone, Debug)]
pub struct WssSettings {
    /// Dynamic viscosity μ (g/(cm·s)).
    pub mu: f64,
    /// Sample distances along the normal, in mesh widths h (distinct, > 0).
    pub distances: [f64; 3],
    /// Fit the quadratic through U = J(X)u at s = 0 and the first two samples instead
    /// (biased, kept for the comparison in docs/model.md §12).
    pub anchor_wall_velocity: bool,
    pub route: WssRoute,
}

impl WssSettings {
    pub fn new(mu: f64) -> Self {
        WssSettings {
            mu,
            distances: [3.0, 4.0, 5.0],
            anchor_wall_velocity: false,
            // Not the force route, although it is as accurate in the channel tests: in the
            // vessel the per-point Lagrangian force carries point-to-point tangential
            // oscillations of ~1e5 dyn/cm² (modes at ds = h/2 that spreading filters out), so
            // its pointwise τ is noise (docs/model.md §12).
            route: WssRoute::Gradient,
        }
    }
}

/// WSS on one range of points of one curve, with every buffer allocated at construction.
#[derive(Clone, Debug)]
pub struct WallShear {
    /// The curve's name (`left`, `right`, …).
    pub name: String,
    /// The points sampled (the arterial segment).
    pub range: Range<usize>,
    /// Per point: +1 when the counter-clockwise normal of the downstream tangent points into
    /// the lumen, −1 otherwise (fixed at construction from the reference shape).
    lumen_side: Vec<f64>,
    /// +1 when increasing point index runs downstream, −1 otherwise.
    downstream_sign: f64,
    /// Unit downstream tangent and unit lumen normal at the last evaluation.
    pub tangent: Vec<[f64; 2]>,
    pub normal: Vec<[f64; 2]>,
    /// Current length per point (cm), |X_{k+1} − X_{k−1}|/2.
    ds_now: Vec<f64>,
    /// Wall velocity J(X)u (cm/s).
    u_wall: Vec<[f64; 2]>,
    /// τ by the force route (dyn/cm²), exterior correction applied.
    pub force: Vec<f64>,
    /// τ by the gradient route (dyn/cm²).
    pub gradient: Vec<f64>,
    /// Exterior-side WSS estimate used by the force route (dyn/cm²).
    pub exterior: Vec<f64>,
}

impl WallShear {
    /// WSS on `curve`'s points `range`. `downstream` is the direction the flow runs (for the
    /// paper's vessel `[0, −1]`); the lumen lies on the side of each point facing the nearest
    /// point of `other_wall` (the opposite wall's reference positions).
    pub fn new(
        curve: &Curve,
        range: Range<usize>,
        downstream: [f64; 2],
        other_wall: &[[f64; 2]],
    ) -> Self {
        let n = range.len();
        let z = &curve.z;
        // One orientation for the whole segment (its mean tangent), so a curved artery keeps
        // one downstream sense.
        let mean_t = range.clone().fold([0.0, 0.0], |a, k| {
            let t = chord(curve, z, k);
            [a[0] + t[0], a[1] + t[1]]
        });
        let downstream_sign = if mean_t[0] * downstream[0] + mean_t[1] * downstream[1] >= 0.0 {
            1.0
        } else {
            -1.0
        };
        let lumen_side = range
            .clone()
            .map(|k| {
                let t = chord(curve, z, k);
                let t = [downstream_sign * t[0], downstream_sign * t[1]];
                let nrm = [-t[1], t[0]];
                let p = z[k];
                let q = other_wall
                    .iter()
                    .min_by(|a, b| dist2(**a, p).total_cmp(&dist2(**b, p)))
                    .copied()
                    .unwrap_or(p);
                if nrm[0] * (q[0] - p[0]) + nrm[1] * (q[1] - p[1]) >= 0.0 {
                    1.0
                } else {
                    -1.0
                }
            })
            .collect();
        let zeros = vec![0.0; n];
        let zeros2 = vec![[0.0; 2]; n];
        WallShear {
            name: curve.name.clone(),
            range,
            lumen_side,
            downstream_sign,
            tangent: zeros2.clone(),
            normal: zeros2.clone(),
            ds_now: zeros.clone(),
            u_wall: zeros2,
            force: zeros.clone(),
            gradient: zeros.clone(),
            exterior: zeros,
        }
    }

    pub fn len(&self) -> usize {
        self.range.len()
    }

    pub fn is_empty(&self) -> bool {
        self.range.is_empty()
    }

    /// The primary τ array.
    pub fn primary(&self, route: WssRoute) -> &[f64] {
        match route {
            WssRoute::Force => &self.force,
            WssRoute::Gradient => &self.gradient,
        }
    }

    /// Evaluates both routes at the curve's current positions. `vel` must have its ghosts
    /// filled (the bilinear samples near a periodic edge read them); `force` is the curve's
    /// last Lagrangian force density (dyn/cm²).
    // The fluid state, the transfer geometry and the curve are separate owners in a run (the
    // fluid solver and the IB system), so they come in separately.
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate(
        &mut self,
        settings: &WssSettings,
        grid: &Grid,
        transfer: &TransferGrid,
        kernel: &dyn Kernel,
        vel: &StaggeredVelocity,
        curve: &Curve,
        force: &[[f64; 2]],
    ) {
        let x = &curve.x;
        for (i, k) in self.range.clone().enumerate() {
            let c = chord(curve, x, k);
            let len = c[0].hypot(c[1]).max(1e-300);
            let t = [
                self.downstream_sign * c[0] / len,
                self.downstream_sign * c[1] / len,
            ];
            let s = self.lumen_side[i];
            self.tangent[i] = t;
            self.normal[i] = [-s * t[1], s * t[0]];
            self.ds_now[i] = 0.5 * len;
        }
        transfer.interpolate(
            kernel,
            vel.u.view(),
            vel.v.view(),
            &x[self.range.clone()],
            &mut self.u_wall,
        );
        let h = grid.h();
        let d = settings.distances.map(|v| v * h);
        let anchor = settings.anchor_wall_velocity;
        // d/ds at 0 of the quadratic through (d_i, f_i), or through (0, 0), (d₁, f₁), (d₂, f₂).
        let w = if anchor {
            let [d1, d2, _] = d;
            [d2 / (d1 * (d2 - d1)), -d1 / (d2 * (d2 - d1)), 0.0]
        } else {
            let l = |i: usize, j: usize, k: usize| -(d[j] + d[k]) / ((d[i] - d[j]) * (d[i] - d[k]));
            [l(0, 1, 2), l(1, 0, 2), l(2, 0, 1)]
        };
        let mu = settings.mu;
        for (i, k) in self.range.clone().enumerate() {
            let (p, t, n) = (x[k], self.tangent[i], self.normal[i]);
            let uw = if anchor { self.u_wall[i] } else { [0.0; 2] };
            let slope = |sign: f64| {
                (0..3)
                    .filter(|&m| w[m] != 0.0)
                    .map(|m| {
                        let q = [p[0] + sign * d[m] * n[0], p[1] + sign * d[m] * n[1]];
                        let u = velocity_at(grid, vel, q);
                        w[m] * ((u[0] - uw[0]) * t[0] + (u[1] - uw[1]) * t[1])
                    })
                    .sum::<f64>()
            };
            self.gradient[i] = mu * slope(1.0);
            // The exterior traction along t uses the exterior normal −n.
            self.exterior[i] = mu * slope(-1.0);
            let f = force[k];
            let per_length = curve.ds[k] / self.ds_now[i];
            self.force[i] = -(f[0] * t[0] + f[1] * t[1]) * per_length - self.exterior[i];
        }
    }

    /// Scatters a per-segment array into a whole-curve array (0 outside the segment).
    pub fn scatter(&self, values: &[f64], out: &mut [f64]) {
        out.iter_mut().for_each(|o| *o = 0.0);
        out[self.range.clone()].copy_from_slice(values);
    }
}

/// `X_{k+1} − X_{k−1}` (one-sided at the ends of an open curve), through the periodic wrap.
fn chord(curve: &Curve, x: &[[f64; 2]], k: usize) -> [f64; 2] {
    let n = x.len();
    let fwd = if curve.closed || k + 1 < n {
        curve.link(x, k)
    } else {
        [0.0; 2]
    };
    let back = if curve.closed || k > 0 {
        curve.link(x, (k + n - 1) % n)
    } else {
        [0.0; 2]
    };
    [fwd[0] + back[0], fwd[1] + back[1]]
}

fn dist2(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

/// Bilinear velocity at `q` from the MAC faces, with `q` wrapped into the box on periodic axes.
pub fn velocity_at(grid: &Grid, vel: &StaggeredVelocity, q: [f64; 2]) -> [f64; 2] {
    let wrap = |v: f64, lo: f64, len: f64, periodic: bool| {
        if periodic {
            lo + (v - lo).rem_euclid(len)
        } else {
            v
        }
    };
    let x = wrap(q[0], grid.x0, grid.width(), grid.periodic_x);
    let y = wrap(q[1], grid.y0, grid.height(), grid.periodic_y);
    [u_at(grid, &vel.u, x, y), v_at(grid, &vel.v, x, y)]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A straight wall at x = x_w, points ordered upwards; lumen towards x = 0.
    fn wall(x_w: f64) -> Curve {
        let pts: Vec<[f64; 2]> = (0..40).map(|k| [x_w, 0.05 * k as f64]).collect();
        Curve::from_points("w", pts, false)
    }

    #[test]
    fn orientation_follows_downstream_and_lumen() {
        let c = wall(1.0);
        let other = [[-1.0, 1.0]];
        let w = WallShear::new(&c, 5..30, [0.0, -1.0], &other);
        // Points run upwards, downstream is −y: the sense flips.
        assert_eq!(w.downstream_sign, -1.0);
        // t = (0, −1); its counter-clockwise normal (1, 0) points away from the lumen.
        assert!(w.lumen_side.iter().all(|&s| s == -1.0));
    }

    #[test]
    fn quadratic_profiles_are_differentiated_exactly() {
        // u_y = 3 + 2x − 5x² left of a wall at x = 1 (lumen at x < 1): along t = (0, −1) and
        // n = (−1, 0), τ = μ d(−u_y)/d(−x) = μ u_y'(1).
        let g = Grid::new([-2.0, 2.0], [0.0, 2.0], [64, 32], [true, true]);
        let mut vel = StaggeredVelocity::zeros(&g);
        for ((_, i), v) in vel.v.indexed_iter_mut() {
            let x = g.x0 + (i as f64 - 0.5) * g.hx;
            *v = 3.0 + 2.0 * x - 5.0 * x * x;
        }
        let c = wall(1.0);
        let mut w = WallShear::new(&c, 5..30, [0.0, -1.0], &[[-1.0, 0.5]]);
        let t = TransferGrid::new(&g, [[false; 2]; 2]);
        let kernel = crate::ib::KernelKind::Cosine4.kernel();
        let s = WssSettings::new(0.5);
        w.evaluate(&s, &g, &t, kernel, &vel, &c, &vec![[0.0; 2]; c.len()]);
        let exact = 0.5 * (2.0 - 10.0);
        // The samples fall half-way between v-face columns, where linear interpolation of the
        // quadratic errs by the same u''h²/8 at each; the derivative weights (summing to 0)
        // cancel it.
        for v in &w.gradient {
            assert!((v - exact).abs() < 1e-9 * exact.abs(), "{v} vs {exact}");
        }
    }
}
