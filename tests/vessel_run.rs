//! A short normal-artery run at 32×128 (cases/normal_quick.toml, 0.3 s: the systolic
//! rise and fall of the first beat): it stays stable, the lumen area between the driving
//! regions changes as the measured fluxes say (mass balance), and the diameter follows the
//! transmural pressure. Runs in ≈ 15 s in release.

use ibvessel::compare::series::Series;
use ibvessel::model::Model;
use ibvessel::scene::load_scene;
use ibvessel::simulation::{run, NoProgress, RunOptions};
use std::path::Path;

/// A column of the run's `series.csv` (read by the library's reader, by header name).
fn col(s: &Series, name: &str) -> Vec<f64> {
    s.required(name).expect("column in series.csv").to_vec()
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt()
}

/// Runs `scene` with `overrides` in a temporary folder; the run must end "ok". Returns its
/// step count and `series.csv`.
fn run_scene(scene: &str, overrides: &[&str]) -> (usize, Series) {
    let dir = tempfile::tempdir().unwrap();
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let loaded = load_scene(Path::new(scene), &overrides).expect("scene loads");
    let model = Model::from_scene(&loaded).expect("model builds");
    let opts = RunOptions {
        out_dir: dir.path().to_path_buf(),
        quiet: true,
        ..Default::default()
    };
    let report = run(&model, &opts, &mut NoProgress).expect("the run stays stable");
    let s = Series::read(&dir.path().join("series.csv")).expect("series.csv");
    (report.steps, s)
}

#[test]
fn normal_artery_short_run() {
    let (steps, s) = run_scene(
        "cases/normal_quick.toml",
        &[
            "time.cycles=0.3",
            "output.fields=false",
            "output.series_every=5",
        ],
    );
    assert!(steps >= 3000);
    let t = col(&s, "t");
    let d = col(&s, "diameter");
    let p = col(&s, "p_transmural");
    let area = col(&s, "lumen_area");
    let (q_up, q_dw) = (col(&s, "q_up"), col(&s, "q_dw"));

    // 1. Stable: every diagnostic finite, the pressure within a physiological range.
    for name in [
        "diameter",
        "p_transmural",
        "q_up",
        "q_dw",
        "lumen_area",
        "v_mid",
    ] {
        assert!(
            col(&s, name).iter().all(|v| v.is_finite()),
            "{name} not finite"
        );
    }
    let p_max = p.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(p_max < 100.0, "|p_transmural| reached {p_max} mmHg");
    let d_min = d.iter().cloned().fold(f64::INFINITY, f64::min);
    let d_max = d.iter().cloned().fold(0.0, f64::max);
    assert!(
        d_min > 1.5 && d_max < 2.1,
        "diameter range {d_min}..{d_max}"
    );

    // 2. Mass balance: ∫(Q_up − Q_dw)dt (measured at the regions' centres) against the change of
    //    the lumen area between them computed from the wall positions.
    //    The walls leak in proportion to the transmural pressure (docs/ib.md §10), so the
    //    balance holds as ΔA = ∫(Q_up − Q_dw)dt − κ ∫Δp dt. Measured at this resolution:
    //    κ ≈ 0.066–0.083 cm²/s per mmHg over the first 0.3 s, 0.018 over the third cycle
    //    (0.038 averaged over three). Bound the defect by κ = 0.1 times ∫Δp dt, plus 0.05 cm²
    //    for the flux and area quadratures: a leak twice as bad, or fluid appearing, fails.
    let (mut int_q, mut int_p) = (0.0, 0.0);
    for k in 1..t.len() {
        let dt = t[k] - t[k - 1];
        int_q += 0.5 * dt * ((q_up[k] - q_dw[k]) + (q_up[k - 1] - q_dw[k - 1]));
        int_p += 0.5 * dt * (p[k].max(0.0) + p[k - 1].max(0.0));
        let defect = int_q - (area[k] - area[0]);
        let bound = 0.1 * int_p + 0.05;
        assert!(
            defect.abs() <= bound,
            "mass balance at t = {}: ∫(Q_up − Q_dw)dt − ΔA = {defect} cm², bound {bound} cm²",
            t[k]
        );
        assert!(
            defect > -0.05,
            "fluid appeared: ∫(Q_up − Q_dw)dt − ΔA = {defect} cm²"
        );
    }

    // 3. The diameter responds to the pressure: positively correlated with p_transmural, and
    //    larger in systole (t ∈ [0.1, 0.25], target ≥ 45 mmHg) than at the start of the beat
    //    once the start-up has settled (t ∈ [0.02, 0.06]).
    let r = correlation(&d, &p);
    assert!(r > 0.3, "corr(diameter, p_transmural) = {r}");
    let mean_in = |a: f64, b: f64| {
        let v: Vec<f64> = t
            .iter()
            .zip(&d)
            .filter(|(tt, _)| **tt >= a && **tt <= b)
            .map(|(_, dd)| *dd)
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    let (early, systole) = (mean_in(0.02, 0.06), mean_in(0.1, 0.25));
    assert!(
        systole > early,
        "diameter in systole {systole} not above the early-diastolic {early}"
    );
}

/// The mean of `pressure_cycles` over the rows with t in [t0, t1].
fn mean_cycles(s: &Series, t0: f64, t1: f64) -> f64 {
    let (t, c) = (col(s, "t"), col(s, "pressure_cycles"));
    let inside: Vec<f64> = t
        .iter()
        .zip(&c)
        .filter(|(t, _)| (t0..=t1).contains(*t))
        .map(|(_, c)| *c)
        .collect();
    inside.iter().sum::<f64>() / inside.len() as f64
}

/// The bridges' own oscillation (their stiff springs near the step's Nyquist frequency, which
/// neither scheme damps: docs/ib.md §12) grows over the first two cycles of the embedded
/// default into a pressure ringing at the bridges that the projection's warm start cannot
/// follow. With `wall.bridge_damping` (the default) the pressure solve stays at ≈ 2 cycles per
/// step; undamped it climbs to ≈ 4.6 by t = 1.8 s. Two runs of 9000 steps, ≈ 20 s.
#[test]
fn damped_bridges_keep_the_pressure_solve_from_growing() {
    let cycles = |extra: &[&str]| {
        let base = [
            "time.cycles=1.8",
            "output.fields=false",
            "output.plots=false",
            // The periodic box would take the FFT solve (no cycles to count).
            "solver.pressure=\"multigrid\"",
        ];
        let (_, s) = run_scene("cases/default.toml", &[&base[..], extra].concat());
        (mean_cycles(&s, 0.2, 0.5), mean_cycles(&s, 1.5, 1.8))
    };
    let (damped_early, damped_late) = cycles(&[]);
    let (undamped_early, undamped_late) = cycles(&["wall.bridge_damping=0"]);
    println!(
        "pressure cycles per step, t ∈ [0.2, 0.5] and [1.5, 1.8] s: damped {damped_early:.2} → \
         {damped_late:.2}, undamped {undamped_early:.2} → {undamped_late:.2}"
    );
    assert!(damped_late < 2.6, "{damped_late}");
    assert!(
        damped_late <= damped_early + 0.1,
        "{damped_early} → {damped_late}"
    );
    assert!(
        undamped_late > 1.5 * damped_late,
        "{undamped_late} vs {damped_late}"
    );
}

/// `[solver] pressure = "auto"` takes the FFT solve in the periodic box: the same discrete
/// Poisson problem solved exactly, so the vessel's figures are those of a tightly converged
/// multigrid run. A different operator (or a solution that missed the driving regions' or the
/// wall's contribution) would move the diameter and the transmural pressure by far more than
/// the written precision (`series.csv` keeps 7 significant digits of p_transmural; measured:
/// identical series at a 1e-12 tolerance); 1000 steps of the embedded default, ≈ 2 s.
#[test]
fn the_periodic_box_takes_the_fft_solve_and_multigrid_agrees_with_it() {
    let base = [
        "time.cycles=0.2",
        "output.fields=false",
        "output.plots=false",
        "output.series_every=10",
        // Tight, for the Helmholtz sweeps of both runs too (the tolerance is shared): at 1e-10
        // the multigrid run's own error still shows in p_transmural (2e-7).
        "solver.tolerance=1e-12",
    ];
    let (_, auto) = run_scene("cases/default.toml", &base);
    let (_, mg) = run_scene(
        "cases/default.toml",
        &[&base[..], &["solver.pressure=\"multigrid\""]].concat(),
    );
    let cycles = |s: &Series| col(s, "pressure_cycles").iter().sum::<f64>();
    assert_eq!(
        cycles(&auto),
        0.0,
        "auto chose multigrid in the periodic box"
    );
    assert!(cycles(&mg) > 0.0);
    assert!(col(&auto, "max_divergence").iter().all(|d| *d < 1e-9));
    for (name, floor) in [("diameter", 1.0), ("p_transmural", 1.0), ("v_mid", 1.0)] {
        let (a, b) = (col(&auto, name), col(&mg, name));
        let worst = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).abs() / y.abs().max(floor))
            .fold(0.0f64, f64::max);
        assert!(
            worst < 2e-6,
            "{name}: FFT and multigrid differ by {worst:e}"
        );
    }
}

/// `[ib] stiff_mobility = "aligned"` leaves the saw-tooth of walls along grid lines to the
/// explicit force (docs/ib.md §12, "Which mobility"): the fluid cannot see it there, and
/// filtering it changes how the wall moves. The normal artery at 128×512, `stiff` at
/// Δt = 5e-5 (1.3× the explicit bending limit) against the explicit scheme at 2e-5, first
/// 0.05 s: measured 3.7e-3 cm apart in the diameter with `aligned`, 1.0e-2 cm with the default
/// `smoothed` (1.2e-3 when `aligned` took a = 1/4 at every point, the reservoirs' bends and the
/// tapers too, which is unstable beyond a cycle on the paper's grid: docs/ib.md §12,
/// "Per point"). Three runs, ≈ 20 s.
#[test]
fn the_aligned_mobility_follows_the_explicit_scheme_where_the_smoothed_one_does_not() {
    let run = |scheme: &str, dt: &str, every: &str, mobility: &str| {
        let (_, s) = run_scene(
            "cases/normal.toml",
            &[
                "domain.cells=[128,512]",
                "time.cycles=0.05",
                "ib.penalty_stiffness=1e7",
                "wall.initial_pressure=35",
                "output.fields=false",
                "output.plots=false",
                "fluid.viscous=\"crank_nicolson\"",
                &format!("ib.scheme=\"{scheme}\""),
                &format!("ib.stiff_mobility=\"{mobility}\""),
                &format!("time.dt={dt}"),
                &format!("output.series_every={every}"),
            ],
        );
        (col(&s, "t"), col(&s, "diameter"))
    };
    // All sampled every 1e-4 s.
    let (t_ref, d_ref) = run("midpoint", "2e-5", "5", "smoothed");
    let apart = |(t, d): (Vec<f64>, Vec<f64>)| {
        assert_eq!(t.len(), t_ref.len());
        let mut worst: f64 = 0.0;
        for ((ta, tb), (a, b)) in t.iter().zip(&t_ref).zip(d.iter().zip(&d_ref)) {
            assert!((ta - tb).abs() < 1e-9, "sample times {ta} and {tb}");
            worst = worst.max((a - b).abs());
        }
        worst
    };
    let aligned = apart(run("stiff", "5e-5", "2", "aligned"));
    let smoothed = apart(run("stiff", "5e-5", "2", "smoothed"));
    println!(
        "largest diameter difference against midpoint at 2e-5 (cm): stiff 5e-5 aligned \
         {aligned:.3e}, smoothed {smoothed:.3e}"
    );
    assert!(aligned < 4.5e-3, "{aligned:e} cm");
    assert!(
        smoothed > 2.5 * aligned,
        "{smoothed:e} against {aligned:e} cm"
    );
}
