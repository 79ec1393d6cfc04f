//! The `stiff` IB scheme (issue 13, docs/ib.md §12) against the explicit midpoint scheme on
//! small coupled problems: stability well beyond the explicit bending, penalty and holders'
//! target-spring limits (and of the measurement-only implicit damping), the limits that remain
//! (`stiff_dt_limits`, ½× bounded and 2× caught), and a pressurised ring whose load-bearing
//! radius the scheme must not change.

use ibvessel::fluid::SolverParams;
use ibvessel::ib::stiff::stiff_dt_limits;
use ibvessel::ib::{
    Curve, CurveSegment, IbScheme, IbSystem, KernelKind, SegmentCoefficients, StabilityContext,
    Structure,
};
use ibvessel::validate::ib::{max_deviation, periodic_box, run_steps};

/// How a perturbed-circle run ended.
#[derive(Debug)]
struct Outcome {
    steps: usize,
    error: Option<String>,
    /// Largest |X − Z| at the end over the initial perturbation.
    growth: f64,
    /// Largest second difference |X_{k+1} − 2X_k + X_{k−1}| at the end over the initial one:
    /// the short (bending-stiff) modes, blind to a drift of the whole circle.
    roughness: f64,
    /// Final positions.
    x: Vec<[f64; 2]>,
}

/// A circle R = 0.25 (ds = h/2) in the periodic unit box (n = 32, ρ = 1, μ = 0.01, Peskin
/// 4-point) with a deterministic perturbation of 0.05 h on every point (every mode present),
/// as `validate::ib::stability_run`, stepped `steps` times at `dt` under `scheme`.
fn circle_run(
    scheme: IbScheme,
    coeffs: SegmentCoefficients,
    penalty_k: Option<f64>,
    dt: f64,
    steps: usize,
) -> Outcome {
    let c = test_circle().with_uniform(coeffs);
    circle_run_with(scheme, c, penalty_k, dt, steps, |_| {})
}

/// The test circle of [`circle_run`] before its coefficients are given.
fn test_circle() -> Curve {
    Curve::circle("circle", [0.5, 0.5], 0.25, 0.5 / 32.0)
}

/// [`circle_run`] with the coefficients already on the curve `c` (a [`test_circle`]) and
/// `tune` applied to the IB system before the first step.
fn circle_run_with(
    scheme: IbScheme,
    mut c: Curve,
    penalty_k: Option<f64>,
    dt: f64,
    steps: usize,
    tune: impl Fn(&mut IbSystem),
) -> Outcome {
    let n = 32;
    let h = 1.0 / n as f64;
    let (mut fluid, bc) = periodic_box(n, 1.0, 1.0, 0.01);
    let eps = 0.05 * h;
    for (k, x) in c.x.iter_mut().enumerate() {
        let a = ((k as f64 * 12.9898).sin() * 43758.5453).fract() - 0.5;
        let b = ((k as f64 * 78.233).sin() * 12345.678).fract() - 0.5;
        *x = [x[0] + 2.0 * eps * a, x[1] + 2.0 * eps * b];
    }
    let rough0 = roughness(&c.x);
    let s = Structure::new(c, penalty_k);
    let mut ib = IbSystem::new(
        vec![s],
        KernelKind::Peskin4,
        scheme,
        &fluid,
        &SolverParams::default(),
    )
    .expect("ib");
    scale_assumed_mass(&mut ib);
    tune(&mut ib);
    let mut out = Outcome {
        steps: 0,
        error: None,
        growth: 0.0,
        roughness: 0.0,
        x: Vec::new(),
    };
    (out.steps, out.error) = run_steps(&mut ib, &mut fluid, dt, &bc, steps);
    let s = &ib.structures[0];
    out.growth = max_deviation(&s.curve) / eps;
    out.roughness = roughness(&s.curve.x) / rough0;
    out.x = s.curve.x.clone();
    out
}

/// Largest second difference along a closed curve (NaN propagates).
fn roughness(x: &[[f64; 2]]) -> f64 {
    let n = x.len();
    (0..n)
        .map(|k| {
            let (a, b, c) = (x[(k + n - 1) % n], x[k], x[(k + 1) % n]);
            (a[0] - 2.0 * b[0] + c[0]).hypot(a[1] - 2.0 * b[1] + c[1])
        })
        .fold(0.0, |m: f64, d| if d.is_nan() || d > m { d } else { m })
}

/// Exploration knob of the `sweep`: `IB_STIFF_MA_SCALE` multiplies the assumed mass θ m_f.
fn scale_assumed_mass(ib: &mut IbSystem) {
    if let Ok(v) = std::env::var("IB_STIFF_MA_SCALE") {
        let f: f64 = v.parse().expect("IB_STIFF_MA_SCALE is a number");
        ib.stiff.iter_mut().for_each(|w| w.assumed_mass *= f);
    }
    if let Ok(v) = std::env::var("IB_STIFF_SMOOTHING") {
        let a: f64 = v.parse().expect("IB_STIFF_SMOOTHING is a number");
        ib.stiff.iter_mut().for_each(|w| w.mobility_smoothing = a);
    }
}

fn ctx() -> StabilityContext {
    StabilityContext {
        density: 1.0,
        h: 1.0 / 32.0,
        kernel: ibvessel::ib::KernelKind::Peskin4,
        ds_min: 0.5 / 32.0,
    }
}

fn bending() -> SegmentCoefficients {
    SegmentCoefficients {
        bending: 1e-2,
        // A weak tether so the circle does not drift off the reference.
        target: 10.0,
        ..Default::default()
    }
}

/// The outcome without the positions, for messages.
fn brief(o: &Outcome) -> String {
    format!(
        "{} steps, error {:?}, growth {:.3}, roughness {:.3}",
        o.steps, o.error, o.growth, o.roughness
    )
}

/// Bounded: no error and the short modes (second differences) have not grown more than
/// tenfold; a weakly tethered circle may drift as a whole (`growth`) without being unstable.
fn bounded(o: &Outcome) -> bool {
    o.error.is_none() && o.roughness < 10.0
}

#[test]
fn stiff_scheme_runs_bending_far_beyond_the_explicit_limit() {
    let limit = ibvessel::ib::stability::bending_dt(1e-2, &ctx());
    // The explicit scheme is caught at 8× its reported bending limit (measured unstable above
    // ≈ 5.6×, docs/ib.md §8) …
    let e = circle_run(IbScheme::Midpoint, bending(), None, 8.0 * limit, 200);
    println!("explicit 8×: {}", brief(&e));
    assert!(!bounded(&e), "{}", brief(&e));
    // … the stiff scheme stays bounded there and far beyond.
    for factor in [8.0, 16.0] {
        let o = circle_run(IbScheme::Stiff, bending(), None, factor * limit, 200);
        println!("stiff {factor}×: {}", brief(&o));
        assert!(bounded(&o) && o.roughness < 2.0, "{factor}: {}", brief(&o));
    }
}

/// Largest point distance between two runs' final positions.
fn max_diff(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]))
        .fold(0.0, f64::max)
}

/// Successive max point differences of the perturbed ring at these steps, and the orders.
fn ring_orders(scheme: IbScheme, dts: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let runs: Vec<Vec<[f64; 2]>> = dts
        .iter()
        .map(|&dt| ring_run(32, scheme, dt, 0.02, false, 0.02).expect("ring"))
        .collect();
    let d: Vec<f64> = runs.windows(2).map(|w| max_diff(&w[0], &w[1])).collect();
    let orders: Vec<f64> = d.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!("{scheme:?}: dt {dts:?}: successive differences {d:?}, orders {orders:.3?}");
    (d, orders)
}

#[test]
fn stiff_scheme_is_second_order_in_time() {
    // The pressurised ring at 32² (h = 1/8) with an elliptic perturbation of 0.02 cm, to
    // t = 0.02 s at dt = 4, 2, 1, 0.5 × 10⁻⁴ s (the largest 1/3 of the explicit bending
    // limit; β·16c_b/Δs⁴ = 10 there). Measured: midpoint 2.00, 2.00; stiff 1.74, 1.95 (with
    // the purely local mobility, a = 0: 1.39, 0.99 — docs/ib.md §12).
    let dts = [4e-4, 2e-4, 1e-4, 5e-5];
    let (_, mid) = ring_orders(IbScheme::Midpoint, &dts);
    assert!(mid.iter().all(|&p| (p - 2.0).abs() < 0.1), "{mid:?}");
    let (_, stiff) = ring_orders(IbScheme::Stiff, &dts);
    assert!(stiff[0] > 1.6 && stiff[1] > 1.85, "{stiff:?}");
}

/// The binding limit `stiff_dt_limits` reports for the test circle with these coefficients.
fn stiff_binding(coeffs: &SegmentCoefficients, penalty_k: Option<f64>) -> (f64, String) {
    stiff_binding_of(test_circle().with_uniform(coeffs.clone()), penalty_k)
}

/// The binding limit `stiff_dt_limits` reports for the curve `c`.
fn stiff_binding_of(c: Curve, penalty_k: Option<f64>) -> (f64, String) {
    let s = Structure::new(c, penalty_k);
    let limits = stiff_dt_limits(
        std::slice::from_ref(&s),
        KernelKind::Peskin4,
        1.0,
        1.0 / 32.0,
    );
    let b = ibvessel::ib::stability::binding(&limits).expect("a limit");
    (b.dt, b.reason.clone())
}

#[test]
fn stiff_limits_hold_at_half_and_are_caught_at_twice() {
    let cases = [
        (
            "penalty (fluid side) + bending",
            SegmentCoefficients {
                target: 10.0,
                mass: 1.0,
                bending: 1e-2,
                ..Default::default()
            },
            Some(1e5),
        ),
        (
            "target + bending",
            SegmentCoefficients {
                target: 1e5,
                bending: 1e-2,
                ..Default::default()
            },
            None,
        ),
        (
            "damping + bending",
            SegmentCoefficients {
                target: 10.0,
                damping: 100.0,
                bending: 1e-2,
                ..Default::default()
            },
            None,
        ),
    ];
    for (name, coeffs, k) in cases {
        let (limit, reason) = stiff_binding(&coeffs, k);
        let half = circle_run(IbScheme::Stiff, coeffs.clone(), k, 0.5 * limit, 400);
        let twice = circle_run(IbScheme::Stiff, coeffs.clone(), k, 2.0 * limit, 400);
        println!(
            "{name}: {reason} = {limit:.3e}\n  ½×: {}\n  2×: {}",
            brief(&half),
            brief(&twice)
        );
        assert!(bounded(&half), "{name}: {}", brief(&half));
        assert!(twice.error.is_some(), "{name}: {}", brief(&twice));
    }
}

/// A holder's target spring: stiff, meant to keep its points in place.
fn holder(c_s: f64) -> SegmentCoefficients {
    SegmentCoefficients {
        target: c_s,
        bending: 1e-2,
        holder: true,
        ..Default::default()
    }
}

/// The test circle, half holder (c_s = 1e5) and half a soft wall (c_s = 1e3), bending 1e-2.
fn half_holder_circle() -> Curve {
    let c = test_circle();
    let n = c.len();
    let wall = SegmentCoefficients {
        holder: false,
        ..holder(1e3)
    };
    let seg = |name: &str, range, coeffs| CurveSegment {
        name: name.into(),
        range,
        coeffs,
    };
    c.with_segments(vec![
        seg("holder", 0..n / 2, holder(1e5)),
        seg("wall", n / 2..n, wall),
    ])
    .expect("segments")
}

#[test]
fn holders_target_springs_are_implicit_under_stiff() {
    let limit = ibvessel::ib::stability::target_dt(1e5, &ctx());
    let c = || test_circle().with_uniform(holder(1e5));
    // Under `stiff` a curve of holders keeps no target limit (bending is implicit too) …
    let s = Structure::new(c(), None);
    let left = stiff_dt_limits(
        std::slice::from_ref(&s),
        KernelKind::Peskin4,
        1.0,
        1.0 / 32.0,
    );
    assert!(left.is_empty(), "{left:?}");
    let half = circle_run_with(IbScheme::Midpoint, c(), None, 0.5 * limit, 400, |_| {});
    println!("midpoint ½×: {}", brief(&half));
    for factor in [4.0, 16.0] {
        let dt = factor * limit;
        // … the explicit treatment of the same springs is caught (midpoint, and `stiff`
        // with the holders explicit, the scheme before they were implicit) …
        let mid = circle_run_with(IbScheme::Midpoint, c(), None, dt, 200, |_| {});
        let explicit = circle_run_with(IbScheme::Stiff, c(), None, dt, 200, |ib| {
            ib.stiff.iter_mut().for_each(|w| w.implicit_holders = false)
        });
        // … and the implicit one stays bounded, its points held.
        let o = circle_run_with(IbScheme::Stiff, c(), None, dt, 400, |_| {});
        println!(
            "{factor}× the target limit {limit:.3e}: midpoint {}\n  stiff, explicit holders {}\n  stiff {}",
            brief(&mid),
            brief(&explicit),
            brief(&o)
        );
        assert!(mid.error.is_some(), "{}", brief(&mid));
        assert!(explicit.error.is_some(), "{}", brief(&explicit));
        // Held: the perturbation grows no more than in the explicit runs at ½× their limit
        // (growth 2–3, docs/ib.md §8).
        assert!(bounded(&o) && o.growth < 3.0, "{factor}: {}", brief(&o));
    }
}

#[test]
fn stiff_limit_of_a_curve_with_holders_holds_at_half_and_is_caught_at_twice() {
    // The binding limit is the soft half's explicit springs (c_s = 1e3), ten times the
    // holders' explicit limit.
    let (limit, reason) = stiff_binding_of(half_holder_circle(), None);
    let expect = ibvessel::ib::stability::target_dt(1e3, &ctx());
    assert!((limit - expect).abs() < 1e-12 * expect, "{limit} {reason}");
    let run = |f: f64| {
        circle_run_with(
            IbScheme::Stiff,
            half_holder_circle(),
            None,
            f * limit,
            400,
            |_| {},
        )
    };
    let (half, twice) = (run(0.5), run(2.0));
    println!(
        "{reason} = {limit:.3e}\n  ½×: {}\n  2×: {}",
        brief(&half),
        brief(&twice)
    );
    assert!(bounded(&half), "{}", brief(&half));
    assert!(twice.error.is_some(), "{}", brief(&twice));
}

#[test]
fn implicit_damping_is_stable_far_beyond_the_explicit_limit() {
    // Measurement knob, off in the scheme (it scales the damping of every mode by
    // 1/(1 + γc_r), docs/ib.md §12): its stability at several × m_f/c_r.
    let coeffs = SegmentCoefficients {
        target: 10.0,
        damping: 100.0,
        bending: 1e-2,
        ..Default::default()
    };
    let limit = ibvessel::ib::stability::damping_dt(100.0, &ctx());
    let c = || test_circle().with_uniform(coeffs.clone());
    for factor in [4.0, 16.0] {
        let dt = factor * limit;
        let explicit = circle_run_with(IbScheme::Stiff, c(), None, dt, 200, |_| {});
        let implicit = circle_run_with(IbScheme::Stiff, c(), None, dt, 400, |ib| {
            ib.stiff.iter_mut().for_each(|w| w.implicit_damping = true)
        });
        println!(
            "{factor}× m_f/c_r = {limit:.3e}: explicit damping {}\n  implicit {}",
            brief(&explicit),
            brief(&implicit)
        );
        assert!(explicit.error.is_some(), "{}", brief(&explicit));
        assert!(bounded(&implicit), "{factor}: {}", brief(&implicit));
    }
}

#[test]
fn damping_on_the_massive_points_is_stable_where_explicit_damping_blows_up() {
    // A wall with mass under the penalty method: `stiff` integrates the damping with the
    // massive points (docs/ib.md §12), so `m_f/c_r` no longer binds; midpoint keeps it
    // explicit on the massless points. A weak tether, no bending: damping is the only stiff
    // term (the penalty's fluid side 2√(m_f/K) is ≈ 100× m_f/c_r).
    let (c_r, k) = (1000.0, 1e4);
    let coeffs = SegmentCoefficients {
        target: 10.0,
        damping: c_r,
        mass: 1.0,
        ..Default::default()
    };
    let limit = ibvessel::ib::stability::damping_dt(c_r, &ctx());
    let (binding, reason) = stiff_binding(&coeffs, Some(k));
    println!("m_f/c_r = {limit:.3e}; stiff binding {binding:.3e} ({reason})");
    assert!(!reason.contains("damping"), "{reason}");
    assert!(binding > 30.0 * limit, "{binding} vs {limit}");
    let explicit = circle_run(
        IbScheme::Midpoint,
        coeffs.clone(),
        Some(k),
        4.0 * limit,
        200,
    );
    println!("midpoint at 4× m_f/c_r: {}", brief(&explicit));
    assert!(explicit.error.is_some(), "{}", brief(&explicit));
    for factor in [4.0, 16.0] {
        let carried = circle_run(
            IbScheme::Stiff,
            coeffs.clone(),
            Some(k),
            factor * limit,
            400,
        );
        println!("stiff at {factor}× m_f/c_r: {}", brief(&carried));
        assert!(bounded(&carried), "{factor}: {}", brief(&carried));
    }
    // ½× / 2× of what `check` reports under stiff for this wall (the penalty's fluid side and
    // the tether combined).
    let half = circle_run(IbScheme::Stiff, coeffs.clone(), Some(k), 0.5 * binding, 400);
    let twice = circle_run(IbScheme::Stiff, coeffs, Some(k), 2.0 * binding, 400);
    println!("½×: {}\n2×: {}", brief(&half), brief(&twice));
    assert!(bounded(&half), "{}", brief(&half));
    assert!(twice.error.is_some(), "{}", brief(&twice));
}

/// A pressurised ring (docs/ib.md §10): R = 0.9 tied by target springs c_s = 7e5 to a
/// reference of radius 0.87, bending c_b = 40, in the periodic 4 cm box (ρ = 1.05,
/// μ = 0.04, cosine kernel, ds = h/2), fluid at rest. Returns the mean radius √(A/π) after
/// `t_end` (or the error).
fn ring_radius(
    n: usize,
    scheme: IbScheme,
    dt: f64,
    t_end: f64,
    implicit_target: bool,
) -> Result<f64, String> {
    ring_run(n, scheme, dt, t_end, implicit_target, 0.0).map(|x| {
        let c = Curve::from_points("r", x, true);
        (c.enclosed_area(&c.x).abs() / std::f64::consts::PI).sqrt()
    })
}

/// The ring of [`ring_radius`] with an elliptic (n = 2) perturbation of amplitude `a2` (cm)
/// on the initial shape; returns the final positions.
fn ring_run(
    n: usize,
    scheme: IbScheme,
    dt: f64,
    t_end: f64,
    implicit_target: bool,
    a2: f64,
) -> Result<Vec<[f64; 2]>, String> {
    let l = 4.0;
    let h = l / n as f64;
    let (mut fluid, bc) = periodic_box(n, l, 1.05, 0.04);
    let shape = Curve::circle("ring", [2.0, 2.0], 0.9, 0.5 * h);
    let mut c = shape.with_uniform(SegmentCoefficients {
        target: 7e5,
        bending: 40.0,
        ..Default::default()
    });
    let shrink = 0.87 / 0.9;
    for z in c.z.iter_mut() {
        *z = [2.0 + (z[0] - 2.0) * shrink, 2.0 + (z[1] - 2.0) * shrink];
    }
    for x in c.x.iter_mut() {
        let (dx, dy) = (x[0] - 2.0, x[1] - 2.0);
        let th = dy.atan2(dx);
        let r = 1.0 + a2 * (2.0 * th).cos() / 0.9;
        *x = [2.0 + dx * r, 2.0 + dy * r];
    }
    let s = Structure::new(c, None);
    let mut ib = IbSystem::new(
        vec![s],
        KernelKind::Cosine4,
        scheme,
        &fluid,
        &SolverParams::default(),
    )
    .expect("ib");
    if let Some(w) = ib.stiff.first_mut() {
        w.implicit_target = implicit_target;
    }
    scale_assumed_mass(&mut ib);
    let steps = (t_end / dt).round() as usize;
    for _ in 0..steps {
        ib.step(&mut fluid, dt, &bc, None)
            .map_err(|e| e.to_string())?;
    }
    Ok(ib.structures[0].curve.x.clone())
}

/// Exploration (not a check): `IB_STIFF_SWEEP=circle|ring` prints stability and radii over a
/// range of steps. `cargo test --release --test ib_stiff -- --ignored --nocapture sweep`.
#[test]
#[ignore]
fn sweep() {
    let what = std::env::var("IB_STIFF_SWEEP").unwrap_or_default();
    let factors: Vec<f64> = std::env::var("IB_STIFF_FACTORS")
        .unwrap_or("1,2,4,8,16,32,64".into())
        .split(',')
        .map(|s| s.parse().unwrap())
        .collect();
    let scheme = match std::env::var("IB_STIFF_SCHEME").as_deref() {
        Ok("midpoint") => IbScheme::Midpoint,
        _ => IbScheme::Stiff,
    };
    if what == "circle" {
        let cb: f64 = std::env::var("IB_STIFF_CB").map_or(1e-2, |s| s.parse().unwrap());
        let cs: f64 = std::env::var("IB_STIFF_CS").map_or(0.0, |s| s.parse().unwrap());
        let coeffs = SegmentCoefficients {
            bending: cb,
            target: cs,
            ..Default::default()
        };
        let lb = ibvessel::ib::stability::bending_dt(cb.max(1e-300), &ctx());
        let lt = ibvessel::ib::stability::target_dt(cs.max(1e-300), &ctx());
        println!("bending limit {lb:.3e}, target limit {lt:.3e}");
        for f in factors {
            let steps = std::env::var("IB_STIFF_STEPS").map_or(400, |s| s.parse().unwrap());
            let o = circle_run(scheme, coeffs.clone(), None, f * lb, steps);
            println!(
                "{scheme:?} {f}× bending limit (dt {:.3e}): {}",
                f * lb,
                brief(&o)
            );
        }
    } else if what == "ring" {
        let n: usize = std::env::var("IB_STIFF_N").map_or(64, |s| s.parse().unwrap());
        let t_end: f64 = std::env::var("IB_STIFF_T").map_or(0.04, |s| s.parse().unwrap());
        let it = std::env::var("IB_STIFF_IMPLICIT_TARGET").is_ok();
        for dt in factors {
            let r = ring_radius(n, scheme, dt, t_end, it);
            println!("ring n {n} {scheme:?} dt {dt:.3e} implicit target {it}: {r:?}");
        }
    }
}
