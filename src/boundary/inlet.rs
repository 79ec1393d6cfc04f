//! The one velocity inlet: a run of boundary faces whose inflow speed is a fixed shape across
//! the faces times a function of time, or (Womersley) a sum of modes per face. Both the flow
//! scenes' side inlets (`[boundary] north = { inlet = … }`) and the open vessel's inlet fill
//! their faces through [`InletFaces::fill`].
//!
//! Two ways to put a profile on faces, kept because each scene's numbers depend on its own:
//! - [`InletFaces::sampled`]: the profile at each face's centre (the side inlets);
//! - [`InletFaces::averaged`]: the profile averaged over each face by Gauss–Legendre
//!   quadrature, so the faces carry the profile's flux exactly (the open vessel, where the
//!   inlet's flux is the measured quantity).

use crate::boundary::womersley_inlet::gauss_legendre;
use crate::boundary::{Waveform, WomersleyInlet};
use num_complex::Complex64;
use std::f64::consts::PI;
use std::ops::Range;

/// Gauss points per face for the face averages of the inlet profile.
const FACE_QUADRATURE: usize = 8;

/// The shape across a sampled inlet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SampledShape {
    /// `4s(1 − s)` of the position s ∈ [0, 1] across the inlet: zero at both ends.
    Parabolic,
    Uniform,
}

/// The shape across an averaged (open vessel) inlet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AveragedProfile {
    /// v_c(t)(1 − (x − x_c)²/R²).
    Parabolic,
    /// Mode by mode from the centre-speed waveform (docs/model.md §11).
    Womersley,
}

/// How the face speeds change in time.
#[derive(Clone, Debug, PartialEq)]
enum InletTime {
    /// shape × (1 − e^{−t/ramp}) (× 1 without a ramp); the shape holds the peak speed.
    Ramp { peak: f64, ramp: Option<f64> },
    /// shape × the centre speed v_c(t).
    Centre(Waveform),
    /// Re Σ_k A[f][k] e^{ikωt} per face f (k = 0 real); `centre` is what it was built from.
    Modes {
        centre: Waveform,
        table: Vec<Vec<Complex64>>,
        omega: f64,
    },
}

/// An inlet's faces and their inflow speed (cm/s, positive into the domain) at any time.
#[derive(Clone, Debug, PartialEq)]
pub struct InletFaces {
    pub faces: Range<usize>,
    /// Per face: the factor the time function multiplies (unused by `Modes`).
    shape: Vec<f64>,
    time: InletTime,
    /// Face width (cm).
    h: f64,
}

impl InletFaces {
    /// A side inlet between `from` and `to` along the side (cm), faces `faces` starting at
    /// `x0` with width `h`: the shape at each face's centre times `peak` (cm/s), ramped in by
    /// `1 − e^{−t/ramp}` if `ramp` is given.
    pub fn sampled(
        shape: SampledShape,
        peak: f64,
        ramp: Option<f64>,
        faces: Range<usize>,
        x0: f64,
        h: f64,
        [from, to]: [f64; 2],
    ) -> Self {
        let factor = |c: f64| match shape {
            SampledShape::Uniform => 1.0,
            SampledShape::Parabolic => {
                let s = ((c - from) / (to - from)).clamp(0.0, 1.0);
                4.0 * s * (1.0 - s)
            }
        };
        let shape = faces
            .clone()
            .map(|k| peak * factor(x0 + (k as f64 + 0.5) * h))
            .collect();
        InletFaces {
            faces,
            shape,
            time: InletTime::Ramp { peak, ramp },
            h,
        }
    }

    /// The open vessel's inlet: `centre` is the centre velocity (cm/s, positive downstream);
    /// `x0 + k h` the face edges; the lumen is `x_c ± r`; each face carries the profile's
    /// average over its part of the lumen.
    #[allow(clippy::too_many_arguments)]
    pub fn averaged(
        profile: AveragedProfile,
        centre: &Waveform,
        faces: Range<usize>,
        x0: f64,
        h: f64,
        [x_c, r]: [f64; 2],
        rho: f64,
        mu: f64,
        harmonics: usize,
    ) -> Result<Self, super::ParameterError> {
        let (gx, gw) = gauss_legendre(FACE_QUADRATURE);
        // ∫ over the face ∩ lumen of g(s), divided by h.
        let average = |k: usize, g: &dyn Fn(f64) -> Complex64| -> Complex64 {
            let a = (x0 + k as f64 * h).max(x_c - r);
            let b = (x0 + (k + 1) as f64 * h).min(x_c + r);
            if b <= a {
                return Complex64::new(0.0, 0.0);
            }
            let mut sum = Complex64::new(0.0, 0.0);
            for (x, w) in gx.iter().zip(&gw) {
                let s = 0.5 * (a + b) + 0.5 * (b - a) * x - x_c;
                sum += g(s) * (0.5 * (b - a) * w);
            }
            sum / h
        };
        let shape: Vec<f64> = faces
            .clone()
            .map(|k| average(k, &|s| Complex64::new(1.0 - (s / r).powi(2), 0.0)).re)
            .collect();
        let time = match profile {
            AveragedProfile::Parabolic => InletTime::Centre(centre.clone()),
            AveragedProfile::Womersley => {
                let w = WomersleyInlet::from_center_velocity(centre, r, rho, mu, harmonics)?;
                let n = w.modes().len();
                let table = faces
                    .clone()
                    .map(|f| {
                        (0..n)
                            .map(|k| average(f, &|s| w.mode_profile(k, s)))
                            .collect()
                    })
                    .collect();
                InletTime::Modes {
                    centre: centre.clone(),
                    table,
                    omega: 2.0 * PI / w.period(),
                }
            }
        };
        Ok(InletFaces {
            faces,
            shape,
            time,
            h,
        })
    }

    /// Writes `inward × speed(t)` on the inlet's faces of a side's `normal_velocity`
    /// (`inward` = −(the side's outward sign): the grid's sign of flow into the domain).
    pub fn fill(&self, t: f64, inward: f64, normal_velocity: &mut [f64]) {
        self.write(t, inward, &mut normal_velocity[self.faces.clone()]);
    }

    /// Inflow speed (cm/s) on each inlet face at time t (`out` has one entry per face).
    pub fn speeds(&self, t: f64, out: &mut [f64]) {
        self.write(t, 1.0, out);
    }

    /// `sign × speed(t)` per inlet face into `out`.
    fn write(&self, t: f64, sign: f64, out: &mut [f64]) {
        match &self.time {
            InletTime::Ramp { ramp, .. } => {
                let f = ramp_factor(*ramp, t);
                for (o, s) in out.iter_mut().zip(&self.shape) {
                    *o = sign * (s * f);
                }
            }
            InletTime::Centre(centre) => {
                let vc = centre.value(t);
                for (o, s) in out.iter_mut().zip(&self.shape) {
                    *o = sign * (s * vc);
                }
            }
            InletTime::Modes { table, omega, .. } => {
                for (o, row) in out.iter_mut().zip(table) {
                    let mut v = row[0].re;
                    for (k, a) in row.iter().enumerate().skip(1) {
                        v += (a * Complex64::from_polar(1.0, k as f64 * omega * t)).re;
                    }
                    *o = sign * v;
                }
            }
        }
    }

    /// The prescribed centre (peak) speed at t (cm/s).
    pub fn centre_speed(&self, t: f64) -> f64 {
        match &self.time {
            InletTime::Ramp { peak, ramp } => peak * ramp_factor(*ramp, t),
            InletTime::Centre(c) | InletTime::Modes { centre: c, .. } => c.value(t),
        }
    }

    /// The flux the faces carry at t (cm²/s).
    pub fn flux(&self, t: f64) -> f64 {
        let mut v = vec![0.0; self.faces.len()];
        self.speeds(t, &mut v);
        v.iter().sum::<f64>() * self.h
    }
}

/// Ramp factor `1 − e^{−t/ramp}` (1 without a ramp).
fn ramp_factor(ramp: Option<f64>, t: f64) -> f64 {
    match ramp {
        Some(r) if r > 0.0 => 1.0 - (-t / r).exp(),
        _ => 1.0,
    }
}
