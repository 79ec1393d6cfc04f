//! The sections checked on their own, each key against its range: `[domain]`, `[fluid]`,
//! `[time]`, `[exact]`, `[solver]`, `[output]`, `[body_force]` and the scene's `name`. A
//! section here needs at most a glance at the boundary (whether it is fully periodic), so these
//! read as one list of ranges.

use super::boundary::fully_periodic;
use super::{Problems, MAX_CELLS, MAX_STEPS};
use crate::scene::*;
use crate::units::compact;

/// `name`: it names the output folder `out/<name>/`, so no path separators.
pub(super) fn name(scene: &Scene, p: &mut Problems) {
    if let Some(name) = &scene.name {
        if !crate::output::folder::is_folder_name(name) {
            p.push(
                "name",
                format!("name = {name:?}: expected a non-empty name without /, \\ or control characters (it names the output folder out/<name>/)"),
            );
        }
    }
}

/// `[body_force]`: a finite force, frequency and phase.
pub(super) fn body_force(scene: &Scene, p: &mut Problems) {
    if let Some(f) = &scene.body_force {
        p.finite("body_force.value.0", f.value[0], "in dyn/cm³");
        p.finite("body_force.value.1", f.value[1], "in dyn/cm³");
        p.non_negative("body_force.frequency", f.frequency, "in Hz");
        p.finite("body_force.phase", f.phase, "in rad");
    }
}

/// Returns whether the geometry is sound enough to check the sides against it.
pub(super) fn domain(d: &DomainSpec, p: &mut Problems) -> bool {
    let before = p.0.len();
    for (axis, ext) in [("x", d.x), ("y", d.y)] {
        let path = format!("domain.{axis}");
        if !(ext[0].is_finite() && ext[1].is_finite() && ext[1] > ext[0]) {
            p.push(
                &path,
                format!(
                    "{path} = [{}, {}]: expected [{axis}0, {axis}1] in cm with {axis}1 > {axis}0",
                    compact(ext[0]),
                    compact(ext[1])
                ),
            );
        }
    }
    for k in 0..2 {
        if d.cells[k] == 0 {
            p.push(
                format!("domain.cells.{k}"),
                format!("domain.cells.{k} = 0: expected at least 1 cell"),
            );
        }
    }
    if d.cells[0].saturating_mul(d.cells[1]) > MAX_CELLS {
        p.push(
            "domain.cells",
            format!(
                "domain.cells = [{}, {}]: expected at most {MAX_CELLS} cells in all",
                d.cells[0], d.cells[1]
            ),
        );
    }
    if p.0.len() > before {
        return false;
    }
    let hx = (d.x[1] - d.x[0]) / d.cells[0] as f64;
    let hy = (d.y[1] - d.y[0]) / d.cells[1] as f64;
    if (hx - hy).abs() > 1e-9 * hx.max(hy) {
        p.push(
            "domain.cells",
            format!(
                "domain.cells = [{}, {}] gives cells of {hx} × {hy} cm: expected square cells (hx = hy within 1e-9)",
                d.cells[0], d.cells[1]
            ),
        );
        let ny = (d.y[1] - d.y[0]) / hx;
        p.hint(format!(
            "with {} cells across x, square cells need {ny} cells along y",
            d.cells[0]
        ));
        return false;
    }
    true
}

/// The densities accepted (g/cm³): from a thin gas to beyond the densest metal. The solver
/// divides by ρ, so a subnormal density gives infinite accelerations, not a fluid.
pub const DENSITY_RANGE: [f64; 2] = [1e-6, 1e3];

pub(super) fn fluid(f: &FluidSpec, p: &mut Problems) {
    let [lo, hi] = DENSITY_RANGE;
    if !(f.density.is_finite() && (lo..=hi).contains(&f.density)) {
        p.range(
            "fluid.density",
            f.density,
            &format!("a value in [{lo:e}, {hi:e}] g/cm³ (blood: 1.05)"),
        );
    }
    if !(f.viscosity.is_finite() && f.viscosity >= 0.0) {
        p.range(
            "fluid.viscosity",
            f.viscosity,
            "a finite value ≥ 0 in g/(cm·s) (blood: 0.04; 0 turns viscosity off)",
        );
    }
}

pub(super) fn time(t: &TimeSpec, p: &mut Problems) {
    if let TimeStep::Fixed(dt) = t.dt {
        p.positive("time.dt", dt, "in s");
    }
    // A safety factor beside a fixed dt is ignored (a `--set time.dt=…` on an auto scene).
    if let (TimeStep::Auto, Some(s)) = (t.dt, t.safety) {
        if !(s.is_finite() && s > 0.0 && s <= 1.0) {
            p.range(
                "time.safety",
                s,
                "a factor in (0, 1] of the binding limit (dt = \"auto\")",
            );
        }
    }
    p.positive("time.period", t.period, "in s");
    match (t.end, t.cycles) {
        (Some(_), Some(_)) => p.push(
            "time.cycles",
            "time.end and time.cycles are both given: expected exactly one of them",
        ),
        (None, None) => p.push(
            "time",
            "[time] gives neither end nor cycles: expected exactly one of end (s) or cycles",
        ),
        (Some(end), None) => p.positive("time.end", end, "in s"),
        (None, Some(c)) => p.positive("time.cycles", c, "(number of periods)"),
    }
    let spans_ok = match (t.end, t.cycles) {
        (Some(e), None) => e.is_finite() && e > 0.0,
        (None, Some(c)) => c.is_finite() && c > 0.0 && t.period.is_finite() && t.period > 0.0,
        _ => false,
    };
    if spans_ok && t_end(t).is_none() {
        p.push(
            "time.cycles",
            format!(
                "time.cycles × time.period = {} × {} s is not a finite time",
                t.cycles.unwrap_or(0.0),
                t.period
            ),
        );
    }
    if let (Some(t_end), TimeStep::Fixed(dt)) = (t_end(t), t.dt) {
        // A step longer than the run would simulate past its end in one jump (and overflow
        // the time-step limits into a failed run rather than a refused scene).
        if dt.is_finite() && dt > t_end {
            p.push(
                "time.dt",
                format!(
                    "time.dt = {} s exceeds the run's length {} s",
                    compact(dt),
                    compact(t_end)
                ),
            );
        }
        if dt.is_finite() && dt > 0.0 && t_end / dt > MAX_STEPS {
            p.push(
                "time.dt",
                format!(
                    "time.dt = {}: {} s would take more than {MAX_STEPS:e} steps",
                    compact(dt),
                    compact(t_end)
                ),
            );
        }
    }
}

/// The simulated time span, when the `[time]` table determines one.
pub fn t_end(t: &TimeSpec) -> Option<f64> {
    let v = match (t.end, t.cycles) {
        (Some(e), None) => e,
        (None, Some(c)) => c * t.period,
        _ => return None,
    };
    (v.is_finite() && v > 0.0).then_some(v)
}

pub(super) fn exact(scene: &Scene, p: &mut Problems) {
    match &scene.exact {
        None => {
            if matches!(scene.initial, InitialSpec::Exact {}) {
                p.push(
                    "initial.kind",
                    "initial.kind = \"exact\" needs an [exact] table naming the solution",
                );
            }
        }
        Some(ExactSpec::TaylorGreen { amplitude, waves }) => {
            p.finite("exact.amplitude", *amplitude, "in cm/s");
            taylor_green_waves(&scene.domain, *waves, p);
            if !fully_periodic(&scene.boundary) {
                p.push(
                    "exact.solution",
                    "exact.solution = \"taylor_green\" holds only on a fully periodic domain: remove the [boundary] sides",
                );
            }
        }
        Some(ExactSpec::Poiseuille {
            centerline_velocity,
            ..
        }) => p.finite("exact.centerline_velocity", *centerline_velocity, "in cm/s"),
        Some(ExactSpec::Womersley {
            radius,
            amplitude,
            frequency,
        }) => {
            p.positive("exact.radius", *radius, "in cm");
            p.finite("exact.amplitude", *amplitude, "in dyn/cm³");
            p.positive("exact.frequency", *frequency, "in Hz");
            womersley_radius(scene, *radius, p);
        }
    }
}

/// Fewest cells per wavelength of a Taylor–Green vortex the grid is taken to resolve: at 4
/// the centred second differences already err by 20 % in k²; below, the decay rate (and so
/// the error norm, relative to a vanishing solution) means nothing.
const MIN_CELLS_PER_WAVE: f64 = 4.0;

/// `exact.waves`: a whole number of vortex pairs across the periodic box (else the solution
/// is not periodic on it), each resolved by the grid.
fn taylor_green_waves(d: &DomainSpec, waves: f64, p: &mut Problems) {
    if !(waves.is_finite() && waves >= 1.0 && waves.fract() == 0.0) {
        p.range(
            "exact.waves",
            waves,
            "a whole number ≥ 1 of vortex pairs across the periodic box",
        );
        return;
    }
    let fewest = d.cells[0].min(d.cells[1]) as f64;
    if fewest / waves < MIN_CELLS_PER_WAVE {
        p.push(
            "exact.waves",
            format!(
                "exact.waves = {waves}: {} cells per wavelength on {} × {} cells; expected at least {MIN_CELLS_PER_WAVE} (waves ≤ {})",
                fewest / waves,
                d.cells[0],
                d.cells[1],
                (fewest / MIN_CELLS_PER_WAVE).floor()
            ),
        );
    }
}

/// `exact.radius` of a Womersley solution: the walls it assumes at ±R about the domain's
/// centre must be the scene's — a straight `[vessel]`'s r_up = r_dw, or no-slip west and east
/// sides. (Other walls, e.g. `[[structures]]`, are not compared.)
fn womersley_radius(scene: &Scene, radius: f64, p: &mut Problems) {
    let d = &scene.domain;
    let walls = match &scene.vessel {
        Some(v) if v.centerline.is_none() => Some(([v.r_up, v.r_dw], "vessel.r_up, vessel.r_dw")),
        Some(_) => None,
        None => {
            let wall = |s: &SideSpec| matches!(s, SideSpec::Wall { .. });
            let half = 0.5 * (d.x[1] - d.x[0]);
            (wall(&scene.boundary.west) && wall(&scene.boundary.east))
                .then_some(([half, half], "the west and east walls"))
        }
    };
    let Some(([a, b], which)) = walls else { return };
    let off = |r: f64| (r - radius).abs() > 1e-9 * radius.abs().max(r.abs());
    if radius.is_finite() && radius > 0.0 && (off(a) || off(b)) {
        p.push(
            "exact.radius",
            format!(
                "exact.radius = {radius} cm: the channel's walls ({which}) are at {a} and {b} cm from its axis; expected the same half-width"
            ),
        );
    }
}

/// Most multigrid cycles per solve: the slowest factor measured is 0.58 per cycle
/// (docs/multigrid.md), which reaches 1e-14 in 60 cycles; a solve that has not converged in
/// 1000 never will, and a step of more cycles cannot be interrupted (signals are honoured
/// between steps).
pub const MAX_SOLVER_CYCLES: usize = 1000;
/// Most smoothing sweeps before (or after) a coarse-grid correction: red-black Gauss–Seidel
/// damps the high modes by about ¼ per sweep, so 20 sweeps take them down 1e-12, below any
/// tolerance; more only repeat work the coarse grid must do.
pub const MAX_SWEEPS: usize = 20;

pub(super) fn solver(scene: &Scene, p: &mut Problems) {
    let s = &scene.solver;
    if !(s.tolerance > 0.0 && s.tolerance < 1.0) {
        p.range("solver.tolerance", s.tolerance, "a value in (0, 1)");
    }
    if s.max_cycles == 0 || s.max_cycles > MAX_SOLVER_CYCLES {
        p.push(
            "solver.max_cycles",
            format!(
                "solver.max_cycles = {}: expected 1 to {MAX_SOLVER_CYCLES} cycles",
                s.max_cycles
            ),
        );
    }
    for (key, n) in [
        ("solver.pre_sweeps", s.pre_sweeps),
        ("solver.post_sweeps", s.post_sweeps),
    ] {
        if n > MAX_SWEEPS {
            p.push(
                key,
                format!("{key} = {n}: expected at most {MAX_SWEEPS} sweeps"),
            );
        }
    }
    if s.pre_sweeps + s.post_sweeps == 0 {
        p.push(
            "solver.pre_sweeps",
            "solver.pre_sweeps = 0 and solver.post_sweeps = 0: expected at least one smoothing sweep",
        );
    }
    if s.pressure == PressureSolverKind::Fft && !fully_periodic(&scene.boundary) {
        p.push(
            "solver.pressure",
            "solver.pressure = \"fft\" needs a fully periodic domain: expected \"multigrid\" with these boundaries",
        );
    }
}

pub(super) fn output(o: &OutputSpec, p: &mut Problems) {
    p.non_negative(
        "output.fields_every",
        o.fields_every,
        "in s (0: final state only)",
    );
    p.non_negative(
        "output.checkpoint_every",
        o.checkpoint_every,
        "in simulated s (0: no checkpoints)",
    );
    if o.series_every == 0 {
        p.push(
            "output.series_every",
            "output.series_every = 0: expected at least 1 step",
        );
    }
    if let FieldsSpec::Named(names) = &o.fields {
        for (k, name) in names.iter().enumerate() {
            if !FIELD_NAMES.contains(&name.as_str()) {
                p.push(
                    format!("output.fields.{k}"),
                    format!(
                        "output.fields: unknown array \"{name}\": expected one of {}",
                        FIELD_NAMES.join(", ")
                    ),
                );
            }
        }
    }
    if let Some(dir) = &o.dir {
        if dir.trim().is_empty() {
            p.push("output.dir", "output.dir is empty: expected a folder name");
        }
    }
}
