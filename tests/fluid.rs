//! Verification of the MAC Navier–Stokes solver against exact solutions (issue 3).
//! Every test asserts an observed order or an error bound and can fail.

use ibvessel::analysis::norms::observed_order;
use ibvessel::fluid::{
    max_divergence, ConvectionScheme, FluidError, FluidParams, FluidSolver, PressureSolver,
    SolverParams, ViscousTreatment,
};
use ibvessel::grid::{BoundaryConditions, FaceBc, Grid, SideBc, StaggeredVelocity};
use ibvessel::validate::check::assert_all_pass;
use ibvessel::validate::flows::{
    poiseuille_checks, taylor_green, taylor_green_space_order, taylor_green_time_order,
    womersley_fourth_cycle, womersley_from_rest, womersley_space_order,
};

#[test]
fn taylor_green_is_second_order_in_space_and_time_together() {
    assert_all_pass(&taylor_green_space_order(&[16, 32, 64]));
}

#[test]
fn taylor_green_is_second_order_in_time() {
    assert_all_pass(&[taylor_green_time_order(32)]);
}

#[test]
fn taylor_green_explicit_viscosity_and_upwind_converge() {
    // dt ∝ h² below the explicit limit h²/(8ν) (AB2 diffusion), so the time error is negligible.
    let dt = |n: usize| 0.5 / (8.0 * 0.01 * (n * n) as f64);
    let (e1, _) = taylor_green(
        32,
        dt(32),
        0.25,
        Some(ConvectionScheme::Centered),
        ViscousTreatment::Explicit,
    );
    let (e2, _) = taylor_green(
        64,
        dt(64),
        0.25,
        Some(ConvectionScheme::Centered),
        ViscousTreatment::Explicit,
    );
    let order = observed_order(e1.relative_l2(), e2.relative_l2(), 2.0);
    assert!(order > 1.8, "explicit viscosity order {order}");
    // The limited upwind scheme is at least first order and stays bounded.
    let (u1, _) = taylor_green(
        32,
        1.0 / 64.0,
        0.25,
        Some(ConvectionScheme::Upwind),
        ViscousTreatment::CrankNicolson,
    );
    let (u2, _) = taylor_green(
        64,
        1.0 / 128.0,
        0.25,
        Some(ConvectionScheme::Upwind),
        ViscousTreatment::CrankNicolson,
    );
    let order = observed_order(u1.relative_l2(), u2.relative_l2(), 2.0);
    assert!(
        order > 1.0 && u2.relative_l2() < 0.02,
        "upwind order {order}, error {}",
        u2.relative_l2()
    );
}

#[test]
fn stokes_taylor_green_without_convection() {
    let (e1, _) = taylor_green(16, 1.0 / 32.0, 0.5, None, ViscousTreatment::CrankNicolson);
    let (e2, _) = taylor_green(32, 1.0 / 64.0, 0.5, None, ViscousTreatment::CrankNicolson);
    let order = observed_order(e1.relative_l2(), e2.relative_l2(), 2.0);
    assert!(order > 1.8, "Stokes order {order}");
}

/// Steady Poiseuille by a body force and between an inlet and a pressure or traction outlet
/// (fully developed flow has ∂v/∂y = 0 at the outlet, so the traction condition reduces to the
/// prescribed pressure there; the transient in between exercises the strain term).
#[test]
fn poiseuille_is_exact_at_steady_state_with_body_force_or_outlets() {
    assert_all_pass(&poiseuille_checks());
}

#[test]
fn womersley_meets_one_percent_in_the_fourth_cycle() {
    assert_all_pass(&[womersley_fourth_cycle(0.25), womersley_fourth_cycle(0.04)]);
}

#[test]
fn womersley_from_rest_settles_below_one_percent() {
    // From rest the transient decays like e^{−t/1.46 s} at μ = 0.25; by the 8th cycle it is gone.
    assert_all_pass(&[womersley_from_rest(0.25, 8, 200)]);
}

#[test]
fn womersley_is_second_order_in_space() {
    assert_all_pass(&womersley_space_order(&[16, 32, 64]));
}

#[test]
fn projection_leaves_divergence_at_round_off() {
    // A rough, non-solenoidal start in a box with walls, an inlet segment and an outlet.
    let (nx, ny) = (48, 96);
    let grid = Grid::new([0.0, 1.0], [0.0, 2.0], [nx, ny], [false, false]);
    let mut bc = BoundaryConditions::all_walls(nx, ny);
    for i in 16..32 {
        bc.north.normal_velocity[i] = -1.0;
    }
    bc.south = SideBc::uniform(FaceBc::Pressure { traction: false }, nx);
    let params = FluidParams {
        density: 1.0,
        viscosity: 0.01,
        convection: Some(ConvectionScheme::Centered),
        viscous: ViscousTreatment::CrankNicolson,
    };
    let solver_params = SolverParams {
        tolerance: 1e-12,
        max_cycles: 80,
        ..SolverParams::default()
    };
    let mut solver = FluidSolver::new(grid.clone(), bc.clone(), params, solver_params).unwrap();
    let mut vel = StaggeredVelocity::zeros(&grid);
    for ((j, i), x) in vel.u.indexed_iter_mut() {
        *x = ((i * 7 + j * 13) % 11) as f64 / 11.0 - 0.5;
    }
    for ((j, i), x) in vel.v.indexed_iter_mut() {
        *x = ((i * 5 + j * 3) % 7) as f64 / 7.0 - 0.5;
    }
    solver.set_velocity(&vel);
    for _ in 0..3 {
        let stats = solver.step(1e-3, None, &bc).unwrap();
        let div = max_divergence(&grid, &solver.vel.u, &solver.vel.v);
        let scale = solver.vel.max_abs() / grid.h();
        assert!(div <= 1e-10 * scale, "max div {div:e} vs |u|/h = {scale:e}");
        // The step takes max |u| on the gradient correction's pass and the prescribed faces:
        // it must be the maximum over every face (the inlet's ghosts, 2g − interior, are no
        // face and are left out).
        assert_eq!(stats.max_velocity, solver.vel.max_abs_on_faces());
    }
}

/// The step's max |u| (the guards' input, taken on the projection's pass and the prescribed
/// faces) is the exact maximum over the faces on a periodic box and a walled one, and a
/// non-finite value anywhere is reported as a non-finite step, not as a number.
#[test]
fn the_steps_max_velocity_is_exact_and_catches_non_finite_values() {
    let n = 24;
    let boxes = [
        (
            Grid::new([0.0, 1.0], [0.0, 2.0], [n, 2 * n], [true, true]),
            BoundaryConditions::periodic(n, 2 * n),
        ),
        {
            let mut bc = BoundaryConditions::all_walls(n, 2 * n);
            for i in 6..18 {
                bc.north.normal_velocity[i] = -2.5;
            }
            bc.south = SideBc::uniform(FaceBc::Pressure { traction: false }, n);
            (
                Grid::new([0.0, 1.0], [0.0, 2.0], [n, 2 * n], [false, false]),
                bc,
            )
        },
    ];
    for (grid, bc) in boxes {
        let params = FluidParams {
            density: 1.0,
            viscosity: 0.01,
            convection: Some(ConvectionScheme::Upwind),
            viscous: ViscousTreatment::Explicit,
        };
        let mut solver =
            FluidSolver::new(grid.clone(), bc.clone(), params, SolverParams::default()).unwrap();
        let mut vel = StaggeredVelocity::zeros(&grid);
        for ((j, i), x) in vel.v.indexed_iter_mut() {
            *x = ((i * 5 + j * 3) % 7) as f64 / 7.0 - 0.5;
        }
        solver.set_velocity(&vel);
        for _ in 0..5 {
            let stats = solver.step(1e-3, None, &bc).unwrap();
            assert_eq!(stats.max_velocity, solver.vel.max_abs_on_faces());
        }
        for bad in [f64::NAN, f64::INFINITY] {
            let mut broken = FluidSolver::new(
                grid.clone(),
                bc.clone(),
                solver.params.clone(),
                SolverParams::default(),
            )
            .unwrap();
            broken.set_velocity(&solver.vel);
            let mut force = StaggeredVelocity::zeros(&grid);
            force.u[[n / 2, n / 3]] = bad;
            assert!(
                matches!(
                    broken.step(1e-3, Some(&force), &bc),
                    Err(FluidError::NonFinite(_))
                ),
                "a {bad} force must stop the step"
            );
        }
    }
}

/// In the periodic box the FFT's increment has no mean, so the solver does not renormalise the
/// pressure there: its mean must stay at round-off over many steps of a forced, rough flow
/// (and the multigrid path, which does renormalise, must agree with it to the solve's
/// tolerance).
#[test]
fn the_fft_path_keeps_the_pressure_mean_at_round_off() {
    let n = 32;
    let grid = Grid::new([0.0, 1.0], [0.0, 2.0], [n, 2 * n], [true, true]);
    let bc = BoundaryConditions::periodic(n, 2 * n);
    let params = FluidParams {
        density: 1.0,
        viscosity: 0.01,
        convection: Some(ConvectionScheme::Upwind),
        viscous: ViscousTreatment::Explicit,
    };
    let solver_params = |pressure| SolverParams {
        pressure,
        tolerance: 1e-12,
        max_cycles: 80,
        ..SolverParams::default()
    };
    let mut vel = StaggeredVelocity::zeros(&grid);
    for ((j, i), x) in vel.u.indexed_iter_mut() {
        *x = ((i * 7 + j * 13) % 11) as f64 / 11.0 - 0.5;
    }
    let mut force = StaggeredVelocity::zeros(&grid);
    for ((j, i), x) in force.v.indexed_iter_mut() {
        *x = 3.0 + ((i * 5 + j * 3) % 7) as f64;
    }
    let run = |pressure| {
        let mut s = FluidSolver::new(
            grid.clone(),
            bc.clone(),
            params.clone(),
            solver_params(pressure),
        )
        .unwrap();
        s.set_velocity(&vel);
        for _ in 0..400 {
            s.step(1e-3, Some(&force), &bc).unwrap();
        }
        s
    };
    let (fft, mg) = (run(PressureSolver::Fft), run(PressureSolver::Multigrid));
    let interior = |s: &FluidSolver| {
        s.p.slice(ndarray::s![1..=2 * n, 1..=n])
            .iter()
            .copied()
            .collect::<Vec<f64>>()
    };
    let p = interior(&fft);
    let pmax = p.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let mean = p.iter().sum::<f64>() / p.len() as f64;
    assert!(
        pmax > 1e-3,
        "the flow must build a pressure: max |p| = {pmax:e}"
    );
    assert!(
        mean.abs() <= 1e-12 * pmax,
        "mean {mean:e} against max |p| {pmax:e}"
    );
    let worst = p
        .iter()
        .zip(interior(&mg))
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(
        worst <= 1e-8 * pmax,
        "FFT against multigrid: {worst:e} of {pmax:e}"
    );
}

/// A lid moving at U over fluid at rest: its ghosts hold 2U − u, no velocity of the flow. The
/// step's max |u| (which the CFL guard reads) must be the faces' — at most U — where counting
/// the ghosts read ≈ 2U and stopped runs at a Δt `check` accepts (second adversarial round).
#[test]
fn a_moving_lid_s_ghosts_are_no_velocity_of_the_flow() {
    let n = 16;
    let grid = Grid::new([0.0, 1.0], [0.0, 1.0], [n, n], [false, false]);
    let mut bc = BoundaryConditions::all_walls(n, n);
    let lid = 5.0;
    bc.north
        .tangential_velocity
        .iter_mut()
        .for_each(|t| *t = lid);
    let params = FluidParams {
        density: 1.0,
        viscosity: 0.01,
        convection: Some(ConvectionScheme::Upwind),
        viscous: ViscousTreatment::Explicit,
    };
    let mut solver = FluidSolver::new(grid, bc.clone(), params, SolverParams::default()).unwrap();
    let stats = solver.step(1e-4, None, &bc).unwrap();
    assert!(solver.vel.max_abs() > 1.5 * lid, "the ghosts hold ≈ 2U");
    assert!(
        stats.max_velocity <= lid * (1.0 + 1e-12),
        "max |u| {} over the lid speed {lid}",
        stats.max_velocity
    );
    assert_eq!(stats.max_velocity, solver.vel.max_abs_on_faces());
}
