//! The one place a scene becomes what is simulated: the single resolved truth.
//!
//! [`Model::from_scene`] resolves the grid, the per-face boundary conditions, the fluid and
//! solver parameters, every runtime object (each curve's forces and penalty mass, the driving
//! regions and feedback of the periodic box, the open vessel's inlet and outlet models) and
//! the list of [`Effect`]s that describes them. An effect the scene does not ask for, or
//! whose size is zero, is not in the list, so the run spends nothing on it and
//! `ibvessel check` shows exactly what will be computed — from the very objects the run uses.
//! After this, nothing reads the raw scene again (it is kept only to write `scene.toml`).

mod effects;
mod open;
mod params;

mod scales;
mod sides;
mod structures;
#[cfg(test)]
mod tests;
pub mod time_step;
mod warnings;

pub use crate::periodic_box::PeriodicBox;
pub use effects::{Effect, InletEffect, OpenEffect, OutletEffect};
pub use params::{
    convection_scheme, convective_limit, fluid_params, penalty_stiffness, solver_params,
    ExactSolution, IbParams, InitialCondition, OutputPlan, CONVECTIVE_COURANT,
};
pub use structures::{combined_limits, StructureEffect, WallForce};
pub use time_step::DtChoice;

use crate::boundary::waveform::Quantity;
use crate::error::{Diagnostic, SceneError};
use crate::fluid::{FluidParams, SolverParams, ViscousTreatment};
use crate::grid::{BoundaryConditions, Grid, Side};
use crate::ib::forces::LagrangianForce;
use crate::ib::Structure;
use crate::open_vessel::OpenVessel;
use crate::scene::validate::{t_end, validate};
use crate::scene::{ConvectionSpec, LoadedScene, Scene, SideSpec, TimeStep, ViscousSpec};

/// The largest time step one effect tolerates, and why (one type for the whole crate).
pub use crate::ib::stability::DtLimit;

/// What differs between scenes at run time: nothing (plain flows), the paper's periodic box,
/// or the open vessel.
#[derive(Clone, Debug)]
pub enum Scenario {
    Plain,
    PeriodicBox(Box<PeriodicBox>),
    Open(Box<OpenVessel>),
}

/// Everything the simulation needs, resolved from a scene.
#[derive(Clone, Debug)]
pub struct Model {
    pub name: String,
    pub origin: String,
    /// The scene as resolved (file + overrides): written to `scene.toml` and echoed by
    /// `check`; the run reads the resolved fields below instead.
    pub scene: Scene,
    pub grid: Grid,
    /// Per-face kinds; values as at t = 0 (use [`Model::update_boundary_values`] for time t).
    pub bc: BoundaryConditions,
    /// s
    pub dt: f64,
    /// How `dt` was chosen: fixed by the scene or `"auto"`, and the limit beside it.
    pub dt_choice: DtChoice,
    /// s
    pub t_end: f64,
    /// `⌈t_end / dt⌉`.
    pub steps: usize,
    /// The cycle length the last-cycle statistics use (s).
    pub period: f64,
    pub effects: Vec<Effect>,
    pub fluid: FluidParams,
    pub solver: SolverParams,
    /// The unconverged-solve guard: consecutive steps with an unconverged solve that stop
    /// the run (`[solver] max_unconverged_steps`; 0: never).
    pub max_unconverged_steps: usize,
    pub ib: IbParams,
    /// Per curve, the stiff filter's smoothing weight at each point, from the saw-tooth
    /// visibility at the initial positions (`[ib] stiff_mobility`; empty: uniform).
    pub stiff_point_smoothing: Vec<Vec<f64>>,
    pub output: OutputPlan,
    pub initial: InitialCondition,
    pub exact: Option<ExactSolution>,
    /// Immersed curves (free-standing structures and the vessel's walls), their geometry.
    pub structures: crate::structures::Structures,
    /// Centre velocity of Ω_up (cm/s, positive downstream), scaled as the scene asks.
    pub inlet_waveform: Option<crate::boundary::waveform::Waveform>,
    /// Target transmural pressure (dyn/cm²), scaled as the scene asks.
    pub pressure_waveform: Option<crate::boundary::waveform::Waveform>,
    pub scenario: Scenario,
    /// U for the convective limit and the blow-up test (cm/s), see [`Model::velocity_scale`].
    velocity_scale: f64,
}

/// A problem found while resolving, located like a validation problem: the file's line of
/// `key` (of its table when the key took its default), or the `--set` that gave it. A message
/// that already starts with its key (`inlet.harmonics = 30: …`) is not prefixed again.
fn resolve_error(loaded: &LoadedScene, key: &str, message: impl std::fmt::Display) -> SceneError {
    let message = message.to_string();
    let message = if message.starts_with(key) {
        message
    } else {
        format!("{key}: {message}")
    };
    crate::scene::locate_key(loaded, &loaded.overrides, key, message)
}

/// A validation problem found again here (a hand-built [`LoadedScene`]), located as the
/// loader locates it.
fn located_problem(loaded: &LoadedScene, p: crate::scene::validate::Problem) -> Vec<Diagnostic> {
    let mut e = crate::scene::locate_key(loaded, &loaded.overrides, &p.path, p.message);
    for d in &mut e.diagnostics {
        d.hint = p.hint.clone();
    }
    e.diagnostics
}

impl Model {
    /// The scene as a run writes it out (`OUT/scene.toml`, a checkpoint, an emitted Slurm
    /// scene): its input files named by the absolute paths this model read them from.
    pub fn written_scene(&self) -> crate::scene::Scene {
        crate::scene::inputs::with_absolute_paths(&self.scene, &self.origin)
    }

    /// Assembles the model. Re-validates the scene so a hand-built [`LoadedScene`] cannot
    /// smuggle in values that would make the solver panic.
    pub fn from_scene(loaded: &LoadedScene) -> Result<Model, SceneError> {
        let scene = &loaded.scene;
        let problems = validate(scene);
        if !problems.is_empty() {
            return Err(SceneError {
                diagnostics: problems
                    .into_iter()
                    .flat_map(|p| located_problem(loaded, p))
                    .collect(),
            });
        }
        match scene.time.dt {
            TimeStep::Fixed(dt) => {
                let mut model = Self::assemble(loaded, dt)?;
                time_step::limits_are_numbers(&model)
                    .map_err(|(key, e)| resolve_error(loaded, &key, e))?;
                model.dt_choice = time_step::fixed_choice(&model);
                Ok(model)
            }
            TimeStep::Auto => {
                // The limits `dt = "auto"` scales do not depend on dt: any provisional step.
                let provisional = Self::assemble(loaded, t_end(&scene.time).unwrap_or(1.0))?;
                time_step::limits_are_numbers(&provisional)
                    .map_err(|(key, e)| resolve_error(loaded, &key, e))?;
                let choice = time_step::choose_auto(&provisional)
                    .map_err(|e| resolve_error(loaded, "time.dt", e))?;
                let mut model = Self::assemble(loaded, choice.dt)?;
                model.dt_choice = choice;
                Ok(model)
            }
        }
    }

    /// The model of a validated scene run with time step `dt`.
    fn assemble(loaded: &LoadedScene, dt: f64) -> Result<Model, SceneError> {
        let scene = &loaded.scene;
        let origin = loaded.origin.as_str();
        let grid = resolve_grid(scene);
        let viscous = params::viscous_treatment(scene, grid.h(), dt);
        let mut effects = fluid_effects(scene, viscous);
        let mut bc = BoundaryConditions::periodic(grid.nx, grid.ny);
        for side in Side::ALL {
            let (sbc, mut side_effects) =
                sides::resolve_side(&grid, side, sides::side_spec(&scene.boundary, side));
            *bc.side_mut(side) = sbc;
            effects.append(&mut side_effects);
        }
        let open_boundary = crate::open_vessel::resolve(scene, &grid, origin)
            .map_err(|(key, message)| resolve_error(loaded, &key, message))?;
        if let Some(o) = &open_boundary {
            o.apply_sides(&grid, &mut bc);
            effects.extend(open::open_effects(o, &grid, &scene.fluid));
        }
        let t_end = t_end(&scene.time).unwrap_or(dt);
        let steps = ((t_end / dt) - 1e-9).ceil().max(1.0) as usize;
        let structures = crate::structures::build(scene, &grid)
            .map_err(|(key, message)| resolve_error(loaded, &key, message))?;
        let ib = IbParams::from_scene(scene, grid.h(), dt);
        let visibility = structures::saw_tooth_visibilities(&ib, &grid, &bc, &structures);
        structures::check_stiff_mobility(&ib, &visibility, &structures)
            .map_err(|message| resolve_error(loaded, "ib.stiff_mobility", message))?;
        effects.extend(structures::structure_effects(
            scene.fluid.density,
            &ib,
            &grid,
            &visibility,
            &structures,
        ));
        let stiff_point_smoothing = structures::stiff_point_smoothing(&ib, &visibility);
        let (inlet_waveform, pressure_waveform) =
            resolve_waveforms(loaded, open_boundary.as_ref())?;
        let scenario = resolve_scenario(
            scene,
            &grid,
            &structures,
            open_boundary,
            &inlet_waveform,
            &pressure_waveform,
        )
        .map_err(|e| resolve_error(loaded, &e.name, &e))?;
        effects.extend(box_effects(scene, &scenario));
        let solver = solver_params(scene, &grid);
        let mut model = Model {
            name: loaded.name.clone(),
            origin: origin.to_string(),
            scene: scene.clone(),
            exact: ExactSolution::from_scene(scene, &grid),
            grid,
            bc,
            dt,
            dt_choice: DtChoice {
                dt,
                safety: None,
                limit: None,
            },
            t_end,
            steps,
            period: scene.time.period,
            effects,
            fluid: fluid_params(scene, viscous),
            solver,
            max_unconverged_steps: scene.solver.max_unconverged_steps,
            ib,
            stiff_point_smoothing,
            output: OutputPlan::from_scene(scene),
            initial: scene.initial.clone().into(),
            structures,
            inlet_waveform,
            pressure_waveform,
            scenario,
            velocity_scale: 0.0,
        };
        model.velocity_scale = model.estimate_velocity_scale(scene);
        let mut bc = model.bc.clone();
        model.update_boundary_values(0.0, &mut bc);
        model.bc = bc;
        Ok(model)
    }

    /// A velocity scale U for the convective limit (cm/s): the largest of the inlet and wall
    /// speeds, the exact solution's amplitude, and what the body force can drive (estimated
    /// once when the model is built).
    pub fn velocity_scale(&self) -> f64 {
        self.velocity_scale
    }

    /// The IB structures of the run, built from this model's curves and force objects (the
    /// same objects `check` describes; each structure gets its own state buffers).
    pub fn ib_structures(&self) -> Vec<Structure> {
        self.structures
            .curves
            .iter()
            .enumerate()
            .map(|(k, curve)| {
                let mut forces: Vec<std::sync::Arc<dyn LagrangianForce>> = Vec::new();
                let mut penalty = None;
                for e in &self.effects {
                    match e {
                        Effect::Structure(s) if s.curve == k => match &s.force {
                            WallForce::Elastic(f) => forces.push(f.clone()),
                            WallForce::PenaltyMass(p) => penalty = Some(p.clone()),
                        },
                        _ => {}
                    }
                }
                Structure::with_forces(curve.clone(), forces, penalty)
            })
            .collect()
    }

    /// The index of the vessel's two wall curves among the structures, when it has walls.
    pub fn wall_index(&self) -> Option<[usize; 2]> {
        match &self.scenario {
            Scenario::Plain => None,
            Scenario::PeriodicBox(b) => Some(b.wall_index),
            Scenario::Open(o) => Some(o.wall_index),
        }
    }

    /// The smallest of the effects' limits: the one that binds.
    pub fn binding_dt_limit(&self) -> Option<DtLimit> {
        self.effects
            .iter()
            .filter_map(|e| e.dt_limit(self))
            .min_by(|a, b| a.dt.total_cmp(&b.dt))
    }

    /// Fills the boundary values for time `t`: inlet normal velocities (grid sign convention:
    /// inflow on the north or east side is negative), outlet pressures, and the walls'
    /// tangential velocities. Every value is rewritten, so `bc` may come from anywhere with
    /// this model's face counts.
    pub fn update_boundary_values(&self, t: f64, bc: &mut BoundaryConditions) {
        for side in Side::ALL {
            let target = bc.side_mut(side);
            let own = self.bc.side(side);
            target.kinds.clone_from(&own.kinds);
            target
                .tangential_velocity
                .clone_from(&own.tangential_velocity);
            target.normal_velocity.clear();
            target.normal_velocity.resize(own.faces(), 0.0);
            target.pressure.clear();
            target.pressure.resize(own.faces(), 0.0);
        }
        for e in &self.effects {
            match e {
                Effect::Inlet(i) => {
                    let inward = -i.side.outward_sign();
                    let target = bc.side_mut(i.side);
                    i.values.fill(t, inward, &mut target.normal_velocity);
                }
                Effect::Outlet(o) => {
                    let target = bc.side_mut(o.side);
                    for k in o.faces.clone() {
                        target.pressure[k] = o.pressure;
                    }
                }
                _ => {}
            }
        }
    }
}

fn resolve_grid(scene: &Scene) -> Grid {
    let b = &scene.boundary;
    let periodic_x = matches!(b.west, SideSpec::Periodic {});
    let is_open = scene
        .vessel
        .as_ref()
        .is_some_and(|v| v.layout == crate::vessel::VesselLayout::Open);
    let periodic_y = matches!(b.south, SideSpec::Periodic {}) && !is_open;
    let d = &scene.domain;
    Grid::new(d.x, d.y, d.cells, [periodic_x, periodic_y])
}

/// Convection, viscosity and the body force, as the scene asks.
fn fluid_effects(scene: &Scene, viscous: ViscousTreatment) -> Vec<Effect> {
    let mut effects = Vec::new();
    if scene.fluid.convection != ConvectionSpec::Off {
        effects.push(Effect::Convection {
            scheme: scene.fluid.convection,
        });
    }
    if scene.fluid.viscosity > 0.0 {
        effects.push(Effect::Viscosity {
            mu: scene.fluid.viscosity,
            treatment: viscous,
            auto: scene.fluid.viscous == ViscousSpec::Auto,
        });
    }
    if let Some(f) = &scene.body_force {
        if f.value != [0.0, 0.0] {
            effects.push(Effect::BodyForce {
                value: f.value,
                frequency: f.frequency,
                phase: f.phase,
            });
        }
    }
    effects
}

type Waveforms = (
    Option<crate::boundary::waveform::Waveform>,
    Option<crate::boundary::waveform::Waveform>,
);

/// The inlet centre-velocity and target-pressure waveforms, scaled.
fn resolve_waveforms(
    loaded: &LoadedScene,
    open: Option<&crate::open_vessel::OpenBoundary>,
) -> Result<Waveforms, SceneError> {
    let (scene, origin) = (&loaded.scene, loaded.origin.as_str());
    let inlet_waveform = match &scene.driving {
        Some(d) if matches!(d.desired, crate::scene::DesiredVelocity::Waveform {}) => Some(
            crate::waveforms::load(&d.inlet_waveform, origin, Quantity::Velocity)
                .map_err(|e| resolve_error(loaded, "driving.inlet_waveform", e))?
                .scaled(d.velocity_scale),
        ),
        _ => None,
    };
    let pressure_waveform = match &scene.feedback {
        Some(f) => Some(
            crate::waveforms::load(&f.pressure_waveform, origin, Quantity::Pressure)
                .map_err(|e| resolve_error(loaded, "feedback.pressure_waveform", e))?
                .scaled(f.pressure_scale * crate::units::DYN_PER_CM2_PER_MMHG),
        ),
        // The open vessel's target is its first outlet's (diagnostic `p_target`).
        None => open.and_then(|o| o.outlets.iter().find_map(|x| x.target.clone())),
    };
    let inlet_waveform = inlet_waveform.or_else(|| open.map(|o| o.inlet_waveform.clone()));
    Ok((inlet_waveform, pressure_waveform))
}

/// The runtime objects of the periodic box or the open vessel (plain flows have none).
fn resolve_scenario(
    scene: &Scene,
    grid: &Grid,
    structures: &crate::structures::Structures,
    open: Option<crate::open_vessel::OpenBoundary>,
    inlet: &Option<crate::boundary::waveform::Waveform>,
    pressure: &Option<crate::boundary::waveform::Waveform>,
) -> Result<Scenario, crate::boundary::ParameterError> {
    let Some(vessel) = structures.vessel.clone() else {
        return Ok(Scenario::Plain);
    };
    Ok(match open {
        Some(open) => Scenario::Open(Box::new(OpenVessel::new(
            open,
            vessel,
            grid,
            &scene.fluid,
            scene.structures.len(),
            pressure.clone(),
        )?)),
        None => Scenario::PeriodicBox(Box::new(PeriodicBox::resolve(
            scene,
            grid,
            vessel,
            inlet.clone(),
            pressure.clone(),
        ))),
    })
}

/// The driving regions and the feedback of the periodic box, described from its objects.
fn box_effects(scene: &Scene, scenario: &Scenario) -> Vec<Effect> {
    let Scenario::PeriodicBox(b) = scenario else {
        return Vec::new();
    };
    let mut out = Vec::new();
    if let Some(d) = &scene.driving {
        out.push(Effect::Driving {
            alpha: d.alpha,
            desired: match &d.desired {
                crate::scene::DesiredVelocity::Waveform {} => {
                    format!("the inlet waveform {}", d.inlet_waveform)
                }
                crate::scene::DesiredVelocity::Womersley { .. } => {
                    "the exact Womersley profile".into()
                }
            },
            regions: b.regions.clone(),
        });
    }
    if let Some(f) = &scene.feedback {
        out.push(Effect::Feedback {
            beta: f.beta,
            target: f.pressure_waveform.clone(),
            response_time: b.response_time,
            inertial: f.response_time.is_none(),
        });
    }
    out
}
