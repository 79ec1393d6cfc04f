//! Unit tests of the stiff scheme's local pieces: the implicit massive points, the bending
//! filter, the holders' implicit springs, the damping knob and the limits that remain.

use super::*;
use crate::ib::forces::{Bending, LagrangianForce};

fn massive_point(m: f64, k: f64) -> (Curve, PenaltyMass) {
    let c = Curve::circle("c", [0.0, 0.0], 1.0, 0.5).with_uniform(SegmentCoefficients {
        mass: m,
        ..Default::default()
    });
    let p = PenaltyMass::from_curve(&c, k).unwrap();
    (c, p)
}

/// `M ÿ = −K y` with X fixed, from y = a, ẏ = 0, for `steps` steps: the largest error
/// against the exact `a cos ωt` and the largest |y|/a.
fn oscillator(m: f64, k: f64, dt: f64, steps: usize) -> (f64, f64) {
    let (c, mut p) = massive_point(m, k);
    let a = 1e-3;
    p.y[0][0] += a;
    let omega = (k / m).sqrt();
    let wall = StiffWall::new(&c, Some(&p), 1.0);
    let (mut err, mut amp) = (0.0f64, 0.0f64);
    for s in 1..=steps {
        p.predict_half(dt);
        advance_penalty(&mut p, &wall, &c.x, dt);
        let y = p.y[0][0] - c.x[0][0];
        err = err.max((y - a * (omega * s as f64 * dt).cos()).abs() / a);
        amp = amp.max(y.abs() / a);
    }
    (err, amp)
}

#[test]
fn implicit_massive_point_converges_to_the_exact_oscillator_at_second_order() {
    let (m, k) = (1.06f64, 1e6);
    let period = std::f64::consts::TAU * (m / k).sqrt();
    // Two periods at 50, 100, 200 steps per period.
    let errs: Vec<f64> = [50, 100, 200]
        .iter()
        .map(|&n| oscillator(m, k, period / n as f64, 2 * n).0)
        .collect();
    println!("implicit midpoint oscillator errors {errs:?}");
    assert!(errs[0] < 2e-2, "{errs:?}");
    for w in errs.windows(2) {
        assert!((w[0] / w[1] - 4.0).abs() < 0.2, "order: {errs:?}");
    }
}

/// `M ÿ = −K y − c_r ẏ` with X fixed, from y = a, ẏ = 0, the damping carried by the massive
/// point: the largest error against the exact damped solution over `steps` steps.
fn damped_oscillator(m: f64, k: f64, c_r: f64, dt: f64, steps: usize) -> f64 {
    let c = Curve::circle("c", [0.0, 0.0], 1.0, 0.5).with_uniform(SegmentCoefficients {
        mass: m,
        damping: c_r,
        ..Default::default()
    });
    let mut p = PenaltyMass::from_curve(&c, k).unwrap();
    let wall = StiffWall::new(&c, Some(&p), 1.0);
    let a = 1e-3;
    p.y[0][0] += a;
    // Underdamped: y = a e^{−ζt}(cos ωt + (ζ/ω) sin ωt), ζ = c_r/(2M), ω² = K/M − ζ².
    let zeta = c_r / (2.0 * m);
    let omega = (k / m - zeta * zeta).sqrt();
    let exact =
        |t: f64| a * (-zeta * t).exp() * ((omega * t).cos() + zeta / omega * (omega * t).sin());
    let mut err = 0.0f64;
    for s in 1..=steps {
        p.predict_half(dt);
        advance_penalty(&mut p, &wall, &c.x, dt);
        let y = p.y[0][0] - c.x[0][0];
        err = err.max((y - exact(s as f64 * dt)).abs() / a);
    }
    err
}

#[test]
fn damping_carried_by_the_massive_points_is_second_order_and_stable_at_any_dt() {
    let (m, k, c_r) = (1.06f64, 1e6, 400.0);
    let period = std::f64::consts::TAU * (m / k).sqrt();
    let errs: Vec<f64> = [50, 100, 200]
        .iter()
        .map(|&n| damped_oscillator(m, k, c_r, period / n as f64, 2 * n))
        .collect();
    println!("damped implicit midpoint errors {errs:?}");
    assert!(errs[0] < 2e-2, "{errs:?}");
    for w in errs.windows(2) {
        assert!((w[0] / w[1] - 4.0).abs() < 0.3, "order: {errs:?}");
    }
    // Far beyond 2M/c_r (the explicit damping limit of the massive point) and the
    // oscillator's: the amplitude only decays.
    for dt in [10.0 * 2.0 * m / c_r, 1e3 * period] {
        assert!(damped_oscillator(m, k, c_r, dt, 200) < 1.0 + 1e-9, "{dt}");
    }
}

#[test]
fn damping_moves_to_the_massive_points_and_leaves_the_limit_of_massless_ones() {
    let c = Curve::circle("c", [0.0, 0.0], 1.0, 0.1);
    let n = c.len();
    let half = n / 2;
    let mut c = c.with_uniform(SegmentCoefficients {
        mass: 1.0,
        damping: 500.0,
        ..Default::default()
    });
    // Half the points without mass: their damping stays explicit.
    let mass = c.mass.as_mut().unwrap();
    mass[half..].fill(0.0);
    let p = PenaltyMass::from_curve(&c, 1e6).unwrap();
    let carried = carried_damping(&c, Some(&p));
    assert_eq!(carried[..half], vec![500.0; half][..]);
    assert!(carried[half..].iter().all(|&x| x == 0.0));
    let ctx = StabilityContext {
        density: 1.0,
        h: 0.1,
        kernel: KernelKind::Peskin4,
        ds_min: 0.1,
    };
    let limit = explicit_damping_limit(&c, Some(&p), &ctx).expect("massless damped points");
    assert!((limit.dt - damping_dt(500.0, &ctx)).abs() < 1e-15);
    // Every point massive: no damping limit; no penalty at all: all of it explicit.
    c.mass.as_mut().unwrap().fill(1.0);
    let p = PenaltyMass::from_curve(&c, 1e6).unwrap();
    assert!(explicit_damping_limit(&c, Some(&p), &ctx).is_none());
    assert!(explicit_damping_limit(&c, None, &ctx).is_some());
    assert!(carried_damping(&c, None).is_empty());
}

#[test]
fn implicit_massive_point_keeps_its_amplitude_far_beyond_the_explicit_limit() {
    let (m, k) = (1.06f64, 1e6);
    let leapfrog = 2.0 * (m / k).sqrt();
    for factor in [0.5, 3.0, 30.0, 300.0] {
        let (_, amp) = oscillator(m, k, factor * leapfrog, 500);
        // The implicit midpoint rule conserves the oscillator's energy exactly.
        assert!(amp <= 1.0 + 1e-9, "{factor}: {amp}");
        assert!(amp > 0.5, "{factor}: {amp}");
    }
    // The explicit drift–kick–drift at 3× blows up (the test can fail).
    let (c, mut p) = massive_point(m, k);
    p.y[0][0] += 1e-3;
    for _ in 0..100 {
        p.predict_half(3.0 * leapfrog);
        p.advance(&c.x, 3.0 * leapfrog);
    }
    assert!(p.max_separation(&c.x) > 1.0);
}

#[test]
fn fluid_gets_the_impulse_the_massive_points_lose() {
    // Undamped, all of it; damped, all but the damping's impulse `Δt c_r V̄` (to the tissue).
    for c_r in [0.0, 300.0] {
        let (m, k, dt) = (1.06, 1e6, 1e-2);
        let c = Curve::circle("c", [0.0, 0.0], 1.0, 0.5).with_uniform(SegmentCoefficients {
            mass: m,
            damping: c_r,
            ..Default::default()
        });
        let mut p = PenaltyMass::from_curve(&c, k).unwrap();
        p.y[3] = [p.y[3][0] + 1e-3, p.y[3][1] - 2e-3];
        p.vy[3] = [0.5, 0.1];
        let mut wall = StiffWall::new(&c, Some(&p), 1.0);
        p.predict_half(dt);
        let mut f = vec![[0.0; 2]; c.len()];
        p.accumulate(&c, &c.x, &c.x, &mut f);
        // The explicit damping on the (still) wall points adds nothing here.
        let still = vec![[0.0; 2]; c.len()];
        wall.correct_forces(&c, Some(&p), &c.x, &still, &mut f, dt)
            .unwrap();
        let v0 = p.vy[3];
        advance_penalty(&mut p, &wall, &c.x, dt);
        for d in 0..2 {
            let lost = m * (v0[d] - p.vy[3][d]) - dt * c_r * 0.5 * (v0[d] + p.vy[3][d]);
            assert!(
                (lost - dt * f[3][d]).abs() < 1e-12 * lost.abs().max(1e-6),
                "c_r = {c_r}: {lost} vs {}",
                dt * f[3][d]
            );
        }
    }
}

fn bending_curve(closed: bool, n: usize) -> Curve {
    let c = if closed {
        Curve::circle("c", [0.0, 0.0], 1.0, std::f64::consts::TAU / n as f64)
    } else {
        Curve::from_polyline("o", &[[0.0, 0.0], [0.0, 1.0]], 1.0 / (n - 1) as f64, false)
    };
    c.with_uniform(SegmentCoefficients {
        bending: 40.0,
        ..Default::default()
    })
}

#[test]
fn bending_filter_keeps_smooth_loads_and_total_force_and_damps_the_saw_tooth() {
    let dt = 1e-4;
    // Open line: loads linear in arclength are in the null space of B.
    let c = bending_curve(false, 41);
    let mut w = StiffWall::new(&c, None, 0.02);
    let load: Vec<[f64; 2]> = (0..c.len()).map(|k| [3.0 + 0.5 * k as f64, -2.0]).collect();
    let mut f = load.clone();
    w.filter("o", &mut f, dt).unwrap();
    for (a, b) in f.iter().zip(&load) {
        assert!(
            (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9,
            "{a:?} {b:?}"
        );
    }
    // Closed circle: the saw-tooth is an eigenvector of B, eigenvalue 16 c_b/ds⁴.
    let c = bending_curve(true, 64);
    let mut w = StiffWall::new(&c, None, 0.02);
    let ds = c.ds[0];
    let saw: Vec<[f64; 2]> = (0..64)
        .map(|k| if k % 2 == 0 { [1.0, 0.5] } else { [-1.0, -0.5] })
        .collect();
    let mut f = saw.clone();
    w.filter("c", &mut f, dt).unwrap();
    let g = 1.0 - 4.0 * w.mobility_smoothing;
    let expect = 1.0 / (1.0 + w.beta(dt) * g * g * 16.0 * 40.0 / ds.powi(4));
    assert!(expect < 0.96, "{expect}"); // a real damping at this dt
    for (a, b) in f.iter().zip(&saw) {
        assert!(
            (a[0] - expect * b[0]).abs() < 1e-10 * expect,
            "{a:?} {b:?} {expect}"
        );
    }
    // Any load: Σ F Δs is unchanged, and F − βBF_new = F_old.
    let mut f: Vec<[f64; 2]> = (0..64)
        .map(|k| [(0.7 * k as f64).sin(), (1.9 * k as f64).cos()])
        .collect();
    let before = f.clone();
    w.filter("c", &mut f, dt).unwrap();
    let tot = |f: &[[f64; 2]]| {
        f.iter()
            .zip(&c.ds)
            .fold([0.0, 0.0], |t, (v, d)| [t[0] + v[0] * d, t[1] + v[1] * d])
    };
    let (t0, t1) = (tot(&before), tot(&f));
    assert!((t0[0] - t1[0]).abs() < 1e-12 && (t0[1] - t1[1]).abs() < 1e-12);
    // With the local mobility, B F is −(bending force) of F read as positions: check
    // (I + βB)F_new = F_old.
    let mut w = StiffWall::new(&c, None, 0.02);
    w.mobility_smoothing = 0.0;
    let mut f = before.clone();
    w.filter("c", &mut f, dt).unwrap();
    let mut bf = vec![[0.0; 2]; 64];
    Bending::from_curve(&c)
        .unwrap()
        .accumulate(&c, &f, &f, &mut bf);
    for k in 0..64 {
        for d in 0..2 {
            let lhs = f[k][d] - w.beta(dt) * bf[k][d];
            assert!((lhs - before[k][d]).abs() < 1e-9, "{k} {d}");
        }
    }
}

#[test]
fn holders_springs_are_implicit_and_the_walls_stay_explicit() {
    // An open line, no bending: the first half holders (c_s = 7e7), the rest a wall.
    let c = Curve::from_polyline("o", &[[0.0, 0.0], [0.0, 1.0]], 0.05, false);
    let n = c.len();
    let seg = |range, holder| crate::ib::curve::CurveSegment {
        name: "s".into(),
        range,
        coeffs: SegmentCoefficients {
            target: 7e7,
            holder,
            ..Default::default()
        },
    };
    let c = c
        .with_segments(vec![seg(0..n / 2, true), seg(n / 2..n, false)])
        .unwrap();
    let (dt, m_a) = (5e-5, 0.022);
    let mut w = StiffWall::new(&c, None, m_a);
    let load = vec![[1.0, -2.0]; n];
    let mut f = load.clone();
    w.filter("o", &mut f, dt).unwrap();
    // A local spring: the holders' force is scaled by 1/(1 + βc_s), the wall's untouched.
    let scale = 1.0 / (1.0 + w.beta(dt) * 7e7);
    assert!(scale < 0.5, "{scale}");
    for (k, (a, b)) in f.iter().zip(&load).enumerate() {
        let s = if k < n / 2 { scale } else { 1.0 };
        assert!((a[0] - s * b[0]).abs() < 1e-12 && (a[1] - s * b[1]).abs() < 1e-12);
    }
    // Off: the filter is the identity (no bending, no implicit spring).
    w.implicit_holders = false;
    let mut f = load.clone();
    w.filter("o", &mut f, dt).unwrap();
    assert_eq!(f, load);
    // The limit left is the wall's; a curve of holders only keeps none.
    let ctx = StabilityContext {
        density: 1.05,
        h: 4.0 / 256.0,
        kernel: crate::ib::kernels::KernelKind::Peskin4,
        ds_min: 0.05,
    };
    let l = explicit_target_limit(&c, &ctx).unwrap();
    assert_eq!(l.dt, target_dt(7e7, &ctx));
    let holders = c.clone().with_uniform(SegmentCoefficients {
        target: 7e7,
        holder: true,
        ..Default::default()
    });
    assert!(explicit_target_limit(&holders, &ctx).is_none());
    let tethered = c.with_uniform(SegmentCoefficients {
        target: 7e7,
        tethered: true,
        ..Default::default()
    });
    assert!(explicit_target_limit(&tethered, &ctx).is_none());
}

#[test]
fn implicit_damping_scales_only_the_damping_force() {
    let c = Curve::circle("c", [0.0, 0.0], 1.0, 0.5).with_uniform(SegmentCoefficients {
        damping: 8000.0,
        ..Default::default()
    });
    let n = c.len();
    let u: Vec<[f64; 2]> = (0..n).map(|k| [0.3 * k as f64, -1.0]).collect();
    let load = [5.0, 7.0]; // any other force on the wall
    let damping = crate::ib::forces::WallDamping::from_curve(&c).unwrap();
    let mut f = vec![load; n];
    damping.accumulate(&c, &c.x, &u, &mut f);
    let explicit = f.clone();
    let (dt, m_a) = (1e-4, 0.175);
    let mut w = StiffWall::new(&c, None, m_a);
    w.correct_forces(&c, None, &c.x, &u, &mut f, dt).unwrap();
    assert_eq!(f, explicit); // off in the scheme
    w.implicit_damping = true;
    w.correct_forces(&c, None, &c.x, &u, &mut f, dt).unwrap();
    let scale = 1.0 / (1.0 + w.gamma(dt) * 8000.0);
    assert!(scale < 0.35, "{scale}"); // the bias on every mode (docs/ib.md §12)
    for (fk, uk) in f.iter().zip(&u) {
        for d in 0..2 {
            let want = load[d] - 8000.0 * uk[d] * scale;
            assert!((fk[d] - want).abs() < 1e-9 * want.abs().max(1.0));
        }
    }
}

#[test]
fn stiff_limits_drop_bending_and_the_massive_side_of_the_penalty() {
    let c = bending_curve(true, 64);
    let c = c.with_uniform(SegmentCoefficients {
        bending: 40.0,
        target: 7e5,
        mass: 1.06,
        ..Default::default()
    });
    let s = Structure::new(c, Some(4e8));
    let (rho, h) = (1.05, 4.0 / 256.0);
    let limits = stiff_dt_limits(std::slice::from_ref(&s), KernelKind::Peskin4, rho, h);
    let names: Vec<&str> = limits.iter().map(|l| l.reason.as_str()).collect();
    assert!(names.iter().all(|r| !r.contains("bending")), "{names:?}");
    let mf = rho * h * 8.0 / 3.0;
    assert!(limits
        .iter()
        .any(|l| (l.dt - 2.0 * (mf / 4e8).sqrt()).abs() < 1e-15));
    assert_eq!(limits.len(), 3, "{names:?}"); // target, penalty, combined
}

fn damped_wall(closed: bool, n: usize, eps: f64) -> StiffWall {
    let mut w = StiffWall::new(&bending_curve(closed, n), None, 1.0);
    w.saw_tooth_damping = eps;
    w
}

#[test]
fn saw_tooth_damping_scales_each_mode_by_its_symbol() {
    let (n, eps) = (64, 0.1);
    let mut w = damped_wall(true, n, eps);
    // Mode m of a closed curve: θ = 2πm/n, scaled by exactly 1 − ε sin⁶(θ/2).
    for m in [1usize, 4, 16, 31, 32] {
        let theta = std::f64::consts::TAU * m as f64 / n as f64;
        let mode = |k: usize| [(theta * k as f64).cos(), 2.0 * (theta * k as f64).sin()];
        let mut u: Vec<[f64; 2]> = (0..n).map(mode).collect();
        let sum_before: [f64; 2] = u.iter().fold([0.0; 2], |a, x| [a[0] + x[0], a[1] + x[1]]);
        w.damp_saw_tooth(&mut u);
        let factor = 1.0 - eps * (theta / 2.0).sin().powi(6);
        for (k, x) in u.iter().enumerate() {
            let want = mode(k);
            assert!((x[0] - factor * want[0]).abs() < 1e-13, "m = {m}, k = {k}");
            assert!((x[1] - factor * want[1]).abs() < 1e-13, "m = {m}, k = {k}");
        }
        let sum_after: [f64; 2] = u.iter().fold([0.0; 2], |a, x| [a[0] + x[0], a[1] + x[1]]);
        for c in 0..2 {
            assert!(
                (sum_after[c] - factor * sum_before[c]).abs() < 1e-11,
                "m = {m}"
            );
        }
    }
    // The saw-tooth loses exactly ε.
    let mut saw: Vec<[f64; 2]> = (0..n).map(|k| [(-1f64).powi(k as i32), 0.5]).collect();
    w.damp_saw_tooth(&mut saw);
    for (k, x) in saw.iter().enumerate() {
        assert!((x[0] - (1.0 - eps) * (-1f64).powi(k as i32)).abs() < 1e-14);
        assert!((x[1] - 0.5).abs() < 1e-14);
    }
}

#[test]
fn saw_tooth_damping_keeps_quintics_and_the_open_ends() {
    let n = 40;
    let mut w = damped_wall(false, n, 0.1);
    let quintic = |k: usize| {
        let s = k as f64 / n as f64;
        [1.0 + s - 3.0 * s.powi(3) + 2.0 * s.powi(5), s * s]
    };
    let mut u: Vec<[f64; 2]> = (0..n).map(quintic).collect();
    w.damp_saw_tooth(&mut u);
    for (k, x) in u.iter().enumerate() {
        let want = quintic(k);
        assert!(
            (x[0] - want[0]).abs() < 1e-13 && (x[1] - want[1]).abs() < 1e-13,
            "k = {k}"
        );
    }
    // A saw-tooth is damped inside and left alone on the three end points of each side.
    let mut saw: Vec<[f64; 2]> = (0..n).map(|k| [(-1f64).powi(k as i32), 0.0]).collect();
    w.damp_saw_tooth(&mut saw);
    for (k, x) in saw.iter().enumerate() {
        let sign = (-1f64).powi(k as i32);
        let want = if (3..n - 3).contains(&k) { 0.9 } else { 1.0 };
        assert!((x[0] - want * sign).abs() < 1e-14, "k = {k}");
    }
}

#[test]
fn only_the_aligned_mobility_damps_the_saw_tooth() {
    assert_eq!(StiffMobility::Smoothed.saw_tooth_damping(), 0.0);
    assert!(StiffMobility::Aligned.saw_tooth_damping() > 0.0);
    let mut w = damped_wall(true, 16, 0.0);
    let mut saw: Vec<[f64; 2]> = (0..16).map(|k| [(-1f64).powi(k), 0.0]).collect();
    let before = saw.clone();
    w.damp_saw_tooth(&mut saw);
    assert_eq!(saw, before);
}

#[test]
fn per_point_smoothing_reduces_to_the_uniform_one_and_keeps_symmetry_and_total_force() {
    let dt = 1e-4;
    for closed in [true, false] {
        let c = bending_curve(closed, 40);
        let uniform = StiffWall::new(&c, None, 0.02);
        let mut same = StiffWall::new(&c, None, 0.02);
        same.point_smoothing = vec![uniform.mobility_smoothing; c.len()];
        let (a, b) = (uniform.matrix(dt).to_dense(), same.matrix(dt).to_dense());
        assert_eq!(a, b, "closed = {closed}");
        // Mixed weights (aligned stretch inside a smoothed curve): still symmetric, and the
        // bending part annihilates a uniform load (row sums are the diagonal Δs).
        let mut mixed = StiffWall::new(&c, None, 0.02);
        mixed.point_smoothing = (0..c.len())
            .map(|k| {
                if (10..25).contains(&k) {
                    0.25
                } else {
                    MOBILITY_SMOOTHING
                }
            })
            .collect();
        let m = mixed.matrix(dt).to_dense();
        let n = c.len();
        for i in 0..n {
            let row: f64 = (0..n).map(|j| m[[i, j]]).sum();
            assert!((row - c.ds[i]).abs() < 1e-9 * m[[i, i]], "row {i}: {row}");
            for j in 0..n {
                assert!((m[[i, j]] - m[[j, i]]).abs() <= 1e-12 * m[[i, i]].abs());
            }
        }
        assert_ne!(m, a, "the mixed weights change the operator");
    }
}

#[test]
fn aligned_keeps_the_smoothed_weight_where_a_point_shows_its_saw_tooth() {
    let visibility = [
        0.0,
        0.5 * mobility::POINT_VISIBILITY_LIMIT,
        mobility::POINT_VISIBILITY_LIMIT,
        1e-2,
        f64::NAN,
    ];
    let aligned = StiffMobility::Aligned.point_smoothing(&visibility);
    assert_eq!(
        aligned,
        [
            0.25,
            0.25,
            MOBILITY_SMOOTHING,
            MOBILITY_SMOOTHING,
            MOBILITY_SMOOTHING
        ]
    );
    let smoothed = StiffMobility::Smoothed.point_smoothing(&visibility);
    assert!(smoothed.iter().all(|&a| a == MOBILITY_SMOOTHING));
}
