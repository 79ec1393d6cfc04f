//! Womersley flow in a rigid IB channel, by a body force or by driving regions.

use super::*;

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
    let mut case = IbChannel::new(kind, n_across, drive, steps_per_cycle);
    let (error_per_cycle, max_wall_displacement) = case.run(cycles);
    WomersleyIbResult {
        alpha: case.inner.alpha(),
        error_per_cycle,
        max_wall_displacement,
        n_across,
        steps_per_cycle: case.steps_per_cycle,
    }
}

/// Temporal order of the coupled IB Womersley channel: one cycle from the exact start at
/// `steps` (or the walls' explicit limit, if larger), 2×, 4× the steps per cycle on one grid,
/// the velocity at the cycle's end compared between successive Δt (max over the channel's
/// band, relative to the largest |v| there). The
/// regions' α is fixed at its value for the coarsest Δt (λΔt = 20 there), so the three runs
/// solve one problem (the default α = 20ρ/Δt changes with Δt).
pub fn womersley_ib_time_order(
    kind: KernelKind,
    n_across: usize,
    drive: WomersleyDrive,
    steps: usize,
) -> TimeOrder {
    let mut finals = Vec::new();
    let mut alpha = None;
    let mut seconds_per_step = 0.0;
    // The walls' springs may need more steps than asked for: start the sequence there.
    let probe = IbChannel::new(kind, n_across, drive, steps);
    let base = probe.steps_per_cycle;
    for k in 0..3 {
        let mut case = IbChannel::new(kind, n_across, drive, base << k);
        let a = *alpha.get_or_insert(case.regions.first().map_or(0.0, |r| r.alpha));
        for reg in &mut case.regions {
            reg.alpha = a;
        }
        let start = std::time::Instant::now();
        case.run(1);
        seconds_per_step = start.elapsed().as_secs_f64() / case.steps_per_cycle as f64;
        finals.push(case.fluid.vel.clone());
    }
    // Compared where the validation measures the error (v in the channel's band). The fluid
    // outside the walls is driven only through them and is not part of the problem.
    let (grid, in_band) = (&probe.grid, probe.in_band());
    let faces: Vec<[usize; 2]> = (0..grid.ny)
        .flat_map(|j| (0..grid.nx).map(move |i| (i, j)))
        .filter(|&(i, j)| {
            let (x, y) = grid.v_face(i, j);
            in_band(x, y)
        })
        .map(|(i, j)| [j + 1, i + 1])
        .collect();
    let band_max = |a: &StaggeredVelocity| faces.iter().fold(0.0f64, |m, &f| m.max(a.v[f].abs()));
    let scale = band_max(&finals[2]);
    let diff = |a: &StaggeredVelocity, b: &StaggeredVelocity| {
        faces
            .iter()
            .fold(0.0f64, |m, &f| m.max((a.v[f] - b.v[f]).abs()))
            / scale
    };
    let differences = [diff(&finals[0], &finals[1]), diff(&finals[1], &finals[2])];
    TimeOrder {
        differences,
        order: (differences[0] / differences[1]).log2(),
        seconds_per_step,
    }
}

/// Half the channel's width (cm), its viscosity (g/cm/s) and the box's width (cm).
const RADIUS: f64 = 0.925;
const VISCOSITY: f64 = 0.25;
const BOX_WIDTH: f64 = 4.0;
/// Height (cm) of each driving region at the channel's ends.
const REGION_HEIGHT: f64 = 0.25;

/// The set-up of [`womersley_ib`]: the fluid, the two walls, the regions and the step.
struct IbChannel {
    kind: KernelKind,
    drive: WomersleyDrive,
    grid: Grid,
    /// The box's (periodic) height (cm).
    ly: f64,
    bc: BoundaryConditions,
    fluid: FluidSolver,
    ib: IbSystem,
    regions: Vec<DrivingRegion>,
    /// The exact flow inside the channel.
    inner: Womersley,
    dt: f64,
    steps_per_cycle: usize,
}

struct Field<'a>(&'a (dyn Fn(f64, f64) -> f64 + Sync));
impl ExactFlow for Field<'_> {
    fn velocity(&self, x: f64, _y: f64, t: f64) -> (f64, f64) {
        (0.0, (self.0)(x, t))
    }
}

impl IbChannel {
    fn new(
        kind: KernelKind,
        n_across: usize,
        drive: WomersleyDrive,
        steps_per_cycle: usize,
    ) -> Self {
        let h = BOX_WIDTH / n_across as f64;
        // Body force: the flow is uniform in y, so a short periodic box (8 cells) suffices.
        // Driving regions need length: the channel is 2 cm long with 0.25 cm regions at
        // each end.
        let ny = match drive {
            WomersleyDrive::BodyForce => 8,
            WomersleyDrive::DrivingRegions => n_across / 2,
        };
        let half = 0.5 * BOX_WIDTH;
        let ly = ny as f64 * h;
        let grid = Grid::new([-half, half], [0.0, ly], [n_across, ny], [true, true]);
        let bc = BoundaryConditions::periodic(n_across, ny);
        let inner = paper_womersley(RADIUS, 0.0, VISCOSITY);
        let params = fluid_params(inner.rho, inner.mu, Some(ConvectionScheme::Centered));
        let mut fluid =
            FluidSolver::new(grid.clone(), bc.clone(), params, solver_params()).expect("fluid");
        fluid.set_velocity(&initial_velocity(&grid, &inner, drive));
        let (c_s, steps_per_cycle) = wall_stiffness_and_steps(kind, &inner, h, steps_per_cycle);
        let dt = TAU / inner.omega / steps_per_cycle as f64;
        let walls = [("left", -RADIUS), ("right", RADIUS)]
            .map(|(name, x)| straight_wall(name, x, ly, 0.5 * h, c_s));
        let ib = system(walls.into(), kind, IbScheme::Midpoint, &fluid);
        let regions = match drive {
            WomersleyDrive::BodyForce => vec![],
            WomersleyDrive::DrivingRegions => driving_regions(&grid, ly, &inner, dt),
        };
        Self {
            kind,
            drive,
            grid,
            ly,
            bc,
            fluid,
            ib,
            regions,
            inner,
            dt,
            steps_per_cycle,
        }
    }

    /// Runs `cycles` cycles: the relative L2 error of each (20 samples a cycle) and the
    /// largest wall displacement |X − Z| seen.
    fn run(&mut self, cycles: usize) -> (Vec<f64>, f64) {
        let (dt, inner) = (self.dt, self.inner);
        let mut force = StaggeredVelocity::zeros(&self.grid);
        let in_band = self.in_band();
        let inner_velocity = |x, t| inner.v(x, t);
        let exact_inner = Field(&inner_velocity);
        let sample_every = (self.steps_per_cycle / 20).max(1);
        let mut error_per_cycle = Vec::new();
        let mut max_disp = 0.0f64;
        let mut step = 0usize;
        for _ in 0..cycles {
            let mut cycle_error = crate::analysis::norms::SampledL2::default();
            for k in 0..self.steps_per_cycle {
                self.advance(step as f64 * dt, &mut force);
                step += 1;
                max_disp = max_disp.max(self.max_wall_displacement());
                if (k + 1) % sample_every == 0 {
                    let v = &self.fluid.vel;
                    let t = step as f64 * dt;
                    let e = velocity_error(&self.grid, &v.u, &v.v, &exact_inner, t, &in_band);
                    cycle_error.add(&e);
                }
            }
            error_per_cycle.push(cycle_error.relative());
        }
        (error_per_cycle, max_disp)
    }

    /// One step from `t`: the drive's force at t + dt/2 (body force or regions), then the
    /// coupled step.
    fn advance(&mut self, t: f64, force: &mut StaggeredVelocity) {
        let (dt, rho) = (self.dt, self.inner.rho);
        force.u.fill(0.0);
        force.v.fill(0.0);
        if self.drive == WomersleyDrive::BodyForce {
            let w = &self.inner;
            force.v.fill(w.amplitude * (w.omega * (t + 0.5 * dt)).cos());
        }
        self.fluid.relaxation.clear();
        for reg in &self.regions {
            reg.add_relaxation(t, dt, rho, &mut self.fluid.relaxation);
        }
        self.ib
            .step(&mut self.fluid, dt, &self.bc, Some(force))
            .expect("Womersley IB step");
    }

    /// Where the error is measured: inside the channel outside the kernel's band at the walls
    /// and, with driving regions, away from them.
    fn in_band(&self) -> impl Fn(f64, f64) -> bool {
        let margin = self.kind.kernel().support() as f64 * 0.5 * self.grid.h();
        let (ly, drive) = (self.ly, self.drive);
        move |x: f64, y: f64| {
            x.abs() < RADIUS - margin
                && (drive == WomersleyDrive::BodyForce
                    || (y > 2.0 * REGION_HEIGHT && y < ly - 2.0 * REGION_HEIGHT))
        }
    }

    fn max_wall_displacement(&self) -> f64 {
        self.ib
            .structures
            .iter()
            .map(|s| max_deviation(&s.curve))
            .fold(0.0, f64::max)
    }
}

/// The exact velocity at t = 0: the channel's Womersley flow inside; outside, the two outer
/// channels' (between the wall and the periodic side) under a body force, rest under regions.
fn initial_velocity(grid: &Grid, inner: &Womersley, drive: WomersleyDrive) -> StaggeredVelocity {
    let outer = |c: f64| Womersley {
        radius: 0.5 * BOX_WIDTH - RADIUS,
        center: c,
        ..*inner
    };
    let (outer_e, outer_w) = (outer(0.5 * BOX_WIDTH), outer(-0.5 * BOX_WIDTH));
    let v_exact = |x: f64, t: f64| {
        if x.abs() <= RADIUS {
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
    sample_velocity(grid, &Field(&v_exact), 0.0)
}

/// "Nearly rigid" walls: a fixed c_s = 4e4 dyn/cm³ moves the wall by ≈ Δp/c_s ≈ 2.5e-3 cm
/// under the ≈ 100 dyn/cm² the flow puts on it; the steps per cycle are raised if needed to
/// keep dt below 0.4 × the springs' explicit limit.
fn wall_stiffness_and_steps(
    kind: KernelKind,
    flow: &Womersley,
    h: f64,
    steps_per_cycle: usize,
) -> (f64, usize) {
    let c_s = 4e4;
    let period = TAU / flow.omega;
    let m_f = flow.rho * crate::ib::stability::effective_width_cells(kind.kernel().support()) * h;
    let dt_max = 0.4 * crate::ib::stability::oscillator_dt(c_s, m_f);
    (c_s, steps_per_cycle.max((period / dt_max).ceil() as usize))
}

/// A straight line of points at `x` along the whole periodic height `ly`, spacing `ds` and
/// uniform weights (it wraps through the periodic boundary, so it has no ends).
fn straight_wall(name: &str, x: f64, ly: f64, ds: f64, c_s: f64) -> Structure {
    let m = (ly / ds).round() as usize;
    let pts: Vec<[f64; 2]> = (0..m).map(|k| [x, (k as f64 + 0.5) * ds]).collect();
    let mut c = Curve::from_points(name, pts, false).with_uniform(SegmentCoefficients {
        target: c_s,
        ..Default::default()
    });
    c.ds = vec![ds; m];
    Structure::new(c, None)
}

/// The exact channel velocity imposed in a region at each end of the channel.
fn driving_regions(grid: &Grid, ly: f64, flow: &Womersley, dt: f64) -> Vec<DrivingRegion> {
    let mk = |name: &str, y0: f64, y1: f64| {
        DrivingRegion::new(
            name,
            grid,
            [[-RADIUS, RADIUS], [y0, y1]],
            // ρ/α = dt/20: the region follows u₀ within a small lag.
            20.0 * flow.rho / dt,
            DesiredVelocity::Womersley(*flow),
        )
    };
    vec![
        mk("bottom", 0.0, REGION_HEIGHT),
        mk("top", ly - REGION_HEIGHT, ly),
    ]
}

// ---------------------------------------------------------------------------------------------
// Penalty mass.
