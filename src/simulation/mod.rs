//! Running a model: the time loop, its diagnostics, output and the run summary.
//!
//! One step, as data flows: boundary values at tⁿ⁺¹ → body forces at tⁿ⁺½ → fluid step
//! (convection, viscosity, projection) → checks (finite, bounded) → diagnostics → output.

use crate::analysis::exact::{ExactFlow, Poiseuille, TaylorGreen, Womersley};
use crate::analysis::norms::velocity_error;
use crate::fluid::{
    max_divergence, ConvectionScheme, FluidParams, FluidSolver, PressureSolver, SolverParams,
    StepStats, ViscousTreatment,
};
use crate::grid::StaggeredVelocity;
use crate::ib::{IbScheme, IbSystem};
use crate::model::{Effect, Model};
use crate::output::fields::FluidView;
use crate::output::{Frames, RunFolder, SeriesWriter};
use crate::scene::{
    Axis, ConvectionSpec, ExactSpec, IbSchemeSpec, InitialSpec, PressureSolverKind, ViscousSpec,
};

pub mod open;
pub mod vessel;
pub mod wall_shear;
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

/// How a run writes its results.
pub struct RunOptions {
    /// Output folder; created by the caller after the scene validated.
    pub out_dir: PathBuf,
    pub quiet: bool,
}

/// Progress reporting, called by the time loop.
pub trait Progress {
    fn start(&mut self, t_end: f64, steps: usize);
    fn update(&mut self, t: f64, step: usize);
    fn finish(&mut self);
}

/// A progress sink that shows nothing (tests, sweeps).
pub struct NoProgress;

impl Progress for NoProgress {
    fn start(&mut self, _t_end: f64, _steps: usize) {}
    fn update(&mut self, _t: f64, _step: usize) {}
    fn finish(&mut self) {}
}

/// What a finished run reports.
pub struct RunReport {
    pub steps: usize,
    pub wall_seconds: f64,
    pub summary: serde_json::Value,
}

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("run became unstable: {0}")]
    Unstable(String),
    #[error("{0}")]
    Io(#[from] std::io::Error),
    #[error("{0}")]
    Failed(String),
}

/// Builds the fluid solver the model describes.
pub fn build_fluid(model: &Model) -> Result<FluidSolver, RunError> {
    build_fluid_with(model, model.bc.clone())
}

/// Builds the fluid solver with the boundary values `bc` at t = 0 (the open vessel fills its
/// inlet and outlet values before the solver records them as the n − ½ boundary pressure).
pub fn build_fluid_with(
    model: &Model,
    bc: crate::grid::BoundaryConditions,
) -> Result<FluidSolver, RunError> {
    let s = &model.scene;
    let convection = model.effects.iter().find_map(|e| match e {
        Effect::Convection { scheme } => Some(match scheme {
            ConvectionSpec::Upwind => ConvectionScheme::Upwind,
            _ => ConvectionScheme::Centered,
        }),
        _ => None,
    });
    let params = FluidParams {
        density: s.fluid.density,
        viscosity: s.fluid.viscosity,
        convection,
        viscous: match s.fluid.viscous {
            ViscousSpec::Explicit => ViscousTreatment::Explicit,
            ViscousSpec::CrankNicolson => ViscousTreatment::CrankNicolson,
        },
    };
    FluidSolver::new(model.grid.clone(), bc, params, solver_params(model))
        .map_err(|e| RunError::Failed(e.to_string()))
}

/// The linear-solver settings of the scene.
pub fn solver_params(model: &Model) -> SolverParams {
    let s = &model.scene;
    SolverParams {
        pressure: match s.solver.pressure {
            PressureSolverKind::Multigrid => PressureSolver::Multigrid,
            PressureSolverKind::Fft => PressureSolver::Fft,
        },
        tolerance: s.solver.tolerance,
        max_cycles: s.solver.max_cycles,
        pre_sweeps: s.solver.pre_sweeps,
        post_sweeps: s.solver.post_sweeps,
    }
}

/// The exact solution a verification scene names, if any.
pub fn exact_flow(model: &Model) -> Option<Box<dyn ExactFlow>> {
    let s = &model.scene;
    let g = &model.grid;
    let (rho, mu) = (s.fluid.density, s.fluid.viscosity);
    s.exact.as_ref().map(|e| -> Box<dyn ExactFlow> {
        match e {
            ExactSpec::TaylorGreen { amplitude, waves } => Box::new(TaylorGreen::new(
                *amplitude,
                *waves,
                [g.x0, g.x1()],
                [g.y0, g.y1()],
                mu / rho,
                rho,
            )),
            ExactSpec::Poiseuille {
                centerline_velocity,
                across,
            } => {
                let (lo, hi) = match across {
                    Axis::X => (g.x0, g.x1()),
                    Axis::Y => (g.y0, g.y1()),
                };
                Box::new(Poiseuille {
                    lo,
                    hi,
                    centerline: *centerline_velocity,
                    walls_across_x: *across == Axis::X,
                    mu,
                })
            }
            ExactSpec::Womersley {
                radius,
                amplitude,
                frequency,
            } => Box::new(Womersley {
                radius: *radius,
                center: 0.5 * (g.x0 + g.x1()),
                amplitude: *amplitude,
                omega: 2.0 * std::f64::consts::PI * frequency,
                rho,
                mu,
            }),
        }
    })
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

/// Runs the model to its end time, writing `series.csv`, the VTK series and `summary.json`
/// into `opts.out_dir` (which must exist).
pub fn run(
    model: &Model,
    opts: &RunOptions,
    progress: &mut dyn Progress,
) -> Result<RunReport, RunError> {
    let started = Instant::now();
    let mut open = open::OpenDriver::new(model).map_err(RunError::Failed)?;
    let mut bc0 = model.bc.clone();
    if let Some(o) = open.as_mut() {
        o.fill_bc(0.0, &model.grid, None, &mut bc0);
    }
    let mut fluid = build_fluid_with(model, bc0)?;
    if let Some(o) = &open {
        fluid.set_pressure(&o.initial_pressure(&model.grid));
    }
    let grid = model.grid.clone();
    let exact = exact_flow(model);
    if model.scene.initial == InitialSpec::Exact {
        let e = exact.as_ref().ok_or_else(|| {
            RunError::Failed("initial.kind = \"exact\" needs an [exact] section".into())
        })?;
        fluid.set_velocity(&crate::validate::flows::sample_velocity(
            &grid,
            e.as_ref(),
            0.0,
        ));
    }
    let mut ib = build_ib(model, &fluid)?;
    // The open vessel has its own driver; the periodic-box driver only runs the paper's box.
    let mut vessel = if open.is_some() {
        None
    } else {
        vessel::VesselDriver::new(model)
    };
    let wall_index = vessel
        .as_ref()
        .map(|v| v.wall_index)
        .or(open.as_ref().map(|o| o.wall_index));
    let mut wss = match (wall_index, &ib) {
        (Some(w), Some(ib)) => wall_shear::WallShearRun::new(model, ib, w),
        _ => None,
    };
    let dt = model.dt;
    let out = &opts.out_dir;
    let folder = RunFolder::new(out);
    let mut series = SeriesWriter::create(&folder.series())?;
    write!(
        series,
        "t,kinetic_energy,max_velocity,max_divergence,pressure_cycles,helmholtz_cycles,rel_l2_error"
    )?;
    if vessel.is_some() {
        write!(series, ",{}", vessel::VESSEL_COLUMNS)?;
    }
    if let Some(o) = &open {
        write!(series, ",{},{}", vessel::VESSEL_COLUMNS, o.extra_columns())?;
    }
    // Closed free curves (not the vessel walls, which close through the wrap): their enclosed
    // area, the IB method's volume-conservation diagnostic.
    let area_curves: Vec<usize> = match (&ib, wall_index) {
        (Some(ib), None) => (0..ib.structures.len())
            .filter(|&k| {
                let c = &ib.structures[k].curve;
                c.closed && c.wrap_shift == [0.0, 0.0]
            })
            .collect(),
        _ => Vec::new(),
    };
    if let Some(ib) = &ib {
        for &k in &area_curves {
            write!(series, ",area_{}", ib.structures[k].curve.name)?;
        }
    }
    writeln!(series)?;
    let mut frames = Frames::new(&folder, &model.scene.output, dt);
    let mut bc_next = model.bc.clone();
    let needs_force =
        body_force(model, 0.0).is_some() || vessel.as_ref().is_some_and(|v| v.drives());
    let mut force = needs_force.then(|| StaggeredVelocity::zeros(&grid));
    let u_scale = model.velocity_scale().max(1e-12);
    let blowup = 1e3 * u_scale;
    let mut last_stats = StepStats::default();
    let mut max_div_seen = 0.0f64;
    let mut last_error = None;
    progress.start(model.t_end, model.steps);
    for step in 0..=model.steps {
        let t = step as f64 * dt;
        if frames.due(t, step == model.steps) {
            fluid.fill_velocity_ghosts();
            let ib_force = ib.as_ref().filter(|_| frames.wants_force());
            let forces: Vec<&StaggeredVelocity> = ib_force
                .map(|ib| ib.eulerian_force())
                .into_iter()
                .chain(force.as_ref())
                .collect();
            let view = FluidView {
                u: &fluid.vel.u,
                v: &fluid.vel.v,
                p: &fluid.p,
                forces: &forces,
            };
            frames.write_fields(t, &grid, &view)?;
            if let Some(ib) = &ib {
                let extra = wss.as_mut().map(|w| {
                    w.evaluate(step, &mut fluid, ib);
                    w.snapshot_arrays(ib)
                });
                frames.write_walls(t, ib, extra.as_deref().unwrap_or_default())?;
            }
        }
        if step % model.scene.output.series_every == 0 || step == model.steps {
            let div = max_divergence(&grid, &fluid.vel.u, &fluid.vel.v);
            // The initial field need not be solenoidal; what a run leaves matters.
            if step > 0 {
                max_div_seen = max_div_seen.max(div);
            }
            let err = exact.as_ref().map(|e| {
                let mask = womersley_mask(model);
                velocity_error(&grid, &fluid.vel.u, &fluid.vel.v, e.as_ref(), t, &mask)
                    .relative_l2()
            });
            last_error = err;
            write!(
                series,
                "{t:.9e},{:.9e},{:.9e},{div:.6e},{},{},{}",
                kinetic_energy(&fluid),
                fluid.vel.max_abs(),
                last_stats.pressure_cycles,
                last_stats.helmholtz_cycles[0] + last_stats.helmholtz_cycles[1],
                err.map_or(String::new(), |e| format!("{e:.6e}")),
            )?;
            if let (Some(v), Some(ib)) = (vessel.as_mut(), ib.as_ref()) {
                fluid.fill_velocity_ghosts();
                let [l, r] = v.wall_index;
                let row = v.sample(
                    &fluid,
                    [&ib.structures[l].curve.x, &ib.structures[r].curve.x],
                    t,
                );
                write!(series, ",{}", row.csv())?;
            }
            if let (Some(o), Some(ib)) = (open.as_mut(), ib.as_ref()) {
                fluid.fill_velocity_ghosts();
                let [l, r] = o.wall_index;
                let (row, extra) = o.sample(
                    &fluid,
                    [&ib.structures[l].curve.x, &ib.structures[r].curve.x],
                    t,
                );
                write!(series, ",{},{extra}", row.csv())?;
            }
            if let Some(ib) = &ib {
                for &k in &area_curves {
                    let c = &ib.structures[k].curve;
                    write!(series, ",{:.12e}", c.enclosed_area(&c.x).abs())?;
                }
            }
            if let (Some(w), Some(ib)) = (wss.as_mut(), ib.as_ref()) {
                w.evaluate(step, &mut fluid, ib);
                w.accumulate(t);
            }
            writeln!(series)?;
        }
        if step == model.steps {
            break;
        }
        model.update_boundary_values(t + dt, &mut bc_next);
        if let Some(o) = open.as_mut() {
            o.fill_bc(t + dt, &grid, Some(&fluid.vel.v), &mut bc_next);
        }
        if let Some(f) = force.as_mut() {
            let (fx, fy) = body_force(model, t + 0.5 * dt).unwrap_or((0.0, 0.0));
            f.u.fill(fx);
            f.v.fill(fy);
            if let Some(v) = &vessel {
                v.add_force(&fluid.vel, t, dt, f);
            }
        }
        let stepped = match ib.as_mut() {
            Some(ib) => ib
                .step(&mut fluid, dt, &bc_next, force.as_ref())
                .map(|s| s.fluid)
                .map_err(|e| e.to_string()),
            None => fluid
                .step(dt, force.as_ref(), &bc_next)
                .map_err(|e| e.to_string()),
        };
        last_stats = stepped.map_err(|e| {
            let _ = series.flush();
            RunError::Unstable(format!("{e} (t = {:.6} s){}", t + dt, limit_hint(model)))
        })?;
        if let Some(v) = vessel.as_mut() {
            v.after_step(&fluid, t + dt);
        }
        if let Some(o) = open.as_mut() {
            o.after_step(&fluid, dt);
        }
        let umax = fluid.vel.max_abs();
        if !umax.is_finite() || umax > blowup {
            series.flush()?;
            return Err(RunError::Unstable(format!(
                "max |u| = {umax:.3e} cm/s at t = {:.6} s (step {}), over 1000× the scene's velocity scale {u_scale:.3e} cm/s; dt = {dt:.3e} s{}",
                t + dt,
                step + 1,
                limit_hint(model)
            )));
        }
        progress.update(t + dt, step + 1);
    }
    progress.finish();
    series.flush()?;
    let wall = started.elapsed().as_secs_f64();
    let binding = model.binding_dt_limit();
    let mut summary = serde_json::json!({
        "scene": model.name,
        "steps": model.steps,
        "dt": dt,
        "t_end": model.t_end,
        "cells": [grid.nx, grid.ny],
        "wall_seconds": wall,
        "wall_seconds_per_simulated_second": wall / model.t_end.max(1e-300),
        "max_divergence": max_div_seen,
        "final_rel_l2_error": last_error,
        "effects": model.effects.iter().map(|e| e.name()).collect::<Vec<_>>(),
        // Added for `ibvessel compare`: the cycle length its statistics use, and the largest
        // stable dt (the binding limit `ibvessel check` prints; null when nothing limits dt).
        "period": model.scene.time.period,
        "dt_limit": binding.as_ref().map(|l| l.dt),
        "dt_limit_reason": binding.as_ref().map(|l| l.reason.clone()),
    });
    let samples = vessel
        .as_ref()
        .map(|v| &v.samples)
        .or(open.as_ref().map(|o| &o.samples));
    if let Some(samples) = samples {
        let period = model.scene.time.period;
        let cycle = crate::diagnostics::cycle::last_cycle(samples, period);
        let obj = summary.as_object_mut().expect("summary is an object");
        match cycle {
            Some(c) => {
                obj.insert(
                    "diameter_change_percent".into(),
                    c.diameter_change_percent.into(),
                );
                obj.insert(
                    "systolic_pressure_ratio".into(),
                    c.systolic_pressure_ratio.into(),
                );
                obj.insert(
                    "max_inlet_velocity_error_percent".into(),
                    c.max_inlet_velocity_error_percent.into(),
                );
                obj.insert("hysteresis_loop_area".into(), c.hysteresis_loop_area.into());
                obj.insert(
                    "last_cycle".into(),
                    serde_json::to_value(c).unwrap_or_default(),
                );
            }
            None => {
                obj.insert(
                    "note".into(),
                    "shorter than one full cycle: no cycle statistics".into(),
                );
            }
        }
    }
    if let (Some(w), Some(ib)) = (&wss, &ib) {
        let obj = summary.as_object_mut().expect("summary is an object");
        obj.insert("wall_shear_stress".into(), w.finish(ib, out)?);
    }
    crate::output::write_atomic(
        &folder.summary(),
        serde_json::to_string_pretty(&summary)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    Ok(RunReport {
        steps: model.steps,
        wall_seconds: wall,
        summary,
    })
}

/// `; the binding limit is …` for instability messages.
fn limit_hint(model: &Model) -> String {
    model
        .binding_dt_limit()
        .map(|l| format!("; the binding limit is dt ≤ {:.3e} s ({})", l.dt, l.reason))
        .unwrap_or_default()
}

/// The immersed-boundary system of the model's curves, if it has any.
fn build_ib(model: &Model, fluid: &FluidSolver) -> Result<Option<IbSystem>, RunError> {
    if model.structures.is_empty() {
        return Ok(None);
    }
    let spec = model.scene.ib.clone().unwrap_or_default();
    let scheme = match spec.scheme {
        IbSchemeSpec::Midpoint => IbScheme::Midpoint,
        IbSchemeSpec::PaperTwoStep => IbScheme::PaperTwoStep,
    };
    let solver = solver_params(model);
    IbSystem::from_curves(
        model.structures.curves.clone(),
        spec.kernel,
        scheme,
        Some(crate::model::penalty_stiffness(&model.scene)),
        fluid,
        &solver,
    )
    .map(Some)
    .map_err(|e| RunError::Failed(e.to_string()))
}

/// The immersed curves as the VTK writer takes them (a curve closed through the periodic
/// wrap is written open: its closing link would cross the domain).
pub(crate) fn curve_data(ib: &IbSystem) -> Vec<crate::output::curves::CurveData<'_>> {
    crate::output::walls::curve_data(ib)
}

/// Womersley errors are measured inside the channel only.
fn womersley_mask(model: &Model) -> impl Fn(f64, f64) -> bool {
    let (r, c) = match &model.scene.exact {
        Some(ExactSpec::Womersley { radius, .. }) => {
            (*radius, 0.5 * (model.grid.x0 + model.grid.x1()))
        }
        _ => (f64::INFINITY, 0.0),
    };
    move |x, _| (x - c).abs() <= r
}

fn kinetic_energy(fluid: &FluidSolver) -> f64 {
    let g = &fluid.grid;
    let rho = fluid.params.density;
    let su: f64 = fluid
        .vel
        .u
        .slice(ndarray::s![1..=g.ny, 1..=g.nx])
        .iter()
        .map(|x| x * x)
        .sum();
    let sv: f64 = fluid
        .vel
        .v
        .slice(ndarray::s![1..=g.ny, 1..=g.nx])
        .iter()
        .map(|x| x * x)
        .sum();
    0.5 * rho * (su + sv) * g.cell_area()
}
