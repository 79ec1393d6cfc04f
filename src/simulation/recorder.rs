//! What a run records, called after each step: `series.csv` rows, field and wall snapshots,
//! the wall shear stress, and the solver statistics the summary reports.

use super::step::Simulation;
use super::wall_shear::WallShearRun;
use super::RunError;
use crate::analysis::norms::velocity_error;
use crate::diagnostics::wss_cycle::ShearCycle;
use crate::fluid::{max_divergence, FluidSolver, StepStats};
use crate::grid::StaggeredVelocity;
use crate::model::{ExactSolution, Model};
use crate::output::fields::FluidView;
use crate::output::frames::FramesState;
use crate::output::profiles::ProfilesState;
use crate::output::solver_stats::SolverStatistics;
use crate::output::{Frames, ProfileSampler, RunFolder, SeriesWriter};
use std::fmt::Write as _;
use std::io::Write as _;

/// The base columns of `series.csv` (units in docs/outputs.md); the scenario's and the closed
/// curves' areas follow.
pub const BASE_COLUMNS: &str = "t,kinetic_energy,max_velocity,max_divergence,pressure_cycles,helmholtz_cycles,rel_l2_error,pressure_residual,pressure_converged,helmholtz_residual,helmholtz_converged";

/// Solves that stopped at their cycle limit before reaching the tolerance.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct UnconvergedSolves {
    pub pressure: usize,
    pub helmholtz: usize,
    /// The first step with an unconverged solve.
    pub first_step: Option<usize>,
}

/// A recorder's state in a checkpoint.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct RecorderState {
    /// Bytes of whole rows in `series.csv`.
    series_bytes: u64,
    frames: FramesState,
    wall_shear: Option<Vec<[ShearCycle; 2]>>,
    max_divergence: f64,
    last_error: Option<f64>,
    unconverged: UnconvergedSolves,
    solver: SolverStatistics,
    profiles: Option<ProfilesState>,
    last_frame: Option<f64>,
}

pub struct Recorder {
    folder: RunFolder,
    /// `series.csv`, written in whole rows.
    series: SeriesWriter,
    /// One series row, reused.
    row: String,
    frames: Frames,
    wss: Option<WallShearRun>,
    /// Closed free curves (not the vessel walls, which close through the wrap): their
    /// enclosed area, the IB method's volume-conservation diagnostic.
    area_curves: Vec<usize>,
    pub max_divergence: f64,
    pub last_error: Option<f64>,
    pub unconverged: UnconvergedSolves,
    /// Per-step solver statistics over the run and its blocks (summary, log.txt).
    pub solver: SolverStatistics,
    /// Velocity profiles at eight phases of the last period (channel exact solutions).
    profiles: Option<ProfileSampler>,
    /// The time of the last frame written.
    last_frame: Option<f64>,
}

impl Recorder {
    /// Opens `series.csv` in the run folder (which must exist) and writes its header.
    pub fn new(model: &Model, sim: &Simulation, folder: &RunFolder) -> Result<Self, RunError> {
        let mut series = SeriesWriter::create(&folder.series())?;
        let header = series_header(sim);
        writeln!(series, "{header}")?;
        let profiles = ProfileSampler::new(model, &folder.velocity_profiles())?;
        Ok(Self::with_series(
            model,
            sim,
            folder,
            series,
            header.len(),
            profiles,
        ))
    }

    /// A resumed run's recorder: `series.csv` continued after the rows the checkpoint
    /// counted, the frame lists, the wall-shear statistics and the counters as saved.
    pub fn resume(
        model: &Model,
        sim: &Simulation,
        folder: &RunFolder,
        state: RecorderState,
    ) -> Result<Self, RunError> {
        let series = SeriesWriter::resume(&folder.series(), state.series_bytes)?;
        let header = series_header(sim);
        let profiles = ProfileSampler::resume(model, &folder.velocity_profiles(), state.profiles)?;
        let mut recorder = Self::with_series(model, sim, folder, series, header.len(), profiles);
        recorder.frames.restore_state(state.frames)?;
        let fits = match (recorder.wss.as_mut(), state.wall_shear) {
            (Some(w), Some(saved)) => w.restore_state(saved),
            (None, None) => true,
            _ => false,
        };
        if !fits {
            return Err(RunError::Failed(
                "the checkpoint's wall-shear statistics do not fit this scene".into(),
            ));
        }
        recorder.max_divergence = state.max_divergence;
        recorder.last_error = state.last_error;
        recorder.unconverged = state.unconverged;
        recorder.solver = state.solver;
        recorder.last_frame = state.last_frame;
        Ok(recorder)
    }

    fn with_series(
        model: &Model,
        sim: &Simulation,
        folder: &RunFolder,
        series: SeriesWriter,
        header_len: usize,
        profiles: Option<ProfileSampler>,
    ) -> Self {
        let wss = match (model.wall_index(), &sim.ib) {
            (Some(w), Some(ib)) => WallShearRun::new(model, ib, w),
            _ => None,
        };
        let plan = &model.output;
        Recorder {
            folder: folder.clone(),
            series,
            row: String::with_capacity(4 * header_len),
            frames: Frames::new(folder, &plan.fields, plan.fields_every, model.dt),
            wss,
            area_curves: area_curves(model, sim),
            max_divergence: 0.0,
            last_error: None,
            unconverged: UnconvergedSolves::default(),
            solver: SolverStatistics::new(model.steps),
            profiles,
            last_frame: None,
        }
    }

    /// What a checkpoint keeps of the recorder. Call after [`Self::flush`]: the byte count is
    /// of the rows in the file.
    pub fn save_state(&self) -> RecorderState {
        RecorderState {
            series_bytes: self.series.written(),
            frames: self.frames.save_state(),
            wall_shear: self.wss.as_ref().map(WallShearRun::save_state),
            max_divergence: self.max_divergence,
            last_error: self.last_error,
            unconverged: self.unconverged.clone(),
            solver: self.solver.clone(),
            profiles: self.profiles.as_ref().map(ProfileSampler::save_state),
            last_frame: self.last_frame,
        }
    }

    /// Records the state after `sim.step` steps: a snapshot when one is due, a series row
    /// when one is due.
    pub fn record(&mut self, sim: &mut Simulation) -> Result<(), RunError> {
        let model = sim.model;
        let (step, t) = (sim.step, sim.time());
        if step > 0 {
            self.count_unconverged(step, &sim.last_stats);
            self.solver.add(step, &sim.last_stats);
        }
        if self.frames.due(t, step == model.steps) {
            self.snapshot(sim, t)?;
        }
        if let Some(p) = &mut self.profiles {
            p.record(t, step == model.steps, &sim.fluid.vel.u, &sim.fluid.vel.v)?;
        }
        if step % model.output.series_every == 0 || step == model.steps {
            self.series_row(sim, step, t)?;
        }
        Ok(())
    }

    /// The field and wall frame of the current state.
    fn snapshot(&mut self, sim: &mut Simulation, t: f64) -> Result<(), RunError> {
        let with_ib_force = self.frames.wants_force();
        self.field_frame(sim, t, with_ib_force)?;
        self.last_frame = Some(t);
        if let Some(ib) = &sim.ib {
            let extra = self.wss.as_mut().map(|w| {
                w.evaluate(sim.step, &mut sim.fluid, ib);
                w.snapshot_arrays(ib)
            });
            self.frames
                .write_walls(t, ib, extra.as_deref().unwrap_or_default())?;
        }
        Ok(())
    }

    fn series_row(&mut self, sim: &mut Simulation, step: usize, t: f64) -> Result<(), RunError> {
        let model = sim.model;
        let fluid = &sim.fluid;
        let div = max_divergence(&model.grid, &fluid.vel.u, &fluid.vel.v);
        // The initial field need not be solenoidal; what a run leaves matters.
        if step > 0 {
            self.max_divergence = self.max_divergence.max(div);
        }
        self.last_error = model.exact.as_ref().map(|e| exact_error(fluid, e, t));
        let s = &sim.last_stats;
        let row = &mut self.row;
        row.clear();
        let _ = write!(
            row,
            "{t:.9e},{:.9e},{:.9e},{div:.6e},{},{},",
            kinetic_energy(fluid),
            fluid.vel.max_abs_on_faces(),
            s.pressure_cycles,
            s.helmholtz_cycles[0] + s.helmholtz_cycles[1],
        );
        if let Some(e) = self.last_error {
            let _ = write!(row, "{e:.6e}");
        }
        let _ = write!(
            row,
            ",{:.3e},{},{:.3e},{}",
            s.pressure_residual,
            u8::from(s.pressure_converged),
            s.helmholtz_residual[0].max(s.helmholtz_residual[1]),
            u8::from(s.helmholtz_converged),
        );
        sim.driver.sample(&mut sim.fluid, sim.ib.as_ref(), t, row);
        if let Some(ib) = &sim.ib {
            for &k in &self.area_curves {
                let c = &ib.structures[k].curve;
                let _ = write!(row, ",{:.12e}", c.enclosed_area(&c.x).abs());
            }
            if let Some(w) = self.wss.as_mut() {
                w.evaluate(step, &mut sim.fluid, ib);
                w.accumulate(t);
            }
        }
        row.push('\n');
        // One write per row: the file holds whole rows up to the buffer's last flush.
        self.series.write_all(row.as_bytes())?;
        Ok(())
    }

    fn count_unconverged(&mut self, step: usize, s: &StepStats) {
        let u = &mut self.unconverged;
        let (p, h) = (!s.pressure_converged, !s.helmholtz_converged);
        u.pressure += usize::from(p);
        u.helmholtz += usize::from(h);
        if (p || h) && u.first_step.is_none() {
            u.first_step = Some(step);
        }
    }

    /// Writes the fields of the current state at `t`, with the IB force among the force
    /// fields when `with_ib_force`.
    fn field_frame(
        &mut self,
        sim: &mut Simulation,
        t: f64,
        with_ib_force: bool,
    ) -> std::io::Result<()> {
        sim.fluid.fill_velocity_ghosts();
        sim.refresh_eulerian_forcing();
        let ib_force = sim.ib.as_ref().filter(|_| with_ib_force);
        let forces: Vec<&StaggeredVelocity> = ib_force
            .map(|ib| ib.eulerian_force())
            .into_iter()
            .chain(sim.eulerian_forcing())
            .collect();
        let view = FluidView {
            u: &sim.fluid.vel.u,
            v: &sim.fluid.vel.v,
            p: &sim.fluid.p,
            forces: &forces,
        };
        self.frames.write_fields(t, &sim.model.grid, &view)
    }

    /// After a guard fired at time `t`: a frame of the state as the guard left it when it is
    /// finite (no wall shear: a wall may be outside the domain); returns the summary's
    /// `last_frame` object (which frame is the last and why).
    pub fn failure_frame(
        &mut self,
        sim: &mut Simulation,
        t: f64,
    ) -> std::io::Result<serde_json::Value> {
        let finite = state_is_finite(sim);
        if finite && self.frames.wants_any() {
            self.field_frame(sim, t, false)?;
            if let Some(ib) = &sim.ib {
                self.frames.write_walls(t, ib, &[])?;
            }
            self.last_frame = Some(t);
            return Ok(serde_json::json!({ "t": t, "state": "the state the guard fired on" }));
        }
        let why = if finite {
            "the scene writes no frames"
        } else {
            "the state the guard fired on is not finite: the last frame written is kept"
        };
        Ok(serde_json::json!({ "t": self.last_frame, "state": why }))
    }

    /// Flushes `series.csv` (also when the run stops early).
    pub fn flush(&mut self) -> std::io::Result<()> {
        self.series.flush()
    }

    /// After the last step (whose frame the clock has written): the wall-shear outputs;
    /// returns the summary's `wall_shear_stress` object, if any.
    pub fn finish(&mut self, sim: &mut Simulation) -> Result<Option<serde_json::Value>, RunError> {
        self.flush()?;
        match (&self.wss, &sim.ib) {
            (Some(w), Some(ib)) => Ok(Some(w.finish(ib, self.folder.root())?)),
            _ => Ok(None),
        }
    }
}

/// The closed free curves whose area the series reports (not the vessel walls, which close
/// through the wrap).
fn area_curves(model: &Model, sim: &Simulation) -> Vec<usize> {
    match (&sim.ib, model.wall_index()) {
        (Some(ib), None) => (0..ib.structures.len())
            .filter(|&k| {
                let c = &ib.structures[k].curve;
                c.closed && c.wrap_shift == [0.0, 0.0]
            })
            .collect(),
        _ => Vec::new(),
    }
}

/// The `series.csv` header of the simulation's scene.
fn series_header(sim: &Simulation) -> String {
    let mut header = format!("{BASE_COLUMNS}{}", sim.driver.columns());
    if let Some(ib) = &sim.ib {
        for k in area_curves(sim.model, sim) {
            let _ = write!(header, ",area_{}", ib.structures[k].curve.name);
        }
    }
    header
}

/// Whether velocity, pressure and every curve point are finite.
fn state_is_finite(sim: &Simulation) -> bool {
    let fluid = &sim.fluid;
    let fields = [&fluid.vel.u, &fluid.vel.v, &fluid.p];
    let curves_finite = sim.ib.as_ref().is_none_or(|ib| {
        ib.structures.iter().all(|s| {
            s.curve
                .x
                .iter()
                .all(|x| x[0].is_finite() && x[1].is_finite())
        })
    });
    fields.iter().all(|a| a.iter().all(|x| x.is_finite())) && curves_finite
}

fn exact_error(fluid: &FluidSolver, e: &ExactSolution, t: f64) -> f64 {
    let mask = |x: f64, y: f64| e.measured_at(x, y);
    velocity_error(&fluid.grid, &fluid.vel.u, &fluid.vel.v, e.flow(), t, &mask).relative_l2()
}

fn kinetic_energy(fluid: &FluidSolver) -> f64 {
    let g = &fluid.grid;
    let rho = fluid.params.density;
    let interior = ndarray::s![1..=g.ny, 1..=g.nx];
    let su: f64 = fluid.vel.u.slice(interior).iter().map(|x| x * x).sum();
    let sv: f64 = fluid.vel.v.slice(interior).iter().map(|x| x * x).sum();
    0.5 * rho * (su + sv) * g.cell_area()
}
