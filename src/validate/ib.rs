//! The immersed-boundary verification set (issue 4): each case builds a fluid solver and an
//! [`IbSystem`] directly, runs it, and measures one thing. Tests (`tests/ib_coupling.rs`) assert
//! the bounds; `ibvessel validate ib` prints the same numbers as a table.

use super::flows::{sample_velocity, FlowCheck};
use crate::analysis::exact::{ExactFlow, Womersley};
use crate::analysis::norms::velocity_error;
use crate::fluid::{ConvectionScheme, FluidParams, FluidSolver, SolverParams, ViscousTreatment};
use crate::forcing::{DesiredVelocity, DrivingRegion};
use crate::grid::{BoundaryConditions, Grid, StaggeredVelocity};
use crate::ib::curve::{Curve, SegmentCoefficients};
use crate::ib::forces::LagrangianForce;
use crate::ib::{DtLimit, IbError, IbScheme, IbSystem, KernelKind, Structure};
use std::f64::consts::{PI, TAU};
use std::time::Instant;

fn solver_params() -> SolverParams {
    SolverParams {
        tolerance: 1e-10,
        max_cycles: 40,
        ..SolverParams::default()
    }
}

/// A periodic box `[0, l]²` of `n²` cells and its fluid.
fn periodic_box(n: usize, l: f64, rho: f64, mu: f64) -> (FluidSolver, BoundaryConditions) {
    let grid = Grid::new([0.0, l], [0.0, l], [n, n], [true, true]);
    let bc = BoundaryConditions::periodic(n, n);
    let params = FluidParams {
        density: rho,
        viscosity: mu,
        convection: Some(ConvectionScheme::Centered),
        viscous: ViscousTreatment::CrankNicolson,
    };
    let fluid = FluidSolver::new(grid, bc.clone(), params, solver_params()).expect("fluid setup");
    (fluid, bc)
}

fn system(
    structures: Vec<Structure>,
    kind: KernelKind,
    scheme: IbScheme,
    f: &FluidSolver,
) -> IbSystem {
    IbSystem::new(structures, kind, scheme, f, &solver_params()).expect("IB setup")
}

/// Largest |u|, |v| over the distinct faces.
fn max_speed(v: &StaggeredVelocity) -> f64 {
    v.max_abs()
}

// ---------------------------------------------------------------------------------------------
// Quiescent circles.

/// What the quiescent-circle runs measure.
#[derive(Clone, Debug)]
pub struct QuiescentResult {
    /// Circle at its reference shape with target springs only: max |u| after the run (cm/s).
    pub target_only_max_u: f64,
    /// Pressurised circle (stretching springs under tension, rest ratio 0.8, T = 1 dyn/cm):
    /// max |u| after the run, relative to the capillary velocity scale `τ/μ`.
    pub tension_relative_max_u: f64,
    /// Its largest radial displacement relative to R.
    pub tension_relative_displacement: f64,
}

/// A circle of radius 0.25 in the periodic unit box (ρ = 1, μ = 0.1), `steps` steps of 1e-3 s.
pub fn quiescent_circle(kind: KernelKind, n: usize, steps: usize) -> QuiescentResult {
    let (rho, mu, r, dt) = (1.0, 0.1, 0.25, 1e-3);
    let h = 1.0 / n as f64;
    let run = |coeffs: SegmentCoefficients| {
        let (mut fluid, bc) = periodic_box(n, 1.0, rho, mu);
        let c = Curve::circle("circle", [0.5, 0.5], r, 0.5 * h).with_uniform(coeffs);
        let mut ib = system(
            vec![Structure::new(c, None)],
            kind,
            IbScheme::Midpoint,
            &fluid,
        );
        for _ in 0..steps {
            ib.step(&mut fluid, dt, &bc, None).expect("quiescent step");
        }
        let x = &ib.structures[0].curve.x;
        let disp = x
            .iter()
            .map(|p| ((p[0] - 0.5).hypot(p[1] - 0.5) - r).abs())
            .fold(0.0, f64::max);
        (max_speed(&fluid.vel), disp)
    };
    let (u_t, _) = run(SegmentCoefficients {
        target: 1e3,
        ..Default::default()
    });
    let t = 1.0;
    let ratio = 0.8;
    let (u_s, d_s) = run(SegmentCoefficients {
        stretching: t,
        rest_ratio: ratio,
        ..Default::default()
    });
    // Link tension at the reference shape τ = T(1/ratio − 1).
    let tau = t * (1.0 / ratio - 1.0);
    QuiescentResult {
        target_only_max_u: u_t,
        tension_relative_max_u: u_s / (tau / mu),
        tension_relative_displacement: d_s / r,
    }
}

// ---------------------------------------------------------------------------------------------
// Relaxing membrane.

/// Outcome of [`relaxing_membrane`].
#[derive(Clone, Debug)]
pub struct MembraneResult {
    pub area0: f64,
    pub area_end: f64,
    /// Largest |A(t) − A(0)|/A(0) seen during the run.
    pub max_relative_area_change: f64,
    /// max/min distance from the centroid, at the start and the end.
    pub aspect0: f64,
    pub aspect_end: f64,
    pub final_positions: Vec<[f64; 2]>,
    pub steps: usize,
    /// Wall-clock seconds per step (shared machine: indicative).
    pub seconds_per_step: f64,
}

fn aspect(x: &[[f64; 2]]) -> f64 {
    let n = x.len() as f64;
    let c = x
        .iter()
        .fold([0.0, 0.0], |a, p| [a[0] + p[0] / n, a[1] + p[1] / n]);
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for p in x {
        let d = (p[0] - c[0]).hypot(p[1] - c[1]);
        lo = lo.min(d);
        hi = hi.max(d);
    }
    hi / lo
}

/// An ellipse (semi-axes 0.3 × 0.2) of stretching springs under tension (T = 1 dyn/cm,
/// rest ratio 0.5) in the periodic unit box (ρ = 1, μ = 0.1, n² cells, ds = h/2), relaxing
/// towards a circle until `t_end`.
pub fn relaxing_membrane(
    kind: KernelKind,
    n: usize,
    scheme: IbScheme,
    dt: f64,
    t_end: f64,
) -> MembraneResult {
    let h = 1.0 / n as f64;
    let (mut fluid, bc) = periodic_box(n, 1.0, 1.0, 0.1);
    let c = Curve::ellipse("membrane", [0.5, 0.5], 0.3, 0.2, 0.5 * h).with_uniform(
        SegmentCoefficients {
            stretching: 1.0,
            rest_ratio: 0.5,
            ..Default::default()
        },
    );
    let area0 = c.enclosed_area(&c.x);
    let aspect0 = aspect(&c.x);
    let mut ib = system(vec![Structure::new(c, None)], kind, scheme, &fluid);
    let steps = (t_end / dt).round() as usize;
    let mut max_change = 0.0f64;
    let t0 = Instant::now();
    for _ in 0..steps {
        ib.step(&mut fluid, dt, &bc, None).expect("membrane step");
        let s = &ib.structures[0];
        let a = s.curve.enclosed_area(&s.curve.x);
        max_change = max_change.max(((a - area0) / area0).abs());
    }
    let seconds_per_step = t0.elapsed().as_secs_f64() / steps.max(1) as f64;
    let s = &ib.structures[0];
    MembraneResult {
        area0,
        area_end: s.curve.enclosed_area(&s.curve.x),
        max_relative_area_change: max_change,
        aspect0,
        aspect_end: aspect(&s.curve.x),
        final_positions: s.curve.x.clone(),
        steps,
        seconds_per_step,
    }
}

/// Observed order in time from three runs at dt, dt/2, dt/4 (max point differences).
#[derive(Clone, Debug)]
pub struct TimeOrder {
    pub differences: [f64; 2],
    pub order: f64,
    pub seconds_per_step: f64,
}

pub fn membrane_time_order(
    kind: KernelKind,
    n: usize,
    scheme: IbScheme,
    dt: f64,
    t_end: f64,
) -> TimeOrder {
    let runs: Vec<MembraneResult> = [1.0, 0.5, 0.25]
        .iter()
        .map(|f| relaxing_membrane(kind, n, scheme, dt * f, t_end))
        .collect();
    let diff = |a: &[[f64; 2]], b: &[[f64; 2]]| {
        a.iter()
            .zip(b)
            .map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]))
            .fold(0.0, f64::max)
    };
    let d1 = diff(&runs[0].final_positions, &runs[1].final_positions);
    let d2 = diff(&runs[1].final_positions, &runs[2].final_positions);
    TimeOrder {
        differences: [d1, d2],
        order: (d1 / d2).log2(),
        seconds_per_step: runs[2].seconds_per_step,
    }
}

// ---------------------------------------------------------------------------------------------
// Womersley in an IB channel.

/// How the Womersley flow is driven (the paper's two approaches).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WomersleyDrive {
    /// A cos ωt over the whole domain.
    BodyForce,
    /// The exact velocity imposed in driving regions at the top and bottom of the channel.
    DrivingRegions,
}

#[derive(Clone, Debug)]
pub struct WomersleyIbResult {
    pub alpha: f64,
    /// Cycle-integrated relative L2 error inside the channel, per cycle.
    pub error_per_cycle: Vec<f64>,
    /// Largest wall displacement |X − Z| seen (cm).
    pub max_wall_displacement: f64,
    pub n_across: usize,
    pub steps_per_cycle: usize,
}

/// The Womersley problem of the paper's validation: a 4 cm wide periodic box with `n_across`
/// cells, walls at x = ±R (R = 0.925) made of stiff target springs, ρ = 1.05, μ = 0.25,
/// ω = 2π, A = 100 dyn/cm³. Started from the exact solution (inside the channel and, for the
/// body force, the outer channel too) so the 4th cycle measures the scheme, not the start-up
/// transient (docs/model.md §7). The error is taken over faces with |x| < R − 2h (outside the
/// kernel's smearing band) and, for the driving regions, away from the regions.
pub fn womersley_ib(
    kind: KernelKind,
    n_across: usize,
    drive: WomersleyDrive,
    steps_per_cycle: usize,
    cycles: usize,
) -> WomersleyIbResult {
    let (r, rho, mu, omega, a) = (0.925, 1.05, 0.25, TAU, 100.0);
    let width = 4.0;
    let h = width / n_across as f64;
    // Body force: the flow is uniform in y, so a short periodic box (8 cells) suffices. Driving
    // regions need length: the channel is 2 cm long with 0.25 cm regions at each end.
    let ny = match drive {
        WomersleyDrive::BodyForce => 8,
        WomersleyDrive::DrivingRegions => n_across / 2,
    };
    let ly = ny as f64 * h;
    let grid = Grid::new([-2.0, 2.0], [0.0, ly], [n_across, ny], [true, true]);
    let bc = BoundaryConditions::periodic(n_across, ny);
    let params = FluidParams {
        density: rho,
        viscosity: mu,
        convection: Some(ConvectionScheme::Centered),
        viscous: ViscousTreatment::CrankNicolson,
    };
    let mut fluid =
        FluidSolver::new(grid.clone(), bc.clone(), params, solver_params()).expect("fluid");
    let inner = Womersley {
        radius: r,
        center: 0.0,
        amplitude: a,
        omega,
        rho,
        mu,
    };
    let outer = |c: f64| Womersley {
        radius: 0.5 * width - r,
        center: c,
        amplitude: a,
        omega,
        rho,
        mu,
    };
    let (outer_e, outer_w) = (outer(2.0), outer(-2.0));
    let v_exact = |x: f64, t: f64| {
        if x.abs() <= r {
            inner.v(x, t)
        } else if drive == WomersleyDrive::BodyForce {
            if x > 0.0 {
                outer_e.v(x, t)
            } else {
                outer_w.v(x, t)
            }
        } else {
            0.0
        }
    };
    struct Field<'a>(&'a (dyn Fn(f64, f64) -> f64 + Sync));
    impl ExactFlow for Field<'_> {
        fn velocity(&self, x: f64, _y: f64, t: f64) -> (f64, f64) {
            (0.0, (self.0)(x, t))
        }
    }
    fluid.set_velocity(&sample_velocity(&grid, &Field(&v_exact), 0.0));

    // Walls: straight periodic lines of points at x = ±R, spacing h/2, uniform weights (the
    // lines wrap through the periodic boundary, so there are no ends). "Nearly rigid": a fixed
    // c_s = 4e4 dyn/cm³ moves the wall by ≈ Δp/c_s ≈ 2.5e-3 cm under the ≈ 100 dyn/cm² the
    // flow puts on it; the step is refined if needed to stay below 0.4 × its explicit limit.
    let period = TAU / omega;
    let c_s = 4e4;
    let m_f = rho * crate::ib::stability::effective_width_cells(kind.kernel().support()) * h;
    let dt_max = 0.4 * crate::ib::stability::oscillator_dt(c_s, m_f);
    let steps_per_cycle = steps_per_cycle.max((period / dt_max).ceil() as usize);
    let dt = period / steps_per_cycle as f64;
    let ds = 0.5 * h;
    let m = (ly / ds).round() as usize;
    let wall = |name: &str, x: f64| {
        let pts: Vec<[f64; 2]> = (0..m).map(|k| [x, (k as f64 + 0.5) * ds]).collect();
        let mut c = Curve::from_points(name, pts, false).with_uniform(SegmentCoefficients {
            target: c_s,
            ..Default::default()
        });
        c.ds = vec![ds; m];
        Structure::new(c, None)
    };
    let mut ib = system(
        vec![wall("left", -r), wall("right", r)],
        kind,
        IbScheme::Midpoint,
        &fluid,
    );
    let region_h = 0.25;
    let regions: Vec<DrivingRegion> = match drive {
        WomersleyDrive::BodyForce => vec![],
        WomersleyDrive::DrivingRegions => {
            let mk = |name: &str, y0: f64, y1: f64| {
                let w = Womersley { ..inner };
                DrivingRegion::new(
                    name,
                    &grid,
                    [[-r, r], [y0, y1]],
                    // ρ/α = dt/20: the region follows u₀ within a small lag.
                    20.0 * rho / dt,
                    DesiredVelocity::Field(Box::new(move |x, _, t| [0.0, w.v(x, t)])),
                )
            };
            vec![mk("bottom", 0.0, region_h), mk("top", ly - region_h, ly)]
        }
    };
    let mut force = StaggeredVelocity::zeros(&grid);
    let margin = kind.kernel().support() as f64 * 0.5 * h;
    let in_band = |x: f64, y: f64| {
        x.abs() < r - margin
            && (drive == WomersleyDrive::BodyForce
                || (y > 2.0 * region_h && y < ly - 2.0 * region_h))
    };
    let exact_inner = Field(&|x, t| inner.v(x, t));
    let sample_every = (steps_per_cycle / 20).max(1);
    let mut error_per_cycle = Vec::new();
    let mut max_disp = 0.0f64;
    let mut step = 0usize;
    for _ in 0..cycles {
        let mut cycle_error = crate::analysis::norms::SampledL2::default();
        for k in 0..steps_per_cycle {
            let t = step as f64 * dt;
            force.u.fill(0.0);
            force.v.fill(0.0);
            if drive == WomersleyDrive::BodyForce {
                force.v.fill(a * (omega * (t + 0.5 * dt)).cos());
            }
            for reg in &regions {
                reg.add_force(&fluid.vel, t, dt, rho, &mut force);
            }
            ib.step(&mut fluid, dt, &bc, Some(&force))
                .expect("Womersley IB step");
            step += 1;
            for s in &ib.structures {
                for (x, z) in s.curve.x.iter().zip(&s.curve.z) {
                    max_disp = max_disp.max((x[0] - z[0]).hypot(x[1] - z[1]));
                }
            }
            if (k + 1) % sample_every == 0 {
                let e = velocity_error(
                    &grid,
                    &fluid.vel.u,
                    &fluid.vel.v,
                    &exact_inner,
                    step as f64 * dt,
                    &in_band,
                );
                cycle_error.add(&e);
            }
        }
        error_per_cycle.push(cycle_error.relative());
    }
    WomersleyIbResult {
        alpha: inner.alpha(),
        error_per_cycle,
        max_wall_displacement: max_disp,
        n_across,
        steps_per_cycle,
    }
}

// ---------------------------------------------------------------------------------------------
// Penalty mass.

#[derive(Clone, Debug)]
pub struct PenaltyResult {
    /// Measured angular frequency of the n = 2 mode (rad/s).
    pub omega_measured: f64,
    /// The n = 2 mode of the two-mass system: the massless points carry the fluid's added mass
    /// `m_a = ρR/2` (inside, potential flow ∝ r² cos 2θ) `+ ρR/2` (outside, ∝ r⁻² cos 2θ)
    /// `+ ρδ` (the two Stokes layers, δ = √(2ν/ω), where the potential flow's tangential slip
    /// is brought to the wall's), held by `c_s` and tied to `M` by `K` in series; see
    /// [`two_mass_omega`]. For K → ∞ and δ → 0 it is `√(c_s/(M + ρR))`.
    pub omega_predicted: f64,
    /// `√(c_s/(M + ρR))` (inviscid, rigid penalty springs), for reference.
    pub omega_inviscid: f64,
    /// Largest |Y − X| over the run (cm).
    pub max_separation: f64,
    pub k: f64,
    pub dt: f64,
}

/// A circle (R = 0.25) of massive points (M = 1 g/cm²) tethered by target springs
/// (c_s = 100 dyn/cm³) in the periodic unit box (n², ρ = 1, μ = 0.01), started with an
/// n = 2 radial perturbation of 0.1 h; penalty K = `k_dt2`/dt². Runs `periods` predicted
/// periods and measures the frequency from the zero crossings of the mode amplitude.
pub fn penalty_oscillation(
    kind: KernelKind,
    n: usize,
    k_dt2: f64,
    dt: f64,
    periods: f64,
) -> PenaltyResult {
    let (rho, mu, r, m, c_s) = (1.0, 0.01, 0.25, 1.0, 100.0);
    let h = 1.0 / n as f64;
    let (mut fluid, bc) = periodic_box(n, 1.0, rho, mu);
    let mut c = Curve::circle("wall", [0.5, 0.5], r, 0.5 * h).with_uniform(SegmentCoefficients {
        target: c_s,
        mass: m,
        ..Default::default()
    });
    let eps = 0.1 * h;
    let np = c.len();
    let theta: Vec<f64> = (0..np).map(|k| TAU * k as f64 / np as f64).collect();
    for (x, th) in c.x.iter_mut().zip(&theta) {
        let d = eps * (2.0 * th).cos();
        *x = [x[0] + d * th.cos(), x[1] + d * th.sin()];
    }
    let k = k_dt2 / (dt * dt);
    let mut ib = system(
        vec![Structure::new(c, Some(k))],
        kind,
        IbScheme::Midpoint,
        &fluid,
    );
    let omega_inviscid = (c_s / (m + rho * r)).sqrt();
    let k_pen = k;
    // δ depends on ω: two fixed-point passes converge to far below the tolerance.
    let mut omega_predicted = omega_inviscid;
    for _ in 0..3 {
        let delta = (2.0 * mu / rho / omega_predicted).sqrt();
        omega_predicted = two_mass_omega(c_s, k_pen, m, rho * (r + delta));
    }
    let steps = (periods * TAU / omega_predicted / dt).round() as usize;
    let mode = |x: &[[f64; 2]]| {
        x.iter()
            .zip(&theta)
            .map(|(p, th)| ((p[0] - 0.5).hypot(p[1] - 0.5) - r) * (2.0 * th).cos())
            .sum::<f64>()
            * 2.0
            / np as f64
    };
    let mut prev = mode(&ib.structures[0].curve.x);
    let mut crossings = Vec::new();
    let mut max_sep = 0.0f64;
    for s in 0..steps {
        let st = ib.step(&mut fluid, dt, &bc, None).expect("penalty step");
        max_sep = max_sep.max(st.max_penalty_separation);
        let cur = mode(&ib.structures[0].curve.x);
        if prev.signum() != cur.signum() && cur != 0.0 {
            crossings.push((s as f64 + prev / (prev - cur)) * dt);
        }
        prev = cur;
    }
    // Successive zero crossings are half a period apart.
    let omega_measured = if crossings.len() >= 3 {
        let half = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        PI / half
    } else {
        f64::NAN
    };
    PenaltyResult {
        omega_measured,
        omega_predicted,
        omega_inviscid,
        max_separation: max_sep,
        k,
        dt,
    }
}

/// Lower eigenfrequency of `m_a ẍ = −c_s x + K (y − x)`, `M ÿ = −K (y − x)`:
/// `m_a M ω⁴ − ((c_s + K) M + K m_a) ω² + c_s K = 0`.
pub fn two_mass_omega(c_s: f64, k: f64, m: f64, m_a: f64) -> f64 {
    let (a, b, c) = (m_a * m, (c_s + k) * m + k * m_a, c_s * k);
    // The smaller root in the cancellation-free form 2c/(b + √(b² − 4ac)).
    (2.0 * c / (b + (b * b - 4.0 * a * c).sqrt())).sqrt()
}

// ---------------------------------------------------------------------------------------------
// Stability against the reported limits.

/// Which force a stability run stresses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StabilityCase {
    Target,
    Bending,
    Penalty,
}

#[derive(Clone, Debug)]
pub struct StabilityOutcome {
    /// The reported limit of the stressed force.
    pub limit: DtLimit,
    pub dt: f64,
    pub steps_run: usize,
    /// The error that stopped the run, if any.
    pub error: Option<String>,
    /// Largest |X − Z| at the end relative to the initial perturbation.
    pub growth: f64,
}

/// A circle (R = 0.25, ds = h/2) in the periodic unit box (ρ = 1, μ = 0.01, n = 32) with a
/// perturbation of 0.05 h on every point (a mix of all wavenumbers), stepped at
/// `factor` × the reported limit of the stressed force for up to `max_steps` steps.
pub fn stability_run(
    kind: KernelKind,
    case: StabilityCase,
    factor: f64,
    ds_over_h: f64,
    max_steps: usize,
) -> StabilityOutcome {
    let n = 32;
    let h = 1.0 / n as f64;
    let (mut fluid, bc) = periodic_box(n, 1.0, 1.0, 0.01);
    let coeffs = match case {
        StabilityCase::Target => SegmentCoefficients {
            target: 1e5,
            ..Default::default()
        },
        StabilityCase::Bending => SegmentCoefficients {
            bending: 1e-2,
            ..Default::default()
        },
        StabilityCase::Penalty => SegmentCoefficients {
            target: 10.0,
            mass: 1.0,
            ..Default::default()
        },
    };
    let mut c = Curve::circle("circle", [0.5, 0.5], 0.25, ds_over_h * h).with_uniform(coeffs);
    let eps = 0.05 * h;
    for (k, x) in c.x.iter_mut().enumerate() {
        // Deterministic pseudo-random perturbation: every mode present.
        let a = ((k as f64 * 12.9898).sin() * 43758.5453).fract() - 0.5;
        let b = ((k as f64 * 78.233).sin() * 12345.678).fract() - 0.5;
        *x = [x[0] + 2.0 * eps * a, x[1] + 2.0 * eps * b];
    }
    let ctx = crate::ib::StabilityContext {
        density: 1.0,
        h,
        kernel_support: kind.kernel().support(),
        ds_min: c.ds_min(),
    };
    let (structure, limit) = match case {
        StabilityCase::Penalty => {
            // K from the limit of a reference K so the test scales the step, not K.
            let k = 1e5;
            let s = Structure::new(c, Some(k));
            let l = s
                .penalty
                .as_ref()
                .and_then(|p| p.dt_limit(&ctx))
                .expect("penalty");
            (s, l)
        }
        _ => {
            let s = Structure::new(c, None);
            let l = s.forces[0].dt_limit(&ctx).expect("limit");
            (s, l)
        }
    };
    let dt = factor * limit.dt;
    let mut ib = system(vec![structure], kind, IbScheme::Midpoint, &fluid);
    let mut steps_run = 0;
    let mut error = None;
    for _ in 0..max_steps {
        match ib.step(&mut fluid, dt, &bc, None) {
            Ok(_) => steps_run += 1,
            Err(e) => {
                error = Some(e.to_string());
                break;
            }
        }
    }
    let s = &ib.structures[0];
    let dev = s
        .curve
        .x
        .iter()
        .zip(&s.curve.z)
        .map(|(x, z)| (x[0] - z[0]).hypot(x[1] - z[1]))
        .fold(0.0, |a: f64, d| if d.is_nan() || d > a { d } else { a });
    StabilityOutcome {
        limit,
        dt,
        steps_run,
        error,
        growth: dev / eps,
    }
}

/// Maps an [`IbError`] to a short tag for tables.
pub fn error_kind(e: &IbError) -> &'static str {
    match e {
        IbError::NonFinite { .. } => "non-finite",
        IbError::LeftDomain { .. } => "left domain",
        IbError::Fluid { .. } => "fluid",
        IbError::Stiff(_) => "stiff solve",
    }
}

// ---------------------------------------------------------------------------------------------
// The table.

/// Runs the IB verification set (smaller grids and fewer kernels with `quick`).
pub fn run_all(quick: bool) -> Vec<FlowCheck> {
    let mut out = Vec::new();
    let check = |name: String, value: f64, bound: f64, at_least: bool, note: String| FlowCheck {
        name,
        value,
        bound,
        at_least,
        note,
    };
    let kernels: &[KernelKind] = if quick {
        &[KernelKind::Peskin4, KernelKind::Bao6]
    } else {
        &KernelKind::ALL
    };
    for &kind in kernels {
        let name = kind.kernel().name();
        let q = quiescent_circle(kind, 32, 50);
        out.push(check(
            format!("{name}: quiescent circle (targets, X = Z) max |u|"),
            q.target_only_max_u,
            1e-12,
            false,
            "cm/s after 50 steps".into(),
        ));
        out.push(check(
            format!("{name}: pressurised circle spurious |u| / (τ/μ)"),
            q.tension_relative_max_u,
            1e-3,
            false,
            format!("radial drift {:.1e} R", q.tension_relative_displacement),
        ));
        let m = relaxing_membrane(kind, 64, IbScheme::Midpoint, 5e-4, 1.0);
        out.push(check(
            format!("{name}: relaxing ellipse, max |ΔA|/A over t ≤ 1 s"),
            m.max_relative_area_change,
            3e-2,
            false,
            format!("64², A0 = {:.4}, A_end = {:.4}", m.area0, m.area_end),
        ));
        out.push(check(
            format!("{name}: relaxing ellipse, aspect ratio at t = 1 s"),
            m.aspect_end,
            1.05,
            false,
            format!("from {:.3}", m.aspect0),
        ));
        let n_w = if quick { 64 } else { 256 };
        for drive in [WomersleyDrive::BodyForce, WomersleyDrive::DrivingRegions] {
            let w = womersley_ib(kind, n_w, drive, 400, 4);
            out.push(check(
                format!("{name}: Womersley IB ({drive:?}) 4th cycle rel L2"),
                w.error_per_cycle[3],
                if quick { 0.1 } else { 0.03 },
                false,
                format!(
                    "{n_w} across 4 cm, α = {:.2}, wall |X − Z| ≤ {:.1e} cm",
                    w.alpha, w.max_wall_displacement
                ),
            ));
        }
    }
    for scheme in [IbScheme::Midpoint, IbScheme::PaperTwoStep] {
        let o = membrane_time_order(KernelKind::Peskin4, 64, scheme, 1e-3, 0.05);
        out.push(check(
            format!("peskin4: time order ({scheme:?})"),
            o.order,
            1.8,
            true,
            format!(
                "differences {:.2e}, {:.2e}; {:.2} ms/step at 64²",
                o.differences[0],
                o.differences[1],
                o.seconds_per_step * 1e3
            ),
        ));
    }
    let p = penalty_oscillation(KernelKind::Peskin4, 64, 0.01, 2e-3, 3.0);
    out.push(check(
        "peskin4: massive wall frequency |ω/ω_pred − 1|".into(),
        (p.omega_measured / p.omega_predicted - 1.0).abs(),
        0.03,
        false,
        format!(
            "ω = {:.3} vs two-mass + added mass {:.3} (inviscid √(c_s/(M + ρR)) {:.3}) rad/s",
            p.omega_measured, p.omega_predicted, p.omega_inviscid
        ),
    ));
    let seps: Vec<f64> = [1.0, 0.5, 0.25]
        .iter()
        .map(|f| penalty_oscillation(KernelKind::Peskin4, 64, 0.01, 2e-3 * f, 0.5).max_separation)
        .collect();
    out.push(check(
        "peskin4: |Y − X| decrease per 4× K (K dt² fixed)".into(),
        (seps[0] / seps[2]).sqrt(),
        3.0,
        true,
        format!("max |Y − X| = {}", fmt_list(&seps)),
    ));
    for case in [
        StabilityCase::Target,
        StabilityCase::Bending,
        StabilityCase::Penalty,
    ] {
        let bad = stability_run(KernelKind::Peskin4, case, 2.0, 0.5, 400);
        let good = stability_run(KernelKind::Peskin4, case, 0.5, 0.5, 400);
        out.push(check(
            format!("peskin4: {case:?} at 2× limit stops with an error (1 = yes)"),
            if bad.error.is_some() { 1.0 } else { 0.0 },
            1.0,
            true,
            format!(
                "limit {:.2e} s; {} steps; {}",
                bad.limit.dt,
                bad.steps_run,
                bad.error.as_deref().unwrap_or("no error")
            ),
        ));
        out.push(check(
            format!("peskin4: {case:?} at ½ limit, |X − Z| growth (no error)"),
            if good.error.is_some() {
                f64::INFINITY
            } else {
                good.growth
            },
            // Bounded, not decaying: the untethered bending circle drifts (growth ≈ 100).
            1e3,
            false,
            format!(
                "{} steps; {}",
                good.steps_run,
                good.error.as_deref().unwrap_or("stable")
            ),
        ));
    }
    out
}

fn fmt_list(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.2e}"))
        .collect::<Vec<_>>()
        .join(", ")
}
