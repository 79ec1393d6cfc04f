//! Unit tests of `kernels.rs`.

use super::*;

/// A small deterministic generator so the tests need no extra dependency.
fn lcg(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

/// Discrete sums over all nodes j of f(r − j) φ(r − j) for a point at s.
fn sums(k: &dyn Kernel, s: f64) -> [f64; 7] {
    let mut out = [0.0; 7];
    for j in -16i32..=16 {
        let d = s - j as f64;
        let p = k.phi(d);
        out[0] += p;
        if j.rem_euclid(2) == 0 {
            out[1] += p;
        } else {
            out[2] += p;
        }
        out[3] += d * p;
        out[4] += d * d * p;
        out[5] += d * d * d * p;
        out[6] += p * p;
    }
    out
}

#[test]
fn weights_match_phi_and_support() {
    let mut st = 1;
    for kind in KernelKind::SCENE {
        let k = kind.kernel();
        let w = k.support();
        assert!(w <= MAX_SUPPORT);
        let half = 0.5 * w as f64;
        assert_eq!(k.phi(half), 0.0, "{}", k.name());
        assert_eq!(k.phi(-half), 0.0, "{}", k.name());
        assert_eq!(k.phi(half + 1e-9), 0.0, "{}", k.name());
        assert!(k.phi(half - 1e-3) >= 0.0 || kind == KernelKind::Bao6);
        for _ in 0..2000 {
            let s = 40.0 * lcg(&mut st) - 20.0;
            let (i0, r0) = stencil_start(s, w);
            let mut ww = [0.0; MAX_SUPPORT];
            k.weights(r0, &mut ww);
            for (m, wm) in ww.iter().take(w).enumerate() {
                let j = i0 + m as isize;
                let p = k.phi(s - j as f64);
                assert!(
                    (p - wm).abs() < 1e-14,
                    "{} s={s} m={m}: {p} vs {wm}",
                    k.name()
                );
            }
            // Nodes outside the stencil carry no weight.
            assert_eq!(k.phi(s - (i0 - 1) as f64), 0.0, "{} s={s}", k.name());
            assert_eq!(
                k.phi(s - (i0 + w as isize) as f64),
                0.0,
                "{} s={s}",
                k.name()
            );
        }
    }
}

#[test]
fn moment_conditions_hold_where_promised_and_fail_elsewhere() {
    let mut st = 7;
    for kind in KernelKind::SCENE {
        let k = kind.kernel();
        let p = k.moments();
        let mut max_dev = [0.0f64; 7];
        let first = sums(k, 0.0);
        for _ in 0..5000 {
            let s = 20.0 * lcg(&mut st) - 10.0;
            let v = sums(k, s);
            let targets = [
                1.0,
                0.5,
                0.5,
                0.0,
                p.second_moment.unwrap_or(first[4]),
                0.0,
                p.sum_of_squares.unwrap_or(first[6]),
            ];
            for q in 0..7 {
                max_dev[q] = max_dev[q].max((v[q] - targets[q]).abs());
            }
        }
        println!(
            "{:8} unity {:.1e} even {:.1e} odd {:.1e} m1 {:.1e} m2 {:.1e} (K={:?}) m3 {:.1e} sq {:.1e} (C={:?})",
            k.name(),
            max_dev[0],
            max_dev[1],
            max_dev[2],
            max_dev[3],
            max_dev[4],
            p.second_moment,
            max_dev[5],
            max_dev[6],
            p.sum_of_squares
        );
        let promised = [
            p.partition_of_unity,
            p.even_odd,
            p.even_odd,
            p.first_moment,
            p.second_moment.is_some(),
            p.third_moment,
            p.sum_of_squares.is_some(),
        ];
        for q in 0..7 {
            if promised[q] {
                assert!(
                    max_dev[q] < 1e-14,
                    "{} condition {q}: {}",
                    k.name(),
                    max_dev[q]
                );
            } else {
                // The table must not under-promise either: a condition left out really fails.
                assert!(
                    max_dev[q] > 1e-6,
                    "{} condition {q} holds but is not listed",
                    k.name()
                );
            }
        }
    }
}

#[test]
fn bao6_constants_and_smoothness() {
    let b = bao6();
    let (k2, c) = b.constants();
    println!("bao6: K = {k2:.15}, C = {c:.15}");
    assert!((k2 - 0.714075092976608).abs() < 1e-12);
    // Joins between the polynomial/root pieces are at the integers: compare one-sided
    // derivatives (up to the third) from the left and the right.
    let h = 1e-3;
    let d = |f: &dyn Fn(f64) -> f64, x: f64, sgn: f64, order: usize| -> f64 {
        let g = |m: f64| f(x + sgn * m * h);
        let v = match order {
            1 => (-3.0 * g(0.0) + 4.0 * g(1.0) - g(2.0)) / (2.0 * h),
            2 => (2.0 * g(0.0) - 5.0 * g(1.0) + 4.0 * g(2.0) - g(3.0)) / (h * h),
            _ => {
                (-2.5 * g(0.0) + 9.0 * g(1.0) - 12.0 * g(2.0) + 7.0 * g(3.0) - 1.5 * g(4.0))
                    / (h * h * h)
            }
        };
        v * sgn.powi(order as i32)
    };
    let fb = |r: f64| b.phi(r);
    let fp = |r: f64| Peskin4.phi(r);
    for x in [0.0, 1.0, 2.0, 3.0] {
        for order in 1..=3 {
            let jump = (d(&fb, x, 1.0, order) - d(&fb, x, -1.0, order)).abs();
            println!("bao6 derivative {order} jump at {x}: {jump:.2e}");
            assert!(
                jump < 2e-2,
                "bao6 derivative {order} jumps by {jump} at {x}"
            );
        }
    }
    // The check can fail: Peskin's 4-point kernel is only C¹ and its second derivative jumps.
    let jump = (d(&fp, 1.0, 1.0, 2) - d(&fp, 1.0, -1.0, 2)).abs();
    assert!(jump > 0.5, "peskin4 second-derivative jump {jump}");
}

#[test]
fn serde_names() {
    let names: Vec<String> = KernelKind::SCENE
        .iter()
        .map(|k| serde_json::to_string(k).unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "\"cosine4\"",
            "\"peskin4\"",
            "\"roma3\"",
            "\"bao6\"",
            "\"linear\"",
            "\"composite_bspline\""
        ]
    );
    for k in KernelKind::SCENE {
        assert_eq!(
            format!("\"{}\"", k.kernel().name()),
            serde_json::to_string(&k).unwrap()
        );
    }
}

/// The composite kernel's two 1-D pieces: cubic B₃ along a component's own axis, quadratic B₂
/// across; each a partition of unity on the 4-node stencil (B₂ zero on its far node), and
/// B₃′(t) = B₂(t + ½) − B₂(t − ½), the identity that makes its interpolant divergence-free.
#[test]
fn composite_bspline_pieces() {
    let k = CompositeBspline;
    let mut st = 5;
    for _ in 0..2000 {
        let s = 20.0 * lcg(&mut st) - 10.0;
        let (_, r0) = stencil_start(s, 4);
        let (mut n, mut t) = ([0.0; MAX_SUPPORT], [0.0; MAX_SUPPORT]);
        k.component_weights(true, r0, &mut n);
        k.component_weights(false, r0, &mut t);
        assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!((t.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        for (m, w) in n.iter().take(4).enumerate() {
            assert!((w - k.phi(r0 - m as f64)).abs() < 1e-15);
        }
        let x = 4.0 * lcg(&mut st) - 2.0;
        let e = 1e-6;
        let slope = (bspline3(x + e) - bspline3(x - e)) / (2.0 * e);
        assert!(
            (slope - (bspline2(x + 0.5) - bspline2(x - 0.5))).abs() < 1e-8,
            "{x}"
        );
    }
}

/// The libm-free floor equals `floor() as isize` everywhere a stencil can start, at the
/// integers, next to them and beyond the representable range.
#[test]
fn floor_to_isize_matches_floor() {
    let mut st = 7u64;
    let mut xs = vec![0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 1e300, -1e300, f64::NAN];
    xs.extend([
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::EPSILON,
        -f64::EPSILON,
    ]);
    for k in -40..=40 {
        let i = k as f64;
        xs.extend([i, i + 1e-13, i - 1e-13, i + 0.5]);
    }
    for _ in 0..10_000 {
        xs.push(2000.0 * (lcg(&mut st) - 0.5));
    }
    for x in xs {
        assert_eq!(floor_to_isize(x), x.floor() as isize, "x = {x:e}");
    }
}

/// The two components' weights from `staggered_weights` against one `component_weights` each,
/// at random points and at the nodes and half-nodes themselves (where the pair's second
/// stencil may start at either of two nodes): the largest difference. The points are dyadic
/// (multiples of 2⁻²⁰), so `s ± ½` and both `r0` are exact and what remains is the pair's own
/// round-off; in a run the position's rounding in `(x − origin)/h` (an ulp of s) differs
/// between the components as much as this.
fn staggered_pair_error(k: &dyn Kernel, normal_first: bool) -> f64 {
    let w = k.support();
    let mut state = 7;
    let mut worst: f64 = 0.0;
    let dyadic = |x: f64| (x * 1048576.0).round() / 1048576.0;
    let mut points: Vec<f64> = (0..4000)
        .map(|_| dyadic(40.0 * lcg(&mut state) - 20.0))
        .collect();
    points.extend((-8..=8).map(|n| 0.5 * n as f64));
    for s in points {
        for shift in [-0.5, 0.5] {
            let (_, ra) = stencil_start(s, w);
            let (_, rb) = stencil_start(s + shift, w);
            let (mut a, mut b) = ([0.0; MAX_SUPPORT], [0.0; MAX_SUPPORT]);
            k.staggered_weights((normal_first, ra, &mut a), (!normal_first, rb, &mut b));
            let (mut a1, mut b1) = ([0.0; MAX_SUPPORT], [0.0; MAX_SUPPORT]);
            k.component_weights(normal_first, ra, &mut a1);
            k.component_weights(!normal_first, rb, &mut b1);
            for m in 0..w {
                worst = worst.max((a[m] - a1[m]).abs()).max((b[m] - b1[m]).abs());
            }
        }
    }
    worst
}

#[test]
fn the_staggered_pair_matches_two_evaluations() {
    for kind in KernelKind::ALL {
        let k = kind.kernel();
        for normal_first in [true, false] {
            let e = staggered_pair_error(k, normal_first);
            if kind == KernelKind::Cosine4 {
                // Round-off of the rotation by π/4 and of sin_cos (weights ≤ ½, ulp 5.6e-17).
                assert!(e <= f64::EPSILON, "{kind:?}: {e:e}");
            } else {
                assert_eq!(e, 0.0, "{kind:?}: the default evaluates each component");
            }
        }
    }
}
