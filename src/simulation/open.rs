//! The open vessel at run time (`[vessel] layout = "open"`, docs/boundaries.md): inlet face
//! velocities from the waveform (parabolic or Womersley), outlet pressures from each outlet's
//! model with the flux of the previous step (explicit coupling), the exterior held at zero
//! pressure, optional backflow stabilisation, and the vessel diagnostics — the same
//! `VESSEL_COLUMNS` as the periodic box plus per-outlet columns.

use super::vessel::{lumen_area, mid_crossings, VesselRow};
use crate::boundary::womersley_inlet::gauss_legendre;
use crate::boundary::{stabilise_backflow, Waveform, WomersleyInlet};
use crate::diagnostics::cycle::VesselSample;
use crate::diagnostics::probes::{mean_pressure, mean_pressure_union, v_at};
use crate::fluid::FluidSolver;
use crate::grid::{BoundaryConditions, Grid};
use crate::model::Model;
use crate::open_boundary::{OpenBoundary, ResolvedOutlet};
use crate::scene::{OpenInletProfile, OutletKind};
use crate::units::dyn_to_mmhg;
use crate::vessel::Vessel;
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
    center: Waveform,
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

/// Runtime state of the open vessel.
pub struct OpenDriver {
    open: OpenBoundary,
    inlet: InletFaces,
    vessel: Vessel,
    density: f64,
    viscosity: f64,
    /// Backflow β of each face of the south and north sides (0: no stabilisation there).
    beta_south: Vec<f64>,
    beta_north: Vec<f64>,
    /// Outward normal velocity of each face of one side (scratch of `fill_bc`).
    u_n: Vec<f64>,
    pressure: Option<Waveform>,
    /// Index of the left and right wall curves among the IB structures.
    pub wall_index: [usize; 2],
    reference_mid: [f64; 2],
    /// Last measured outflow of each outlet (cm²/s).
    q_out: Vec<f64>,
    scratch: Vec<f64>,
    pub samples: Vec<VesselSample>,
}

/// Outward normal velocity on south-side face i (v at the boundary row j = 1 points along +y,
/// the outward normal along −y).
fn south_out(v: &ndarray::Array2<f64>, i: usize) -> f64 {
    -v[[1, i + 1]]
}

fn north_out(grid: &Grid, v: &ndarray::Array2<f64>, i: usize) -> f64 {
    v[[grid.ny + 1, i + 1]]
}

impl OpenDriver {
    /// `None` unless the model is an open vessel.
    pub fn new(model: &Model) -> Result<Option<Self>, String> {
        let (Some(open), Some(vessel)) = (model.open.clone(), model.structures.vessel.clone())
        else {
            return Ok(None);
        };
        let g = &model.grid;
        let s = &model.scene;
        let inlet = InletFaces::new(
            open.inlet.profile,
            &open.inlet_waveform,
            open.faces.inlet.clone(),
            g.x0,
            g.hx,
            open.faces.inlet_lumen,
            s.fluid.density,
            s.fluid.viscosity,
            open.inlet.harmonics,
        )?;
        let n_free = s.structures.len();
        let mid = vessel.regions.mid;
        let q0 = inlet.flux(0.0);
        let (mut beta_south, mut beta_north) = (vec![0.0; g.nx], vec![0.0; g.nx]);
        for o in &open.outlets {
            beta_south[o.faces.clone()].fill(o.backflow.unwrap_or(0.0));
        }
        let b_ext = open.exterior_backflow.unwrap_or(0.0);
        for (betas, ranges) in [
            (&mut beta_south, &open.faces.exterior_south),
            (&mut beta_north, &open.faces.exterior_north),
        ] {
            for r in ranges {
                betas[r.clone()].fill(b_ext);
            }
        }
        Ok(Some(OpenDriver {
            q_out: vec![q0 / open.outlets.len().max(1) as f64; open.outlets.len()],
            scratch: vec![0.0; open.faces.inlet.len()],
            inlet,
            open,
            vessel,
            density: s.fluid.density,
            viscosity: s.fluid.viscosity,
            beta_south,
            beta_north,
            u_n: vec![0.0; g.nx],
            pressure: model.pressure_waveform.clone(),
            wall_index: [n_free, n_free + 1],
            reference_mid: [mid.x_left, mid.x_right],
            samples: Vec::new(),
        }))
    }

    /// The outlets as resolved (names, kinds, faces).
    pub fn outlets(&self) -> &[ResolvedOutlet] {
        &self.open.outlets
    }

    /// Writes the inlet velocities and the outlet and exterior pressures for time `t` into
    /// `bc` (after `Model::update_boundary_values`). `vel` is the current velocity, used by the
    /// backflow stabilisation (None: no stabilisation, e.g. for the initial state).
    pub fn fill_bc(
        &mut self,
        t: f64,
        grid: &Grid,
        vel: Option<&ndarray::Array2<f64>>,
        bc: &mut BoundaryConditions,
    ) {
        self.inlet.speeds(t, &mut self.scratch);
        for (k, s) in self.inlet.faces.clone().zip(&self.scratch) {
            // North side: the downstream direction is −y.
            bc.north.normal_velocity[k] = -s;
        }
        for o in &self.open.outlets {
            bc.south.pressure[o.faces.clone()].fill(o.model.pressure(t));
        }
        for r in &self.open.faces.exterior_north {
            bc.north.pressure[r.clone()].fill(0.0);
        }
        for r in &self.open.faces.exterior_south {
            bc.south.pressure[r.clone()].fill(0.0);
        }
        let Some(v) = vel else { return };
        // Backflow stabilisation, both parts, on the faces that ask for it.
        let (rho, mu, h) = (self.density, self.viscosity, grid.hy);
        for (i, u) in self.u_n.iter_mut().enumerate() {
            *u = south_out(v, i);
        }
        stabilise_backflow(&self.beta_south, &self.u_n, rho, mu, h, &mut bc.south);
        for (i, u) in self.u_n.iter_mut().enumerate() {
            *u = north_out(grid, v, i);
        }
        stabilise_backflow(&self.beta_north, &self.u_n, rho, mu, h, &mut bc.north);
    }

    /// The initial pressure field: the first outlet's pressure inside the lumen, 0 in the
    /// tissue (the wall is preloaded to hold the jump, `wall.initial_pressure`), so the
    /// first step sees no impulse.
    pub fn initial_pressure(&self, grid: &Grid) -> ndarray::Array2<f64> {
        let p0 = self
            .open
            .outlets
            .first()
            .map_or(0.0, |o| o.model.pressure(0.0));
        let mut p = grid.cell_array();
        let spec = &self.vessel.spec;
        for j in 0..grid.ny {
            let y = grid.y0 + (j as f64 + 0.5) * grid.hy;
            let (l, r) = (
                spec.wall_x(crate::vessel::Side::Left, y),
                spec.wall_x(crate::vessel::Side::Right, y),
            );
            for i in 0..grid.nx {
                let x = grid.x0 + (i as f64 + 0.5) * grid.hx;
                if x > l && x < r {
                    p[[j + 1, i + 1]] = p0;
                }
            }
        }
        p
    }

    fn flux(&self, grid: &Grid, v: &ndarray::Array2<f64>, faces: Range<usize>) -> f64 {
        faces.map(|i| south_out(v, i)).sum::<f64>() * grid.hx
    }

    /// After the step to time t (length dt): measure each outlet's flux and advance its model.
    pub fn after_step(&mut self, fluid: &FluidSolver, dt: f64) {
        let g = &fluid.grid;
        for (k, o) in self.open.outlets.iter_mut().enumerate() {
            let q = o
                .faces
                .clone()
                .map(|i| south_out(&fluid.vel.v, i))
                .sum::<f64>()
                * g.hx;
            self.q_out[k] = q;
            o.model.advance(q, dt);
        }
    }

    /// Header of the columns after `VESSEL_COLUMNS`.
    pub fn extra_columns(&self) -> String {
        let mut cols = Vec::new();
        for o in &self.open.outlets {
            cols.push(format!("q_out_{}", o.name));
            cols.push(format!("p_out_{}", o.name));
            if o.kind == OutletKind::Windkessel {
                cols.push(format!("pd_out_{}", o.name));
            }
        }
        cols.push("q_exterior".into());
        cols.join(",")
    }

    /// The diagnostics at time t: the vessel row and the extra columns as CSV.
    pub fn sample(
        &mut self,
        fluid: &FluidSolver,
        walls: [&[[f64; 2]]; 2],
        t: f64,
    ) -> (VesselRow, String) {
        let g = &fluid.grid;
        let v = &fluid.vel.v;
        let r = &self.vessel.regions;
        let (up_c, dw_c) = (r.up.rect.center(), r.dw.rect.center());
        let y_mid = r.mid.y;
        let [xl, xr] = mid_crossings(&self.vessel, walls);
        let transmural =
            mean_pressure(g, &fluid.p, &r.probe_in) - mean_pressure_union(g, &fluid.p, &r.probe_ex);
        let q_up = -self
            .inlet
            .faces
            .clone()
            .map(|i| north_out(g, v, i))
            .sum::<f64>()
            * g.hx;
        let q_outs: Vec<f64> = self
            .open
            .outlets
            .iter()
            .map(|o| self.flux(g, v, o.faces.clone()))
            .collect();
        let q_exterior = self
            .open
            .faces
            .exterior_north
            .iter()
            .flat_map(|r| r.clone())
            .map(|i| north_out(g, v, i))
            .sum::<f64>()
            * g.hx
            + self
                .open
                .faces
                .exterior_south
                .iter()
                .map(|r| self.flux(g, v, r.clone()))
                .sum::<f64>();
        let p_target = self.pressure.as_ref().map_or(0.0, |p| p.value(t));
        let l = self.vessel.spec.domain_length;
        let row = VesselRow {
            diameter: xr - xl,
            p_transmural: dyn_to_mmhg(transmural),
            p_target: dyn_to_mmhg(p_target),
            // Centre of the upper anchor's lumen, against the prescribed inlet centre speed.
            v_up: v_at(g, v, up_c[0], up_c[1]),
            v_up_target: -self.inlet.center.value(t),
            v_dw: v_at(g, v, dw_c[0], dw_c[1]),
            // The outlet prescribes a pressure, not a velocity.
            v_dw_target: f64::NAN,
            q_up,
            q_dw: q_outs.iter().sum(),
            v_mid: v_at(g, v, 0.5 * (xl + xr), y_mid),
            wall_disp_mid: 0.5 * ((xr - self.reference_mid[1]) - (xl - self.reference_mid[0])),
            lumen_area: lumen_area(walls[1], 0.0, l) - lumen_area(walls[0], 0.0, l),
        };
        let mut extra = Vec::new();
        for (o, q) in self.open.outlets.iter().zip(&q_outs) {
            // Mean boundary pressure over the outlet's faces: the face value between the first
            // cell and its ghost (which carry the prescribed value, traction part included).
            let p_face = o
                .faces
                .clone()
                .map(|i| 0.5 * (fluid.p[[0, i + 1]] + fluid.p[[1, i + 1]]))
                .sum::<f64>()
                / o.faces.len().max(1) as f64;
            extra.push(format!("{q:.6e}"));
            extra.push(format!("{:.6e}", dyn_to_mmhg(p_face)));
            if let Some(pd) = o.model.distal_pressure() {
                extra.push(format!("{:.6e}", dyn_to_mmhg(pd)));
            }
        }
        extra.push(format!("{q_exterior:.6e}"));
        self.samples.push(row.cycle_sample(t));
        (row, extra.join(","))
    }
}
