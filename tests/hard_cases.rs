//! Hard cases (issue 14): a run either stays stable or stops with a named guard and writes a
//! `summary.json` saying why. Each case is short and coarse (the shipped quick scenes, a few
//! dozen steps).

mod common;

use common::{ibvessel, path, stderr};
use serde_json::Value;
use std::path::Path;

/// Runs `args` (plus `--out dir -q --threads 1`) and returns the exit code and the summary.
fn run_in(dir: &Path, args: &[&str]) -> (Option<i32>, Value) {
    let mut all = args.to_vec();
    all.extend(["--out", path(dir), "-q", "--threads", "1"]);
    let out = ibvessel(&all);
    let text = std::fs::read_to_string(dir.join("summary.json"))
        .unwrap_or_else(|e| panic!("no summary.json ({e}); stderr: {}", stderr(&out)));
    let summary = serde_json::from_str(&text).expect("summary.json is JSON");
    (out.status.code(), summary)
}

fn unstable_failure(summary: &Value) -> &Value {
    assert_eq!(summary["status"], "unstable", "{summary:#}");
    let failure = &summary["failure"];
    assert!(failure["guard"].as_str().is_some_and(|g| !g.is_empty()));
    assert!(
        failure["step"].as_u64().is_some_and(|s| s >= 1),
        "{failure:#}"
    );
    assert!(failure["t"].as_f64().is_some() && failure["dt"].as_f64().is_some());
    assert!(failure["message"].as_str().is_some());
    failure
}

/// normal_quick at 4× its binding limit (the target springs, dt ≤ 1.414e-4 s) stops with a
/// guard, exit 1, and a summary naming the step and listing every effect's limit.
#[test]
fn dt_four_times_the_binding_limit_stops_with_an_unstable_summary() {
    let dir = tempfile::tempdir().unwrap();
    let (code, summary) = run_in(
        dir.path(),
        &[
            "run",
            "cases/normal_quick.toml",
            "--set",
            "time.dt=5.6e-4",
            "--force",
            "--set",
            "time.cycles=0.1",
            "--set",
            "output.plots=false",
        ],
    );
    assert_eq!(code, Some(1));
    let failure = unstable_failure(&summary);
    assert!(failure["step"].as_u64().unwrap() < summary["steps"].as_u64().unwrap());
    let limits = summary["limits"].as_array().expect("limits list");
    assert!(
        limits.iter().any(|l| l["effect"] == "wall force"),
        "{limits:#?}"
    );
    assert!(limits
        .iter()
        .all(|l| l["dt"].as_f64().is_some_and(|d| d > 0.0)));
    assert!(summary["last_frame"]["state"].as_str().is_some());
    assert!(dir.path().join("series.csv").is_file());
}

/// A massive wall under a stretch bound far below what the default scene reaches (between
/// 0.1 h and 0.15 h): the penalty-stretch guard fires and names the wall point.
#[test]
fn penalty_stretch_guard_names_the_structure_and_point() {
    let dir = tempfile::tempdir().unwrap();
    let (code, summary) = run_in(
        dir.path(),
        &[
            "run",
            "--set",
            "ib.max_stretch=0.01",
            "--set",
            "time.cycles=0.01",
            "--set",
            "output.plots=false",
        ],
    );
    assert_eq!(code, Some(1));
    let failure = unstable_failure(&summary);
    assert_eq!(failure["guard"], "penalty stretch");
    let at = &failure["where"];
    assert!(
        matches!(at["structure"].as_str(), Some("left" | "right")),
        "{at:#}"
    );
    assert!(at["point"].as_u64().is_some());
    assert!(at["position"].as_array().is_some_and(|p| p.len() == 2));
    // The state the guard fired on is finite, so its frame is written.
    assert_eq!(summary["last_frame"]["t"], failure["t"]);
}

/// The same short default run under the default bound finishes with `"status": "ok"`.
#[test]
fn a_normal_short_run_reports_ok() {
    let dir = tempfile::tempdir().unwrap();
    let (code, summary) = run_in(
        dir.path(),
        &[
            "run",
            "--set",
            "time.cycles=0.01",
            "--set",
            "output.plots=false",
        ],
    );
    assert_eq!(code, Some(0));
    assert_eq!(summary["status"], "ok");
    assert!(summary.get("failure").is_none());
}

// ---------------------------------------------------------------------------------------------
// The hard cases of issue 14. Each runs short and coarse and asserts `assert_stable` (or a
// caught failure with the right guard); docs/validation.md, "Hard cases", says which safeguard
// each one leans on and which were shown to fail without it.

/// The box scenes at 32×128 (the default scene's resolution), no frames or plots.
const QUIET: [&str; 4] = [
    "--set",
    "output.plots=false",
    "--set",
    "output.fields_every=0",
];

/// The series columns as numbers, by name.
fn series(dir: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(dir.join("series.csv")).expect("series.csv");
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            // An empty value is a column this scene does not compute (rel_l2_error without an
            // exact solution): 0 here; any other text that is not a number is NaN.
            l.split(',')
                .map(|v| match v {
                    "" => 0.0,
                    v => v.parse::<f64>().unwrap_or(f64::NAN),
                })
                .collect()
        })
        .collect();
    (header, rows)
}

fn column(header: &[String], rows: &[Vec<f64>], name: &str) -> Vec<f64> {
    let k = header.iter().position(|h| h == name).expect(name);
    rows.iter().map(|r| r[k]).collect()
}

/// A stable hard case: exit 0 and `"status": "ok"` — so no guard fired: the walls stayed inside
/// the domain (`left domain`), |Y − X| under `[ib] max_stretch`·h (`penalty stretch`), the CFL
/// number ≤ 1, the solves converged — every series value finite, max |u| ≤ `u_bound`, the
/// kinetic energy ≤ ½ρ u_bound² × the domain's area, and the divergence (the mass balance of
/// every cell) within 100× the solver's tolerance of U/h.
fn assert_stable(code: Option<i32>, summary: &Value, dir: &Path, u_bound: f64, area: f64, h: f64) {
    assert_eq!(code, Some(0), "{summary:#}");
    assert_eq!(summary["status"], "ok", "{summary:#}");
    let (header, rows) = series(dir);
    assert!(rows.len() >= 2, "{} rows", rows.len());
    // A column NaN in every row is one the scene does not define (the open vessel's
    // `v_dw_target`); a run that blows up has finite values first.
    let undefined: Vec<bool> = (0..header.len())
        .map(|k| rows.iter().all(|r| r[k].is_nan()))
        .collect();
    for (i, r) in rows.iter().enumerate() {
        let finite = r.iter().zip(&undefined).all(|(v, &u)| u || v.is_finite());
        assert!(finite, "row {i}: {r:?}");
    }
    let umax = column(&header, &rows, "max_velocity");
    let peak = umax.iter().copied().fold(0.0, f64::max);
    assert!(peak <= u_bound, "max |u| = {peak} > {u_bound}");
    let ke = column(&header, &rows, "kinetic_energy");
    let ke_bound = 0.5 * 1.05 * u_bound * u_bound * area;
    assert!(ke.iter().all(|&e| e <= ke_bound), "KE over {ke_bound}");
    let div = summary["max_divergence"].as_f64().expect("max_divergence");
    assert!(div <= 1e-6 * u_bound / h, "max |∇·u| = {div}");
}

/// The vessel scenes' box: 4 × 16 cm.
const BOX_AREA: f64 = 64.0;
/// The inlet waveform's peak (100 cm/s) with the narrowing and the feedback: 3× is a blow-up.
const BOX_U: f64 = 300.0;

fn box_case(args: &[&str]) -> (tempfile::TempDir, Option<i32>, Value) {
    let dir = tempfile::tempdir().unwrap();
    let mut all = vec!["run"];
    all.extend(args);
    all.extend(QUIET);
    let (code, summary) = run_in(dir.path(), &all);
    (dir, code, summary)
}

/// A stenosis over a full cardiac cycle (1 s, the systolic jet) at 16×64, dt = "auto".
fn stenosis_cycle(scene: &str) {
    let (dir, code, s) = box_case(&[
        scene,
        "--set",
        "domain.cells=[16,64]",
        "--set",
        "time.dt=auto",
        "--set",
        "driving.alpha=5e5",
        "--set",
        "wall.initial_pressure=35",
        "--set",
        "time.cycles=1",
        "--set",
        "output.series_every=50",
    ]);
    assert_stable(code, &s, dir.path(), BOX_U, BOX_AREA, 0.25);
    assert_eq!(s["dt_choice"]["mode"], "auto");
    assert!(s["t_end"].as_f64().unwrap() >= 1.0);
}

#[test]
fn symmetric_stenosis_runs_a_full_cycle() {
    stenosis_cycle("cases/stenosis_symmetric.toml");
}

#[test]
fn asymmetric_stenosis_runs_a_full_cycle() {
    stenosis_cycle("cases/stenosis_asymmetric.toml");
}

/// c_r = 8000 (the paper's largest damping) under the explicit midpoint scheme: dt = "auto"
/// takes half the damping limit m_f/c_r and runs; a fixed 1e-4 s (2.3× that limit, so only
/// with --force) is caught. Under `stiff` (the default scene's scheme) the massive points
/// carry the damping: the scene's 2e-4 s (4.6× m_f/c_r) runs.
#[test]
fn damping_8000_is_stable_at_dt_auto_and_caught_at_the_fixed_dt() {
    let short = ["--set", "wall.damping=8000", "--set", "time.cycles=0.02"];
    let midpoint = ["--set", "ib.scheme=midpoint"];
    let auto = [&midpoint[..], &short, &["--set", "time.dt=auto"]].concat();
    let (dir, code, s) = box_case(&auto);
    assert_stable(code, &s, dir.path(), BOX_U, BOX_AREA, 0.125);
    let bound = s["dt_choice"]["bound_by"].as_str().unwrap();
    assert!(bound.contains("damping c_r = 8.000e3"), "{bound}");
    let fixed = [&midpoint[..], &short, &["--set", "time.dt=1e-4", "--force"]].concat();
    let (_dir, code, s) = box_case(&fixed);
    assert_eq!(code, Some(1));
    assert!(unstable_failure(&s)["step"].as_u64().unwrap() < 50);
    let (dir, code, s) = box_case(&short);
    assert_stable(code, &s, dir.path(), BOX_U, BOX_AREA, 0.125);
    assert_eq!(s["dt"].as_f64(), Some(2e-4));
}

/// The paper's stiffest coefficients together (c_s = 7e5, c_b = 100, c_r = 8000) at exactly
/// their reported binding limit (safety 1).
#[test]
fn stiffest_paper_coefficients_at_their_reported_limit() {
    let (dir, code, s) = box_case(&[
        "--set",
        "time.dt=auto",
        "--set",
        "time.safety=1",
        "--set",
        "wall.bending=100",
        "--set",
        "wall.damping=8000",
        "--set",
        "time.cycles=0.02",
    ]);
    assert_stable(code, &s, dir.path(), BOX_U, BOX_AREA, 0.125);
    assert_eq!(s["dt"], s["dt_choice"]["limit"]);
}

/// Grid Reynolds number ≈ 80 (μ halved from the default scene's ≈ 40) with upwind convection.
#[test]
fn grid_reynolds_80_with_upwind_convection() {
    let (dir, code, s) = box_case(&[
        "--set",
        "fluid.viscosity=0.02",
        "--set",
        "fluid.convection=upwind",
        "--set",
        "time.cycles=0.05",
    ]);
    assert_stable(code, &s, dir.path(), BOX_U, BOX_AREA, 0.125);
}

/// The literal Eq. 18 (τ_q = 0: Q_dw applied at once) at β = 1e-3: stable here; a failure would
/// have to be a caught one, never NaN output (assert_stable reads every series value).
#[test]
fn literal_eq18_feedback_is_never_nan_output() {
    let (dir, code, s) = box_case(&[
        "--set",
        "feedback.response_time=0",
        "--set",
        "feedback.beta=1e-3",
        "--set",
        "time.cycles=0.05",
    ]);
    if code == Some(1) {
        unstable_failure(&s);
        let (_, rows) = series(dir.path());
        assert!(rows.iter().flatten().all(|v| v.is_finite()));
    } else {
        assert_stable(code, &s, dir.path(), BOX_U, BOX_AREA, 0.125);
    }
}

/// α = 5e7 g/(cm³·s), 100× the default: the driving is integrated exactly, so no limit.
#[test]
fn large_alpha_driving() {
    let (dir, code, s) = box_case(&["--set", "driving.alpha=5e7", "--set", "time.cycles=0.05"]);
    assert_stable(code, &s, dir.path(), BOX_U, BOX_AREA, 0.125);
}

/// The channel (x ∈ [−0.5, 0.5] cm walls, h = 1/32 cm) of cases/flows/channel.toml with
/// `edit` applied to its text, run at dt = "auto" for 0.2 s.
fn channel_case(
    edit: impl Fn(String) -> String,
    sets: &[&str],
) -> (tempfile::TempDir, Option<i32>, Value) {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("cases/flows/channel.toml").unwrap();
    let scene = dir.path().join("channel.toml");
    std::fs::write(&scene, edit(text)).unwrap();
    let out = dir.path().join("out");
    let mut all = vec![
        "run",
        path(&scene),
        "--set",
        "time.dt=auto",
        "--set",
        "time.end=0.2",
    ];
    all.extend(sets);
    all.extend(QUIET);
    let (code, summary) = run_in(&out, &all);
    (dir, code, summary)
}

const CHANNEL_AREA: f64 = 4.0;
/// 4× the 5 cm/s inlet peak.
const CHANNEL_U: f64 = 20.0;

/// [`assert_stable`] with the channel's bounds (h = 1/32 cm) on a [`channel_case`] run.
fn assert_channel_stable(dir: &tempfile::TempDir, code: Option<i32>, s: &Value) {
    let out = dir.path().join("out");
    assert_stable(code, s, &out, CHANNEL_U, CHANNEL_AREA, 1.0 / 32.0);
}

/// The inlet at full speed from t = 0 (no ramp): an impulsive start.
#[test]
fn sudden_inlet_start() {
    let (dir, code, s) = channel_case(|t| t.replace("ramp = 0.05", "# no ramp"), &[]);
    assert_channel_stable(&dir, code, &s);
}

/// The inlet reversed: the pressure outlet (south) takes fluid in over its whole width.
#[test]
fn reversed_flow_at_an_outlet() {
    let (dir, code, s) = channel_case(|t| t, &["--set", "boundary.north.velocity=-5"]);
    assert_channel_stable(&dir, code, &s);
}

/// A massive elastic ring whose edge is one kernel half-width (2h, the Peskin kernel's reach)
/// from the east no-slip wall, in the channel's flow.
#[test]
fn a_wall_one_kernel_width_from_a_non_periodic_side() {
    let ring = "\n[[structures]]\nname = \"ring\"\nshape = { kind = \"circle\", center = [0.2375, 2.0], radius = 0.2 }\nstiffness = 1e4\nmass = 0.5\n";
    // K explicit: the default 0.01/dt² is soft at this dt (2.96e-3 s) and lets |Y − X| reach
    // 0.26 h, which the stretch guard stops (measured).
    let (dir, code, s) = channel_case(|t| t + ring, &["--set", "ib.penalty_stiffness=1e5"]);
    assert_channel_stable(&dir, code, &s);
    // One entry per force of the ring, named as `check` lists it.
    let effects = s["effects"].as_array().unwrap();
    assert!(
        effects
            .iter()
            .any(|e| e == "wall force: ring: penalty mass"),
        "{effects:?}"
    );
    let walls = effects
        .iter()
        .filter(|e| e.as_str().unwrap().starts_with("wall force: ring: "));
    let labels: Vec<_> = walls.collect();
    let distinct: std::collections::HashSet<_> = labels.iter().collect();
    assert_eq!(distinct.len(), labels.len(), "{effects:?}");
}

/// The unconverged-solve guard fires: one multigrid cycle per solve to a 1e-14 tolerance
/// stops the channel after `[solver] max_unconverged_steps` = 3 steps, named.
#[test]
fn unconverged_solves_stop_the_run_with_a_named_guard() {
    let (_dir, code, s) = channel_case(
        |t| t,
        &[
            "--set",
            "solver.max_cycles=1",
            "--set",
            "solver.tolerance=1e-14",
            "--set",
            "solver.max_unconverged_steps=3",
        ],
    );
    assert_eq!(code, Some(1));
    let f = unstable_failure(&s);
    assert_eq!(f["guard"], "unconverged solve");
    assert_eq!(f["step"], 3);
    assert!(f["message"].as_str().unwrap().contains("max_cycles = 1"));
}

/// A strongly curved custom vessel: the S-bend centerline (walls slanting up to 5.4° off the
/// grid, open inlet and outlet) at 32 × 96 over 0.2 s of systole at dt = "auto". Stable as
/// above, and the domain's whole-boundary mass balance holds at every row: what the inlet
/// brings in leaves through the outlet and the open exterior (q_up = q_dw + q_exterior, to
/// round-off of the solver's tolerance).
#[test]
fn a_strongly_curved_custom_vessel_at_dt_auto() {
    let dir = tempfile::tempdir().unwrap();
    let mut all = vec![
        "run",
        "cases/centerline_s_bend.toml",
        "--set",
        "domain.cells=[32,96]",
        "--set",
        "time.dt=auto",
        "--set",
        "time.cycles=0.2",
        "--set",
        "output.series_every=5",
    ];
    all.extend(QUIET);
    let (code, summary) = run_in(dir.path(), &all);
    assert_eq!(summary["dt_choice"]["mode"], "auto", "{summary:#}");
    // 4 × 12 cm; 3× the inlet's 100 cm/s peak centre velocity is a blow-up.
    assert_stable(code, &summary, dir.path(), 300.0, 48.0, 0.125);
    let (header, rows) = series(dir.path());
    let q_up = column(&header, &rows, "q_up");
    let q_dw = column(&header, &rows, "q_dw");
    let q_ext = column(&header, &rows, "q_exterior");
    let peak = q_up.iter().fold(0.0f64, |a, q| a.max(q.abs()));
    assert!(peak > 1.0, "no inflow: peak q_up = {peak} cm²/s");
    for k in 1..rows.len() {
        let imbalance = q_up[k] - q_dw[k] - q_ext[k];
        assert!(
            imbalance.abs() < 1e-6 * peak,
            "row {k}: q_up − q_dw − q_exterior = {imbalance} cm²/s"
        );
    }
}

/// Walls sucked shut: the symmetric stenosis at 32×128 with normal_quick's α = 5e5 (its own is
/// 5e4) and undamped bridges (`wall.bridge_damping = 0`, the model before 2026-12-20: their
/// own high-frequency oscillation rings at the bridge–reservoir junction, docs/ib.md §12)
/// sucks the soft reservoir walls from 1.85 cm apart to a third of the walls' smallest
/// reference distance (the 1.0 cm throat) by t ≈ 1.35 s. The `lumen closed` guard stops it,
/// naming both walls; before the guard the run reported "ok". With the bridges damped the
/// same case stays open (α up to 2e6 measured).
#[test]
fn a_reservoir_sucked_shut_stops_with_lumen_closed() {
    let (_dir, code, s) = box_case(&[
        "cases/stenosis_symmetric.toml",
        "--set",
        "domain.cells=[32,128]",
        "--set",
        "time.dt=2e-4",
        "--set",
        "ib.scheme=stiff",
        "--set",
        "ib.penalty_stiffness=1e6",
        "--set",
        "wall.initial_pressure=35",
        "--set",
        "driving.alpha=5e5",
        "--set",
        "wall.bridge_damping=0",
        "--set",
        "time.cycles=1.5",
    ]);
    assert_eq!(code, Some(1), "{s:#}");
    let f = unstable_failure(&s);
    assert_eq!(f["guard"], "lumen closed", "{f:#}");
    let message = f["message"].as_str().unwrap();
    assert!(
        message.contains("\"left\"") && message.contains("\"right\""),
        "{message}"
    );
    let t = f["t"].as_f64().unwrap();
    assert!((1.1..1.5).contains(&t), "{t}");
    // Where: between the upper reservoir and Ω_up, near the axis.
    let y = f["where"]["position"][1].as_f64().unwrap();
    assert!((12.5..14.5).contains(&y), "{y}");
}
