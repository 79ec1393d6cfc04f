//! Exact solutions of the incompressible Navier–Stokes equations used for verification.

use crate::grid::{Grid, StaggeredVelocity};

use num_complex::Complex64;
use std::f64::consts::PI;

/// A velocity field known in closed form.
pub trait ExactFlow: Send + Sync {
    /// Velocity `(u, v)` at `(x, y)` and time `t` (cm/s).
    fn velocity(&self, x: f64, y: f64, t: f64) -> (f64, f64);
    /// Pressure up to a constant (dyn/cm²), where known.
    fn pressure(&self, _x: f64, _y: f64, _t: f64) -> Option<f64> {
        None
    }
    /// Body force the flow needs (dyn/cm³), uniform in space.
    fn body_force(&self, _t: f64) -> (f64, f64) {
        (0.0, 0.0)
    }
}

/// Decaying Taylor–Green vortex on a periodic box of size `lx × ly` starting at `(x0, y0)`:
/// `u = U sin(a x̂) cos(b ŷ) E`, `v = −U (a/b) cos(a x̂) sin(b ŷ) E`, `E = e^{−ν(a²+b²)t}`,
/// an exact solution with convection because `(u·∇)u` is a gradient.
#[derive(Clone, Copy, Debug)]
pub struct TaylorGreen {
    pub amplitude: f64,
    pub a: f64,
    pub b: f64,
    pub x0: f64,
    pub y0: f64,
    pub nu: f64,
    pub rho: f64,
}

impl TaylorGreen {
    pub fn new(amplitude: f64, waves: f64, x: [f64; 2], y: [f64; 2], nu: f64, rho: f64) -> Self {
        TaylorGreen {
            amplitude,
            a: 2.0 * PI * waves / (x[1] - x[0]),
            b: 2.0 * PI * waves / (y[1] - y[0]),
            x0: x[0],
            y0: y[0],
            nu,
            rho,
        }
    }

    fn decay(&self, t: f64) -> f64 {
        (-self.nu * (self.a * self.a + self.b * self.b) * t).exp()
    }
}

impl ExactFlow for TaylorGreen {
    fn velocity(&self, x: f64, y: f64, t: f64) -> (f64, f64) {
        let (xa, yb) = (self.a * (x - self.x0), self.b * (y - self.y0));
        let e = self.amplitude * self.decay(t);
        (
            e * xa.sin() * yb.cos(),
            -e * (self.a / self.b) * xa.cos() * yb.sin(),
        )
    }

    fn pressure(&self, x: f64, y: f64, t: f64) -> Option<f64> {
        let (xa, yb) = (self.a * (x - self.x0), self.b * (y - self.y0));
        let e = self.amplitude * self.decay(t);
        let r = self.a / self.b;
        Some(0.25 * self.rho * e * e * ((2.0 * xa).cos() + r * r * (2.0 * yb).cos()))
    }
}

/// Plane Poiseuille flow between walls at `lo` and `hi` across one axis with centreline speed
/// `vc` along the other; the body force that drives it is `8 μ vc / W²`.
#[derive(Clone, Copy, Debug)]
pub struct Poiseuille {
    pub lo: f64,
    pub hi: f64,
    pub centerline: f64,
    /// True: walls at x = lo, hi and flow along y; false: walls at y and flow along x.
    pub walls_across_x: bool,
    pub mu: f64,
}

impl Poiseuille {
    pub fn profile(&self, s: f64) -> f64 {
        let w = self.hi - self.lo;
        let z = (s - self.lo) / w;
        4.0 * self.centerline * z * (1.0 - z)
    }

    pub fn driving_force(&self) -> f64 {
        let w = self.hi - self.lo;
        8.0 * self.mu * self.centerline / (w * w)
    }
}

impl ExactFlow for Poiseuille {
    fn velocity(&self, x: f64, y: f64, _t: f64) -> (f64, f64) {
        if self.walls_across_x {
            (0.0, self.profile(x))
        } else {
            (self.profile(y), 0.0)
        }
    }

    fn body_force(&self, _t: f64) -> (f64, f64) {
        if self.walls_across_x {
            (0.0, self.driving_force())
        } else {
            (self.driving_force(), 0.0)
        }
    }
}

/// 2D Womersley flow between no-slip walls at `x = xc ± R`, driven by the body force
/// `f_y = A cos ωt` (which acts as `−∂p/∂y`). With `k = √(iωρ/μ) = √i α / R`:
/// `v(x, t) = Re[ A/(iωρ) (1 − cosh(k (x − xc)) / cosh(k R)) e^{iωt} ]`;
/// the paper's Eq. (23) is written for a pressure gradient `∂p/∂y = A e^{iωt}`, i.e. a force
/// `−A`: the same profile with the sign of A flipped (see docs/model.md §7).
#[derive(Clone, Copy, Debug)]
pub struct Womersley {
    pub radius: f64,
    pub center: f64,
    pub amplitude: f64,
    pub omega: f64,
    pub rho: f64,
    pub mu: f64,
}

impl Womersley {
    /// Womersley number α = R √(ρω/μ).
    pub fn alpha(&self) -> f64 {
        self.radius * (self.rho * self.omega / self.mu).sqrt()
    }

    /// The complex amplitude V(x) with v = Re[V e^{iωt}].
    pub fn amplitude_at(&self, x: f64) -> Complex64 {
        let k = (Complex64::i() * self.omega * self.rho / self.mu).sqrt();
        let base = Complex64::new(self.amplitude, 0.0) / (Complex64::i() * self.omega * self.rho);
        let z = x - self.center;
        base * (Complex64::new(1.0, 0.0) - (k * z).cosh() / (k * self.radius).cosh())
    }

    /// Inside the channel the exact velocity; outside zero (the walls are fixed).
    pub fn v(&self, x: f64, t: f64) -> f64 {
        if (x - self.center).abs() > self.radius {
            return 0.0;
        }
        (self.amplitude_at(x) * Complex64::new(0.0, self.omega * t).exp()).re
    }
}

impl ExactFlow for Womersley {
    fn velocity(&self, x: f64, _y: f64, t: f64) -> (f64, f64) {
        (0.0, self.v(x, t))
    }

    fn body_force(&self, t: f64) -> (f64, f64) {
        (0.0, self.amplitude * (self.omega * t).cos())
    }
}

/// Samples an exact flow onto the faces of a grid (ghosts are filled by the solver).
pub fn sample_velocity(grid: &Grid, exact: &dyn ExactFlow, t: f64) -> StaggeredVelocity {
    let mut vel = StaggeredVelocity::zeros(grid);
    for j in 0..grid.ny {
        for i in 0..=grid.nx {
            let (x, y) = grid.u_face(i, j);
            vel.u[[j + 1, i + 1]] = exact.velocity(x, y, t).0;
        }
    }
    for j in 0..=grid.ny {
        for i in 0..grid.nx {
            let (x, y) = grid.v_face(i, j);
            vel.v[[j + 1, i + 1]] = exact.velocity(x, y, t).1;
        }
    }
    vel
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn womersley_satisfies_its_equation_and_walls() {
        let w = Womersley {
            radius: 0.925,
            center: 0.0,
            amplitude: 100.0,
            omega: 2.0 * PI,
            rho: 1.05,
            mu: 0.25,
        };
        assert!((w.alpha() - 4.7).abs() < 0.1, "alpha = {}", w.alpha());
        assert!(w.v(0.925, 0.3).abs() < 1e-12 && w.v(-0.925, 0.7).abs() < 1e-12);
        // ρ v_t = μ v_xx + A cos ωt, checked by finite differences.
        let (x, t, e) = (0.3, 0.41, 1e-4);
        let vt = (w.v(x, t + e) - w.v(x, t - e)) / (2.0 * e);
        let vxx = (w.v(x + e, t) - 2.0 * w.v(x, t) + w.v(x - e, t)) / (e * e);
        let res = w.rho * vt - w.mu * vxx - w.amplitude * (w.omega * t).cos();
        assert!(res.abs() < 1e-3 * w.amplitude, "residual {res}");
    }

    #[test]
    fn taylor_green_is_divergence_free_and_decays() {
        let tg = TaylorGreen::new(1.0, 1.0, [0.0, 1.0], [0.0, 2.0], 0.01, 1.0);
        let e = 1e-6;
        let (x, y, t) = (0.3, 0.7, 0.2);
        let dudx = (tg.velocity(x + e, y, t).0 - tg.velocity(x - e, y, t).0) / (2.0 * e);
        let dvdy = (tg.velocity(x, y + e, t).1 - tg.velocity(x, y - e, t).1) / (2.0 * e);
        assert!((dudx + dvdy).abs() < 1e-8);
        assert!(tg.velocity(0.25, 0.0, 1.0).0 < tg.velocity(0.25, 0.0, 0.0).0);
    }
}
