//! Verification of the multigrid driver: manufactured solutions (observed order), measured
//! V(2,2) convergence factors, agreement with the FFT solver, awkward grid sizes.

use ibvessel::multigrid::{AxisKind, Closure, CycleKind, MgParams, Multigrid, ProblemSpec};
use ibvessel::poisson_fft::FftPoisson;
use ndarray::Array2;
use std::f64::consts::PI;

use Closure::{Dirichlet, Neumann};

fn tight() -> MgParams {
    MgParams {
        pre_sweeps: 2,
        post_sweeps: 2,
        max_cycles: 40,
        rel_tol: 1e-12,
        abs_tol: 0.0,
        fmg_first: true,
    }
}

/// Deterministic pseudo-random numbers in [-1, 1) (no rand dependency needed).
fn lcg_fill(a: &mut Array2<f64>, seed: u64) {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let (ny, nx) = a.dim();
    for j in 1..ny - 1 {
        for i in 1..nx - 1 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            a[[j, i]] = ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0;
        }
    }
}

/// Fill with NaN ghosts: the driver must not read them.
fn nan_ghosts(a: &mut Array2<f64>) {
    let (ny, nx) = a.dim();
    for j in 0..ny {
        a[[j, 0]] = f64::NAN;
        a[[j, nx - 1]] = f64::NAN;
    }
    for i in 0..nx {
        a[[0, i]] = f64::NAN;
        a[[ny - 1, i]] = f64::NAN;
    }
}

fn solve(spec: &ProblemSpec, rhs: &Array2<f64>) -> Array2<f64> {
    let mut mg = Multigrid::new(spec, tight()).expect("setup");
    let mut x = Array2::zeros(rhs.dim());
    let st = mg.solve(rhs.view(), x.view_mut());
    assert!(st.converged, "{st:?}");
    x
}

/// Max error against `exact` over the positions; for singular problems both means removed.
fn max_err(x: &Array2<f64>, exact: &Array2<f64>, remove_mean: bool) -> f64 {
    let (ny, nx) = x.dim();
    let inner = |a: &Array2<f64>| a.slice(ndarray::s![1..ny - 1, 1..nx - 1]).to_owned();
    let (mut a, mut b) = (inner(x), inner(exact));
    if remove_mean {
        let (ma, mb) = (a.mean().unwrap(), b.mean().unwrap());
        a.mapv_inplace(|v| v - ma);
        b.mapv_inplace(|v| v - mb);
    }
    (&a - &b).iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

fn assert_order(errs: &[f64], what: &str) {
    for w in errs.windows(2) {
        let p = (w[0] / w[1]).log2();
        assert!(p > 1.8, "{what}: errors {errs:?}, observed order {p}");
    }
}

/// Cell-centred unit square problem: returns the error of the discrete solution.
fn cell_case(
    n: usize,
    sides: [Closure; 4],
    periodic: [bool; 2],
    height: f64,
    u: impl Fn(f64, f64) -> f64,
    f: impl Fn(f64, f64) -> f64,
    north_segment: Option<(f64, f64)>,
) -> f64 {
    let ny = (n as f64 * height).round() as usize;
    let h = 1.0 / n as f64;
    let mut spec = ProblemSpec::cell_uniform(n, ny, h, h, 0.0, 1.0, periodic, sides);
    let mut rhs = Array2::zeros((ny + 2, n + 2));
    let mut exact = Array2::zeros((ny + 2, n + 2));
    for j in 0..ny {
        for i in 0..n {
            let (x, y) = ((i as f64 + 0.5) * h, (j as f64 + 0.5) * h);
            rhs[[j + 1, i + 1]] = f(x, y);
            exact[[j + 1, i + 1]] = u(x, y);
        }
    }
    if let Some((a, b)) = north_segment {
        for i in 0..n {
            let x = (i as f64 + 0.5) * h;
            if x > a && x < b {
                spec.north[i] = Dirichlet;
                // Ghost = 2g − adjacent: the folded part stays in A, 2g/h² moves to the rhs.
                rhs[[ny, i + 1]] += 2.0 * u(x, height) / (h * h);
            }
        }
    }
    let singular = sides.iter().all(|&s| s == Neumann) && north_segment.is_none();
    let x = solve(&spec, &rhs);
    max_err(&x, &exact, singular || periodic == [true, true])
}

#[test]
fn order_all_neumann() {
    let u = |x: f64, y: f64| (PI * x).cos() * (PI * y).cos();
    let e: Vec<f64> = [32, 64, 128]
        .iter()
        .map(|&n| {
            cell_case(
                n,
                [Neumann; 4],
                [false; 2],
                1.0,
                u,
                |x, y| 2.0 * PI * PI * u(x, y),
                None,
            )
        })
        .collect();
    assert_order(&e, "all-Neumann");
}

#[test]
fn order_all_dirichlet() {
    let u = |x: f64, y: f64| (PI * x).sin() * (PI * y).sin();
    let e: Vec<f64> = [32, 64, 128]
        .iter()
        .map(|&n| {
            cell_case(
                n,
                [Dirichlet; 4],
                [false; 2],
                1.0,
                u,
                |x, y| 2.0 * PI * PI * u(x, y),
                None,
            )
        })
        .collect();
    assert_order(&e, "all-Dirichlet");
}

#[test]
fn order_periodic() {
    let u = |x: f64, y: f64| (2.0 * PI * x).sin() * (PI * y).cos() + 0.5 * (PI * y).sin();
    let f = |x: f64, y: f64| {
        5.0 * PI * PI * (2.0 * PI * x).sin() * (PI * y).cos() + 0.5 * PI * PI * (PI * y).sin()
    };
    let e: Vec<f64> = [32, 64, 128]
        .iter()
        .map(|&n| cell_case(n, [Neumann; 4], [true; 2], 2.0, u, f, None))
        .collect();
    assert_order(&e, "periodic");
}

#[test]
fn order_mixed_segment() {
    // Dirichlet only on a segment of the north side (data moved into the rhs), Neumann
    // elsewhere; cos·cos has zero normal derivative on every side.
    let u = |x: f64, y: f64| (PI * x).cos() * (PI * y).cos() + 1.0;
    let f = |x: f64, y: f64| 2.0 * PI * PI * (PI * x).cos() * (PI * y).cos();
    let e: Vec<f64> = [32, 64, 128]
        .iter()
        .map(|&n| cell_case(n, [Neumann; 4], [false; 2], 1.0, u, f, Some((0.25, 0.75))))
        .collect();
    assert_order(&e, "mixed segment");
}

/// u-face grid of the unit square: nodes along x (both ends fixed), cells along y.
fn face_case(n: usize) -> f64 {
    let (shift, scale) = (1.0, 0.1);
    let h = 1.0 / n as f64;
    let (nx, ny) = (n + 1, n);
    let spec = ProblemSpec {
        nx,
        ny,
        hx: h,
        hy: h,
        axis_x: AxisKind::Node,
        axis_y: AxisKind::Cell,
        periodic_x: false,
        periodic_y: false,
        shift,
        scale,
        west: vec![Dirichlet; ny],
        east: vec![Dirichlet; ny],
        south: vec![Dirichlet; nx],
        north: vec![Dirichlet; nx],
    };
    let u = |x: f64, y: f64| (PI * x).sin() * (PI * y).sin();
    let mut rhs = Array2::zeros((ny + 2, nx + 2));
    let mut exact = Array2::zeros((ny + 2, nx + 2));
    for j in 0..ny {
        for i in 0..nx {
            let (x, y) = (i as f64 * h, (j as f64 + 0.5) * h);
            rhs[[j + 1, i + 1]] = (shift + scale * 2.0 * PI * PI) * u(x, y);
            exact[[j + 1, i + 1]] = u(x, y);
        }
    }
    nan_ghosts(&mut rhs);
    let x = solve(&spec, &rhs);
    max_err(&x, &exact, false)
}

#[test]
fn order_face_grid_helmholtz() {
    let e: Vec<f64> = [32, 64, 128].iter().map(|&n| face_case(n)).collect();
    assert_order(&e, "node/cell Helmholtz");
}

/// Geometric mean of the residual ratios over cycles 2..=8 of (2,2) cycles from zero, with
/// the driver's default cycle kind unless `kind` overrides it.
fn factor_with(spec: &ProblemSpec, seed: u64, kind: Option<CycleKind>) -> f64 {
    let p = MgParams {
        pre_sweeps: 2,
        post_sweeps: 2,
        max_cycles: 8,
        rel_tol: 0.0,
        abs_tol: 0.0,
        fmg_first: false,
    };
    let mut mg = Multigrid::new(spec, p).expect("setup");
    if let Some(k) = kind {
        mg.set_cycle_kind(k);
    }
    let mut rhs = Array2::zeros((spec.ny + 2, spec.nx + 2));
    lcg_fill(&mut rhs, seed);
    nan_ghosts(&mut rhs);
    let mut x = Array2::zeros(rhs.dim());
    nan_ghosts(&mut x);
    let st = mg.solve(rhs.view(), x.view_mut());
    assert_eq!(st.history.len(), 9, "{st:?}");
    let f = (st.history[8] / st.history[1]).powf(1.0 / 7.0);
    eprintln!(
        "{}x{} {:?}: factor {f:.4}, history {:?}",
        spec.nx,
        spec.ny,
        mg.cycle_kind(),
        st.history
    );
    f
}

fn factor(spec: &ProblemSpec, seed: u64) -> f64 {
    factor_with(spec, seed, None)
}

fn mixed_spec(nx: usize, ny: usize) -> ProblemSpec {
    let h = 1.0 / nx as f64;
    let mut s = ProblemSpec::cell_uniform(nx, ny, h, h, 0.0, 1.0, [false; 2], [Neumann; 4]);
    s.south = vec![Dirichlet; nx];
    // Outlet over the middle half of the north side, wall (Neumann for the pressure) elsewhere.
    for c in &mut s.north[nx / 4..3 * nx / 4] {
        *c = Dirichlet;
    }
    s
}

#[test]
fn convergence_factor_all_neumann_256x1024() {
    let h = 1.0 / 256.0;
    let s = ProblemSpec::cell_uniform(256, 1024, h, h, 0.0, 1.0, [false; 2], [Neumann; 4]);
    assert!(factor(&s, 1) <= 0.1);
}

#[test]
fn convergence_factor_mixed_sides_v_cycle_256x1024() {
    // Whole sides of different kinds (no segment): plain V(2,2) cycles.
    let h = 1.0 / 256.0;
    let mut s = ProblemSpec::cell_uniform(256, 1024, h, h, 0.0, 1.0, [false; 2], [Neumann; 4]);
    s.south = vec![Dirichlet; 256];
    s.east = vec![Dirichlet; 1024];
    assert_eq!(
        Multigrid::new(&s, MgParams::default())
            .unwrap()
            .cycle_kind(),
        CycleKind::V
    );
    assert!(factor_with(&s, 7, Some(CycleKind::V)) <= 0.1);
}

#[test]
fn convergence_factor_mixed_256x1024() {
    let s = mixed_spec(256, 1024);
    // Segmented sides select F-cycles by default: that is the solver callers get.
    assert_eq!(
        Multigrid::new(&s, MgParams::default())
            .unwrap()
            .cycle_kind(),
        CycleKind::F
    );
    assert!(factor(&s, 2) <= 0.1);
    // Known weakness, kept as a regression guard: plain V(2,2) degrades with an outlet
    // segment (measured ≈0.42–0.45); see docs/multigrid.md.
    let v = factor_with(&s, 2, Some(CycleKind::V));
    assert!(v < 0.5, "V(2,2) on a segmented side: {v}");
}

#[test]
fn convergence_factor_non_power_of_two_96x384() {
    let h = 1.0 / 96.0;
    let s = ProblemSpec::cell_uniform(96, 384, h, h, 0.0, 1.0, [false; 2], [Neumann; 4]);
    assert!(factor(&s, 3) <= 0.1);
    assert!(factor(&mixed_spec(96, 384), 4) <= 0.1);
}

#[test]
fn convergence_factor_face_grid_helmholtz() {
    // v-face-like grid: cells along x, nodes along y with fixed ends; Neumann on x sides.
    let (nx, ny) = (128, 513);
    let h = 1.0 / 128.0;
    let s = ProblemSpec {
        nx,
        ny,
        hx: h,
        hy: h,
        axis_x: AxisKind::Cell,
        axis_y: AxisKind::Node,
        periodic_x: false,
        periodic_y: false,
        shift: 1.0,
        scale: 1.0,
        west: vec![Neumann; ny],
        east: vec![Neumann; ny],
        south: vec![Dirichlet; nx],
        north: vec![Dirichlet; nx],
    };
    assert!(factor(&s, 5) <= 0.1);
}

#[test]
fn agrees_with_fft_on_periodic_grid() {
    let (nx, ny) = (64, 128);
    let (hx, hy) = (1.0 / 64.0, 1.5 / 128.0);
    let spec = ProblemSpec::cell_uniform(nx, ny, hx, hy, 0.0, 1.0, [true; 2], [Neumann; 4]);
    let mut rhs = Array2::zeros((ny + 2, nx + 2));
    lcg_fill(&mut rhs, 7);
    let mut mg = Multigrid::new(&spec, tight()).expect("setup");
    let mut x = Array2::zeros(rhs.dim());
    let st = mg.solve(rhs.view(), x.view_mut());
    assert!(st.converged && st.rhs_mean_removed.abs() > 0.0, "{st:?}");
    let mut fft = FftPoisson::new(nx, ny, hx, hy);
    let mut y = Array2::zeros(rhs.dim());
    fft.solve(rhs.view(), y.view_mut());
    let e = max_err(&x, &y, false);
    let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(e <= 1e-9 * scale, "MG vs FFT: {e} relative {}", e / scale);
}

#[test]
fn odd_and_non_power_of_two_grids_solve() {
    for (nx, ny, sides) in [
        (37, 50, [Neumann, Dirichlet, Neumann, Neumann]),
        (24, 40, [Neumann; 4]),
        (3, 5, [Dirichlet; 4]),
        (1, 7, [Neumann; 4]),
        (101, 103, [Dirichlet, Neumann, Neumann, Neumann]),
    ] {
        let h = 0.01;
        let spec = ProblemSpec::cell_uniform(nx, ny, h, h, 0.0, 1.0, [false; 2], sides);
        let mut mg = Multigrid::new(&spec, tight()).expect("setup");
        let mut rhs = Array2::zeros((ny + 2, nx + 2));
        lcg_fill(&mut rhs, (nx * ny) as u64);
        let mut x = Array2::zeros(rhs.dim());
        let st = mg.solve(rhs.view(), x.view_mut());
        assert!(st.converged, "{nx}x{ny}: {st:?}");
        assert_eq!(st.coarse_too_large, nx * ny > 1024 && mg.levels() == 1);
        let r = mg.residual_norm(rhs.view(), x.view());
        assert!(
            r <= 1e-11 * st.initial_residual.max(1e-300) + 1e-12,
            "{nx}x{ny}: {r}"
        );
    }
}

#[test]
fn warm_start_one_cycle_reduces_residual_and_keeps_mean() {
    let h = 1.0 / 64.0;
    let spec = ProblemSpec::cell_uniform(64, 128, h, h, 0.0, 1.0, [false; 2], [Neumann; 4]);
    let mut mg = Multigrid::new(&spec, tight()).expect("setup");
    let mut rhs = Array2::zeros((130, 66));
    lcg_fill(&mut rhs, 11);
    let mut x = Array2::from_elem(rhs.dim(), 2.5);
    let r0 = mg.residual_norm(rhs.view(), x.view());
    mg.v_cycle(rhs.view(), x.view_mut());
    let r1 = mg.residual_norm(rhs.view(), x.view());
    assert!(r1 < 0.15 * r0, "{r0} -> {r1}");
    let m = x.slice(ndarray::s![1..129, 1..65]).mean().unwrap();
    assert!((m - 2.5).abs() < 1e-12, "mean drifted to {m}");
}

#[test]
fn convergence_factor_node_axis_neumann() {
    // Node axis with free (first-order Neumann) boundary nodes, singular and Helmholtz.
    for shift in [0.0, 1.0] {
        let (nx, ny) = (257, 256);
        let h = 1.0 / 256.0;
        let s = ProblemSpec {
            nx,
            ny,
            hx: h,
            hy: h,
            axis_x: AxisKind::Node,
            axis_y: AxisKind::Cell,
            periodic_x: false,
            periodic_y: false,
            shift,
            scale: 1.0,
            west: vec![Neumann; ny],
            east: vec![Neumann; ny],
            south: vec![Neumann; nx],
            north: vec![Neumann; nx],
        };
        // Free boundary nodes select F-cycles by default (V measured ≈0.17).
        assert_eq!(
            Multigrid::new(&s, MgParams::default())
                .unwrap()
                .cycle_kind(),
            CycleKind::F
        );
        let f = factor(&s, 9);
        assert!(f <= 0.1, "shift {shift}: F {f}");
        let v = factor_with(&s, 9, Some(CycleKind::V));
        assert!(v <= 0.25, "shift {shift}: V {v}");
    }
}

#[test]
fn solvers_can_move_between_threads() {
    fn assert_send<T: Send>() {}
    assert_send::<Multigrid>();
    assert_send::<FftPoisson>();
}

/// The hierarchy of an awkward size stays small: every level at most about a quarter of the
/// one above (semi-coarsened levels a half), the coarsest level cheap for the direct solver.
fn assert_bounded_hierarchy(mg: &Multigrid, what: &str) {
    let shapes = mg.level_shapes();
    let cells: Vec<usize> = shapes.iter().map(|&(x, y)| x * y).collect();
    let total: usize = cells.iter().sum();
    assert!(total <= 3 * cells[0] / 2, "{what}: levels {shapes:?}");
    let coarsest = *cells.last().unwrap();
    assert!(
        coarsest <= ibvessel::multigrid::COARSE_WARN_UNKNOWNS,
        "{what}: coarsest {coarsest} ({shapes:?})"
    );
}

#[test]
fn convergence_factor_odd_and_prime_sizes_close_to_power_of_two() {
    // Sizes whose sides halve poorly coarsen unevenly; their V(2,2) factor must stay close to
    // the power-of-two one (measured: docs/multigrid.md), with a bounded hierarchy.
    let h = 1.0 / 256.0;
    let reference = ProblemSpec::cell_uniform(256, 1024, h, h, 0.0, 1.0, [false; 2], [Neumann; 4]);
    let f_ref = factor(&reference, 5);
    for (nx, ny, periodic) in [
        (255, 1020, [false, false]),
        (257, 1031, [false, false]),
        (127, 509, [false, true]),
    ] {
        let s = ProblemSpec::cell_uniform(nx, ny, h, h, 0.0, 1.0, periodic, [Neumann; 4]);
        let mg = Multigrid::new(&s, MgParams::default()).expect("setup");
        assert_bounded_hierarchy(&mg, &format!("{nx}x{ny}"));
        let f = factor(&s, 5);
        assert!(
            f <= 1.5 * f_ref,
            "{nx}x{ny}: factor {f:.4} against {f_ref:.4} at 256x1024"
        );
    }
    // Segmented sides (F-cycles) on an odd size against the same segment on 256x1024.
    let mut even = mixed_spec(256, 1024);
    let mut odd = mixed_spec(255, 1020);
    for (s, n) in [(&mut even, 256), (&mut odd, 255)] {
        s.north = vec![Neumann; n];
        for c in &mut s.north[63..191] {
            *c = Dirichlet;
        }
    }
    let f_mixed = factor(&even, 6);
    let f = factor(&odd, 6);
    assert!(
        f <= 1.5 * f_mixed,
        "255x1020 mixed: {f:.4} against {f_mixed:.4}"
    );
}

#[test]
fn convergence_factor_uneven_node_axis() {
    // Face grid: node axis x with an odd number of intervals (256 nodes), fixed ends,
    // Helmholtz operator; against the 257-node grid.
    let case = |nx: usize, ny: usize| {
        let h = 1.0 / (nx - 1) as f64;
        ProblemSpec {
            nx,
            ny,
            hx: h,
            hy: h,
            axis_x: AxisKind::Node,
            axis_y: AxisKind::Cell,
            periodic_x: false,
            periodic_y: false,
            shift: 1.0,
            scale: 1e3 * h * h,
            west: vec![Dirichlet; ny],
            east: vec![Dirichlet; ny],
            south: vec![Neumann; nx],
            north: vec![Neumann; nx],
        }
    };
    let f_ref = factor(&case(257, 1024), 8);
    let s = case(256, 1021);
    let mg = Multigrid::new(&s, MgParams::default()).expect("setup");
    assert_bounded_hierarchy(&mg, "256x1021 node x cell");
    let f = factor(&s, 8);
    assert!(f <= 1.5 * f_ref, "256x1021: {f:.4} against {f_ref:.4}");
}
