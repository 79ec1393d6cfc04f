//! Verification of the IB coupling (issue 4): each test runs a small coupled problem from
//! `ibvessel::validate::ib` and asserts a measured bound. Sizes are chosen so the whole file
//! runs in a few minutes in release on two busy cores; the 256-cell Womersley runs are
//! `#[ignore]`d (`cargo test --release --test ib_coupling -- --ignored --nocapture`).

use ibvessel::fluid::{FluidParams, FluidSolver, SolverParams, ViscousTreatment};
use ibvessel::grid::{BoundaryConditions, Grid};
use ibvessel::ib::{
    Curve, IbError, IbScheme, IbSystem, KernelKind, SegmentCoefficients, Structure,
};
use ibvessel::validate::check::assert_all_pass;
use ibvessel::validate::ib::*;

#[test]
fn quiescent_circles_stay_at_rest() {
    for kind in [KernelKind::Peskin4, KernelKind::Bao6] {
        assert_all_pass(&quiescent_checks(kind, 32));
    }
}

#[test]
fn relaxing_ellipse_keeps_its_area_and_becomes_a_circle() {
    for kind in KernelKind::ALL {
        assert_all_pass(&membrane_checks(kind, 32, 1e-3, 2e-2));
    }
}

#[test]
fn womersley_body_force_in_a_rigid_ib_channel() {
    for kind in KernelKind::ALL {
        assert_all_pass(&womersley_checks(
            kind,
            128,
            WomersleyDrive::BodyForce,
            0.06,
        ));
    }
}

#[test]
fn womersley_driving_regions_in_a_rigid_ib_channel() {
    for kind in [KernelKind::Peskin4, KernelKind::Bao6] {
        assert_all_pass(&womersley_checks(
            kind,
            64,
            WomersleyDrive::DrivingRegions,
            0.07,
        ));
    }
}

#[test]
#[ignore = "256 cells across 4 cm: minutes; run with --ignored --nocapture"]
fn womersley_at_256_cells_meets_three_percent() {
    // IB_KERNELS=peskin4,bao6 limits the run to some kernels (names as `Kernel::name`).
    let only = std::env::var("IB_KERNELS").unwrap_or_default();
    for kind in KernelKind::ALL {
        if !only.is_empty() && !only.split(',').any(|k| k == kind.kernel().name()) {
            continue;
        }
        for drive in [WomersleyDrive::BodyForce, WomersleyDrive::DrivingRegions] {
            assert_all_pass(&womersley_checks(kind, 256, drive, 0.03));
        }
    }
}

#[test]
fn both_schemes_are_second_order_in_time() {
    assert_all_pass(&time_order_checks(64));
}

/// Fails with a driving-region force computed from uⁿ alone: order 0.96, differences
/// 6.4e-2 and 3.3e-2 (relaxed with the other terms: 1.89, 5.6e-4 and 1.5e-4).
#[test]
fn the_ib_womersley_channel_is_second_order_in_time_under_both_drives() {
    assert_all_pass(&womersley_time_order_checks(64));
}

#[test]
fn massive_wall_oscillates_at_its_predicted_frequency_and_separation_vanishes_as_k_grows() {
    assert_all_pass(&penalty_checks());
}

#[test]
fn twice_the_reported_limit_fails_and_half_of_it_is_stable() {
    assert_all_pass(&stability_checks(KernelKind::Peskin4));
}

/// The composite B-spline kernel couples a wall point to less fluid than the 4-point kernels
/// (its quadratic factor's Σφ² is 19/32, not 3/8): with their width 8/3 its bending circle grew
/// 5·10²⁵-fold at ½× the estimate; with its own 32/19 every case is bounded at ½×. The 2× side
/// is not asserted: target, penalty and damping still run 400 steps at 2× (the estimate is
/// conservative for this kernel, docs/ib.md §1).
#[test]
fn the_composite_kernels_limits_hold_at_half() {
    let rows: Vec<_> = STABILITY_CASES
        .iter()
        .map(|&case| bounded_at_half(KernelKind::CompositeBspline, case))
        .collect();
    assert_all_pass(&rows);
}

fn walled_box(n: usize) -> (FluidSolver, BoundaryConditions) {
    let grid = Grid::new([0.0, 1.0], [0.0, 1.0], [n, n], [false, false]);
    let bc = BoundaryConditions::all_walls(n, n);
    let params = FluidParams {
        density: 1.0,
        viscosity: 0.1,
        convection: None,
        viscous: ViscousTreatment::CrankNicolson,
    };
    (
        FluidSolver::new(grid, bc.clone(), params, SolverParams::default()).unwrap(),
        bc,
    )
}

#[test]
fn a_point_outside_the_domain_stops_the_run_with_its_name() {
    let (mut fluid, bc) = walled_box(16);
    let mut c = Curve::circle("wall", [0.5, 0.5], 0.2, 0.03).with_uniform(SegmentCoefficients {
        target: 10.0,
        ..Default::default()
    });
    c.x[3] = [1.2, 0.5];
    let mut ib = IbSystem::new(
        vec![Structure::new(c, None)],
        KernelKind::Peskin4,
        IbScheme::Midpoint,
        &fluid,
        &SolverParams::default(),
    )
    .unwrap();
    let err = ib.step(&mut fluid, 1e-3, &bc, None).unwrap_err();
    let msg = err.to_string();
    println!("{msg}");
    assert!(
        matches!(
            err,
            IbError::LeftDomain {
                point: 3,
                step: 1,
                ..
            }
        ),
        "{msg}"
    );
    assert!(msg.contains("\"wall\"") && msg.contains("point 3"), "{msg}");
}

#[test]
fn dt_limits_report_each_force_and_the_combined_binding_one() {
    let (fluid, _) = walled_box(32);
    let c =
        Curve::circle("artery", [0.5, 0.5], 0.25, 1.0 / 64.0).with_uniform(SegmentCoefficients {
            target: 1e4,
            bending: 1e-3,
            damping: 1.0,
            mass: 1.0,
            ..Default::default()
        });
    let ib = IbSystem::from_curves(
        vec![c],
        KernelKind::Peskin4,
        IbScheme::Midpoint,
        Some(1e5),
        &fluid,
        &SolverParams::default(),
    )
    .unwrap();
    let limits = ib.dt_limits(1.0, 1.0 / 32.0);
    for l in &limits {
        println!("{:.3e}  {}", l.dt, l.reason);
    }
    let names = ["target", "damping", "bending", "penalty", "combined"];
    for n in names {
        assert!(limits.iter().any(|l| l.reason.contains(n)), "{n} missing");
    }
    let bind = ib.binding_dt_limit(1.0, 1.0 / 32.0).unwrap();
    assert!(bind.reason.contains("combined"), "{}", bind.reason);
    let osc_min = limits
        .iter()
        .filter(|l| !l.reason.contains("damping") && !l.reason.contains("combined"))
        .map(|l| l.dt)
        .fold(f64::INFINITY, f64::min);
    assert!(bind.dt <= osc_min);
}

#[test]
#[ignore = "the `validate ib --quick` table (≈ 1 min); run with --ignored --nocapture"]
fn validate_ib_quick_table_passes() {
    assert_eq!(ibvessel::validate::run("ib", true), Ok(true));
}

/// A tethered curve spreads its force at its reference positions Z, not at X: displace a
/// ring rigidly by δ and the spread force's centroid stays at the reference centre (a moving
/// ring's follows X).
#[test]
fn a_tethered_curve_couples_at_its_reference_positions() {
    let centroid = |tethered: bool| {
        let (mut fluid, bc) = walled_box(32);
        let mut c =
            Curve::circle("ring", [0.5, 0.5], 0.2, 0.015).with_uniform(SegmentCoefficients {
                target: 1e3,
                tethered,
                ..Default::default()
            });
        let delta = 0.3 / 32.0;
        for x in &mut c.x {
            x[0] += delta;
        }
        let mut ib = IbSystem::new(
            vec![Structure::new(c, None)],
            KernelKind::Cosine4,
            IbScheme::Midpoint,
            &fluid,
            &SolverParams::default(),
        )
        .unwrap();
        ib.step(&mut fluid, 1e-5, &bc, None).unwrap();
        // u faces sit at x = i h (storage column i + 1).
        let f = &ib.eulerian_force().u;
        let (mut num, mut den) = (0.0, 0.0);
        for ((_, col), v) in f.indexed_iter() {
            let x = (col as f64 - 1.0) / 32.0;
            num += x * v.abs();
            den += v.abs();
        }
        (num / den, delta)
    };
    let (tethered, _) = centroid(true);
    let (moving, delta) = centroid(false);
    assert!(
        (tethered - 0.5).abs() < 1e-3 * delta,
        "tethered centroid {tethered}"
    );
    assert!(
        (moving - 0.5 - delta).abs() < 0.05 * delta,
        "moving centroid {moving}"
    );
}
