//! Problem 1: Womersley flow in a rigid IB channel against the exact solution (paper Eq. 23).
//!
//! The set-up of the IB verification set's body-force case (`validate::ib::womersley_ib`: a
//! 4 cm wide periodic box, walls of stiff target springs, ρ = 1.05, μ = 0.25, ω = 2π,
//! A = 100 dyn/cm³, started from the exact solution), with every study knob open: kernel, IB
//! scheme, convection, viscous treatment, tolerance, wall spacing and dt. One change: the
//! walls sit at x = ±1 cm instead of ±0.925 cm, on a line of faces for every grid of the
//! ladder. The IB error depends on where the wall falls between faces; at 0.925 cm that
//! offset changes from rung to rung (R/h = 7.4, 14.8, 29.6 at 32, 64, 128 across) and the
//! observed order wanders (0.14 from 32 to 64, 0.78 from 64 to 128), at 1 cm it is the
//! same on every rung and the order is the scheme's.

use std::f64::consts::TAU;
use std::time::Instant;

use super::knobs::Knobs;
use super::outcome::{Errors, Outcome, Status};
use crate::analysis::exact::{sample_velocity, ExactFlow, Womersley};
use crate::analysis::norms::{velocity_error, SampledL2};
use crate::fluid::{FluidParams, FluidSolver, SolverParams, ViscousTreatment};
use crate::grid::{BoundaryConditions, Grid, StaggeredVelocity};
use crate::ib::curve::{Curve, SegmentCoefficients};
use crate::ib::{IbSystem, Structure};

const RADIUS: f64 = 1.0;
const RHO: f64 = 1.05;
const MU: f64 = 0.25;
const AMPLITUDE: f64 = 100.0;
const WIDTH: f64 = 4.0;
/// Target-spring stiffness of the nearly rigid wall (dyn/cm³), as in the verification set.
const STIFFNESS: f64 = 4e4;
/// Cells along the channel: the flow is uniform in y.
const NY: usize = 8;
/// The error is taken over |x| < RADIUS − BAND_MARGIN, the same faces on every grid and for
/// every kernel: outside the widest kernel's smearing band (Bao6, 3 h) on the coarsest grid
/// (h = 1/8 cm). A band that shrinks with h would add faces nearer the wall on each finer
/// rung and understate the order.
const BAND_MARGIN: f64 = 0.375;
/// Error samples per cycle.
const SAMPLES: usize = 20;

/// The exact flow: Womersley in the channel and in the two outer channels that the periodic
/// box closes through the wrap (the body force drives them too).
struct Channels {
    inner: Womersley,
    east: Womersley,
    west: Womersley,
    /// Only the inner channel (the error's reference).
    inner_only: bool,
}

impl ExactFlow for Channels {
    fn velocity(&self, x: f64, _y: f64, t: f64) -> (f64, f64) {
        let v = if x.abs() <= RADIUS {
            self.inner.v(x, t)
        } else if self.inner_only {
            0.0
        } else if x > 0.0 {
            self.east.v(x, t)
        } else {
            self.west.v(x, t)
        };
        (0.0, v)
    }
}

fn channels() -> Channels {
    let w = |radius: f64, center: f64| Womersley {
        radius,
        center,
        amplitude: AMPLITUDE,
        omega: TAU,
        rho: RHO,
        mu: MU,
    };
    let outer = 0.5 * WIDTH - RADIUS;
    Channels {
        inner: w(RADIUS, 0.0),
        east: w(outer, 0.5 * WIDTH),
        west: w(outer, -0.5 * WIDTH),
        inner_only: false,
    }
}

/// A straight periodic wall line at `x` with spacing close to `ds`, wrapping through y.
fn wall(name: &str, x: f64, ly: f64, ds: f64) -> Structure {
    let m = ((ly / ds).round() as usize).max(1);
    let ds = ly / m as f64;
    let pts: Vec<[f64; 2]> = (0..m).map(|k| [x, (k as f64 + 0.5) * ds]).collect();
    let mut c = Curve::from_points(name, pts, false).with_uniform(SegmentCoefficients {
        target: STIFFNESS,
        ..Default::default()
    });
    c.ds = vec![ds; m];
    Structure::new(c, None)
}

/// The study's time-step yardstick, which its `dt_factor`s multiply: the IB forces' limit,
/// the Courant-number-1 time h/U (U the inviscid core amplitude A/(ρω), an upper bound of
/// the speed) and, when explicit, the viscous limit. Not `check`'s convective limit
/// (`model::convective_limit`, ½·h/U): the ladder's Δt were chosen and documented on this
/// yardstick, and the channel's flow is parallel to its walls, so the convective term it
/// integrates vanishes up to the walls' smearing and does not bind.
fn dt_limit(ib: &IbSystem, k: &Knobs) -> f64 {
    let h = k.h();
    let mut limit = ib.binding_dt_limit(RHO, h).map_or(f64::INFINITY, |l| l.dt);
    if k.convection.is_some() {
        limit = limit.min(h / (AMPLITUDE / (RHO * TAU)));
    }
    if k.viscous == ViscousTreatment::Explicit {
        limit = limit.min(h * h * RHO / (4.0 * MU));
    }
    limit
}

/// Runs `cycles` periods and measures the last one.
pub fn run(k: &Knobs, cycles: f64) -> Outcome {
    let started = Instant::now();
    let h = k.h();
    let ly = NY as f64 * h;
    let grid = Grid::new(
        [-0.5 * WIDTH, 0.5 * WIDTH],
        [0.0, ly],
        [k.n_across, NY],
        [true; 2],
    );
    let bc = BoundaryConditions::periodic(k.n_across, NY);
    let params = FluidParams {
        density: RHO,
        viscosity: MU,
        convection: k.convection,
        viscous: k.viscous,
    };
    let solver = SolverParams {
        tolerance: k.tolerance,
        ..SolverParams::default()
    };
    let setup = FluidSolver::new(grid.clone(), bc.clone(), params, solver.clone())
        .map_err(|e| e.to_string())
        .and_then(|mut fluid| {
            let exact = channels();
            fluid.set_velocity(&sample_velocity(&grid, &exact, 0.0));
            let ds = k.ds_over_h * h;
            let walls = vec![wall("left", -RADIUS, ly, ds), wall("right", RADIUS, ly, ds)];
            IbSystem::new(walls, k.kernel, k.scheme, &fluid, &solver)
                .map(|ib| (fluid, ib))
                .map_err(|e| e.to_string())
        });
    let (mut fluid, mut ib) = match setup {
        Ok(s) => s,
        Err(e) => return Outcome::failed(Status::Failed, e),
    };
    let steps_per_cycle = (1.0 / (k.dt_factor * dt_limit(&ib, k)))
        .ceil()
        .max(SAMPLES as f64);
    let steps_per_cycle = steps_per_cycle as usize;
    let dt = 1.0 / steps_per_cycle as f64;
    let total = (cycles.round().max(1.0) as usize) * steps_per_cycle;
    let wall_points = ib.structures.iter().map(|s| s.curve.len()).sum();
    let mut measure = LastCycle::new(steps_per_cycle, total);
    let mut force = StaggeredVelocity::zeros(&grid);
    for step in 0..total {
        let t = step as f64 * dt;
        force.v.fill(AMPLITUDE * (TAU * (t + 0.5 * dt)).cos());
        match ib.step(&mut fluid, dt, &bc, Some(&force)) {
            Ok(stats) => measure.after_step(step + 1, dt, &grid, &fluid, stats.max_point_speed),
            Err(e) => {
                let mut o = Outcome::failed(Status::Unstable, e.to_string());
                o.dt = dt;
                o.steps = step;
                o.wall_seconds = started.elapsed().as_secs_f64();
                return o;
            }
        }
    }
    let finite = fluid.vel.v.iter().all(|v| v.is_finite());
    Outcome {
        status: if finite { Status::Ok } else { Status::Unstable },
        message: if finite {
            String::new()
        } else {
            "non-finite velocity".into()
        },
        dt,
        steps: total,
        cells: k.n_across * NY,
        wall_points,
        wall_seconds: started.elapsed().as_secs_f64(),
        errors: measure.errors(),
        signal: fluid.vel.v.iter().copied().collect(),
    }
}

/// The last cycle's error samples, peak exact speed and wall slip.
struct LastCycle {
    exact: Channels,
    first_step: usize,
    every: usize,
    l2: SampledL2,
    linf: f64,
    peak: f64,
    slip: f64,
}

impl LastCycle {
    fn new(steps_per_cycle: usize, total: usize) -> Self {
        let mut exact = channels();
        exact.inner_only = true;
        LastCycle {
            exact,
            first_step: total - steps_per_cycle,
            every: steps_per_cycle / SAMPLES,
            l2: SampledL2::default(),
            linf: 0.0,
            peak: 0.0,
            slip: 0.0,
        }
    }

    fn after_step(&mut self, step: usize, dt: f64, grid: &Grid, f: &FluidSolver, speed: f64) {
        if step <= self.first_step {
            return;
        }
        self.slip = self.slip.max(speed);
        if !(step - self.first_step).is_multiple_of(self.every) {
            return;
        }
        let t = step as f64 * dt;
        let r = RADIUS - BAND_MARGIN;
        let band = |x: f64, _y: f64| x.abs() < r;
        let e = velocity_error(grid, &f.vel.u, &f.vel.v, &self.exact, t, &band);
        self.l2.add(&e);
        self.linf = self.linf.max(e.linf);
        for i in 0..grid.nx {
            let x = grid.v_face(i, 0).0;
            if band(x, 0.0) {
                self.peak = self.peak.max(self.exact.inner.v(x, t).abs());
            }
        }
    }

    fn errors(&self) -> Errors {
        let peak = self.peak.max(1e-300);
        Errors {
            l2: self.l2.relative(),
            linf: self.linf / peak,
            wall_slip: self.slip / peak,
            ..Errors::default()
        }
    }
}
