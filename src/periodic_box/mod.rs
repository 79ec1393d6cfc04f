//! The paper's periodic box resolved once (Eqs. 15–18): the driving regions Ω_up and Ω_dw
//! with their desired velocities, the pressure feedback and its response time. The run's
//! driver clones these objects and keeps only the state that changes (Ω_dw's speed, samples).

use crate::analysis::exact::Womersley;
use crate::boundary::feedback::PressureFeedback;
use crate::boundary::waveform::Waveform;
use crate::forcing::driving::{CenterSpeed, DesiredVelocity, DrivingRegion};
use crate::grid::Grid;
use crate::scene::{DesiredVelocity as DesiredSpec, Scene};
use crate::vessel::Vessel;

mod driver;
pub use driver::BoxDriver;

/// Everything the periodic-box vessel needs at run time.
#[derive(Clone, Debug)]
pub struct PeriodicBox {
    pub vessel: Vessel,
    /// Ω_up then Ω_dw (empty without `[driving]`).
    pub regions: Vec<DrivingRegion>,
    pub feedback: Option<PressureFeedback>,
    /// τ_q of the feedback's flux relaxation (s).
    pub response_time: f64,
    /// Centre velocity of Ω_up (cm/s, positive downstream).
    pub inlet: Option<Waveform>,
    /// Target transmural pressure (dyn/cm²).
    pub pressure: Option<Waveform>,
    /// Index of the left and right wall curves among the IB structures.
    pub wall_index: [usize; 2],
}

impl PeriodicBox {
    pub fn resolve(
        scene: &Scene,
        grid: &Grid,
        vessel: Vessel,
        inlet: Option<Waveform>,
        pressure: Option<Waveform>,
    ) -> Self {
        let density = scene.fluid.density;
        let r = &vessel.regions;
        let mut regions = Vec::new();
        if let Some(d) = &scene.driving {
            let rect = |x: &crate::vessel::DrivingRegion| [x.rect.x, x.rect.y];
            let (up, dw) = match &d.desired {
                DesiredSpec::Womersley {
                    amplitude,
                    frequency,
                } => {
                    let w = Womersley {
                        radius: vessel.spec.r_up,
                        center: 0.0,
                        amplitude: *amplitude,
                        omega: 2.0 * std::f64::consts::PI * frequency,
                        rho: density,
                        mu: scene.fluid.viscosity,
                    };
                    (DesiredVelocity::Womersley(w), DesiredVelocity::Womersley(w))
                }
                DesiredSpec::Waveform {} => {
                    let inlet = inlet.clone().unwrap_or_else(zero_waveform);
                    // Start Ω_dw at the flow Ω_up carries, so the first step sees no jump.
                    let dw0 = inlet.value(0.0) * r.up.half_width / r.dw.half_width;
                    (
                        DesiredVelocity::ParabolicY {
                            x_c: r.up.x_center,
                            half_width: r.up.half_width,
                            downstream: CenterSpeed::Waveform(inlet),
                        },
                        DesiredVelocity::ParabolicY {
                            x_c: r.dw.x_center,
                            half_width: r.dw.half_width,
                            downstream: CenterSpeed::Controlled(dw0),
                        },
                    )
                }
            };
            regions.push(DrivingRegion::new("up", grid, rect(&r.up), d.alpha, up));
            regions.push(DrivingRegion::new("dw", grid, rect(&r.dw), d.alpha, dw));
        }
        let feedback = scene
            .feedback
            .as_ref()
            .and_then(|f| PressureFeedback::new(f.beta, r.dw.half_width).ok());
        // τ_q: the scene's, or the inertial time of the fluid loop that must accelerate when
        // Ω_dw changes its flux — the whole periodic column, lumen and reservoir
        // (PressureFeedback::relaxed_outflow says why; docs/model.md A6).
        let response_time = match (&feedback, scene.feedback.as_ref()) {
            (Some(fb), Some(spec)) => spec
                .response_time
                .unwrap_or_else(|| fb.inertial_response_time(density, grid.height())),
            _ => 0.0,
        };
        let n_free = scene.structures.len();
        PeriodicBox {
            vessel,
            regions,
            feedback,
            response_time,
            inlet,
            pressure,
            wall_index: [n_free, n_free + 1],
        }
    }
}

fn zero_waveform() -> Waveform {
    Waveform::from_samples("zero", vec![0.0, 0.25, 0.5, 0.75], vec![0.0; 4], Some(1.0))
        .expect("constant waveform")
}
