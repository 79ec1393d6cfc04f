//! The open vessel's inlet faces: the prescribed profile (parabolic, or Womersley mode by
//! mode) averaged over each face, so the faces carry the profile's flux exactly.

use crate::boundary::womersley_inlet::gauss_legendre;
use crate::boundary::{Waveform, WomersleyInlet};
use crate::scene::OpenInletProfile;
use num_complex::Complex64;
use std::f64::consts::PI;
use std::ops::Range;

/// Gauss points per face for the face averages of the inlet profile.
const FACE_QUADRATURE: usize = 8;

/// The inlet's face velocities as a sum of modes: face f carries
/// Re Σ_k A[f][k] e^{ikωt} (k = 0 real), the profile averaged over the face, so that the faces
/// carry the profile's flux exactly (up to the quadrature).
#[derive(Clone, Debug)]
pub struct InletFaces {
    pub faces: Range<usize>,
    /// `None`: parabolic, face value = shape[f] · v_c(t).
    modes: Option<(Vec<Vec<Complex64>>, f64)>,
    shape: Vec<f64>,
    pub(super) center: Waveform,
    h: f64,
}

impl InletFaces {
    /// `center` is the centre velocity (cm/s, positive downstream); `x0 + k h` the face edges;
    /// the lumen is `x_c ± r`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        profile: OpenInletProfile,
        center: &Waveform,
        faces: Range<usize>,
        x0: f64,
        h: f64,
        [x_c, r]: [f64; 2],
        rho: f64,
        mu: f64,
        harmonics: usize,
    ) -> Result<Self, String> {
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
        let modes = match profile {
            OpenInletProfile::Parabolic => None,
            OpenInletProfile::Womersley => {
                let w = WomersleyInlet::from_center_velocity(center, r, rho, mu, harmonics)
                    .map_err(|e| e.to_string())?;
                let n = w.modes().len();
                let table = faces
                    .clone()
                    .map(|f| {
                        (0..n)
                            .map(|k| average(f, &|s| w.mode_profile(k, s)))
                            .collect()
                    })
                    .collect();
                Some((table, 2.0 * PI / w.period()))
            }
        };
        Ok(InletFaces {
            faces,
            modes,
            shape,
            center: center.clone(),
            h,
        })
    }

    /// Downstream speed (cm/s) on each inlet face at time t.
    pub fn speeds(&self, t: f64, out: &mut [f64]) {
        match &self.modes {
            None => {
                let vc = self.center.value(t);
                for (o, s) in out.iter_mut().zip(&self.shape) {
                    *o = s * vc;
                }
            }
            Some((table, omega)) => {
                for (o, row) in out.iter_mut().zip(table) {
                    let mut v = row[0].re;
                    for (k, a) in row.iter().enumerate().skip(1) {
                        v += (a * Complex64::from_polar(1.0, k as f64 * omega * t)).re;
                    }
                    *o = v;
                }
            }
        }
    }

    /// The flux the faces carry at t (cm²/s).
    pub fn flux(&self, t: f64) -> f64 {
        let mut v = vec![0.0; self.faces.len()];
        self.speeds(t, &mut v);
        v.iter().sum::<f64>() * self.h
    }
}
