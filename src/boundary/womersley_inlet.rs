//! 2D Womersley inlet profile carrying a prescribed flux Q(t) (docs/model.md §7 and §11).
//!
//! For each Fourier mode of the flux, Q(t) = c_0 + Σ_{k≥1} 2 Re[c_k e^{ikωt}], the channel
//! |s| ≤ R with no slip at s = ±R and a spatially uniform driving G_k (a pressure gradient or
//! body force) has the periodic solution of the paper's Eq. 22,
//!
//! ```text
//! ρ ikω V_k = μ V_k'' + G_k,   V_k ∝ 1 − cosh(λ_k s/R)/cosh λ_k,   λ_k = √i α_k,
//! ```
//!
//! α_k = R √(ρkω/μ). Scaling each mode so that ∫ V_k ds = Q̂_k = 2c_k gives
//!
//! ```text
//! V_k(s) = (Q̂_k/(2R)) (1 − cosh(λ_k s/R)/cosh λ_k) / (1 − tanh(λ_k)/λ_k),
//! ```
//!
//! and k = 0 is the Poiseuille parabola V_0 = (3c_0/(4R))(1 − s²/R²) (the λ → 0 limit). The
//! sum therefore carries exactly the (truncated) flux at every instant, which is what makes an
//! inlet built from it mass-consistent with the parabolic inlet it replaces.
//!
//! Numerics: cosh(λz)/cosh λ overflows for large α if written naively, so it is evaluated as
//! (e^{λ(z−1)} + e^{−λ(z+1)})/(1 + e^{−2λ}) (Re λ > 0); for small |λ| (high viscosity or low
//! harmonics) both brackets cancel catastrophically, so there the ratio is summed as the
//! quotient of their Taylor series, which has no cancellation.

use super::{ParameterError, Waveform};
use num_complex::Complex64;
use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// Below this |λ| the profile uses the series form.
const SERIES_LIMIT: f64 = 2.0;

/// The Womersley inlet for one flux waveform across a lumen of half-width R.
#[derive(Clone, Debug, PartialEq)]
pub struct WomersleyInlet {
    half_width: f64,
    rho: f64,
    mu: f64,
    period: f64,
    /// c_k of the flux, k = 0..=k_max.
    modes: Vec<Complex64>,
}

impl WomersleyInlet {
    /// From a flux waveform Q(t) [cm²/s] with `k_max` harmonics.
    pub fn new(
        flow: &Waveform,
        half_width: f64,
        rho: f64,
        mu: f64,
        k_max: usize,
    ) -> Result<Self, ParameterError> {
        // A spline through n samples resolves at most n/2 harmonics (Nyquist); more only cost
        // time (each mode is a quadrature over the whole waveform).
        let resolved = flow.times().len() / 2;
        if k_max > resolved {
            return Err(ParameterError {
                name: "inlet.harmonics".into(),
                value: k_max as f64,
                reason: format!(
                    "more than the {resolved} harmonics the {} samples of {} resolve (half their number)",
                    flow.times().len(),
                    flow.source()
                ),
            });
        }
        Self::from_modes(flow.fourier(k_max), flow.period(), half_width, rho, mu)
    }

    /// From a *centre-velocity* waveform as in `cases/data/aorta_velocity.csv`: the flux is that
    /// of the parabolic profile, Q = (4/3) R v_c, so both inlet treatments carry the same flow.
    pub fn from_center_velocity(
        velocity: &Waveform,
        half_width: f64,
        rho: f64,
        mu: f64,
        k_max: usize,
    ) -> Result<Self, ParameterError> {
        Self::new(
            &velocity.scaled(4.0 / 3.0 * half_width),
            half_width,
            rho,
            mu,
            k_max,
        )
    }

    /// From flux coefficients c_k (k = 0 first, its imaginary part ignored).
    pub fn from_modes(
        modes: Vec<Complex64>,
        period: f64,
        half_width: f64,
        rho: f64,
        mu: f64,
    ) -> Result<Self, ParameterError> {
        ParameterError::check(
            "inlet.half_width",
            half_width,
            half_width > 0.0,
            "must be > 0",
        )?;
        ParameterError::check("fluid.density", rho, rho > 0.0, "must be > 0")?;
        ParameterError::check("fluid.viscosity", mu, mu > 0.0, "must be > 0")?;
        ParameterError::check("waveform.period", period, period > 0.0, "must be > 0")?;
        if modes.is_empty() {
            return Err(ParameterError {
                name: "inlet.harmonics".into(),
                value: 0.0,
                reason: "need at least the mean mode".into(),
            });
        }
        Ok(Self {
            half_width,
            rho,
            mu,
            period,
            modes,
        })
    }

    pub fn half_width(&self) -> f64 {
        self.half_width
    }
    pub fn period(&self) -> f64 {
        self.period
    }
    pub fn modes(&self) -> &[Complex64] {
        &self.modes
    }
    fn omega(&self, k: usize) -> f64 {
        2.0 * PI * k as f64 / self.period
    }

    /// α_k = R √(ρ k ω / μ).
    pub fn womersley_number(&self, k: usize) -> f64 {
        self.half_width * (self.rho * self.omega(k) / self.mu).sqrt()
    }

    /// Complex amplitude V_k(s) of mode k (the velocity is Σ Re[·] with V_0 real and the
    /// k ≥ 1 amplitudes already doubled, i.e. v = V_0 + Σ_{k≥1} Re[V_k e^{ikωt}]).
    pub fn mode_profile(&self, k: usize, s: f64) -> Complex64 {
        let r = self.half_width;
        let z = (s / r).abs();
        if z > 1.0 || k >= self.modes.len() {
            return Complex64::new(0.0, 0.0);
        }
        if k == 0 {
            return Complex64::new(0.75 * self.modes[0].re / r * (1.0 - z * z), 0.0);
        }
        let q_hat = 2.0 * self.modes[k];
        let lambda = Complex64::new(1.0, 1.0) * FRAC_1_SQRT_2 * self.womersley_number(k);
        q_hat / (2.0 * r) * normalised_shape(lambda, z)
    }

    /// The uniform driving G_k of mode k (dyn/cm³ per unit of the flux's units): ρikωV_k − μV_k''.
    pub fn mode_driving(&self, k: usize) -> Complex64 {
        let r = self.half_width;
        if k >= self.modes.len() {
            return Complex64::new(0.0, 0.0);
        }
        if k == 0 {
            // −μ V_0'' with V_0'' = −(3c_0/(4R)) 2/R².
            return Complex64::new(1.5 * self.mu * self.modes[0].re / (r * r * r), 0.0);
        }
        let lambda = Complex64::new(1.0, 1.0) * FRAC_1_SQRT_2 * self.womersley_number(k);
        // ρikω (Q̂/(2R)) / (1 − tanh λ/λ): the cosh parts cancel against μV'' exactly.
        let denominator = one_minus_tanh_over(lambda);
        Complex64::new(0.0, self.rho * self.omega(k)) * (self.modes[k] / r) / denominator
    }

    /// Axial velocity at position s ∈ [−R, R] across the inlet (0 outside), positive along the
    /// flow; time t wraps with the period.
    pub fn velocity(&self, s: f64, t: f64) -> f64 {
        let mut v = self.mode_profile(0, s).re;
        for k in 1..self.modes.len() {
            let phase = Complex64::from_polar(1.0, self.omega(k) * t);
            v += (self.mode_profile(k, s) * phase).re;
        }
        v
    }

    /// The flux the profile carries, c_0 + Σ 2Re[c_k e^{ikωt}] (the truncated waveform).
    pub fn flow(&self, t: f64) -> f64 {
        let mut q = self.modes[0].re;
        for k in 1..self.modes.len() {
            q += 2.0 * (self.modes[k] * Complex64::from_polar(1.0, self.omega(k) * t)).re;
        }
        q
    }

    /// The uniform driving G(t) = Σ modes under which the profile solves ρ∂v/∂t = μ∂²v/∂s² + G.
    pub fn driving(&self, t: f64) -> f64 {
        let mut g = self.mode_driving(0).re;
        for k in 1..self.modes.len() {
            g += (self.mode_driving(k) * Complex64::from_polar(1.0, self.omega(k) * t)).re;
        }
        g
    }
}

/// (1 − cosh(λz)/cosh λ) / (1 − tanh λ/λ) for z ∈ [0, 1]: the mode's shape per mean velocity
/// (its integral over z ∈ [−1, 1] is 2).
fn normalised_shape(lambda: Complex64, z: f64) -> Complex64 {
    if lambda.norm() < SERIES_LIMIT {
        // Numerator Σ λ^{2n}(1 − z^{2n})/(2n)!, denominator Σ λ^{2n} 2n/(2n+1)! (both after
        // multiplying by cosh λ), n ≥ 1; the common λ² is divided out.
        let l2 = lambda * lambda;
        let (mut num, mut den) = (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
        let mut power = Complex64::new(1.0, 0.0); // λ^{2(n−1)}
        let mut fact = 1.0; // (2n)!
        let z2 = z * z;
        let mut z_pow = 1.0;
        for n in 1..30 {
            fact *= (2 * n - 1) as f64 * (2 * n) as f64;
            z_pow *= z2;
            num += power * ((1.0 - z_pow) / fact);
            den += power * ((2 * n) as f64 / (fact * (2 * n + 1) as f64));
            power *= l2;
        }
        num / den
    } else {
        let ratio = ((lambda * (z - 1.0)).exp() + (-lambda * (z + 1.0)).exp())
            / (1.0 + (-2.0 * lambda).exp());
        (1.0 - ratio) / one_minus_tanh_over(lambda)
    }
}

/// 1 − tanh(λ)/λ, by series for small |λ|.
fn one_minus_tanh_over(lambda: Complex64) -> Complex64 {
    if lambda.norm() < SERIES_LIMIT {
        // (λ cosh λ − sinh λ)/(λ cosh λ) = Σ λ^{2n} 2n/(2n+1)! / Σ λ^{2n}/(2n)!.
        let l2 = lambda * lambda;
        let (mut num, mut den) = (Complex64::new(0.0, 0.0), Complex64::new(1.0, 0.0));
        let mut power = Complex64::new(1.0, 0.0);
        let mut fact = 1.0;
        for n in 1..30 {
            fact *= (2 * n - 1) as f64 * (2 * n) as f64;
            power *= l2;
            num += power * ((2 * n) as f64 / (fact * (2 * n + 1) as f64));
            den += power / fact;
        }
        num / den
    } else {
        let e = (-2.0 * lambda).exp();
        1.0 - (1.0 - e) / (1.0 + e) / lambda
    }
}

/// Gauss–Legendre nodes and weights on [−1, 1] (Newton on P_n from the Chebyshev-like guess),
/// for checking fluxes to round-off.
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        let mut z = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            // Three-term recurrence for P_n(z) and its derivative.
            let (mut p0, mut p1) = (1.0, z);
            for j in 2..=n {
                let p2 = ((2 * j - 1) as f64 * z * p1 - (j - 1) as f64 * p0) / j as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 { 1.0 } else { p1 };
            let pm = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (z * pn - pm) / (z * z - 1.0);
            let dz = pn / dp;
            z -= dz;
            if dz.abs() < 1e-15 {
                break;
            }
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
        w[n - 1 - i] = w[i];
    }
    (x, w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials() {
        let (x, w) = gauss_legendre(8);
        let s: f64 = w.iter().sum();
        assert!((s - 2.0).abs() < 1e-14);
        let i: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(14)).sum();
        assert!((i - 2.0 / 15.0).abs() < 1e-14);
    }

    #[test]
    fn series_and_exponential_forms_agree_at_the_switch() {
        for z in [0.0, 0.3, 0.8, 1.0] {
            let lam = Complex64::new(1.0, 1.0) * FRAC_1_SQRT_2 * SERIES_LIMIT;
            let a = normalised_shape(lam * (1.0 - 1e-9), z);
            let e = (-2.0 * lam).exp();
            let exp_form = (1.0
                - ((lam * (z - 1.0)).exp() + (-lam * (z + 1.0)).exp())
                    / (1.0 + (-2.0 * lam).exp()))
                / (1.0 - (1.0 - e) / (1.0 + e) / lam);
            assert!((a - exp_form).norm() < 1e-8, "z={z}: {a} vs {exp_form}");
        }
        // λ → 0: the Poiseuille shape 3/2 (1 − z²).
        let small = normalised_shape(Complex64::new(1e-4, 1e-4), 0.5);
        assert!((small.re - 1.125).abs() < 1e-8);
    }
}
