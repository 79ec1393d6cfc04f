//! One step of a run as named phases, and the state it advances.

use super::failure::{self, guard, Failure, WallPoint};
use super::RunError;
use crate::analysis::exact::sample_velocity;
use crate::fluid::{FluidSolver, FluidState, StepStats};
use crate::grid::{BoundaryConditions, StaggeredVelocity};
use crate::ib::{IbState, IbSystem};
use crate::model::{Effect, InitialCondition, Model, Scenario};
use crate::open_vessel::OpenDriver;
use crate::periodic_box::BoxDriver;
use crate::phase_times::{Phase, PhaseTimer, PhaseTimes};
use crate::scenario::{DriverState, PlainFlow, ScenarioDriver};

/// The state of a [`Simulation`] between two steps: the step count, the boundary data, the
/// fluid, the structures and the scenario driver.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct SimulationState {
    step: usize,
    bc_next: BoundaryConditions,
    fluid: FluidState,
    ib: Option<IbState>,
    driver: DriverState,
}

/// A run's state: the fluid, the immersed structures, the scenario's driver, and the buffers
/// the step reuses (allocated once here).
pub struct Simulation<'m> {
    pub model: &'m Model,
    pub fluid: FluidSolver,
    pub ib: Option<IbSystem>,
    pub driver: Box<dyn ScenarioDriver>,
    /// Completed steps; the state is at t = step · dt.
    pub step: usize,
    /// What the last step's solves did.
    pub last_stats: StepStats,
    bc_next: BoundaryConditions,
    /// The body force at n + ½ during a step; after it, plus the driving regions'
    /// equivalent force (the `forcing` output field). `None` when the scene has neither.
    force: Option<StaggeredVelocity>,
    /// Whether the model has a body force (the step then reads `force`).
    body_force: bool,
    blowup: f64,
    /// Off except in `ibvessel bench step` ([`Simulation::time_phases`]).
    timer: PhaseTimer,
    /// The last step's largest |Y − X| (cm) and where: (structure, point).
    stretch: Option<(f64, usize, usize)>,
    /// Consecutive steps, up to the last, with a solve that did not converge.
    unconverged_streak: usize,
    /// The `lumen closed` guard's distance (cm) and its sorting buffer; `None` with fewer
    /// than two walls.
    lumen: Option<LumenWatch>,
}

/// Two walls closer than `bound` mean a closed lumen ([`super::lumen::closing_bound`]).
struct LumenWatch {
    bound: f64,
    keys: Vec<crate::proximity::Key>,
}

impl LumenWatch {
    fn new(ib: Option<&IbSystem>, h: f64) -> Option<Self> {
        let ib = ib.filter(|ib| ib.structures.len() >= 2)?;
        // The reference shapes, not the current positions: a run resumed from a checkpoint
        // gets the same bound as the uninterrupted one.
        let references: Vec<_> = ib.structures.iter().map(|s| &s.curve.z[..]).collect();
        // Once: the walls' smallest distance anywhere.
        let (initial, _, _) = crate::proximity::smallest_distance_between(&references)?;
        let bound = super::lumen::closing_bound(initial, h);
        Some(LumenWatch {
            bound,
            keys: Vec::new(),
        })
    }
}

impl<'m> Simulation<'m> {
    /// The state at t = 0. `rows`: how many series rows the run will write.
    pub fn new(model: &'m Model, rows: usize) -> Result<Self, RunError> {
        let grid = &model.grid;
        let mut driver: Box<dyn ScenarioDriver> = match &model.scenario {
            Scenario::Plain => Box::new(PlainFlow),
            Scenario::PeriodicBox(b) => {
                Box::new(BoxDriver::new(b, grid, model.fluid.density, model.dt, rows))
            }
            Scenario::Open(o) => Box::new(OpenDriver::new(o, grid, rows)),
        };
        // The scenario's boundary values at t = 0 before the solver records them as the
        // n − ½ boundary pressure.
        let mut bc0 = model.bc.clone();
        driver.fill_boundary(0.0, grid, None, &mut bc0);
        let mut fluid =
            FluidSolver::new(grid.clone(), bc0, model.fluid.clone(), model.solver.clone())
                .map_err(|e| RunError::Failed(e.to_string()))?;
        if let Some(p) = driver.initial_pressure(grid) {
            fluid.set_pressure(&p);
        }
        if model.initial == InitialCondition::Exact {
            let e = model.exact.as_ref().ok_or_else(|| {
                RunError::Failed("initial.kind = \"exact\" needs an [exact] section".into())
            })?;
            fluid.set_velocity(&sample_velocity(grid, e.flow(), 0.0));
        }
        let ib = build_ib(model, &fluid)?;
        let lumen = LumenWatch::new(ib.as_ref(), grid.h());
        let has_body_force = body_force(model, 0.0).is_some();
        let force = (has_body_force || driver.drives()).then(|| StaggeredVelocity::zeros(grid));
        Ok(Simulation {
            model,
            fluid,
            ib,
            driver,
            step: 0,
            last_stats: StepStats::default(),
            bc_next: model.bc.clone(),
            force,
            body_force: has_body_force,
            blowup: 1e3 * model.velocity_scale().max(1e-12),
            timer: PhaseTimer::default(),
            stretch: None,
            unconverged_streak: 0,
            lumen,
        })
    }

    /// The Eulerian forcing of the last step (body force and the driving regions' equivalent
    /// force), when the scene has one; call [`Self::refresh_eulerian_forcing`] first.
    pub fn eulerian_forcing(&self) -> Option<&StaggeredVelocity> {
        self.force.as_ref()
    }

    /// Brings the forcing field up to date for output. Without a body force the field is
    /// only an output (the driving regions act inside the predictor), so it is assembled
    /// here, on the steps that write it, from the last step's regions, instead of on every
    /// step; with one, every step keeps it current.
    pub fn refresh_eulerian_forcing(&mut self) {
        if self.body_force {
            return;
        }
        if let Some(f) = self.force.as_mut() {
            f.u.fill(0.0);
            f.v.fill(0.0);
            self.fluid
                .relaxation
                .add_equivalent_force(&self.model.grid, f);
        }
    }

    /// What the next step reads, as plain data (checkpoints).
    pub fn save_state(&self) -> SimulationState {
        SimulationState {
            step: self.step,
            bc_next: self.bc_next.clone(),
            fluid: self.fluid.save_state(),
            ib: self.ib.as_ref().map(IbSystem::save_state),
            driver: self.driver.save_state(),
        }
    }

    /// Puts back a state of [`Self::save_state`] saved from a simulation of the same model.
    pub fn restore_state(&mut self, s: SimulationState) -> Result<(), String> {
        self.fluid.restore_state(s.fluid)?;
        match (self.ib.as_mut(), s.ib) {
            (Some(ib), Some(saved)) => ib.restore_state(saved)?,
            (None, None) => {}
            _ => return Err("the saved immersed structures do not match this model's".into()),
        }
        self.driver.restore_state(s.driver)?;
        self.bc_next = s.bc_next;
        self.step = s.step;
        Ok(())
    }

    /// Simulated time of the current state (s), computed from the step count.
    pub fn time(&self) -> f64 {
        self.step as f64 * self.model.dt
    }

    /// Advances the state by one step tⁿ → tⁿ⁺¹.
    pub fn advance(&mut self) -> Result<(), RunError> {
        let (t, dt) = (self.time(), self.model.dt);
        self.timer.begin();
        self.boundary_values(t + dt);
        self.timer.lap(Phase::BoundaryValues);
        self.forcing(t, dt);
        self.timer.lap(Phase::Forcing);
        // The coupled step's phases are timed by the IB system and the fluid solver.
        self.last_stats = self.coupled_fluid_step(t, dt)?;
        let converged = self.last_stats.pressure_converged && self.last_stats.helmholtz_converged;
        self.unconverged_streak = if converged {
            0
        } else {
            self.unconverged_streak + 1
        };
        self.timer.begin();
        self.record_driving_force();
        self.driver.after_step(&self.fluid, t + dt, dt);
        self.step += 1;
        self.timer.lap(Phase::AfterStep);
        let bounded = self.check_bounded();
        self.timer.lap(Phase::Diagnostics);
        bounded
    }

    /// Switches phase timing on (or, with `on = false`, off) in the simulation, the IB system
    /// and the fluid solver; any times so far are dropped.
    pub fn time_phases(&mut self, on: bool) {
        let timer = || {
            if on {
                PhaseTimer::on()
            } else {
                PhaseTimer::default()
            }
        };
        self.timer = timer();
        self.fluid.timer = timer();
        if let Some(ib) = self.ib.as_mut() {
            ib.timer = timer();
        }
    }

    /// The phase times of every owner added up (`None` unless timing is on).
    pub fn phase_times(&self) -> Option<PhaseTimes> {
        let mut sum = self.timer.times()?.clone();
        let owners = [
            self.fluid.timer.times(),
            self.ib.as_ref().and_then(|ib| ib.timer.times()),
        ];
        for times in owners.into_iter().flatten() {
            sum.add(times);
        }
        Some(sum)
    }

    /// Boundary values at tⁿ⁺¹: the model's inlets and outlets, then the scenario's.
    fn boundary_values(&mut self, t_next: f64) {
        self.model.update_boundary_values(t_next, &mut self.bc_next);
        let grid = &self.model.grid;
        let v = Some(&self.fluid.vel.v);
        self.driver
            .fill_boundary(t_next, grid, v, &mut self.bc_next);
    }

    /// The Eulerian forcing of the step: the body force at tⁿ⁺½ and the faces the scenario
    /// drives (relaxed by the fluid's predictor, `src/fluid/relaxation.rs`).
    fn forcing(&mut self, t: f64, dt: f64) {
        if let Some(f) = self.force.as_mut().filter(|_| self.body_force) {
            let (fx, fy) = body_force(self.model, t + 0.5 * dt).unwrap_or((0.0, 0.0));
            f.u.fill(fx);
            f.v.fill(fy);
        }
        self.fluid.relaxation.clear();
        self.driver.add_driving(t, dt, &mut self.fluid.relaxation);
    }

    /// After the step: the driving regions' equivalent force joins the body force in the
    /// `forcing` output field (without a body force, [`Self::refresh_eulerian_forcing`]
    /// assembles the field when it is written).
    fn record_driving_force(&mut self) {
        if let Some(f) = self.force.as_mut().filter(|_| self.body_force) {
            let grid = &self.model.grid;
            self.fluid.relaxation.add_equivalent_force(grid, f);
        }
    }

    /// The fluid step, coupled to the immersed structures when there are any.
    fn coupled_fluid_step(&mut self, t: f64, dt: f64) -> Result<StepStats, RunError> {
        let force = self.force.as_ref().filter(|_| self.body_force);
        let (guard, at, e) = match self.ib.as_mut() {
            Some(ib) => match ib.step(&mut self.fluid, dt, &self.bc_next, force) {
                Ok(s) => {
                    self.stretch = s
                        .max_penalty_separation_at
                        .map(|(i, k)| (s.max_penalty_separation, i, k));
                    return Ok(s.fluid);
                }
                Err(e) => {
                    let curves = ib.structures.iter().map(|s| &s.curve);
                    let (guard, at) = failure::from_ib_error(&e, curves);
                    (guard, at, e.to_string())
                }
            },
            None => match self.fluid.step(dt, force, &self.bc_next) {
                Ok(s) => return Ok(s),
                Err(e @ crate::fluid::FluidError::NonFinite(_)) => {
                    (guard::NON_FINITE, None, e.to_string())
                }
                Err(e) => (guard::FLUID_SOLVE, None, e.to_string()),
            },
        };
        let message = format!("{e} (t = {:.6} s){}", t + dt, limit_hint(self.model));
        let mut f = Failure::new(self.model, guard, self.step + 1, message);
        f.at = at;
        Err(RunError::Unstable(Box::new(f)))
    }

    /// The guards run after every step, cheapest first; each names what it found.
    fn check_bounded(&mut self) -> Result<(), RunError> {
        // The fluid step's finite check measured it, on the velocity the step left.
        let umax = self.last_stats.max_velocity;
        let failed = self
            .velocity_guard(umax)
            .or_else(|| self.cfl_guard(umax))
            .or_else(|| self.stretch_guard())
            .or_else(|| self.convergence_guard())
            .or_else(|| self.lumen_guard());
        match failed {
            None => Ok(()),
            Some(f) => Err(RunError::Unstable(Box::new(f))),
        }
    }

    /// Non-finite velocity, or one over 1000× the scene's velocity scale (blow-up).
    fn velocity_guard(&self, umax: f64) -> Option<Failure> {
        if umax.is_finite() && umax <= self.blowup {
            return None;
        }
        let message = format!(
            "max |u| = {umax:.3e} cm/s at t = {:.6} s (step {}), over 1000× the scene's velocity scale {:.3e} cm/s; dt = {:.3e} s{}",
            self.time(),
            self.step,
            self.blowup / 1e3,
            self.model.dt,
            limit_hint(self.model)
        );
        let guard = if umax.is_finite() {
            guard::BLOW_UP
        } else {
            guard::NON_FINITE
        };
        Some(Failure::new(self.model, guard, self.step, message))
    }

    /// The CFL number max|u|·dt/h must stay ≤ 1.
    fn cfl_guard(&self, umax: f64) -> Option<Failure> {
        let (dt, h) = (self.model.dt, self.model.grid.h());
        let cfl = umax * dt / h;
        (cfl > 1.0).then(|| {
            let message = format!(
                "CFL number max|u|·dt/h = {cfl:.3} > 1 at t = {:.6} s (step {}): max |u| = {umax:.3e} cm/s, dt = {dt:.3e} s, h = {h:.3e} cm{}",
                self.time(),
                self.step,
                limit_hint(self.model)
            );
            Failure::new(self.model, guard::CFL, self.step, message)
        })
    }

    /// The penalty stretch: a massive point's |Y − X| above `[ib] max_stretch` · h.
    fn stretch_guard(&self) -> Option<Failure> {
        let (sep, i, k) = self.stretch?;
        let bound = self.model.ib.max_stretch;
        if sep <= bound {
            return None;
        }
        let ib = self.ib.as_ref()?;
        let curve = &ib.structures[i].curve;
        let at = WallPoint::on(curve, k, curve.x[k]);
        let segment = at
            .segment
            .as_ref()
            .map(|s| format!(" (segment \"{s}\")"))
            .unwrap_or_default();
        let message = format!(
            "structure \"{}\" point {k}{segment}: penalty stretch |Y − X| = {sep:.3e} cm above [ib] max_stretch · h = {bound:.3e} cm at t = {:.6} s (step {}); dt = {:.3e} s{}",
            curve.name,
            self.time(),
            self.step,
            self.model.dt,
            limit_hint(self.model)
        );

        Some(Failure::new(self.model, guard::PENALTY_STRETCH, self.step, message).at(at))
    }
}

impl Simulation<'_> {
    /// Points of two different walls closer than the [`LumenWatch`] bound, a lumen sucked
    /// (nearly) shut (every
    /// [`super::lumen::CHECK_EVERY`] steps).
    fn lumen_guard(&mut self) -> Option<Failure> {
        if !self.step.is_multiple_of(super::lumen::CHECK_EVERY) {
            return None;
        }
        let (ib, watch) = (self.ib.as_ref()?, self.lumen.as_mut()?);
        let bound = watch.bound;
        let walls = ib.structures.iter().map(|s| &s.curve.x[..]);
        let (d, a, b) = crate::proximity::closest_between(walls, bound, &mut watch.keys)?;
        let (ca, cb) = (&ib.structures[a.0].curve, &ib.structures[b.0].curve);
        let (pa, pb) = (ca.x[a.1], cb.x[b.1]);
        let message = format!(
            "walls \"{}\" point {} and \"{}\" point {} are {d:.3e} cm apart at ({:.3}, {:.3}) cm, under {:.3e} cm (a third of their smallest distance in the reference shapes, at least the kernels' reach 2h): the lumen between them has closed at t = {:.6} s (step {}) — a wall sucked in, e.g. by driving regions too strong for the loop ([driving] alpha) or too little feedback",
            ca.name,
            a.1,
            cb.name,
            b.1,
            0.5 * (pa[0] + pb[0]),
            0.5 * (pa[1] + pb[1]),
            bound,
            self.time(),
            self.step,
        );
        let at = WallPoint::on(ca, a.1, pa);
        Some(Failure::new(self.model, guard::LUMEN_CLOSED, self.step, message).at(at))
    }

    /// `[solver] max_unconverged_steps` consecutive steps with a pressure or Helmholtz solve
    /// that ended above its tolerance.
    fn convergence_guard(&self) -> Option<Failure> {
        let limit = self.model.max_unconverged_steps;
        if limit == 0 || self.unconverged_streak < limit {
            return None;
        }
        let s = &self.last_stats;
        let (tol, cycles) = (self.model.solver.tolerance, self.model.solver.max_cycles);
        let message = format!(
            "{limit} consecutive steps with an unconverged solve (last: pressure {} after {} cycles, residual {:.3e}; Helmholtz {}, residuals {:.3e}, {:.3e}) at t = {:.6} s (step {}): [solver] tolerance = {tol:e}, max_cycles = {cycles}; dt = {:.3e} s{}",
            if s.pressure_converged { "converged" } else { "not converged" },
            s.pressure_cycles,
            s.pressure_residual,
            if s.helmholtz_converged { "converged" } else { "not converged" },
            s.helmholtz_residual[0],
            s.helmholtz_residual[1],
            self.time(),
            self.step,
            self.model.dt,
            limit_hint(self.model)
        );
        Some(Failure::new(
            self.model,
            guard::UNCONVERGED,
            self.step,
            message,
        ))
    }
}

/// The immersed-boundary system of the model's curves, if it has any.
fn build_ib(model: &Model, fluid: &FluidSolver) -> Result<Option<IbSystem>, RunError> {
    if model.structures.is_empty() {
        return Ok(None);
    }
    IbSystem::new(
        model.ib_structures(),
        model.ib.kernel,
        model.ib.scheme,
        fluid,
        &model.solver,
    )
    .map(|ib| {
        let smoothing = &model.stiff_point_smoothing;
        Some(ib.with_stiff_mobility(model.ib.stiff_mobility, smoothing, fluid))
    })
    .map_err(|e| RunError::Failed(e.to_string()))
}

/// The uniform body force of the model at time t (dyn/cm³), if it has one.
fn body_force(model: &Model, t: f64) -> Option<(f64, f64)> {
    model.effects.iter().find_map(|e| match e {
        Effect::BodyForce {
            value,
            frequency,
            phase,
        } => {
            let c = (2.0 * std::f64::consts::PI * frequency * t + phase).cos();
            Some((value[0] * c, value[1] * c))
        }
        _ => None,
    })
}

/// `; the binding limit is …` for instability messages.
pub(super) fn limit_hint(model: &Model) -> String {
    model
        .binding_dt_limit()
        .map(|l| format!("; the binding limit is dt ≤ {:.3e} s ({})", l.dt, l.reason))
        .unwrap_or_default()
}
