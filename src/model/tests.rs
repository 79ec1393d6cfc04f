use super::*;
use crate::grid::FaceBc;
use crate::scene::parse_scene;

fn model(text: &str, sets: &[&str]) -> Model {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let loaded = parse_scene(text, "t.toml", &sets).unwrap_or_else(|e| panic!("{e}"));
    Model::from_scene(&loaded).unwrap()
}

fn names(m: &Model) -> Vec<&'static str> {
    m.effects.iter().map(Effect::name).collect()
}

const CHANNEL: &str = r#"
[domain]
x = [-0.5, 0.5]
y = [0.0, 4.0]
cells = [16, 64]
[fluid]
viscosity = 0.25
[time]
dt = 1e-3
end = 0.1
[boundary.west]
kind = "wall"
[boundary.east]
kind = "wall"
[boundary.north]
kind = "inlet"
velocity = 6.0
[boundary.south]
kind = "outlet"
pressure = 10.0
"#;

const SEGMENTED: &str = r#"
[domain]
x = [-2.0, 2.0]
y = [0.0, 4.0]
cells = [16, 16]
[time]
dt = 1e-3
cycles = 2
period = 0.5
[boundary.west]
kind = "wall"
[boundary.east]
kind = "wall"
velocity = 3.0
[boundary.north]
kind = "segmented"
segments = [
  { from = -1.0, to = 1.0, condition = { kind = "inlet", velocity = 10.0, ramp = 0.1 } },
  { from = 1.0, to = 2.0, condition = { kind = "outlet", condition = "traction" } },
]
[boundary.south]
kind = "outlet"
"#;

#[test]
fn effects_follow_the_scene() {
    let m = model(CHANNEL, &[]);
    assert_eq!(names(&m), ["convection", "viscosity", "outlet", "inlet"]);
    let m = model(CHANNEL, &["fluid.convection=off"]);
    assert_eq!(names(&m), ["viscosity", "outlet", "inlet"]);
    let m = model(CHANNEL, &["fluid.viscosity=0"]);
    assert_eq!(names(&m), ["convection", "outlet", "inlet"]);
    let m = model(CHANNEL, &["body_force.value=[0, 0]"]);
    assert!(!names(&m).contains(&"body force"));
    let m = model(
        CHANNEL,
        &["body_force.value=[0, -2.5]", "body_force.frequency=1"],
    );
    assert_eq!(names(&m)[2], "body force");
}

#[test]
fn time_and_grid_are_resolved() {
    let m = model(SEGMENTED, &[]);
    assert_eq!(m.t_end, 1.0);
    assert_eq!(m.steps, 1000);
    assert!(!m.grid.periodic_x && !m.grid.periodic_y);
    assert_eq!(m.grid.h(), 0.25);
    let m = model(CHANNEL, &["time.dt=3e-3"]);
    assert_eq!(m.steps, 34);
}

#[test]
fn segment_faces_are_assigned_by_their_centres() {
    let m = model(SEGMENTED, &[]);
    let north = &m.bc.north;
    // h = 0.25, centres at -2 + (k + ½)h: inlet [-1, 1] holds k = 4..12, outlet [1, 2]
    // holds k = 12..16, the rest are walls.
    for k in 0..16 {
        let want = match k {
            4..=11 => FaceBc::Velocity,
            12..=15 => FaceBc::Pressure { traction: true },
            _ => FaceBc::Velocity,
        };
        assert_eq!(north.kinds[k], want, "face {k}");
    }
    let Effect::Inlet(inlet) = &m.effects.iter().find(|e| e.name() == "inlet").unwrap() else {
        unreachable!()
    };
    assert_eq!(inlet.faces, 4..12);
    assert_eq!(inlet.segment, Some(0));
    assert_eq!(
        m.bc.south.kinds,
        vec![FaceBc::Pressure { traction: false }; 16]
    );
    assert!(m.bc.west.kinds.iter().all(|k| *k == FaceBc::Velocity));
    // The moving east wall's speed sits on its nodes.
    assert!(m.bc.east.tangential_velocity.iter().all(|v| *v == 3.0));
    assert!(m.bc.west.tangential_velocity.iter().all(|v| *v == 0.0));
}

#[test]
fn inlet_values_have_the_right_sign_and_ramp() {
    let m = model(SEGMENTED, &[]);
    let mut bc = m.bc.clone();
    m.update_boundary_values(1e6, &mut bc);
    // North inflow points to −y.
    assert!(bc.north.normal_velocity[4..12].iter().all(|v| *v < 0.0));
    assert!(bc.north.normal_velocity[..4].iter().all(|v| *v == 0.0));
    // Face 7 has its centre at −0.125: s = 0.4375 along [-1, 1], 4s(1−s) = 0.984375.
    assert!((bc.north.normal_velocity[7] + 10.0 * 0.984375).abs() < 1e-12);
    m.update_boundary_values(0.1, &mut bc);
    let f = 1.0 - (-1.0f64).exp();
    assert!((bc.north.normal_velocity[7] + 10.0 * 0.984375 * f).abs() < 1e-12);
    // At t = 0 the ramped inlet is closed.
    assert!(m.bc.north.normal_velocity.iter().all(|v| *v == 0.0));

    let m = model(CHANNEL, &["boundary.north.kind=inlet", "time.end=0.2"]);
    let mut bc = m.bc.clone();
    m.update_boundary_values(0.0, &mut bc);
    assert!(bc.north.normal_velocity.iter().all(|v| *v < 0.0));
    assert!(bc.south.pressure.iter().all(|p| *p == 10.0));
    // The same inlet on the south side flows in along +y.
    let flipped = CHANNEL
        .replace("kind = \"inlet\"\nvelocity = 6.0", "kind = \"outlet\"")
        .replace(
            "kind = \"outlet\"\npressure = 10.0",
            "kind = \"inlet\"\nvelocity = 6.0",
        );
    let m = model(&flipped, &[]);
    assert!(matches!(m.bc.north.kinds[0], FaceBc::Pressure { .. }));
    assert!(m.bc.south.normal_velocity.iter().all(|v| *v > 0.0));
}

#[test]
fn parabolic_flux_is_two_thirds_peak_times_width() {
    for n in [16usize, 64, 256] {
        let text = CHANNEL.replace("cells = [16, 64]", &format!("cells = [{n}, {}]", 4 * n));
        let m = model(&text, &[]);
        let q: f64 =
            m.bc.north
                .normal_velocity
                .iter()
                .map(|v| -v * m.grid.hx)
                .sum();
        let exact = 2.0 / 3.0 * 6.0 * 1.0;
        // Midpoint rule on a parabola: relative error 1/(2 n²).
        let rel = (q - exact).abs() / exact;
        assert!(rel <= 0.5 / (n * n) as f64 + 1e-12, "n = {n}: rel {rel}");
    }
}

#[test]
fn dt_limits_and_the_binding_one() {
    let m = model(CHANNEL, &["fluid.viscous=explicit"]);
    let h = 1.0 / 16.0;
    let conv = m.effects[0].dt_limit(&m).unwrap();
    // AB2's Courant number ½ at the channel's peak inflow of 6 cm/s.
    assert!((conv.dt - 0.5 * h / 6.0).abs() < 1e-15);
    let visc = m.effects[1].dt_limit(&m).unwrap();
    assert!((visc.dt - h * h * 1.05 / (10.0 * 0.25)).abs() < 1e-15);
    assert_eq!(m.binding_dt_limit().unwrap().dt, visc.dt.min(conv.dt));
    let m = model(CHANNEL, &["fluid.convection=off"]);
    assert!(
        m.binding_dt_limit().is_none(),
        "Crank–Nicolson imposes no limit"
    );
}

#[test]
fn body_force_sets_the_velocity_scale() {
    let periodic = r#"
[domain]
x = [-1.0, 1.0]
y = [0.0, 2.0]
cells = [8, 8]
[time]
dt = 1e-3
end = 2.0
[body_force]
value = [0.0, 10.0]
frequency = 2.0
"#;
    let m = model(periodic, &[]);
    assert!((m.velocity_scale() - 10.0 / (1.05 * 2.0 * std::f64::consts::PI * 2.0)).abs() < 1e-12);
    let m = model(periodic, &["body_force.frequency=0"]);
    assert!((m.velocity_scale() - 10.0 * 2.0 / 1.05).abs() < 1e-12);
}

/// `viscous = "auto"`: explicit up to half the explicit limit ρh²/(10μ), Crank–Nicolson
/// above; `dt = "auto"` is chosen as if viscosity were implicit, so it is never bound by the
/// limit that `auto` would only take on where it does not bind.
#[test]
fn auto_viscosity_is_explicit_only_where_dt_is_within_half_its_limit() {
    let limit = (1.0f64 / 16.0).powi(2) * 1.05 / (10.0 * 0.25);
    let treatment = |dt: f64| {
        let m = model(
            CHANNEL,
            &["fluid.viscous=\"auto\"", &format!("time.dt={dt:e}")],
        );
        assert_eq!(m.fluid.viscous, treatment_of_effect(&m));
        m.fluid.viscous
    };
    assert_eq!(treatment(0.25 * limit), ViscousTreatment::Explicit);
    assert_eq!(treatment(0.5 * limit), ViscousTreatment::Explicit);
    assert_eq!(treatment(0.51 * limit), ViscousTreatment::CrankNicolson);
    assert_eq!(treatment(1.5 * limit), ViscousTreatment::CrankNicolson);
    // With the explicit term the run reports its limit; with Crank–Nicolson none.
    let explicit = model(
        CHANNEL,
        &[
            "fluid.viscous=\"auto\"",
            &format!("time.dt={:e}", 0.25 * limit),
        ],
    );
    assert!((explicit.effects[1].dt_limit(&explicit).unwrap().dt - limit).abs() < 1e-15);
    // dt = "auto" on the channel: bound by the convective CFL (h/U = 1.04e-2 s, 25× the
    // viscous limit), so Crank–Nicolson.
    let m = model(CHANNEL, &["fluid.viscous=\"auto\"", "time.dt=\"auto\""]);
    assert!(m.dt > limit, "dt = {} bound by the viscous limit", m.dt);
    assert_eq!(m.fluid.viscous, ViscousTreatment::CrankNicolson);
    // Without viscosity there is nothing to treat.
    let m = model(CHANNEL, &["fluid.viscous=\"auto\"", "fluid.viscosity=0"]);
    assert!(!names(&m).contains(&"viscosity"));
}

fn treatment_of_effect(m: &Model) -> ViscousTreatment {
    m.effects
        .iter()
        .find_map(|e| match e {
            Effect::Viscosity { treatment, .. } => Some(*treatment),
            _ => None,
        })
        .expect("a viscosity effect")
}

/// AB2 applied to `y' = z y/Δt` (z = λΔt) is stable when both roots of
/// `ζ² − (1 + 3z/2)ζ + z/2 = 0` lie in the closed unit disc.
fn ab2_stable(z: (f64, f64)) -> bool {
    // ζ = (b ± √(b² − 2z))/2 with b = 1 + 3z/2, in complex arithmetic on (re, im) pairs.
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let b = (1.0 + 1.5 * z.0, 1.5 * z.1);
    let b2 = mul(b, b);
    let d = (b2.0 - 2.0 * z.0, b2.1 - 2.0 * z.1);
    let (r, theta) = (d.0.hypot(d.1).sqrt(), 0.5 * d.1.atan2(d.0));
    let s = (r * theta.cos(), r * theta.sin());
    [(b.0 + s.0, b.1 + s.1), (b.0 - s.0, b.1 - s.1)]
        .iter()
        .all(|q| 0.5 * q.0.hypot(q.1) <= 1.0 + 1e-12)
}

#[test]
fn the_convective_courant_number_is_within_ab2_upwind_stability() {
    // First-order upwind at Courant number c has the symbol z(θ) = −c(1 − e^{−iθ}): a circle
    // through 0 that leaves AB2's stability region at c = ½ exactly. `check`'s limit must lie
    // inside (the old h/U, c = 1, did not).
    let stable_at = |c: f64| {
        (0..=720).all(|k| {
            let t = k as f64 * std::f64::consts::PI / 360.0;
            ab2_stable((-c * (1.0 - t.cos()), -c * t.sin()))
        })
    };
    assert!(stable_at(CONVECTIVE_COURANT));
    assert!(!stable_at(1.0), "h/U is beyond AB2's reach");
    assert!(
        !stable_at(1.05 * CONVECTIVE_COURANT),
        "½ is the sharp bound"
    );
}
