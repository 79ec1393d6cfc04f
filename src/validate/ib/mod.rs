//! The immersed-boundary verification set (issue 4): each case builds a fluid solver and an
//! [`IbSystem`] directly, runs it, and measures one thing. Tests (`tests/ib_coupling.rs`) assert
//! the bounds; `ibvessel validate ib` prints the same numbers as a table.

use super::check::{fmt_list, FlowCheck};
use super::{fluid_params, paper_womersley};
use crate::analysis::exact::sample_velocity;
use crate::analysis::exact::{ExactFlow, Womersley};
use crate::analysis::norms::velocity_error;
use crate::fluid::{ConvectionScheme, FluidSolver, SolverParams};
use crate::forcing::{DesiredVelocity, DrivingRegion};
use crate::grid::{BoundaryConditions, Grid, StaggeredVelocity};
use crate::ib::curve::{Curve, SegmentCoefficients};
use crate::ib::forces::LagrangianForce;
use crate::ib::{DtLimit, IbError, IbScheme, IbSystem, KernelKind, Structure};
use std::f64::consts::{PI, TAU};
use std::time::Instant;

mod cases;
mod penalty;
mod stability;
mod womersley;
pub use cases::*;
pub use penalty::*;
pub use stability::*;
pub use womersley::*;

pub(crate) fn solver_params() -> SolverParams {
    SolverParams {
        tolerance: 1e-10,
        max_cycles: 40,
        ..SolverParams::default()
    }
}

/// Advances `ib` and `fluid` by up to `steps` steps; the steps taken and the error that
/// stopped them, if any.
pub fn run_steps(
    ib: &mut IbSystem,
    fluid: &mut FluidSolver,
    dt: f64,
    bc: &BoundaryConditions,
    steps: usize,
) -> (usize, Option<String>) {
    for taken in 0..steps {
        if let Err(e) = ib.step(fluid, dt, bc, None) {
            return (taken, Some(e.to_string()));
        }
    }
    (steps, None)
}

/// The largest |X − Z| of a curve (cm); NaN if any point is not finite.
pub fn max_deviation(curve: &Curve) -> f64 {
    curve
        .x
        .iter()
        .zip(&curve.z)
        .map(|(x, z)| (x[0] - z[0]).hypot(x[1] - z[1]))
        .fold(0.0, |a: f64, d| if d.is_nan() || d > a { d } else { a })
}

/// A periodic box `[0, l]²` of `n²` cells and its fluid.
pub fn periodic_box(n: usize, l: f64, rho: f64, mu: f64) -> (FluidSolver, BoundaryConditions) {
    let grid = Grid::new([0.0, l], [0.0, l], [n, n], [true, true]);
    let bc = BoundaryConditions::periodic(n, n);
    let params = fluid_params(rho, mu, Some(ConvectionScheme::Centered));
    let fluid = FluidSolver::new(grid, bc.clone(), params, solver_params()).expect("fluid setup");
    (fluid, bc)
}

pub(crate) fn system(
    structures: Vec<Structure>,
    kind: KernelKind,
    scheme: IbScheme,
    f: &FluidSolver,
) -> IbSystem {
    IbSystem::new(structures, kind, scheme, f, &solver_params()).expect("IB setup")
}

/// Largest |u|, |v| over the distinct faces.
pub(crate) fn max_speed(v: &StaggeredVelocity) -> f64 {
    v.max_abs()
}

// ---------------------------------------------------------------------------------------------
// Quiescent circles.

/// Runs the IB verification set (smaller grids and fewer kernels with `quick`).
pub fn run_all(quick: bool) -> Vec<FlowCheck> {
    let kernels: &[KernelKind] = if quick {
        &[KernelKind::Peskin4, KernelKind::Bao6]
    } else {
        &KernelKind::ALL
    };
    let mut out = Vec::new();
    for &kind in kernels {
        out.extend(quiescent_checks(kind, 32));
        out.extend(membrane_checks(kind, 64, 5e-4, 3e-2));
        let n_w = if quick { 64 } else { 256 };
        for drive in [WomersleyDrive::BodyForce, WomersleyDrive::DrivingRegions] {
            out.extend(womersley_checks(
                kind,
                n_w,
                drive,
                if quick { 0.1 } else { 0.03 },
            ));
        }
    }
    out.extend(time_order_checks(64));
    out.extend(womersley_time_order_checks(64));
    out.extend(penalty_checks());
    out.extend(stability_checks(KernelKind::Peskin4));
    out
}

/// Circles at rest (issue 4): with X = Z no force at all, so the fluid must stay exactly at
/// rest; a tensioned circle is balanced by a pressure jump, whose discrete balance leaves a
/// small spurious flow (measured 3.9e-4 / 2.8e-4 of τ/μ) and no drift.
pub fn quiescent_checks(kind: KernelKind, n: usize) -> Vec<FlowCheck> {
    let name = kind.kernel().name();
    let q = quiescent_circle(kind, n, 50);
    vec![
        FlowCheck::at_most(
            format!("{name}: quiescent circle (targets, X = Z) max |u|"),
            q.target_only_max_u,
            1e-12,
            "cm/s after 50 steps",
        ),
        FlowCheck::at_most(
            format!("{name}: pressurised circle spurious |u| / (τ/μ)"),
            q.tension_relative_max_u,
            1e-3,
            format!("{n}²"),
        ),
        FlowCheck::at_most(
            format!("{name}: pressurised circle radial drift / R"),
            q.tension_relative_displacement,
            1e-3,
            format!("{n}²"),
        ),
    ]
}

/// A relaxing elliptic membrane on `n²` cells at `dt` to t = 1 s: it keeps its area (within
/// `area_bound`, relative) and becomes a circle.
pub fn membrane_checks(kind: KernelKind, n: usize, dt: f64, area_bound: f64) -> Vec<FlowCheck> {
    let name = kind.kernel().name();
    let m = relaxing_membrane(kind, n, IbScheme::Midpoint, dt, 1.0);
    vec![
        FlowCheck::at_most(
            format!("{name}: relaxing ellipse, max |ΔA|/A over t ≤ 1 s"),
            m.max_relative_area_change,
            area_bound,
            format!("{n}², A0 = {:.4}, A_end = {:.4}", m.area0, m.area_end),
        ),
        FlowCheck::at_most(
            format!("{name}: relaxing ellipse, aspect ratio at t = 1 s"),
            m.aspect_end,
            1.05,
            format!("from {:.3}", m.aspect0),
        ),
    ]
}

/// Womersley flow in a rigid IB channel of `n_across` cells: the 4th cycle's relative L2
/// error within `bound`, and (by a body force) a wall that stays put within 0.01 cm.
pub fn womersley_checks(
    kind: KernelKind,
    n_across: usize,
    drive: WomersleyDrive,
    bound: f64,
) -> Vec<FlowCheck> {
    let name = kind.kernel().name();
    let w = womersley_ib(kind, n_across, drive, 400, 4);
    let mut out = vec![FlowCheck::at_most(
        format!("{name}: Womersley IB ({drive:?}) 4th cycle rel L2"),
        w.error_per_cycle[3],
        bound,
        format!(
            "{n_across} across 4 cm, α = {:.2}, wall |X − Z| ≤ {:.1e} cm",
            w.alpha, w.max_wall_displacement
        ),
    )];
    if drive == WomersleyDrive::BodyForce {
        out.push(FlowCheck::at_most(
            format!("{name}: Womersley IB ({drive:?}) wall |X − Z| (cm)"),
            w.max_wall_displacement,
            0.01,
            "nearly rigid target springs",
        ));
    }
    out
}

/// Both explicit schemes are second order in time on the relaxing membrane (`n²` cells): the
/// observed order from differences between successive dt lies in [1.8, 2.3].
pub fn time_order_checks(n: usize) -> Vec<FlowCheck> {
    [IbScheme::Midpoint, IbScheme::PaperTwoStep]
        .into_iter()
        .flat_map(|scheme| {
            let o = membrane_time_order(KernelKind::Peskin4, n, scheme, 1e-3, 0.05);
            second_order(
                format!("peskin4: time order ({scheme:?})"),
                &o,
                &format!("at {n}²"),
            )
        })
        .collect()
}

/// The coupled IB Womersley channel is second order in time under either drive: the
/// observed order from differences between N, 2N and 4N steps per cycle (N at least 100 and
/// the walls' explicit limit; one cycle from the exact start, `n_across` cells across 4 cm)
/// lies in [1.8, 2.3]. With the driving regions this holds because they relax exactly
/// together with the step's other terms (`src/fluid/relaxation.rs`); a relaxation force
/// computed from uⁿ alone made it first order.
pub fn womersley_time_order_checks(n_across: usize) -> Vec<FlowCheck> {
    [WomersleyDrive::BodyForce, WomersleyDrive::DrivingRegions]
        .into_iter()
        .flat_map(|drive| {
            let o = womersley_ib_time_order(KernelKind::Peskin4, n_across, drive, 100);
            let name = format!("peskin4: Womersley IB ({drive:?}) time order");
            second_order(name, &o, "relative, in the channel")
        })
        .collect()
}

/// An observed order in [1.8, 2.3], with the differences it came from in the note.
fn second_order(name: String, o: &TimeOrder, what: &str) -> [FlowCheck; 2] {
    let note = format!(
        "differences {:.2e}, {:.2e} ({what}); {:.2} ms/step",
        o.differences[0],
        o.differences[1],
        o.seconds_per_step * 1e3
    );
    [
        FlowCheck::at_least(&name, o.order, 1.8, note.clone()),
        FlowCheck::at_most(name, o.order, 2.3, note),
    ]
}

/// A massive wall oscillates at the two-mass frequency with the fluid's added mass (and
/// measurably below the inviscid-only figure); |Y − X| ≈ M|Ÿ|/K falls by ≈ 4 per 4× K
/// (K dt² = 0.01 fixed, so K grows 4× each time dt halves).
pub fn penalty_checks() -> Vec<FlowCheck> {
    let p = penalty_oscillation(KernelKind::Peskin4, 64, 0.01, 2e-3, 3.0);
    let mut out = vec![
        FlowCheck::at_most(
            "peskin4: massive wall frequency |ω/ω_pred − 1|",
            (p.omega_measured / p.omega_predicted - 1.0).abs(),
            0.03,
            format!(
                "ω = {:.3} vs two-mass + added mass {:.3} (inviscid √(c_s/(M + ρR)) {:.3}) rad/s",
                p.omega_measured, p.omega_predicted, p.omega_inviscid
            ),
        ),
        FlowCheck::at_most(
            "peskin4: massive wall ω / inviscid ω (added mass lowers it)",
            p.omega_measured / p.omega_inviscid,
            1.0,
            "",
        ),
    ];
    let seps: Vec<f64> = [2e-3, 1e-3, 5e-4]
        .iter()
        .map(|&dt| penalty_oscillation(KernelKind::Peskin4, 64, 0.01, dt, 0.5).max_separation)
        .collect();
    for w in seps.windows(2) {
        out.push(FlowCheck::at_least(
            "peskin4: |Y − X| decrease per 4× K (K dt² fixed)",
            w[0] / w[1],
            3.0,
            format!("max |Y − X| = {}", fmt_list(&seps)),
        ));
    }
    out
}

/// The wall-force cases whose explicit limits `check` reports.
pub const STABILITY_CASES: [StabilityCase; 4] = [
    StabilityCase::Target,
    StabilityCase::Bending,
    StabilityCase::Penalty,
    StabilityCase::Damping,
];

/// Each explicit limit that `check` reports, ½× and 2×: at 2× the run stops with an error
/// within 100 steps; at ½× it runs 400 steps with bounded |X − Z| growth (bounded, not
/// decaying: the untethered bending circle drifts freely, growth ≈ 100 × a tiny perturbation).
pub fn stability_checks(kind: KernelKind) -> Vec<FlowCheck> {
    STABILITY_CASES
        .iter()
        .flat_map(|&case| [caught_at_twice(kind, case), bounded_at_half(kind, case)])
        .collect()
}

/// At 2× the reported limit the run stops with an error within 100 steps.
pub fn caught_at_twice(kind: KernelKind, case: StabilityCase) -> FlowCheck {
    let bad = stability_run(kind, case, 2.0, 0.5, 400);
    let caught = bad.error.is_some() && bad.steps_run < 100;
    FlowCheck::at_least(
        format!(
            "{}: {case:?} at 2× limit stops within 100 steps (1 = yes)",
            kind.kernel().name()
        ),
        if caught { 1.0 } else { 0.0 },
        1.0,
        format!(
            "limit {:.2e} s; {} steps; {}",
            bad.limit.dt,
            bad.steps_run,
            bad.error.as_deref().unwrap_or("no error")
        ),
    )
}

/// At ½× the reported limit the run completes 400 steps with |X − Z| growth under 10³.
pub fn bounded_at_half(kind: KernelKind, case: StabilityCase) -> FlowCheck {
    let good = stability_run(kind, case, 0.5, 0.5, 400);
    let completed = good.error.is_none() && good.steps_run == 400;
    FlowCheck::at_most(
        format!(
            "{}: {case:?} at ½ limit, |X − Z| growth (no error)",
            kind.kernel().name()
        ),
        if completed && good.growth.is_finite() {
            good.growth
        } else {
            f64::INFINITY
        },
        1e3,
        format!(
            "{} steps; {}",
            good.steps_run,
            good.error.as_deref().unwrap_or("stable")
        ),
    )
}
