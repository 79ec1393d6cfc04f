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
// Long by design: one verification experiment read top to bottom (set-up, run, measure); splitting it would scatter one case over several functions.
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
                    DesiredVelocity::Womersley(w),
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
