//! The velocity scale U of a model, estimated once from its effects and scene (the convective
//! limit h/U and the run's blow-up test use it).

use super::{Effect, Model};
use crate::grid::Side;
use crate::scene::{ExactSpec, Scene};

impl Model {
    /// A velocity scale U for the convective limit (cm/s): the largest of the inlet and wall
    /// speeds, the exact solution's amplitude, and what the body force can drive —
    /// `|f|·T/ρ` over one forcing period T (for a steady force T is the run's length, capped by
    /// the Poiseuille balance `|f| L²/(8μ)` across a walled width L).
    pub(super) fn estimate_velocity_scale(&self, s: &Scene) -> f64 {
        let rho = s.fluid.density;
        let mu = s.fluid.viscosity;
        let mut u: f64 = 0.0;
        for e in &self.effects {
            match e {
                Effect::Inlet(i) => u = u.max(i.velocity.abs()),
                Effect::Structure(st) => u = u.max(st.initial_speed),
                Effect::BodyForce {
                    value, frequency, ..
                } => {
                    for (k, f) in value.iter().enumerate() {
                        let f = f.abs();
                        let est = if *frequency > 0.0 {
                            // Inertia-limited response A/(ρω) to an oscillating force.
                            f / (rho * 2.0 * std::f64::consts::PI * frequency)
                        } else {
                            // A force along y is resisted by walls across x and vice versa.
                            let (walled, width) = if k == 1 {
                                (!self.grid.periodic_x, self.grid.width())
                            } else {
                                (!self.grid.periodic_y, self.grid.height())
                            };
                            let free = f * self.t_end / rho;
                            if walled && mu > 0.0 {
                                free.min(f * width * width / (8.0 * mu))
                            } else {
                                free
                            }
                        };
                        u = u.max(est);
                    }
                }
                _ => {}
            }
        }
        for side in Side::ALL {
            for v in &self.bc.side(side).tangential_velocity {
                u = u.max(v.abs());
            }
        }
        if let Some(w) = &self.inlet_waveform {
            // The lumen narrows downstream (R_up/R_dw) and the feedback adds flow: allow 1.5×.
            u = u.max(1.5 * w.max().1.abs().max(w.min().1.abs()));
        }
        if let Some(crate::scene::DesiredVelocity::Womersley {
            amplitude,
            frequency,
        }) = s.driving.as_ref().map(|d| &d.desired)
        {
            u = u.max(amplitude.abs() / (rho * 2.0 * std::f64::consts::PI * frequency));
        }
        match &s.exact {
            Some(ExactSpec::TaylorGreen { amplitude, .. }) => u = u.max(amplitude.abs()),
            Some(ExactSpec::Poiseuille {
                centerline_velocity,
                ..
            }) => u = u.max(centerline_velocity.abs()),
            Some(ExactSpec::Womersley {
                radius,
                amplitude,
                frequency,
            }) => {
                // Inertia-limited A/(ρω) at large α, viscosity-limited A R²/(2μ) at small α.
                let inertial = amplitude.abs() / (rho * 2.0 * std::f64::consts::PI * frequency);
                let viscous = if mu > 0.0 {
                    amplitude.abs() * radius * radius / (2.0 * mu)
                } else {
                    f64::INFINITY
                };
                u = u.max(inertial.min(viscous));
            }
            None => {}
        }
        u
    }
}
