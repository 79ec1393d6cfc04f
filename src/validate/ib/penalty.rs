//! The penalty mass: the oscillation of a massive ring against its two-mass frequency.

use super::*;

#[derive(Clone, Debug)]
pub struct PenaltyResult {
    /// Measured angular frequency of the n = 2 mode (rad/s).
    pub omega_measured: f64,
    /// The n = 2 mode of the two-mass system: the massless points carry the fluid's added mass
    /// `m_a = ρR/2` (inside, potential flow ∝ r² cos 2θ) `+ ρR/2` (outside, ∝ r⁻² cos 2θ)
    /// `+ ρδ` (the two Stokes layers, δ = √(2ν/ω), where the potential flow's tangential slip
    /// is brought to the wall's), held by `c_s` and tied to `M` by `K` in series; see
    /// [`two_mass_omega`]. For K → ∞ and δ → 0 it is `√(c_s/(M + ρR))`.
    pub omega_predicted: f64,
    /// `√(c_s/(M + ρR))` (inviscid, rigid penalty springs), for reference.
    pub omega_inviscid: f64,
    /// Largest |Y − X| over the run (cm).
    pub max_separation: f64,
    pub k: f64,
    pub dt: f64,
}

/// A circle (R = 0.25) of massive points (M = 1 g/cm²) tethered by target springs
/// (c_s = 100 dyn/cm³) in the periodic unit box (n², ρ = 1, μ = 0.01), started with an
/// n = 2 radial perturbation of 0.1 h; penalty K = `k_dt2`/dt². Runs `periods` predicted
/// periods and measures the frequency from the zero crossings of the mode amplitude.
pub fn penalty_oscillation(
    kind: KernelKind,
    n: usize,
    k_dt2: f64,
    dt: f64,
    periods: f64,
) -> PenaltyResult {
    let (rho, mu, r, m, c_s) = (1.0, 0.01, 0.25, 1.0, 100.0);
    let h = 1.0 / n as f64;
    let (mut fluid, bc) = periodic_box(n, 1.0, rho, mu);
    let mut c = Curve::circle("wall", [0.5, 0.5], r, 0.5 * h).with_uniform(SegmentCoefficients {
        target: c_s,
        mass: m,
        ..Default::default()
    });
    let eps = 0.1 * h;
    let np = c.len();
    let theta: Vec<f64> = (0..np).map(|k| TAU * k as f64 / np as f64).collect();
    for (x, th) in c.x.iter_mut().zip(&theta) {
        let d = eps * (2.0 * th).cos();
        *x = [x[0] + d * th.cos(), x[1] + d * th.sin()];
    }
    let k = k_dt2 / (dt * dt);
    let mut ib = system(
        vec![Structure::new(c, Some(k))],
        kind,
        IbScheme::Midpoint,
        &fluid,
    );
    let omega_inviscid = (c_s / (m + rho * r)).sqrt();
    let k_pen = k;
    // δ depends on ω: two fixed-point passes converge to far below the tolerance.
    let mut omega_predicted = omega_inviscid;
    for _ in 0..3 {
        let delta = (2.0 * mu / rho / omega_predicted).sqrt();
        omega_predicted = two_mass_omega(c_s, k_pen, m, rho * (r + delta));
    }
    let steps = (periods * TAU / omega_predicted / dt).round() as usize;
    let mode = |x: &[[f64; 2]]| {
        x.iter()
            .zip(&theta)
            .map(|(p, th)| ((p[0] - 0.5).hypot(p[1] - 0.5) - r) * (2.0 * th).cos())
            .sum::<f64>()
            * 2.0
            / np as f64
    };
    let mut prev = mode(&ib.structures[0].curve.x);
    let mut crossings = Vec::new();
    let mut max_sep = 0.0f64;
    for s in 0..steps {
        let st = ib.step(&mut fluid, dt, &bc, None).expect("penalty step");
        max_sep = max_sep.max(st.max_penalty_separation);
        let cur = mode(&ib.structures[0].curve.x);
        if prev.signum() != cur.signum() && cur != 0.0 {
            crossings.push((s as f64 + prev / (prev - cur)) * dt);
        }
        prev = cur;
    }
    // Successive zero crossings are half a period apart.
    let omega_measured = if crossings.len() >= 3 {
        let half = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        PI / half
    } else {
        f64::NAN
    };
    PenaltyResult {
        omega_measured,
        omega_predicted,
        omega_inviscid,
        max_separation: max_sep,
        k,
        dt,
    }
}

/// Lower eigenfrequency of `m_a ẍ = −c_s x + K (y − x)`, `M ÿ = −K (y − x)`:
/// `m_a M ω⁴ − ((c_s + K) M + K m_a) ω² + c_s K = 0`.
pub fn two_mass_omega(c_s: f64, k: f64, m: f64, m_a: f64) -> f64 {
    let (a, b, c) = (m_a * m, (c_s + k) * m + k * m_a, c_s * k);
    // The smaller root in the cancellation-free form 2c/(b + √(b² − 4ac)).
    (2.0 * c / (b + (b * b - 4.0 * a * c).sqrt())).sqrt()
}

// ---------------------------------------------------------------------------------------------
// Stability against the reported limits.
