//! Open-vessel boundary treatments (issue 6): the RCR Windkessel against its exact periodic
//! solution, the Womersley inlet's flux and the Womersley channel downstream of it, the mass
//! balance of an open-vessel run, and backflow stabilisation. Each runs in well under 30 s in
//! release and can fail.

use ibvessel::boundary::InletFaces;
use ibvessel::boundary::{
    backflow_pressure, stabilise_backflow, Waveform, Windkessel, WomersleyInlet,
};
use ibvessel::compare::series::Series;
use ibvessel::fluid::{ConvectionScheme, FluidParams, FluidSolver, SolverParams, ViscousTreatment};
use ibvessel::grid::{BoundaryConditions, FaceBc, Grid, SideBc, StaggeredVelocity};
use ibvessel::model::Model;
use ibvessel::scene::{load_scene, parse_scene, OpenInletProfile};
use ibvessel::simulation::{run, NoProgress, RunOptions};
use std::f64::consts::PI;
use std::path::Path;

fn waveform(name: &str, f: impl Fn(f64) -> f64) -> Waveform {
    let n = 400;
    let t: Vec<f64> = (0..n).map(|k| k as f64 / n as f64).collect();
    let v = t.iter().map(|&t| f(t)).collect();
    Waveform::from_samples(name, t, v, Some(1.0)).unwrap()
}

fn aorta_velocity() -> Waveform {
    Waveform::from_file(
        format!(
            "{}/cases/data/aorta_velocity.csv",
            env!("CARGO_MANIFEST_DIR")
        ),
        None,
    )
    .unwrap()
}

#[test]
fn windkessel_matches_the_exact_periodic_solution_of_a_sinusoidal_flow() {
    // Q = Q0 + Q1 cos ωt: P_d = P_ref + R_d Q0 + R_d Q1 (cos ωt + ωτ sin ωt)/(1 + ω²τ²),
    // P = P_d + R_p Q (docs/model.md §11). Parameters of the open_windkessel fit.
    let (r_p, c, r_d, p_ref) = (125.9, 3.81e-4, 3470.0, 500.0);
    let (q0, q1, omega) = (16.0, 40.0, 2.0 * PI);
    let tau = r_d * c;
    let q = |t: f64| q0 + q1 * (omega * t).cos();
    let exact = |t: f64| {
        let wt = omega * t;
        p_ref
            + r_d * q0
            + r_d * q1 * (wt.cos() + omega * tau * wt.sin()) / (1.0 + (omega * tau).powi(2))
            + r_p * q(t)
    };
    for dt in [1e-3, 1e-4] {
        let mut wk = Windkessel::new(r_p, c, r_d, p_ref).unwrap();
        // Started on the periodic solution from the flow's harmonics: no transient at all.
        wk.initialise_periodic(&waveform("q", q), 0.0, 8);
        let mut worst: f64 = 0.0;
        let steps = (3.0 / dt) as usize;
        for n in 1..=steps {
            let t = n as f64 * dt;
            let p = wk.advance(q(t), dt);
            worst = worst.max((p - exact(t)).abs());
        }
        let pulse = 2.0 * (r_p + r_d) * q1;
        // The exponential integrator is exact for piecewise-linear Q: the error is the
        // linearisation of cos over a step, O(dt² ω²) relative.
        assert!(
            worst < 1e-4 * pulse,
            "dt = {dt}: max |P − P_exact| = {worst} dyn/cm² (pulse {pulse})"
        );
    }
    // Started at rest instead, the error decays as e^{−t/τ} (τ = 1.32 s): after 3 cycles it
    // is still visible, which is why the runs initialise on the periodic solution.
    let mut wk = Windkessel::new(r_p, c, r_d, p_ref).unwrap();
    wk.initialise_from_flow(q(0.0));
    let mut last = 0.0;
    for n in 1..=3000 {
        last = (wk.advance(q(n as f64 * 1e-3), 1e-3) - exact(n as f64 * 1e-3)).abs();
    }
    assert!(last > 1e-3 * r_d * q0, "start-up transient {last}");
}

#[test]
fn womersley_inlet_faces_carry_the_waveforms_flow_at_every_time() {
    let v = aorta_velocity();
    let (r, rho, mu) = (0.925, 1.05, 0.04);
    let w = WomersleyInlet::from_center_velocity(&v, r, rho, mu, 20).unwrap();
    let q = v.scaled(4.0 / 3.0 * r);
    for (n, h) in [(32usize, 0.125), (256, 0.015625)] {
        // Faces overlapping the lumen (−R, R) of a domain [−2, 2].
        let first = ((2.0 - r) / h).floor() as usize;
        let end = ((2.0 + r) / h).ceil() as usize;
        for profile in [OpenInletProfile::Womersley, OpenInletProfile::Parabolic] {
            let faces = InletFaces::averaged(
                profile.into(),
                &v,
                first..end,
                -2.0,
                h,
                [0.0, r],
                rho,
                mu,
                20,
            )
            .unwrap();
            let mut worst_trunc: f64 = 0.0;
            let mut worst_wave: f64 = 0.0;
            for k in 0..200 {
                let t = k as f64 / 200.0;
                let flux = faces.flux(t);
                let truncated = match profile {
                    OpenInletProfile::Womersley => w.flow(t),
                    OpenInletProfile::Parabolic => q.value(t),
                };
                worst_trunc = worst_trunc.max((flux - truncated).abs());
                worst_wave = worst_wave.max((flux - q.value(t)).abs());
            }
            // Exactly the (truncated) flux: face averages by 8-point Gauss–Legendre.
            assert!(
                worst_trunc < 1e-9 * q.max().1,
                "{n} cells, {profile:?}: {worst_trunc}"
            );
            // 20 harmonics reproduce the waveform's flux to < 0.01 cm²/s of a 123 cm²/s peak.
            assert!(worst_wave < 0.01, "{n} cells, {profile:?}: {worst_wave}");
        }
    }
}

/// A rigid channel |x| ≤ 1 with the Womersley inlet at the top and a pressure outlet at the
/// bottom, started from the Womersley profile at t = 0: the relative L2 error of v at
/// mid-channel over a cycle. The exact solution is fully developed, so convection vanishes
/// identically and every scheme must keep it.
fn womersley_channel_error(convection: Option<ConvectionScheme>) -> f64 {
    let (r, rho, mu) = (1.0, 1.05, 0.25);
    let (nx, ny) = (32, 64);
    let h = 2.0 * r / nx as f64;
    let v_c = waveform("v_c", |t| {
        40.0 + 20.0 * (2.0 * PI * t).cos() + 8.0 * (4.0 * PI * t).sin()
    });
    let w = WomersleyInlet::from_center_velocity(&v_c, r, rho, mu, 4).unwrap();
    let inlet = InletFaces::averaged(
        OpenInletProfile::Womersley.into(),
        &v_c,
        0..nx,
        -r,
        h,
        [0.0, r],
        rho,
        mu,
        4,
    )
    .unwrap();
    let grid = Grid::new([-r, r], [0.0, 4.0], [nx, ny], [false, false]);
    let mut bc = BoundaryConditions::all_walls(nx, ny);
    bc.south = SideBc::uniform(FaceBc::Pressure { traction: false }, nx);
    let set_inlet = |t: f64, bc: &mut BoundaryConditions| {
        let mut s = vec![0.0; nx];
        inlet.speeds(t, &mut s);
        for (k, s) in s.iter().enumerate() {
            bc.north.normal_velocity[k] = -s;
        }
    };
    set_inlet(0.0, &mut bc);
    let params = FluidParams {
        density: rho,
        viscosity: mu,
        convection,
        viscous: ViscousTreatment::CrankNicolson,
    };
    let mut fluid =
        FluidSolver::new(grid.clone(), bc.clone(), params, SolverParams::default()).unwrap();
    let mut init = StaggeredVelocity::zeros(&grid);
    for j in 1..=ny + 1 {
        for i in 0..nx {
            init.v[[j, i + 1]] = -w.velocity(-r + (i as f64 + 0.5) * h, 0.0);
        }
    }
    fluid.set_velocity(&init);
    // Convective CFL ≈ 0.5 at the 62 cm/s peak.
    let dt = 5e-4;
    let (mut num, mut den) = (0.0, 0.0);
    for n in 1..=2000 {
        let t = n as f64 * dt;
        set_inlet(t, &mut bc);
        fluid.step(dt, None, &bc).unwrap();
        // Mid-channel row of v faces (y = 2).
        let j = ny / 2 + 1;
        for i in 0..nx {
            let exact = -w.velocity(-r + (i as f64 + 0.5) * h, t);
            num += (fluid.vel.v[[j, i + 1]] - exact).powi(2);
            den += exact * exact;
        }
    }
    (num / den).sqrt()
}

/// With convection on, the inflow through the inlet once carried the tangential *ghost* value
/// (a mirror image of the first row) and this channel blew up within 70 steps at CFL 0.5; the
/// flux through a prescribed side now carries the side's own value (src/fluid/convection.rs).
#[test]
fn channel_downstream_of_the_womersley_inlet_stays_womersley() {
    for convection in [
        None,
        Some(ConvectionScheme::Upwind),
        Some(ConvectionScheme::Centered),
    ] {
        let rel = womersley_channel_error(convection);
        eprintln!("{convection:?}: relative L2 error at mid-channel {rel:.3e}");
        // Measured 7.1e-4 (Stokes), 6.2e-4 (upwind, centred) at h = 1/16, α₁ = 5.0 (Stokes
        // layer 4.5 h), dt = 5e-4: bound ×2.8.
        assert!(
            rel < 2e-3,
            "{convection:?}: relative L2 error at mid-channel over a cycle: {rel:.3e}"
        );
    }
}

/// A column of the run's `series.csv` (read by the library's reader, by header name).
fn col(s: &Series, name: &str) -> Vec<f64> {
    s.required(name).expect("column in series.csv").to_vec()
}

fn trapezoid(t: &[f64], q: &[f64]) -> f64 {
    t.windows(2)
        .zip(q.windows(2))
        .map(|(t, q)| 0.5 * (q[0] + q[1]) * (t[1] - t[0]))
        .sum()
}

#[test]
fn open_vessel_mass_balance_and_columns() {
    let dir = tempfile::tempdir().unwrap();
    let sets: Vec<String> = [
        "domain.cells=[32,96]",
        "time.dt=1e-4",
        "time.cycles=1",
        "output.fields=false",
        "output.series_every=1",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let loaded = load_scene(Path::new("cases/open_windkessel.toml"), &sets).unwrap();
    let model = Model::from_scene(&loaded).unwrap();
    let opts = RunOptions {
        out_dir: dir.path().to_path_buf(),
        quiet: true,
        ..Default::default()
    };
    run(&model, &opts, &mut NoProgress).expect("stable");
    let s = Series::read(&dir.path().join("series.csv")).expect("series.csv");
    let t = col(&s, "t");
    let (q_up, q_dw, q_ext) = (col(&s, "q_up"), col(&s, "q_dw"), col(&s, "q_exterior"));
    let area = col(&s, "lumen_area");
    // The per-outlet columns exist and agree with the vessel columns.
    let q_out = col(&s, "q_out_distal");
    let pd = col(&s, "pd_out_distal");
    let p_out = col(&s, "p_out_distal");
    assert!(q_out.iter().zip(&q_dw).all(|(a, b)| a == b));
    assert!(pd
        .iter()
        .chain(&p_out)
        .all(|p| p.is_finite() && *p > 20.0 && *p < 80.0));
    // (1) The whole domain is incompressible: what enters at the inlet leaves through the
    // outlet or the exterior, every step, to the projection's tolerance.
    let peak = q_up.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    // (Row 0 is the initial state: fluid at rest, the inlet already open.)
    for k in 1..t.len() {
        let imbalance = q_up[k] - q_dw[k] - q_ext[k];
        assert!(imbalance.abs() < 1e-6 * peak, "t = {}: {imbalance}", t[k]);
    }
    // (2) The lumen: ∫(q_up − q_dw) dt against its area change (= ∫ q_exterior dt). The
    // difference is the flow through the immersed wall (leakage at h = 1/8, ds = h/2),
    // measured 0.0079 cm²/s per mmHg of transmural pressure over the first cycle
    // (docs/boundaries.md).
    let net = trapezoid(&t, &q_up) - trapezoid(&t, &q_dw);
    let d_area = area[area.len() - 1] - area[0];
    let p_mean = trapezoid(&t, &col(&s, "p_transmural")) / (t[t.len() - 1] - t[0]);
    let leak = net - d_area;
    let duration = t[t.len() - 1] - t[0];
    let leak_rate = leak / duration / p_mean;
    eprintln!("mass balance: ∫(q_up − q_dw) = {net:.4} cm², ΔA = {d_area:.4} cm², leak {leak:.4} cm² over {duration} s at {p_mean:.1} mmHg: {leak_rate:.4} cm²/s/mmHg");
    let swing =
        area.iter().fold(f64::MIN, |a, b| a.max(*b)) - area.iter().fold(f64::MAX, |a, b| a.min(*b));
    assert!(
        swing > 0.3,
        "the artery swells in systole: area swing {swing}"
    );
    assert!(
        leak > 0.0 && leak_rate < 0.05,
        "∫(q_up − q_dw) = {net:.4}, ΔA = {d_area:.4}, leak {leak:.4} cm² ({leak_rate:.3} cm²/s/mmHg)"
    );
}

/// The wall points at the end of a run (`walls_cycle.vtp`), both curves, in file order.
fn final_wall_points(dir: &Path) -> Vec<[f64; 2]> {
    use vtkio::model::{DataSet, Piece};
    let vtk = vtkio::Vtk::import(dir.join("walls_cycle.vtp")).expect("walls_cycle.vtp loads");
    let DataSet::PolyData { pieces, .. } = vtk.data else {
        panic!("walls_cycle.vtp is not poly data")
    };
    let Some(Piece::Inline(piece)) = pieces.into_iter().next() else {
        panic!("walls_cycle.vtp has no inline piece")
    };
    let xyz: Vec<f64> = piece.points.cast_into().expect("float points");
    xyz.chunks(3).map(|p| [p[0], p[1]]).collect()
}

/// Largest |x_{k−1} − 2x_k + x_{k+1}| over the first `n` points of the left wall (the upper
/// anchor, at the inlet side): a saw-tooth between neighbouring points shows here.
fn anchor_saw_tooth(points: &[[f64; 2]], n: usize) -> f64 {
    (1..n)
        .map(|k| (points[k - 1][0] - 2.0 * points[k][0] + points[k + 1][0]).abs())
        .fold(0.0, f64::max)
}

fn open_run(extra: &[&str]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let mut sets: Vec<String> = [
        "domain.cells=[32,96]",
        "time.dt=1e-4",
        "time.cycles=0.3",
        "output.fields=false",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    sets.extend(extra.iter().map(|s| s.to_string()));
    let loaded = load_scene(Path::new("cases/open_pressure.toml"), &sets).unwrap();
    let model = Model::from_scene(&loaded).unwrap();
    let opts = RunOptions {
        out_dir: dir.path().to_path_buf(),
        quiet: true,
        ..Default::default()
    };
    run(&model, &opts, &mut NoProgress).expect("stable");
    dir
}

/// The open vessel's anchors end half a spacing from the inlet side, where their stencils are
/// clamped. Moving with their stencils, the end points drift apart along a mode the kernel
/// cannot see (a saw-tooth that grew every systole until point 0 left the domain in the third
/// cycle); tethered to their reference positions (the default) they stay smooth.
#[test]
fn tethered_anchors_do_not_grow_a_saw_tooth() {
    let tethered = anchor_saw_tooth(&final_wall_points(open_run(&[]).path()), 6);
    let moving = anchor_saw_tooth(
        &final_wall_points(open_run(&["wall.tethered_anchors=false"]).path()),
        6,
    );
    eprintln!("anchor saw-tooth after 0.3 s: tethered {tethered:.2e} cm, moving {moving:.2e} cm");
    // Measured 1e-4 (tethered) and 1.9e-2 (moving) cm; h = 0.125 cm.
    assert!(
        tethered < 2e-3,
        "tethered anchors: saw-tooth {tethered:e} cm"
    );
    assert!(moving > 5e-3, "the moving anchors no longer show the saw-tooth ({moving:e} cm): is the test still telling?");
}

/// Reversed outlet flow: a channel whose downstream (south) outlet sits 20 dyn/cm² above the
/// upstream (north) one, so fluid enters through the whole outlet. Returns the kinetic energy
/// (Σ u², cm²/s²) at the end and the largest seen, or `None` if the run blew up.
fn reversed_channel(beta: Option<f64>) -> Option<(f64, f64)> {
    let (nx, ny) = (16, 32);
    let grid = Grid::new([-0.5, 0.5], [0.0, 2.0], [nx, ny], [false, false]);
    let mut bc = BoundaryConditions::all_walls(nx, ny);
    bc.south = SideBc::uniform(FaceBc::Pressure { traction: false }, nx);
    bc.north = SideBc::uniform(FaceBc::Pressure { traction: false }, nx);
    let p_out = 20.0;
    bc.south.pressure.fill(p_out);
    let params = FluidParams {
        density: 1.05,
        viscosity: 0.04,
        convection: Some(ConvectionScheme::Upwind),
        viscous: ViscousTreatment::CrankNicolson,
    };
    let mut fluid =
        FluidSolver::new(grid.clone(), bc.clone(), params, SolverParams::default()).unwrap();
    let dt = 1e-3;
    let mut peak: f64 = 0.0;
    let mut e = 0.0;
    for _ in 0..2000 {
        if let Some(b) = beta {
            for i in 0..nx {
                // Outward normal −y: u·n = −v on the south faces.
                bc.south.pressure[i] = backflow_pressure(p_out, -fluid.vel.v[[1, i + 1]], 1.05, b);
            }
        }
        if fluid.step(dt, None, &bc).is_err() || fluid.vel.max_abs() > 1e4 {
            return None;
        }
        e = fluid
            .vel
            .v
            .iter()
            .chain(fluid.vel.u.iter())
            .map(|x| x * x)
            .sum();
        peak = peak.max(e);
    }
    Some((e, peak))
}

#[test]
fn backflow_stabilisation_changes_a_reversed_outlet() {
    // Without stabilisation the do-nothing outlet lets the flow in at the full pressure
    // difference (Poiseuille, U = ΔP R²/(2μL) ≈ 31 cm/s); with β = 0.2 the inflow pays
    // β ρ (u·n)², a head loss that caps the kinetic energy brought in through the outlet.
    let (e_off, _) = reversed_channel(None).expect("bounded without stabilisation here");
    let (e_on, peak_on) = reversed_channel(Some(0.2)).expect("bounded with stabilisation");
    eprintln!("Σu² without: {e_off:.4e}, with β = 0.2: {e_on:.4e} (peak {peak_on:.4e})");
    assert!(e_on < 0.5 * e_off, "no difference: {e_off:e} vs {e_on:e}");
    assert!(
        peak_on <= 1.05 * e_on + 1e-9 * e_off,
        "the stabilised inflow overshoots"
    );
}

/// A plane jet (|x| < 0.25 cm, 50 cm/s, Re = U d/ν = 5000) entering a 2 × 4 cm box through
/// the top and leaving through a do-nothing outlet at the bottom, with the centred
/// (non-dissipative) convection: the jet's vortices cross the outlet with reversed flow. Returns
/// the step, time and row (v faces from the outlet) where |u| first exceeded 20 U, or the
/// largest reversed outlet velocity when it ran `steps` steps.
fn jet_through_outlet(beta: Option<f64>, steps: usize) -> Result<f64, (usize, f64, usize)> {
    let (nx, ny, u_in, mu) = (32, 64, 50.0, 0.005);
    let grid = Grid::new([-1.0, 1.0], [0.0, 4.0], [nx, ny], [false, false]);
    let h = 2.0 / nx as f64;
    let mut bc = BoundaryConditions::all_walls(nx, ny);
    bc.south = SideBc::uniform(FaceBc::Pressure { traction: false }, nx);
    for i in 0..nx {
        if (-1.0 + (i as f64 + 0.5) * h).abs() < 0.25 {
            bc.north.normal_velocity[i] = -u_in;
        }
    }
    let params = FluidParams {
        density: 1.0,
        viscosity: mu,
        convection: Some(ConvectionScheme::Centered),
        viscous: ViscousTreatment::CrankNicolson,
    };
    let mut fluid = FluidSolver::new(grid, bc.clone(), params, SolverParams::default()).unwrap();
    let dt = 0.2 * h / u_in;
    let mut reversed: f64 = 0.0;
    let betas = vec![beta.unwrap_or(0.0); nx];
    let mut u_n = vec![0.0; nx];
    for n in 0..steps {
        if beta.is_some() {
            // Both parts of σn = −Pn + βρ min(u·n, 0)u, by the function the open vessel uses:
            // the pressure on each face, the Robin ghost of the tangential velocity at each node.
            for (i, u) in u_n.iter_mut().enumerate() {
                *u = -fluid.vel.v[[1, i + 1]];
            }
            bc.south.pressure.fill(0.0);
            stabilise_backflow(&betas, &u_n, 1.0, mu, h, &mut bc.south);
        }
        let ok = fluid.step(dt, None, &bc).is_ok();
        let speed = fluid.vel.max_abs();
        if !ok || speed.is_nan() || speed >= 20.0 * u_in {
            let (mut worst, mut row) = (0.0f64, 0);
            for ((j, _), x) in fluid.vel.v.indexed_iter() {
                if x.is_nan() || x.abs() > worst {
                    worst = x.abs();
                    row = j;
                }
            }
            return Err((n, n as f64 * dt, row.saturating_sub(1)));
        }
        for i in 0..nx {
            reversed = reversed.max(fluid.vel.v[[1, i + 1]]);
        }
    }
    Ok(reversed)
}

#[test]
fn backflow_stabilisation_keeps_a_jet_through_the_outlet_stable() {
    // 8000 steps = 2 s: the jet reaches the outlet at ≈ 0.1 s; its vortices then cross it.
    let steps = 8000;
    let without = jet_through_outlet(None, steps);
    let with = jet_through_outlet(Some(0.2), steps);
    eprintln!("without stabilisation: {without:?}; with β = 0.2: {with:?}");
    // Measured: without, |u| passes 20 U at step 1232 (t = 0.31 s), 7 rows above the outlet;
    // with β = 0.2 the run completes, the largest reversed outlet velocity 41 cm/s (83 with
    // the normal part of the condition alone).
    let (_, t_fail, row) = without.expect_err("the unstabilised outlet should blow up here");
    assert!(
        row <= 16,
        "the blow-up should start at the outlet (within 1 cm), started at row {row}"
    );
    assert!(t_fail > 0.1, "blew up before the jet reached the outlet");
    let reversed = with.expect("stable with β = 0.2");
    assert!(
        reversed > 10.0,
        "the stabilised case must still see backflow: {reversed}"
    );
}

/// `check` reports the explicit backflow pressure's limit h/(4βU) on the outlet and exterior.
#[test]
fn backflow_limit_is_reported_and_scales_with_beta() {
    use ibvessel::model::Effect;
    let limit = |beta: &str, part: &str| {
        let sets = vec![
            "domain.cells=[32,96]".to_string(),
            format!("outlets.0.backflow={beta}"),
            format!("exterior.backflow={beta}"),
        ];
        let loaded = load_scene(Path::new("cases/open_pressure.toml"), &sets).unwrap();
        let model = Model::from_scene(&loaded).unwrap();
        model
            .effects
            .iter()
            .find_map(|e| match e {
                Effect::Open(o) if o.part == part => o.limit.clone(),
                _ => None,
            })
            .expect("a limit")
    };
    for part in ["open outlet", "open exterior"] {
        let (a, b) = (limit("0.2", part), limit("1.0", part));
        assert!(a.reason.contains("backflow"), "{part}: {}", a.reason);
        assert!(
            (a.dt / b.dt - 5.0).abs() < 1e-9,
            "{part}: {} vs {}",
            a.dt,
            b.dt
        );
        // h = 0.125 cm, the shipped waveform's peak centre velocity ≈ 100 cm/s.
        assert!(
            (b.dt - 0.125 / (4.0 * 100.0746)).abs() < 1e-6,
            "{part}: {}",
            b.dt
        );
    }
}

#[test]
fn open_scene_errors_are_located() {
    let base = std::fs::read_to_string("cases/open_pressure.toml").unwrap();
    for (set, want) in [
        ("outlets.0.kind=\"windkessel\"", "needs r_proximal"),
        ("outlets.0.kind=\"resistance\"", "needs resistance"),
        (
            "outlets.0.resistance=-1",
            "not a parameter of a pressure outlet",
        ),
        ("outlets.0.kind=\"lumped\"", "unknown value"),
        ("outlets.0.backflow=2", "[0, 1]"),
        (
            "vessel.layout=\"periodic_box\"",
            "belongs to an open vessel",
        ),
        (
            "boundary.north={ kind = \"wall\" }",
            "set by the open vessel",
        ),
        ("exterior.gap_cells=200", "no open exterior face"),
        // Past usize: the cast saturates and must not wrap into a few exterior faces.
        ("exterior.gap_cells=1e300", "no open exterior face"),
        ("exterior.gap_cells=1", "kernel reach"),
        (
            "outlets.0.from=-0.75 && outlets.0.to=0.75",
            "less the wall's kernel reach",
        ),
        ("wall.tethered_anchors=3", "expected a boolean"),
    ] {
        // Several overrides of one case are joined by "&&".
        let sets: Vec<String> = set.split(" && ").map(str::to_string).collect();
        let err = parse_scene(&base, "open.toml", &sets)
            .and_then(|l| Model::from_scene(&l))
            .map(|_| ())
            .expect_err(set);
        let text = err.to_string();
        assert!(text.contains(want), "{set}: {text}");
    }
}
