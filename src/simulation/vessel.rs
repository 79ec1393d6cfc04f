//! The paper's periodic-box treatment at run time: the driving regions Ω_up and Ω_dw
//! (Eq. 15–16), the pressure feedback on Ω_dw (Eq. 18), and the vessel's diagnostics.

use crate::analysis::exact::Womersley;
use crate::boundary::feedback::{center_velocity, flux_from_center_velocity, PressureFeedback};
use crate::boundary::waveform::Waveform;
use crate::diagnostics::cycle::VesselSample;
use crate::diagnostics::probes::{crossing_x, flux_y, mean_pressure, mean_pressure_union, v_at};
use crate::fluid::FluidSolver;
use crate::forcing::driving::{DesiredVelocity, DrivingRegion};
use crate::grid::StaggeredVelocity;
use crate::model::Model;
use crate::scene::DesiredVelocity as DesiredSpec;
use crate::units::dyn_to_mmhg;
use crate::vessel::{SegmentKind, Vessel};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

/// Column names of the vessel part of `series.csv` (units in docs/outputs.md).
pub const VESSEL_COLUMNS: &str =
    "diameter,p_transmural,p_target,v_up,v_up_target,v_dw,v_dw_target,q_up,q_dw,v_mid,wall_disp_mid,lumen_area";

/// One row of vessel diagnostics.
#[derive(Clone, Copy, Debug, Default)]
pub struct VesselRow {
    /// cm
    pub diameter: f64,
    /// mmHg
    pub p_transmural: f64,
    /// mmHg
    pub p_target: f64,
    /// cm/s, the longitudinal velocity v at the centres of Ω_up and Ω_dw (negative downstream)
    pub v_up: f64,
    pub v_up_target: f64,
    pub v_dw: f64,
    pub v_dw_target: f64,
    /// cm²/s, the flux through the middle of each region, positive downstream
    pub q_up: f64,
    pub q_dw: f64,
    /// cm/s at the middle of the mid cross-section
    pub v_mid: f64,
    /// cm, outward radial displacement at the mid cross-section (mean of both walls)
    pub wall_disp_mid: f64,
    /// cm², the lumen area between the walls from the centre of Ω_dw to the centre of Ω_up
    /// (the region whose area changes at the rate Q_up − Q_dw)
    pub lumen_area: f64,
}

impl VesselRow {
    /// The part of the row the last-cycle statistics keep.
    pub fn cycle_sample(&self, t: f64) -> VesselSample {
        VesselSample {
            t,
            diameter: self.diameter,
            p_transmural: self.p_transmural,
            p_target: self.p_target,
            v_up: self.v_up,
            v_up_target: self.v_up_target,
        }
    }

    pub fn csv(&self) -> String {
        format!(
            "{:.9e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.9e},{:.9e}",
            self.diameter,
            self.p_transmural,
            self.p_target,
            self.v_up,
            self.v_up_target,
            self.v_dw,
            self.v_dw_target,
            self.q_up,
            self.q_dw,
            self.v_mid,
            self.wall_disp_mid,
            self.lumen_area
        )
    }
}

/// ∫ x dy along the open polyline `points` over the part of it with y ∈ [y_lo, y_hi], oriented
/// so that a wall running monotonically in y gives ∫ x dy in the direction of increasing y (cm²). For a right wall minus a left wall this is the area
/// between them in the band (Green's theorem: the horizontal closing segments add nothing), and
/// it stays correct if the wall folds back in y.
pub fn lumen_area(points: &[[f64; 2]], y_lo: f64, y_hi: f64) -> f64 {
    let mut sum = 0.0;
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        if a[1] == b[1] {
            continue;
        }
        let (ya, yb) = (a[1].clamp(y_lo, y_hi), b[1].clamp(y_lo, y_hi));
        if ya == yb {
            continue;
        }
        let x_of = |y: f64| a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
        sum += 0.5 * (x_of(ya) + x_of(yb)) * (yb - ya);
    }
    // The vessel walls run from the top to the bottom.
    match (points.first(), points.last()) {
        (Some(a), Some(b)) if a[1] > b[1] => -sum,
        _ => sum,
    }
}

/// x of the left and right walls' arterial segments where they cross the mid cross-section
/// (NaN where a wall does not cross it).
pub fn mid_crossings(vessel: &Vessel, walls: [&[[f64; 2]]; 2]) -> [f64; 2] {
    let y_mid = vessel.regions.mid.y;
    let geometry = [&vessel.walls.left, &vessel.walls.right];
    std::array::from_fn(|w| {
        let artery = geometry[w]
            .ranges_of(SegmentKind::Artery)
            .next()
            .unwrap_or(0..geometry[w].len());
        crossing_x(walls[w], artery, y_mid).unwrap_or(f64::NAN)
    })
}

/// Runtime state of the driving regions, feedback and vessel probes.
pub struct VesselDriver {
    pub vessel: Vessel,
    regions: Vec<DrivingRegion>,
    /// Centre speed of Ω_dw set by the feedback (cm/s, positive downstream), shared with its
    /// desired-velocity closure.
    dw_speed: Arc<AtomicU64>,
    feedback: Option<PressureFeedback>,
    /// τ_q of the feedback's flux relaxation (s) and the time step it is applied with.
    response_time: f64,
    dt: f64,
    inlet: Option<Waveform>,
    pressure: Option<Waveform>,
    density: f64,
    /// Index of the left and right wall curves among the IB structures.
    pub wall_index: [usize; 2],
    reference_mid: [f64; 2],
    pub samples: Vec<VesselSample>,
}

fn store(a: &AtomicU64, v: f64) {
    a.store(v.to_bits(), Ordering::Relaxed);
}

fn load(a: &AtomicU64) -> f64 {
    f64::from_bits(a.load(Ordering::Relaxed))
}

impl VesselDriver {
    /// `None` when the model has no vessel.
    pub fn new(model: &Model) -> Option<Self> {
        let vessel = model.structures.vessel.clone()?;
        let scene = &model.scene;
        let grid = &model.grid;
        let density = scene.fluid.density;
        let dw_speed = Arc::new(AtomicU64::new(0f64.to_bits()));
        let r = &vessel.regions;
        let womersley = match scene.driving.as_ref().map(|d| &d.desired) {
            Some(DesiredSpec::Womersley {
                amplitude,
                frequency,
            }) => Some(Womersley {
                radius: vessel.spec.r_up,
                center: 0.0,
                amplitude: *amplitude,
                omega: 2.0 * std::f64::consts::PI * frequency,
                rho: density,
                mu: scene.fluid.viscosity,
            }),
            _ => None,
        };
        let mut regions = Vec::new();
        if let Some(d) = &scene.driving {
            let rect = |x: &crate::vessel::DrivingRegion| [x.rect.x, x.rect.y];
            let (up, dw) = match &womersley {
                Some(w) => {
                    let (w1, w2) = (*w, *w);
                    (
                        DesiredVelocity::Field(Box::new(move |x, _, t| [0.0, w1.v(x, t)])),
                        DesiredVelocity::Field(Box::new(move |x, _, t| [0.0, w2.v(x, t)])),
                    )
                }
                None => {
                    let inlet = model.inlet_waveform.clone().unwrap_or_else(|| {
                        Waveform::from_samples(
                            "zero",
                            vec![0.0, 0.25, 0.5, 0.75],
                            vec![0.0; 4],
                            Some(1.0),
                        )
                        .expect("constant waveform")
                    });
                    let speed = dw_speed.clone();
                    (
                        DesiredVelocity::ParabolicY {
                            x_c: r.up.x_center,
                            half_width: r.up.half_width,
                            // The blood flows towards −y: downstream speed → negative v.
                            center_speed: Box::new(move |t| -inlet.value(t)),
                        },
                        DesiredVelocity::ParabolicY {
                            x_c: r.dw.x_center,
                            half_width: r.dw.half_width,
                            center_speed: Box::new(move |_| -load(&speed)),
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
        let column = grid.height();
        let response_time = match (&feedback, scene.feedback.as_ref()) {
            (Some(fb), Some(spec)) => spec
                .response_time
                .unwrap_or_else(|| fb.inertial_response_time(density, column)),
            _ => 0.0,
        };
        let n_free = scene.structures.len();
        let mid = r.mid;
        let driver = VesselDriver {
            regions,
            dw_speed,
            feedback,
            response_time,
            dt: model.dt,
            inlet: model.inlet_waveform.clone(),
            pressure: model.pressure_waveform.clone(),
            density,
            wall_index: [n_free, n_free + 1],
            reference_mid: [mid.x_left, mid.x_right],
            samples: Vec::new(),
            vessel,
        };
        // Start Ω_dw at the flow Ω_up carries, so the first step sees no artificial jump.
        store(
            &driver.dw_speed,
            driver.inlet_center(0.0) * driver.vessel.regions.up.half_width
                / driver.vessel.regions.dw.half_width,
        );
        Some(driver)
    }

    fn inlet_center(&self, t: f64) -> f64 {
        self.inlet.as_ref().map_or(0.0, |w| w.value(t))
    }

    /// Adds the driving force of the step tⁿ → tⁿ⁺¹ into `out`.
    pub fn add_force(&self, vel: &StaggeredVelocity, t: f64, dt: f64, out: &mut StaggeredVelocity) {
        for r in &self.regions {
            r.add_force(vel, t, dt, self.density, out);
        }
    }

    pub fn drives(&self) -> bool {
        !self.regions.is_empty()
    }

    /// Transmural pressure p_in − p_ex from the probes (dyn/cm²).
    fn transmural(&self, fluid: &FluidSolver) -> f64 {
        let r = &self.vessel.regions;
        mean_pressure(&fluid.grid, &fluid.p, &r.probe_in)
            - mean_pressure_union(&fluid.grid, &fluid.p, &r.probe_ex)
    }

    /// After the step to time t: the feedback sets Ω_dw's centre speed for the next step,
    /// Q_dw = Q_up − β(p̃(t) − (p_in − p_ex)).
    pub fn after_step(&mut self, fluid: &FluidSolver, t: f64) {
        let (Some(fb), Some(p)) = (&self.feedback, &self.pressure) else {
            return;
        };
        let q_up =
            flux_from_center_velocity(self.inlet_center(t), self.vessel.regions.up.half_width);
        let half_width = self.vessel.regions.dw.half_width;
        let q_fb = fb.outflow(q_up, p.value(t), self.transmural(fluid), 0.0);
        let q_now = flux_from_center_velocity(load(&self.dw_speed), half_width);
        let q_dw = PressureFeedback::relaxed_outflow(q_now, q_fb, self.dt, self.response_time);
        store(&self.dw_speed, center_velocity(q_dw, half_width));
    }

    /// The diagnostics at time t from the fluid and the wall positions.
    pub fn sample(&mut self, fluid: &FluidSolver, walls: [&[[f64; 2]]; 2], t: f64) -> VesselRow {
        let g = &fluid.grid;
        let r = &self.vessel.regions;
        let (up_c, dw_c) = (r.up.rect.center(), r.dw.rect.center());
        let y_mid = r.mid.y;
        let [xl, xr] = mid_crossings(&self.vessel, walls);
        let desired_v = |region: usize, x: f64, y: f64| {
            self.regions
                .get(region)
                .map_or(0.0, |d| d.desired.at(x, y, t)[1])
        };
        let p_target = self.pressure.as_ref().map_or(0.0, |p| p.value(t));
        let row = VesselRow {
            diameter: xr - xl,
            p_transmural: dyn_to_mmhg(self.transmural(fluid)),
            p_target: dyn_to_mmhg(p_target),
            v_up: v_at(g, &fluid.vel.v, up_c[0], up_c[1]),
            v_up_target: desired_v(0, up_c[0], up_c[1]),
            v_dw: v_at(g, &fluid.vel.v, dw_c[0], dw_c[1]),
            v_dw_target: desired_v(1, dw_c[0], dw_c[1]),
            q_up: -flux_y(
                g,
                &fluid.vel.v,
                up_c[1],
                r.up.x_center - r.up.half_width,
                r.up.x_center + r.up.half_width,
            ),
            q_dw: -flux_y(
                g,
                &fluid.vel.v,
                dw_c[1],
                r.dw.x_center - r.dw.half_width,
                r.dw.x_center + r.dw.half_width,
            ),
            v_mid: v_at(g, &fluid.vel.v, 0.5 * (xl + xr), y_mid),
            wall_disp_mid: 0.5 * ((xr - self.reference_mid[1]) - (xl - self.reference_mid[0])),
            lumen_area: lumen_area(walls[1], dw_c[1], up_c[1])
                - lumen_area(walls[0], dw_c[1], up_c[1]),
        };
        self.samples.push(row.cycle_sample(t));
        row
    }
}
