//! A quiescent circle and a relaxing membrane: rest, relaxation, and the time order.

use super::*;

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
