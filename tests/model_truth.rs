//! `Model` is the single resolved truth: `check` describes the very force objects the run
//! uses, so changing one in the model changes both what `check` prints and what the run
//! computes.

use ibvessel::cli::check::describe_model;
use ibvessel::ib::forces::TargetSpring;
use ibvessel::model::{Effect, Model, WallForce};
use ibvessel::scene::load_scene;
use ibvessel::simulation::{run, NoProgress, RunOptions};
use std::path::Path;
use std::sync::Arc;

fn short_vessel() -> Model {
    let overrides = [
        "time.cycles=0.003".to_string(),
        "output.fields=false".to_string(),
    ];
    let loaded = load_scene(Path::new("cases/normal_quick.toml"), &overrides).expect("scene");
    Model::from_scene(&loaded).expect("model")
}

/// The final kinetic energy of a run of the model.
fn final_kinetic_energy(model: &Model) -> f64 {
    let dir = tempfile::tempdir().unwrap();
    let opts = RunOptions {
        out_dir: dir.path().to_path_buf(),
        quiet: true,
        ..Default::default()
    };
    run(model, &opts, &mut NoProgress).expect("run");
    let series = ibvessel::compare::series::Series::read(&dir.path().join("series.csv"))
        .expect("series.csv");
    *series
        .required("kinetic_energy")
        .expect("column")
        .last()
        .expect("rows")
}

#[test]
fn a_changed_force_changes_check_and_the_run() {
    let model = short_vessel();
    let mut stiffer = model.clone();
    let mut changed = 0;
    for e in &mut stiffer.effects {
        if let Effect::Structure(s) = e {
            if let WallForce::Elastic(f) = &s.force {
                if f.name() == "target" {
                    let spring = TargetSpring::from_curve(&model.structures.curves[s.curve])
                        .expect("a target force");
                    let c_s = spring.c_s.iter().map(|c| 1.2 * c).collect();
                    s.force = WallForce::Elastic(Arc::new(TargetSpring { c_s }));
                    changed += 1;
                }
            }
        }
    }
    assert_eq!(changed, 2, "both walls have target springs");
    let (before, after) = (describe_model(&model), describe_model(&stiffer));
    assert_ne!(before, after, "check must describe the force objects");
    let line = |text: &str| -> String {
        text.lines()
            .find(|l| l.contains("left: target"))
            .expect("the left wall's target line")
            .to_string()
    };
    assert_ne!(line(&before), line(&after));
    let (ke, ke_stiff) = (final_kinetic_energy(&model), final_kinetic_energy(&stiffer));
    assert!(
        (ke - ke_stiff).abs() > 1e-9 * ke.abs(),
        "the run must use the model's force objects: {ke} vs {ke_stiff}"
    );
}

/// The two `auto` choices (`[solver] pressure`, `[fluid] viscous`) are made once, in the model:
/// what `check` prints is what the run does. The embedded default (periodic box, Δt far inside
/// the explicit viscous limit) takes the FFT solve and the explicit viscous term, so its series
/// shows no multigrid cycle and no Helmholtz sweep; with non-periodic sides the pressure goes
/// to multigrid, and at a step beyond half the explicit limit viscosity to Crank–Nicolson.
#[test]
fn the_auto_solver_choices_check_prints_are_the_ones_the_run_takes() {
    use ibvessel::fluid::{PressureSolver, ViscousTreatment};
    let model_of = |scene: &str, sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        Model::from_scene(&load_scene(Path::new(scene), &sets).expect("scene")).expect("model")
    };
    let quick = [
        "time.cycles=0.02",
        "output.fields=false",
        "output.plots=false",
    ];
    let model = model_of("cases/default.toml", &quick);
    let text = describe_model(&model);
    assert!(text.contains("solver: fft pressure (auto"), "{text}");
    assert!(text.contains("explicit (AB2); auto"), "{text}");
    assert_eq!(model.solver.pressure, PressureSolver::Fft);
    assert_eq!(model.fluid.viscous, ViscousTreatment::Explicit);
    let dir = tempfile::tempdir().unwrap();
    let opts = RunOptions {
        out_dir: dir.path().to_path_buf(),
        quiet: true,
        ..Default::default()
    };
    run(&model, &opts, &mut NoProgress).expect("run");
    let series = ibvessel::compare::series::Series::read(&dir.path().join("series.csv"))
        .expect("series.csv");
    for column in ["pressure_cycles", "helmholtz_cycles"] {
        let c = series.required(column).expect("column");
        assert!(c.iter().all(|v| *v == 0.0), "{column}: {c:?}");
    }
    // Open boundaries: multigrid. A step of 0.6 × the explicit limit ρh²/(10μ) = 4.1e-2 s at
    // h = 1/8: Crank–Nicolson.
    let open = model_of("cases/open_pressure.toml", &["domain.cells=[32,96]"]);
    assert_eq!(open.solver.pressure, PressureSolver::Multigrid);
    assert!(describe_model(&open).contains("multigrid pressure (auto: the grid has non-periodic"));
    let coarse_step = model_of("cases/default.toml", &["time.dt=2.5e-2"]);
    assert_eq!(coarse_step.fluid.viscous, ViscousTreatment::CrankNicolson);
    assert!(describe_model(&coarse_step).contains("Crank–Nicolson (implicit); auto"));
}

/// `[ib] stiff_mobility`: `check` prints the choice and the measured saw-tooth visibility
/// on each bending line, and the run computes with it (the model's setting is the run's; a
/// changed setting changes the result).
#[test]
fn the_stiff_mobility_check_prints_is_the_one_the_run_takes() {
    let model = |mobility: &str| {
        let overrides = [
            "time.cycles=0.003".to_string(),
            "output.fields=false".to_string(),
            "ib.scheme=\"stiff\"".to_string(),
            format!("ib.stiff_mobility=\"{mobility}\""),
        ];
        let loaded = load_scene(Path::new("cases/normal_quick.toml"), &overrides).expect("scene");
        Model::from_scene(&loaded).expect("model")
    };
    let (smoothed, aligned) = (model("smoothed"), model("aligned"));
    let text = describe_model(&aligned);
    assert!(
        text.contains("stiff filter mobility aligned (a = 0.25 on "),
        "{text}"
    );
    assert!(
        text.contains(" where a point shows its saw-tooth, θ = 1); saw-tooth visibility"),
        "{text}"
    );
    assert!(text.contains(": aligned with the grid;"), "{text}");
    // The weights the run takes are the model's: per point under `aligned`, 1/4 along the
    // straight walls and the smoothed weight where a point sees its saw-tooth (the tapers and
    // the reservoirs' bends); none (uniform) under `smoothed`.
    let weights = &aligned.stiff_point_smoothing;
    assert_eq!(weights.len(), aligned.structures.curves.len());
    for (w, c) in weights.iter().zip(&aligned.structures.curves) {
        assert_eq!(w.len(), c.len(), "{}", c.name);
        assert!(w.contains(&0.25) && w.contains(&0.1875), "{}", c.name);
    }
    assert!(smoothed.stiff_point_smoothing.iter().all(Vec::is_empty));
    let text = describe_model(&smoothed);
    assert!(
        text.contains("stiff filter mobility smoothed (a = 0.1875, θ = 0.5)"),
        "{text}"
    );
    let (ks, ka) = (
        final_kinetic_energy(&smoothed),
        final_kinetic_energy(&aligned),
    );
    assert!(ks != ka, "the mobility changed nothing: {ks} and {ka}");
}
