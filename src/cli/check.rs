//! `ibvessel check SCENE`: what would be simulated, without simulating it.

use std::fmt::Write as _;
use std::io::Write;

use super::{CheckArgs, CliError};
use crate::model::Model;
use crate::scene::{load_scene, locate_key};

pub fn check(args: &CheckArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let loaded = load_scene(&args.scene, &args.set).map_err(CliError::input)?;
    let model = Model::from_scene(&loaded).map_err(CliError::input)?;
    // The folder a run of it would write to (check takes no --out).
    let out_dir = super::run::out_dir(None, &model);
    crate::resources::guard(&model, &out_dir, args.force).map_err(CliError::input)?;
    crate::model::time_step::guard(&model, args.force)
        .map_err(|m| CliError::input(locate_key(&loaded, &args.set, "time.dt", m)))?;
    out.write_all(describe_model(&model).as_bytes())
        .map_err(CliError::failed)?;
    out.write_all(describe_resources(&model, &out_dir).as_bytes())
        .map_err(CliError::failed)?;
    for w in model.warnings() {
        writeln!(out, "{w}").map_err(CliError::failed)?;
    }
    Ok(())
}

/// What a run of `model` would take: memory, and output written to `out_dir`.
fn describe_resources(model: &Model, out_dir: &std::path::Path) -> String {
    let gb = 1e-9;
    let memory = crate::resources::estimate_model_bytes(model);
    let e = crate::resources::OutputEstimate::of(model);
    let free = crate::resources::free_disk_bytes(out_dir)
        .map_or(String::new(), |f| format!(" of {:.1} GB free", f * gb));
    format!(
        "resources: memory ≈ {:.2} GB; output ≈ {:.2} GB to {}{free} ({} frames, checkpoints {:.2} GB)\n",
        memory * gb,
        e.total() * gb,
        out_dir.display(),
        e.frames,
        e.checkpoint_bytes * gb
    )
}

/// The report `check` prints; `run` prints its first lines too. Effects are listed one per
/// line as `  - NAME: DESCRIPTION` so scripts and tests can pick them out.
pub fn describe_model(model: &Model) -> String {
    let g = &model.grid;
    let s = &model.scene;
    let mut r = String::new();
    let _ = writeln!(r, "scene: {} ({})", model.name, model.origin);
    if !s.description.is_empty() {
        let _ = writeln!(r, "  {}", s.description);
    }
    let periodic = match (g.periodic_x, g.periodic_y) {
        (true, true) => "x and y",
        (true, false) => "x",
        (false, true) => "y",
        (false, false) => "none",
    };
    let _ = writeln!(
        r,
        "grid: {} × {} cells, h = {} cm, [{}, {}] × [{}, {}] cm, periodic: {periodic}",
        g.nx,
        g.ny,
        g.h(),
        g.x0,
        g.x1(),
        g.y0,
        g.y1()
    );
    if let Some(q) = crate::multigrid::grid_quality(g.nx, g.ny) {
        let _ = writeln!(
            r,
            "warning: {} × {} cells: {}; the nearest good size is {} × {} (domain.cells)",
            g.nx, g.ny, q.reason, q.nx, q.ny
        );
    }
    let _ = writeln!(
        r,
        "time: dt = {} s, end = {} s, {} steps",
        model.dt, model.t_end, model.steps
    );
    let _ = writeln!(r, "time step: {}", model.dt_choice.describe());
    let _ = writeln!(r, "solver: {}", solver_line(model));
    let _ = writeln!(r, "effects: {}", model.effects.len());
    for e in &model.effects {
        let _ = writeln!(r, "  - {}: {}", e.name(), e.describe());
        match e.dt_limit(model) {
            Some(l) => {
                let _ = writeln!(r, "      dt ≤ {:.4e} s ({})", l.dt, l.reason);
            }
            None => {
                let _ = writeln!(r, "      no time-step limit");
            }
        }
    }
    for l in crate::model::combined_limits(&model.effects) {
        let _ = writeln!(
            r,
            "  combined: dt ≤ {:.4e} s ({}; an estimate beside the measured per-force limits)",
            l.dt, l.reason
        );
    }
    match model.binding_dt_limit() {
        Some(l) => {
            let _ = writeln!(r, "binding limit: dt ≤ {:.4e} s ({})", l.dt, l.reason);
            if model.dt > l.dt {
                let _ = writeln!(
                    r,
                    "warning: dt = {} s exceeds the binding limit {:.4e} s; the run is likely to go unstable",
                    model.dt, l.dt
                );
            } else {
                let _ = writeln!(
                    r,
                    "dt = {} s is {:.3} of the binding limit",
                    model.dt,
                    model.dt / l.dt
                );
            }
        }
        None => {
            let _ = writeln!(r, "binding limit: none");
        }
    }
    r
}

/// The pressure solver the run uses (and why, when `auto` chose it) and the stopping tests.
fn solver_line(model: &Model) -> String {
    use crate::fluid::{PressureSolver, ViscousTreatment};
    use crate::scene::PressureSolverKind;
    let sv = &model.solver;
    let chosen = match (model.scene.solver.pressure, sv.pressure) {
        (PressureSolverKind::Auto, PressureSolver::Fft) => {
            " (auto: the grid is periodic on both axes)"
        }
        (PressureSolverKind::Auto, _) => " (auto: the grid has non-periodic sides)",
        _ => "",
    };
    let helmholtz = model
        .fluid
        .treats_viscosity(ViscousTreatment::CrankNicolson);
    let (tol, cycles) = (sv.tolerance, sv.max_cycles);
    let tests = match (sv.pressure, helmholtz) {
        (PressureSolver::Fft, false) => "exact, no iterative solve".to_string(),
        (PressureSolver::Fft, true) => {
            format!("exact; the Helmholtz sweeps stop at ≤ {tol:e}·U/h, ≤ {cycles} cycles")
        }
        (PressureSolver::Multigrid, h) => format!(
            "stops at a divergence ≤ {tol:e}·U/h{}, ≤ {cycles} cycles",
            if h {
                " (also the Helmholtz sweeps)"
            } else {
                ""
            }
        ),
    };
    format!("{} pressure{chosen}, {tests}", sv.pressure.name())
}
