//! Wall shear stress verification (docs/model.md §12): a plane channel between two straight
//! immersed walls at x = ±R in a periodic box, driven by a body force applied inside the lumen
//! only (so the exterior fluid stays at rest and the force route's exterior correction is
//! tested against ≈ 0).
//!
//! Steady Poiseuille: u_y(x) = −V(1 − x²/R²) (flowing downstream, −y) with V = fR²/(2μ), so
//! the exact WSS on both walls is τ = μ|du/dx|(±R) = 2μV/R = fR, positive by our convention
//! (the lumen flow drags the wall downstream).

use ibvessel::analysis::exact::Womersley;
use ibvessel::diagnostics::wss::{WallShear, WssSettings};
use ibvessel::diagnostics::wss_cycle::{CycleWindow, ShearCycle};
use ibvessel::fluid::{ConvectionScheme, FluidParams, FluidSolver, SolverParams, ViscousTreatment};
use ibvessel::grid::{BoundaryConditions, Grid, StaggeredVelocity};
use ibvessel::ib::curve::{Curve, SegmentCoefficients};
use ibvessel::ib::{IbScheme, IbSystem, KernelKind, Structure};

const R: f64 = 0.95;
const RHO: f64 = 1.0;
const MU: f64 = 1.0;

#[derive(Clone, Copy)]
enum Drive {
    /// Steady force of this magnitude (dyn/cm³) towards −y (`downstream`) or +y.
    Steady { f: f64, downstream: bool },
    /// A cos ωt towards −y, started from the exact Womersley solution.
    Oscillatory { a: f64, omega: f64 },
}

struct Channel {
    /// Per wall (left, right): mean over the points of τ_gradient, τ_force, τ_exterior.
    gradient: [f64; 2],
    force: [f64; 2],
    exterior: [f64; 2],
    /// Largest deviation of any point's τ_gradient from its wall's mean (uniformity).
    spread: f64,
    /// Last-cycle statistics of the gradient route, per wall: (TAWSS, mean, OSI) averaged.
    cycle: [(f64, f64, f64); 2],
    /// Oscillatory drive: over the last cycle, the largest |τ − τ_exact| of any point relative
    /// to the exact amplitude, for (gradient, force), and the exact TAWSS.
    womersley_error: (f64, f64),
    exact_tawss: f64,
}

/// The channel with `n` cells across the 4 cm box, run to `t_end`; the walls' points run
/// upwards, or downwards when `reverse`.
fn channel(n: usize, drive: Drive, cycles: f64, reverse: bool, settings: &WssSettings) -> Channel {
    let period = match drive {
        Drive::Steady { .. } => 1.0,
        Drive::Oscillatory { omega, .. } => std::f64::consts::TAU / omega,
    };
    let t_end = cycles * period;
    let h = 4.0 / n as f64;
    let ny = 8;
    let ly = ny as f64 * h;
    let grid = Grid::new([-2.0, 2.0], [0.0, ly], [n, ny], [true, true]);
    let bc = BoundaryConditions::periodic(n, ny);
    let params = FluidParams {
        density: RHO,
        viscosity: MU,
        convection: Some(ConvectionScheme::Centered),
        viscous: ViscousTreatment::CrankNicolson,
    };
    let solver = SolverParams {
        tolerance: 1e-10,
        max_cycles: 40,
        ..SolverParams::default()
    };
    let mut fluid = FluidSolver::new(grid.clone(), bc.clone(), params, solver.clone()).unwrap();
    // Start from the exact lumen profile so that only the IB's own transient has to decay.
    let mut init = StaggeredVelocity::zeros(&grid);
    let womersley = |a: f64, omega: f64| Womersley {
        radius: R,
        center: 0.0,
        amplitude: a,
        omega,
        rho: RHO,
        mu: MU,
    };
    for j in 0..=ny {
        for i in 0..n {
            let x = grid.v_face(i, j).0;
            init.v[[j + 1, i + 1]] = match drive {
                Drive::Steady { f, downstream } => {
                    let s = if downstream { -1.0 } else { 1.0 };
                    if x.abs() < R {
                        s * f * (R * R - x * x) / (2.0 * MU)
                    } else {
                        0.0
                    }
                }
                Drive::Oscillatory { a, omega } => -womersley(a, omega).v(x, 0.0),
            };
        }
    }
    fluid.set_velocity(&init);
    // Walls: stiff target springs (tangential displacement τ/c_s ≈ 2e-4 cm), spacing h/2,
    // closed through the periodic wrap so the tangent has neighbours everywhere.
    let c_s = 1e4;
    let ds = 0.5 * h;
    let m = (ly / ds).round() as usize;
    let wall = |name: &str, x: f64| {
        let mut pts: Vec<[f64; 2]> = (0..m).map(|k| [x, (k as f64 + 0.5) * ds]).collect();
        let shift = if reverse {
            pts.reverse();
            -ly
        } else {
            ly
        };
        Curve::from_points(name, pts, false)
            .with_uniform(SegmentCoefficients {
                target: c_s,
                ..Default::default()
            })
            .with_wrap_shift([0.0, shift])
    };
    let curves = [wall("left", -R), wall("right", R)];
    let mut shear: Vec<WallShear> = (0..2)
        .map(|w| WallShear::new(&curves[w], 0..m, [0.0, -1.0], &curves[1 - w].z))
        .collect();
    let kind = KernelKind::Cosine4;
    let mut ib = IbSystem::new(
        curves
            .into_iter()
            .map(|c| Structure::new(c, None))
            .collect(),
        kind,
        IbScheme::Midpoint,
        &fluid,
        &solver,
    )
    .unwrap();
    let m_f = RHO * ibvessel::ib::stability::effective_width_cells(4) * h;
    let dt_max = 0.4 * ibvessel::ib::stability::oscillator_dt(c_s, m_f);
    // The step also resolves the period (CN's phase error (ωΔt)²/12 < 1e-4).
    let steps = (t_end / dt_max.min(0.01).min(period / 300.0)).ceil() as usize;
    let dt = t_end / steps as f64;
    // The body force on the v-faces, weighted by the fraction of each face's cell inside the
    // lumen, so the total force per unit length is exactly 2R·f whatever R/h is.
    let inside = |x: f64| ((R - (x.abs() - 0.5 * h)) / h).clamp(0.0, 1.0);
    let mut force = StaggeredVelocity::zeros(&grid);
    let window = CycleWindow::last_of(t_end, period);
    // Exact Womersley WSS: the lumen flows towards −y, u·t = w.v; on the right wall
    // f(s) = w.v(R − s), so τ = −μ w.v'(R) (the left wall's by symmetry), from the complex
    // amplitude V'(R) by a central difference of the closed form.
    let exact_tau = |t: f64| match drive {
        Drive::Oscillatory { a, omega } => {
            let w = womersley(a, omega);
            let e = 1e-6;
            let (p, m) = (w.amplitude_at(R + e), w.amplitude_at(R - e));
            let (re, im) = ((p.re - m.re) / (2.0 * e), (p.im - m.im) / (2.0 * e));
            -MU * (re * (omega * t).cos() - im * (omega * t).sin())
        }
        Drive::Steady { .. } => f64::NAN,
    };
    let amplitude = (0..200)
        .map(|k| exact_tau(k as f64 * period / 200.0).abs())
        .fold(0.0, f64::max);
    let mut womersley_error = (0.0f64, 0.0f64);
    let mut stats = [ShearCycle::new(window, m), ShearCycle::new(window, m)];
    let evaluate = |ib: &IbSystem, fluid: &mut FluidSolver, shear: &mut [WallShear]| {
        fluid.fill_velocity_ghosts();
        for (w, s) in shear.iter_mut().enumerate() {
            let st = &ib.structures[w];
            s.evaluate(
                settings,
                &grid,
                &ib.transfer,
                ib.kernel.kernel(),
                &fluid.vel,
                &st.curve,
                st.last_force(),
            );
        }
    };
    for step in 0..steps {
        let t = step as f64 * dt;
        let fy = match drive {
            Drive::Steady { f, downstream } => {
                if downstream {
                    -f
                } else {
                    f
                }
            }
            Drive::Oscillatory { a, omega } => -a * (omega * (t + 0.5 * dt)).cos(),
        };
        for j in 0..=ny {
            for i in 0..n {
                force.v[[j + 1, i + 1]] = fy * inside(grid.v_face(i, j).0);
            }
        }
        ib.step(&mut fluid, dt, &bc, Some(&force)).unwrap();
        if (step + 1) % 4 == 0 || step + 1 == steps {
            evaluate(&ib, &mut fluid, &mut shear);
            let t1 = (step + 1) as f64 * dt;
            for w in 0..2 {
                stats[w].add(t1, &shear[w].gradient);
            }
            if t1 >= window.start - 1e-9 && matches!(drive, Drive::Oscillatory { .. }) {
                let ex = exact_tau(t1);
                for s in &shear {
                    for (g, f) in s.gradient.iter().zip(&s.force) {
                        womersley_error.0 = womersley_error.0.max((g - ex).abs() / amplitude);
                        womersley_error.1 = womersley_error.1.max((f - ex).abs() / amplitude);
                    }
                }
            }
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let mut out = Channel {
        gradient: [0.0; 2],
        force: [0.0; 2],
        exterior: [0.0; 2],
        spread: 0.0,
        cycle: [(0.0, 0.0, 0.0); 2],
        womersley_error,
        exact_tawss: 2.0 * amplitude / std::f64::consts::PI,
    };
    for w in 0..2 {
        let s = &shear[w];
        out.gradient[w] = mean(&s.gradient);
        out.force[w] = mean(&s.force);
        out.exterior[w] = mean(&s.exterior);
        let g = out.gradient[w];
        out.spread = s
            .gradient
            .iter()
            .fold(out.spread, |a, v| a.max((v - g).abs()));
        let c = &stats[w];
        out.cycle[w] = (mean(&c.tawss()), mean(&c.mean()), mean(&c.osi()));
    }
    out
}

/// Plain settings with the given sample distances (in h) and anchoring.
fn settings(distances: [f64; 3], anchor: bool) -> WssSettings {
    WssSettings {
        distances,
        anchor_wall_velocity: anchor,
        ..WssSettings::new(MU)
    }
}

const STEADY: Drive = Drive::Steady {
    f: 2.0,
    downstream: true,
};

#[test]
fn poiseuille_wss_both_routes() {
    // τ = fR = 1.9 dyn/cm². Both routes are exact for the parabola up to the IB solution's own
    // error (measured ≈ 1e-4 relative at 7.6–30 cells per radius); the gradient fit anchored
    // at the interpolated wall velocity is biased by ≈ 20–30% at every resolution.
    let exact = 2.0 * R;
    let rel = |v: [f64; 2]| ((v[0] - exact).abs().max((v[1] - exact).abs())) / exact;
    for n in [32, 64] {
        let c = channel(n, STEADY, 2.0, false, &settings([3.0, 4.0, 5.0], false));
        println!(
            "n = {n}: gradient {:?} force {:?} exterior {:?} (exact {exact})",
            c.gradient, c.force, c.exterior
        );
        assert!(rel(c.gradient) < 1e-3, "gradient route {:?}", c.gradient);
        assert!(rel(c.force) < 1e-3, "force route {:?}", c.force);
        assert!(
            c.exterior[0].abs() < 2e-3 * exact,
            "exterior {:?}",
            c.exterior
        );
        assert!(
            c.spread < 1e-6 * exact,
            "τ not uniform along the wall: {}",
            c.spread
        );
        // Steady flow: no reversal, OSI = 0; TAWSS = mean = τ.
        for (tawss, mean, osi) in c.cycle {
            assert!(osi.abs() < 1e-12, "steady OSI {osi}");
            // The window [1, 2] s still holds a little of the start-up transient (1.4e-3 at
            // n = 32), hence the looser bound than for the final value.
            assert!((tawss - exact).abs() < 3e-3 * exact, "TAWSS {tawss}");
            assert!((mean - tawss).abs() < 1e-12 * exact);
        }
    }
    let anchored = channel(64, STEADY, 2.0, false, &settings([2.0, 3.0, 4.0], true));
    println!("anchored at U (2h, 3h), n = 64: {:?}", anchored.gradient);
    assert!(
        rel(anchored.gradient) > 0.15,
        "the anchored fit is expected to be biased"
    );
}

#[test]
fn womersley_wss_converges_and_osi_is_one_half() {
    // α = R√(ρω/μ) ≈ 4.8: a Stokes layer δ = √(2ν/ω) = 0.28 cm, 2.3 cells at n = 32 and 9 at
    // n = 128 (the paper's vessel: α ≈ 12, δ ≈ 7 cells at h = 1/64), so the samples at 3–5h
    // see a profile far from a parabola on the coarse grid and the error is the fit's.
    let drive = Drive::Oscillatory {
        a: 20.0,
        omega: 8.0 * std::f64::consts::PI,
    };
    let mut errors = Vec::new();
    let mut cycles = Vec::new();
    for n in [32, 64, 128] {
        let c = channel(n, drive, 2.0, false, &settings([3.0, 4.0, 5.0], false));
        println!(
            "n = {n}: max error / amplitude: gradient {:.3e}, force {:.3e}; cycle (TAWSS, mean, OSI) {:?}, exact TAWSS {:.4}",
            c.womersley_error.0, c.womersley_error.1, c.cycle, c.exact_tawss
        );
        errors.push(c.womersley_error);
        cycles.push((c.cycle, c.exact_tawss));
    }
    for (cycle, _) in &cycles {
        for (tawss, mean, osi) in cycle {
            assert!((osi - 0.5).abs() < 0.01, "oscillatory OSI {osi}");
            assert!(mean.abs() < 0.02 * tawss, "mean {mean} vs TAWSS {tawss}");
        }
    }
    // On the finest grid TAWSS = 2|τ̂|/π within the route's error (measured 1.9%).
    let (finest, exact_tawss) = cycles[2];
    assert!(
        (finest[0].0 - exact_tawss).abs() < 0.05 * exact_tawss,
        "{finest:?}"
    );
    let order = |a: f64, b: f64| (a / b).log2();
    println!(
        "observed orders: gradient {:.2} {:.2}, force {:.2} {:.2}",
        order(errors[0].0, errors[1].0),
        order(errors[1].0, errors[2].0),
        order(errors[0].1, errors[1].1),
        order(errors[1].1, errors[2].1)
    );
    assert!(
        errors[2].0 < errors[1].0 && errors[1].0 < errors[0].0,
        "{errors:?}"
    );
    assert!(
        errors[2].1 < errors[1].1 && errors[1].1 < errors[0].1,
        "{errors:?}"
    );
    // Measured (max over the cycle and the points, relative to the amplitude): gradient
    // 0.82, 0.34, 0.11 (orders 1.3, 1.6); force 0.49, 0.14, 0.058 (orders 1.8, 1.3).
    assert!(errors[2].0 < 0.15, "{errors:?}");
    assert!(errors[2].1 < 0.08, "{errors:?}");
}

#[test]
fn sign_convention() {
    // Downstream (−y) lumen flow drags the wall downstream: τ > 0 on both walls, whichever way
    // the points are ordered; the same flow towards +y gives τ < 0.
    let s = settings([3.0, 4.0, 5.0], false);
    let down = channel(32, STEADY, 0.5, false, &s);
    let down_rev = channel(32, STEADY, 0.5, true, &s);
    let up = channel(
        32,
        Drive::Steady {
            f: 2.0,
            downstream: false,
        },
        0.5,
        false,
        &s,
    );
    for w in 0..2 {
        assert!(
            down.gradient[w] > 0.0 && down.force[w] > 0.0,
            "{:?}",
            down.gradient
        );
        assert!(
            up.gradient[w] < 0.0 && up.force[w] < 0.0,
            "{:?}",
            up.gradient
        );
        assert!((down_rev.gradient[w] - down.gradient[w]).abs() < 1e-9 * down.gradient[w]);
        assert!((down_rev.force[w] - down.force[w]).abs() < 1e-6 * down.force[w]);
    }
}
