//! The periodic box at run time: the driving regions Ω_up and Ω_dw (Eq. 15–16), the pressure
//! feedback on Ω_dw (Eq. 18), and the vessel's diagnostics.

use super::PeriodicBox;
use crate::boundary::feedback::{center_velocity, flux_from_center_velocity, PressureFeedback};
use crate::diagnostics::cycle::VesselSample;
use crate::diagnostics::probes::{flux_y, v_at, CellSet};
use crate::diagnostics::vessel::{lumen_area, mid_crossings, VesselRow, VESSEL_COLUMNS};
use crate::fluid::{FluidSolver, Relaxation};
use crate::grid::Grid;
use crate::ib::IbSystem;
use crate::scenario::{DriverState, ScenarioDriver};
use crate::units::dyn_to_mmhg;

/// The box's state during a run: its resolved objects (cloned from the model) plus the
/// feedback-controlled speed of Ω_dw and the cycle samples.
pub struct BoxDriver {
    setup: PeriodicBox,
    density: f64,
    dt: f64,
    /// Centre speed of Ω_dw set by the feedback (cm/s, positive downstream).
    dw_speed: f64,
    reference_mid: [f64; 2],
    samples: Vec<VesselSample>,
    /// The cells of the lumen probe and of the tissue probes (Eq. 17), found once.
    probe_in: CellSet,
    probe_ex: CellSet,
}

impl BoxDriver {
    /// `rows`: how many series rows the run will write (the samples are kept for each).
    pub fn new(setup: &PeriodicBox, grid: &Grid, density: f64, dt: f64, rows: usize) -> Self {
        let r = &setup.vessel.regions;
        let mut driver = BoxDriver {
            probe_in: CellSet::new(grid, std::slice::from_ref(&r.probe_in)),
            probe_ex: CellSet::new(grid, &r.probe_ex),
            reference_mid: [r.mid.x_left, r.mid.x_right],
            setup: setup.clone(),
            density,
            dt,
            dw_speed: 0.0,
            samples: Vec::with_capacity(rows),
        };
        // Start Ω_dw at the flow Ω_up carries, so the first step sees no artificial jump.
        driver.set_dw_speed(driver.inlet_center(0.0) * r.up.half_width / r.dw.half_width);
        driver
    }

    fn set_dw_speed(&mut self, s: f64) {
        self.dw_speed = s;
        if let Some(dw) = self.setup.regions.get_mut(1) {
            dw.set_controlled_speed(s);
        }
    }

    fn inlet_center(&self, t: f64) -> f64 {
        self.setup.inlet.as_ref().map_or(0.0, |w| w.value(t))
    }

    /// Transmural pressure p_in − p_ex from the probes (dyn/cm²).
    fn transmural(&self, fluid: &FluidSolver) -> f64 {
        self.probe_in.mean(&fluid.p) - self.probe_ex.mean(&fluid.p)
    }

    /// The diagnostics at time t from the fluid and the wall positions.
    fn row(&self, fluid: &FluidSolver, walls: [&[[f64; 2]]; 2], t: f64) -> VesselRow {
        let g = &fluid.grid;
        let r = &self.setup.vessel.regions;
        let (up_c, dw_c) = (r.up.rect.center(), r.dw.rect.center());
        let [xl, xr] = mid_crossings(&self.setup.vessel, walls);
        let desired_v = |region: usize, x: f64, y: f64| {
            self.setup
                .regions
                .get(region)
                .map_or(0.0, |d| d.desired.at(x, y, t)[1])
        };
        let p_target = self.setup.pressure.as_ref().map_or(0.0, |p| p.value(t));
        let flux = |x: &crate::vessel::DrivingRegion, y: f64| {
            -flux_y(
                g,
                &fluid.vel.v,
                y,
                x.x_center - x.half_width,
                x.x_center + x.half_width,
            )
        };
        VesselRow {
            diameter: xr - xl,
            p_transmural: dyn_to_mmhg(self.transmural(fluid)),
            p_target: dyn_to_mmhg(p_target),
            v_up: v_at(g, &fluid.vel.v, up_c[0], up_c[1]),
            v_up_target: desired_v(0, up_c[0], up_c[1]),
            v_dw: v_at(g, &fluid.vel.v, dw_c[0], dw_c[1]),
            v_dw_target: desired_v(1, dw_c[0], dw_c[1]),
            q_up: flux(&r.up, up_c[1]),
            q_dw: flux(&r.dw, dw_c[1]),
            v_mid: v_at(g, &fluid.vel.v, 0.5 * (xl + xr), r.mid.y),
            wall_disp_mid: 0.5 * ((xr - self.reference_mid[1]) - (xl - self.reference_mid[0])),
            lumen_area: lumen_area(walls[1], dw_c[1], up_c[1])
                - lumen_area(walls[0], dw_c[1], up_c[1]),
        }
    }
}

impl ScenarioDriver for BoxDriver {
    /// The feedback's Ω_dw speed (the regions' speeds follow from it) and the samples.
    fn save_state(&self) -> DriverState {
        DriverState {
            values: vec![self.dw_speed],
            samples: self.samples.clone(),
        }
    }

    fn restore_state(&mut self, state: DriverState) -> Result<(), String> {
        let [dw_speed] = state.values[..] else {
            return Err("the saved periodic-box state is not this driver's".into());
        };
        self.set_dw_speed(dw_speed);
        self.samples = state.samples;
        Ok(())
    }

    fn drives(&self) -> bool {
        !self.setup.regions.is_empty()
    }

    fn add_driving(&self, t: f64, dt: f64, out: &mut Relaxation) {
        for r in &self.setup.regions {
            r.add_relaxation(t, dt, self.density, out);
        }
    }

    /// The feedback sets Ω_dw's centre speed for the next step,
    /// Q_dw = Q_up − β(p̃(t) − (p_in − p_ex)), relaxed over τ_q.
    fn after_step(&mut self, fluid: &FluidSolver, t: f64, _dt: f64) {
        let (Some(fb), Some(p)) = (&self.setup.feedback, &self.setup.pressure) else {
            return;
        };
        let r = &self.setup.vessel.regions;
        let q_up = flux_from_center_velocity(self.inlet_center(t), r.up.half_width);
        let half_width = r.dw.half_width;
        let q_fb = fb.outflow(q_up, p.value(t), self.transmural(fluid), 0.0);
        let q_now = flux_from_center_velocity(self.dw_speed, half_width);
        let q_dw =
            PressureFeedback::relaxed_outflow(q_now, q_fb, self.dt, self.setup.response_time);
        self.set_dw_speed(center_velocity(q_dw, half_width));
    }

    fn columns(&self) -> String {
        format!(",{VESSEL_COLUMNS}")
    }

    fn sample(&mut self, fluid: &mut FluidSolver, ib: Option<&IbSystem>, t: f64, out: &mut String) {
        let Some(ib) = ib else { return };
        fluid.fill_velocity_ghosts();
        let [l, r] = self.setup.wall_index;
        let walls = [&ib.structures[l].curve.x[..], &ib.structures[r].curve.x[..]];
        let row = self.row(fluid, walls, t);
        row.write_csv(out);
        self.samples.push(row.cycle_sample(t));
    }

    fn cycle_samples(&self) -> Option<&[VesselSample]> {
        Some(&self.samples)
    }
}
