//! Short open runs of centerline vessels (issue 15): the S-bend, the fusiform aneurysm, a
//! curved coronary artery and an L-shaped vessel (inlet north, outlet east) stay stable, the
//! domain conserves mass every step, the lumen's balance ∫(q_up − q_dw) − ΔA stays within the
//! straight open vessel's leak bound (tests/open_boundaries.rs), and the walls are in the
//! `.vtp` output. The mid cross-section, west/east outlet extents and the outlet coupling limit
//! of vessels whose ends or middle run east–west are checked here too.

use ibvessel::compare::series::Series;
use ibvessel::grid::{FaceBc, Side};
use ibvessel::model::{Model, Scenario};
use ibvessel::scene::load_scene;
use ibvessel::simulation::{run, NoProgress, RunOptions};
use ibvessel::vessel::SegmentKind;
use std::path::Path;

fn col(s: &Series, name: &str) -> Vec<f64> {
    s.required(name).expect("column in series.csv").to_vec()
}

fn trapezoid(t: &[f64], q: &[f64]) -> f64 {
    t.windows(2)
        .zip(q.windows(2))
        .map(|(t, q)| 0.5 * (q[0] + q[1]) * (t[1] - t[0]))
        .sum()
}

fn short_open_run(scene: &str) {
    let model = coarse_open_model(scene, &[]).unwrap();
    short_open_run_of(scene, &model);
}

/// The scene at h = 1/16 cm, Δt = 10⁻⁴ s for 0.2 s, every step in series.csv, with `extra`
/// overrides.
fn coarse_open_model(scene: &str, extra: &[String]) -> Result<Model, String> {
    let mut sets: Vec<String> = [
        "domain.cells=[64,192]",
        "time.dt=1e-4",
        "time.cycles=0.2",
        "output.fields_every=0.1",
        "output.series_every=1",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    sets.extend_from_slice(extra);
    let loaded = load_scene(Path::new(scene), &sets).map_err(|e| e.to_string())?;
    Model::from_scene(&loaded).map_err(|e| e.to_string())
}

/// Runs the model: stable, the boundary fluxes balance every step, the lumen's leak within
/// the straight open vessel's bound, walls written. Returns the series.
fn short_open_run_of(scene: &str, model: &Model) -> Series {
    let dir = tempfile::tempdir().unwrap();
    let opts = RunOptions {
        out_dir: dir.path().to_path_buf(),
        quiet: true,
        ..Default::default()
    };
    run(model, &opts, &mut NoProgress).expect("stable");
    let s = Series::read(&dir.path().join("series.csv")).expect("series.csv");
    let t = col(&s, "t");
    let (q_up, q_dw, q_ext) = (col(&s, "q_up"), col(&s, "q_dw"), col(&s, "q_exterior"));
    let peak = q_up.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    for k in 1..t.len() {
        let imbalance = q_up[k] - q_dw[k] - q_ext[k];
        assert!(
            imbalance.abs() < 1e-6 * peak,
            "{scene} t = {}: {imbalance}",
            t[k]
        );
    }
    let area = col(&s, "lumen_area");
    let net = trapezoid(&t, &q_up) - trapezoid(&t, &q_dw);
    let d_area = area[area.len() - 1] - area[0];
    let p_mean = trapezoid(&t, &col(&s, "p_transmural")) / (t[t.len() - 1] - t[0]);
    let leak_rate = (net - d_area) / (t[t.len() - 1] - t[0]) / p_mean;
    eprintln!(
        "{scene}: ∫(q_up − q_dw) = {net:.4} cm², ΔA = {d_area:.4} cm², {leak_rate:.4} cm²/s/mmHg"
    );
    assert!(
        leak_rate.abs() < 0.05,
        "{scene}: leak {leak_rate} cm²/s/mmHg"
    );
    let walls: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.starts_with("walls") && n.ends_with(".vtp"))
        .collect();
    assert!(!walls.is_empty(), "{scene}: no walls .vtp written");
    s
}

#[test]
fn s_bend_open_run_is_stable_and_conserves_mass() {
    short_open_run("cases/centerline_s_bend.toml");
}

/// The fusiform aneurysm widens to 1 cm: its probes and the lumen's initial pressure come
/// from its own walls (a tissue probe placed from the built-in straight vessel sat next to
/// the bulge, and the preloaded lumen pressure filled the built-in lumen, not this one).
///
/// With the 4-point cosine kernel it leaked 0.068 cm²/s/mmHg (bound 0.05) through its slanted
/// pressurised walls; its scene now uses the composite B-spline kernel, whose spreading turns
/// the pressure jump into a discrete gradient: 0.003 measured (geometry/README.md). That kernel
/// couples a point to less fluid than the 4-point kernels' estimate assumes, so its stiff
/// anchors need Δt = 5·10⁻⁵ s here (10⁻⁴ s went unstable at step 7).
#[test]
fn fusiform_aneurysm_open_run_is_stable_and_conserves_mass() {
    let scene = "cases/centerline_fusiform_aneurysm.toml";
    let model = coarse_open_model(scene, &["time.dt=5e-5".to_string()]).unwrap();
    short_open_run_of(scene, &model);
}

const S_BEND: &str = "cases/centerline_s_bend.toml";

fn write_csv(dir: &Path, name: &str, pts: &[[f64; 2]]) -> String {
    let mut csv = String::from("x_cm,y_cm,radius_cm\n");
    for [x, y] in pts {
        csv.push_str(&format!("{x},{y},0.4\n"));
    }
    let path = dir.join(name);
    std::fs::write(&path, csv).unwrap();
    path.display().to_string()
}

/// `n` points after the first of an arc of radius `r` about `c`, from angle `a0` to `a1`
/// (in units of π).
fn arc(c: [f64; 2], r: f64, a0: f64, a1: f64, n: usize) -> impl Iterator<Item = [f64; 2]> {
    (1..=n).map(move |k| {
        let a = std::f64::consts::PI * (a0 + (a1 - a0) * k as f64 / n as f64);
        [c[0] + r * a.cos(), c[1] + r * a.sin()]
    })
}

/// Down x = −0.5 from y = 11 to 2.5 (radius 0.4 cm).
fn down_leg() -> Vec<[f64; 2]> {
    (0..=34).map(|k| [-0.5, 11.0 - 0.25 * k as f64]).collect()
}

/// An L-shaped vessel of radius 0.4 cm: down x = −0.5 from y = 11 to 2.5, a quarter circle of
/// radius 1 about (0.5, 2.5), then east along y = 1.5 to x = 1.5. Its middle (half the
/// arclength) lies on the vertical leg, where the mid cross-section is horizontal.
fn l_shape_csv(dir: &Path) -> String {
    let mut pts = down_leg();
    pts.extend(arc([0.5, 2.5], 1.0, 1.0, 1.5, 8));
    pts.extend((1..=4).map(|k| [0.5 + 0.25 * k as f64, 1.5]));
    write_csv(dir, "l.csv", &pts)
}

/// A U: down x = −0.5, a half circle of radius 0.75 about (0.25, 2.5), up x = 1 to y = 11:
/// both ends meet the north side.
fn u_shape_csv(dir: &Path) -> String {
    let mut pts = down_leg();
    pts.extend(arc([0.25, 2.5], 0.75, 1.0, 2.0, 12));
    pts.extend((1..=34).map(|k| [1.0, 2.5 + 0.25 * k as f64]));
    write_csv(dir, "u.csv", &pts)
}

/// The S-bend scene (backflow β = 0.2 on the outlet and the exterior) with another vessel.
fn l_shape_sets(csv: &str) -> Vec<String> {
    vec![format!("vessel.centerline=\"{csv}\"")]
}

#[test]
fn an_l_shaped_vessel_runs_with_its_outlet_on_the_east_side() {
    let dir = tempfile::tempdir().unwrap();
    let csv = l_shape_csv(dir.path());
    let model = coarse_open_model(S_BEND, &l_shape_sets(&csv)).unwrap();
    let Scenario::Open(open) = &model.scenario else {
        panic!("open scenario expected")
    };
    let f = &open.boundary.faces;
    assert_eq!((f.inlet_side, f.outlet_side), (Side::North, Side::East));
    // The inlet is centred on the vertical leg (x = −0.5), the outlet on the horizontal one
    // (y = 1.5), each 0.4 cm wide on either side; the spline through the bend's points leaves
    // the last, short leg 1.2e-3 cm low, under a twentieth of a cell.
    let tol = 0.05 / 16.0;
    assert!((f.inlet_lumen[0] + 0.5).abs() < tol, "{:?}", f.inlet_lumen);
    assert!(
        (f.outlet_lumen[0] - 1.5).abs() < tol,
        "{:?}",
        f.outlet_lumen
    );
    assert!(
        (f.outlet_lumen[1] - 0.4).abs() < 1e-6,
        "{:?}",
        f.outlet_lumen
    );
    // h = 1/16: the inlet faces overlap x ∈ (−0.9, −0.1), the outlet's lie in y ∈ [1.1 + 2h,
    // 1.9 − 2h] on the east side, whose faces are pressure faces there.
    assert_eq!(f.inlet, 17..31);
    assert_eq!(f.outlets, vec![20..28]);
    let east = &model.bc.east.kinds;
    assert!(f.outlets[0]
        .clone()
        .all(|j| matches!(east[j], FaceBc::Pressure { .. })));
    // South now holds no end: a no-slip wall throughout.
    assert!(model.bc.south.kinds.iter().all(|k| *k == FaceBc::Velocity));
    let s = short_open_run_of(S_BEND, &model);
    // The inflow enters through the north inlet and leaves through the east outlet.
    let (q_up, q_dw) = (col(&s, "q_up"), col(&s, "q_dw"));
    let n = q_up.len() - 1;
    assert!(
        q_up[n] > 0.0 && q_dw[n] > 0.0,
        "q_up {} q_dw {}",
        q_up[n],
        q_dw[n]
    );
    // In the inlet anchor the flow runs south (v < 0) as prescribed; in the outlet anchor it
    // runs east (u > 0).
    let (v_up, v_up_target, v_dw) = (col(&s, "v_up"), col(&s, "v_up_target"), col(&s, "v_dw"));
    assert!(
        v_up_target[n] < 0.0 && v_up[n] < 0.0,
        "v_up {} target {}",
        v_up[n],
        v_up_target[n]
    );
    assert!(v_dw[n] > 0.0, "v_dw {}", v_dw[n]);
    assert!(col(&s, "lumen_area")
        .iter()
        .all(|a| a.is_finite() && *a > 0.0));
}

/// A straight vessel across the domain, y = 6 from x = −1.8 to 1.8 (radius 0.4 cm).
fn east_west_csv(dir: &Path) -> String {
    let pts: Vec<[f64; 2]> = (0..=4).map(|k| [-1.8 + 0.9 * k as f64, 6.0]).collect();
    write_csv(dir, "ew.csv", &pts)
}

/// The east–west vessel: inlet west, outlet east. Its middle runs along x: the mid
/// cross-section lies along the centerline's normal there (vertical), so `diameter`,
/// `wall_disp_mid` and `v_mid` (u here) are measured, as for a vessel running down the domain.
/// Without backflow stabilisation on its west and east exterior it became unstable at
/// t = 0.115 s (the tissue flowing in beside the outlet's stub at 475 cm/s), as the S-bend
/// does at 0.161 s without it.
#[test]
fn an_east_west_vessel_runs_from_its_west_inlet_to_its_east_outlet() {
    let dir = tempfile::tempdir().unwrap();
    let csv = east_west_csv(dir.path());
    let model = coarse_open_model(S_BEND, &l_shape_sets(&csv)).unwrap();
    let Scenario::Open(open) = &model.scenario else {
        panic!("open scenario expected")
    };
    let f = &open.boundary.faces;
    assert_eq!((f.inlet_side, f.outlet_side), (Side::West, Side::East));
    // h = 1/16: inlet faces overlap y ∈ (5.6, 6.4); outlet faces lie in [5.725, 6.275].
    assert_eq!(f.inlet, 89..103);
    assert_eq!(f.outlets, vec![92..100]);
    let s = short_open_run_of(S_BEND, &model);
    let (q_up, q_dw, u_up) = (col(&s, "q_up"), col(&s, "q_dw"), col(&s, "v_up"));
    let n = q_up.len() - 1;
    // The flow enters from the west (u > 0 in the inlet anchor) and leaves east.
    assert!(
        q_up[n] > 0.0 && q_dw[n] > 0.0 && u_up[n] > 0.0,
        "{} {} {}",
        q_up[n],
        q_dw[n],
        u_up[n]
    );
    // The mid cross-section across the horizontal middle: the lumen is 0.8 cm wide, widened
    // by the preload (35 mmHg on c_s = 7·10⁵ dyn/cm³: 0.067 cm each side) and the pulse; the
    // walls move symmetrically, and the axial velocity there runs east.
    let (d, disp, u_mid) = (
        col(&s, "diameter"),
        col(&s, "wall_disp_mid"),
        col(&s, "v_mid"),
    );
    for k in 0..=n {
        assert!(d[k] > 0.8 && d[k] < 1.1, "t = {}: diameter {}", k, d[k]);
        assert!(
            (d[k] - 0.8 - 2.0 * disp[k]).abs() < 1e-9,
            "diameter {} against wall_disp_mid {}",
            d[k],
            disp[k]
        );
    }
    assert!(u_mid[n] > 0.0, "v_mid {}", u_mid[n]);
}

/// The L-shaped vessel's middle lies on its vertical leg: there the normal is horizontal and
/// the mid cross-section is the built-in one's, y = const, found at the same walls.
#[test]
fn the_mid_cross_section_of_a_vertical_middle_is_horizontal() {
    let dir = tempfile::tempdir().unwrap();
    let csv = l_shape_csv(dir.path());
    let model = coarse_open_model(S_BEND, &l_shape_sets(&csv)).unwrap();
    let v = model.structures.vessel.as_ref().unwrap();
    let c = v.centerline.as_ref().unwrap();
    assert!(c.mid.runs_along_y());
    let walls = [&v.walls.left.points[..], &v.walls.right.points[..]];
    let [a, b] = c.mid.crossings(walls);
    // The reference walls at ∓0.4 cm along the normal, where the horizontal cross-section
    // finds them, within 10⁻³ cm (a sixtieth of a cell: the spline through the bend tilts
    // the leg slightly).
    let mid = &v.regions.mid;
    assert!((a + 0.4).abs() < 1e-3 && (b - 0.4).abs() < 1e-3, "{a} {b}");
    let n = c.mid.normal();
    assert!(n[1].abs() < 1e-3, "{n:?}");
    assert!(
        (c.mid.along_normal(a)[0] - mid.x_left).abs() < 1e-3
            && (c.mid.along_normal(b)[0] - mid.x_right).abs() < 1e-3,
        "{:?} {:?}",
        mid,
        [a, b]
    );
}

#[test]
fn an_open_vessel_with_both_ends_on_one_side_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let csv = u_shape_csv(dir.path());
    let e = coarse_open_model(S_BEND, &l_shape_sets(&csv)).unwrap_err();
    // The file came from --set, so the error names that --set (as validation errors do).
    assert!(
        e.contains("--set vessel.centerline=")
            && e.contains("vessel.centerline")
            && e.contains("u.csv")
            && e.contains("both ends meet the north side"),
        "{e}"
    );
}

const BOX: &str = "cases/normal_quick.toml";

/// A centerline whose ends line up through the wrap in the periodic box: a bump
/// x = 0.15 (1 − cos(2π(13 − y)/10)), y = 13 … 3, radius 0.85 cm, both ends vertical at x = 0.
fn bump_csv(dir: &Path) -> String {
    let mut csv = String::from("x_cm,y_cm,radius_cm\n");
    for k in 0..=40 {
        let y = 13.0 - 0.25 * k as f64;
        let x = 0.15 * (1.0 - (std::f64::consts::TAU * (13.0 - y) / 10.0).cos());
        csv.push_str(&format!("{x},{y},0.85\n"));
    }
    let path = dir.join("bump.csv");
    std::fs::write(&path, csv).unwrap();
    path.display().to_string()
}

#[test]
fn a_centerline_whose_ends_line_up_runs_in_the_periodic_box() {
    let dir = tempfile::tempdir().unwrap();
    let csv = bump_csv(dir.path());
    let sets: Vec<String> = [
        format!("vessel.centerline=\"{csv}\""),
        "time.cycles=0.05".into(),
        "output.fields_every=0.05".into(),
        "output.series_every=5".into(),
        "output.plots=false".into(),
    ]
    .into();
    let loaded = load_scene(Path::new(BOX), &sets).unwrap();
    let model = Model::from_scene(&loaded).unwrap();
    let v = model.structures.vessel.as_ref().unwrap();
    // The walls close through the wrap, as the built-in vessel's: a 1 cm stiff bridge at
    // each end of the artery, whose lumen is the driving region, then a soft reservoir wall
    // through the wrap (without it the two pumps would fight across a sealed rigid loop).
    assert_eq!(v.walls.left.closed_periodic_y, Some(16.0));
    let kinds: Vec<SegmentKind> = v.walls.left.segments.iter().map(|s| s.0).collect();
    assert_eq!(
        kinds,
        [
            SegmentKind::Reservoir,
            SegmentKind::Bridge,
            SegmentKind::Artery,
            SegmentKind::Bridge,
            SegmentKind::Reservoir
        ],
        "{kinds:?}"
    );
    let r = &v.regions;
    let near = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 0.07 && (a[1] - b[1]).abs() < 0.07;
    // The regions keep the stencils' reach (2h = 0.25 cm) from the artery's ends.
    assert!(near(r.up.rect.y, [13.25, 14.0]), "{:?}", r.up);
    assert!(near(r.dw.rect.y, [2.0, 2.75]), "{:?}", r.dw);
    assert!((r.up.half_width - (0.85 - 0.25)).abs() < 1e-6, "{:?}", r.up);
    let out = dir.path().join("run");
    std::fs::create_dir(&out).unwrap();
    let opts = RunOptions {
        out_dir: out.clone(),
        quiet: true,
        ..Default::default()
    };
    run(&model, &opts, &mut NoProgress).expect("stable");
    let s = Series::read(&out.join("series.csv")).expect("series.csv");
    let (q_up, p) = (col(&s, "q_up"), col(&s, "p_transmural"));
    assert!(q_up.iter().chain(&p).all(|v| v.is_finite()));
    // The pumps drive the flow downstream through the lumen, Ω_up holding its target within
    // 5 %, and the lumen stays near the diastolic 35 mmHg: a sealed loop with the pumps
    // fighting shows here as hundreds of mmHg and a pump far off its target.
    assert!(q_up[q_up.len() - 1] > 0.0, "{q_up:?}");
    let (v_up, target) = (col(&s, "v_up"), col(&s, "v_up_target"));
    let (v, t) = (v_up[v_up.len() - 1], target[target.len() - 1]);
    assert!(
        (v - t).abs() < 0.05 * t.abs(),
        "Ω_up at {v} cm/s, target {t}"
    );
    assert!(p.iter().all(|p| p.abs() < 60.0), "{p:?}");
}

#[test]
fn a_centerline_whose_ends_do_not_line_up_is_refused_in_the_box() {
    let s_bend = concat!(env!("CARGO_MANIFEST_DIR"), "/geometry/s_bend.csv");
    let sets = vec![format!("vessel.centerline=\"{s_bend}\"")];
    let e = load_scene(Path::new(BOX), &sets).unwrap_err().to_string();
    assert!(
        e.contains("s_bend.csv")
            && e.contains("line up through the wrap")
            && e.contains("layout = \"open\""),
        "{e}"
    );
}

const CURVED_ARTERY: &str = "cases/centerline_curved_artery.toml";

/// The curved LAD section (geometry/curved_lad.csv, mm; Dodge et al. 1992 diameters) at its
/// scene's grid (h = 0.1875 mm) and Δt = 2.5·10⁻⁵ s for 0.1 s (into the systolic upstroke: over
/// the first 0.05 s the inflow stays under 1 cm²/s, below the outlet's sloshing): stable, mass
/// conserved, the lumen's leak within the straight open vessel's bound (0.020 cm²/s/mmHg
/// measured), walls written.
#[test]
fn curved_artery_open_run_is_stable_and_conserves_mass() {
    let sets: Vec<String> = [
        "time.cycles=0.1",
        "output.fields_every=0.05",
        "output.series_every=1",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let loaded = load_scene(Path::new(CURVED_ARTERY), &sets).unwrap();
    let model = Model::from_scene(&loaded).unwrap();
    let Scenario::Open(open) = &model.scenario else {
        panic!("open scenario expected")
    };
    // The file's mm: the inlet is the proximal LAD (3.7 mm), the outlet the distal (1.9 mm).
    let f = &open.boundary.faces;
    assert!(
        (f.inlet_lumen[1] - 0.185).abs() < 1e-9,
        "{:?}",
        f.inlet_lumen
    );
    assert!(
        (f.outlet_lumen[1] - 0.095).abs() < 1e-9,
        "{:?}",
        f.outlet_lumen
    );
    // Centred on the file's ends, x = ∓2.5 mm, up to the spline's end slope carried along the
    // 2 mm anchors (under 10⁻³ cm, a twentieth of a cell).
    assert!(
        (f.inlet_lumen[0] + 0.25).abs() < 1e-3 && (f.outlet_lumen[0] - 0.25).abs() < 1e-3,
        "{:?} {:?}",
        f.inlet_lumen,
        f.outlet_lumen
    );
    short_open_run_of(CURVED_ARTERY, &model);
}

/// A scene for the east–west vessel with `extra` overrides.
fn east_west_model(extra: &[&str]) -> Result<Model, String> {
    let dir = tempfile::tempdir().unwrap();
    let csv = east_west_csv(dir.path());
    let mut sets = l_shape_sets(&csv);
    sets.extend(extra.iter().map(|s| s.to_string()));
    coarse_open_model(S_BEND, &sets)
}

/// On the east side the outlet's `from`/`to` are y: faces centred in [5.8, 6.2] are 93..99
/// (h = 1/16); an extent outside the lumen less the wall's reach is an error naming the key
/// and the y range.
#[test]
fn an_east_outlet_takes_its_extent_along_y() {
    let model = east_west_model(&["outlets.0.from=5.8", "outlets.0.to=6.2"]).unwrap();
    let Scenario::Open(open) = &model.scenario else {
        panic!("open scenario expected")
    };
    assert_eq!(open.boundary.faces.outlets, vec![93..99]);
    assert_eq!(open.boundary.outlets[0].faces, 93..99);
    let e = east_west_model(&["outlets.0.from=-0.2", "outlets.0.to=0.2"]).unwrap_err();
    assert!(
        e.contains("outlets.0.from") && e.contains("y ∈ [5.75, 6.25]") && e.contains("east side"),
        "{e}"
    );
}

/// The explicit coupling limit of a resistance outlet, 2ρℓ/(R w), takes the fluid column
/// along the outlet side's normal: ℓ = 4 cm (the domain's width) on the east side, not the
/// domain's 12 cm length; w = 8 faces of 1/16 cm.
#[test]
fn an_east_outlets_coupling_limit_uses_the_domain_width() {
    let r = 1000.0;
    let kind = [
        "outlets.0.kind=\"resistance\"",
        "outlets.0.resistance=1000.0",
    ];
    let model = east_west_model(&kind).unwrap();
    let Scenario::Open(open) = &model.scenario else {
        panic!("open scenario expected")
    };
    let limit = open.boundary.outlets[0].limit.as_ref().expect("a limit");
    let expected = 2.0 * 1.05 * 4.0 / (r * 0.5);
    assert!((limit.dt - expected).abs() < 1e-12 * expected, "{limit:?}");
    assert!(limit.reason.contains("ℓ = 4 cm"), "{}", limit.reason);
    // The S-bend's outlet on the south side keeps the domain's length.
    let sets: Vec<String> = kind.iter().map(|s| s.to_string()).collect();
    let south = coarse_open_model(S_BEND, &sets).unwrap();
    let Scenario::Open(open) = &south.scenario else {
        panic!("open scenario expected")
    };
    let limit = open.boundary.outlets[0].limit.as_ref().expect("a limit");
    assert!(limit.reason.contains("ℓ = 12 cm"), "{}", limit.reason);
}

/// From the command line, a centerline whose ends do not line up through the periodic wrap
/// exits 2 with the message suggesting the open layout, and writes nothing.
#[test]
fn check_refuses_a_centerline_whose_ends_do_not_line_up_with_exit_2() {
    let s_bend = concat!(env!("CARGO_MANIFEST_DIR"), "/geometry/s_bend.csv");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_ibvessel"))
        .args(["check", BOX, "--set"])
        .arg(format!("vessel.centerline=\"{s_bend}\""))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("s_bend.csv")
            && e.contains("line up through the wrap")
            && e.contains("layout = \"open\""),
        "{e}"
    );
}

#[test]
fn a_kernel_reach_wider_than_the_end_lumen_is_an_error_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let csv = bump_csv(dir.path());
    let sets = vec![
        format!("vessel.centerline=\"{csv}\""),
        "regions.kernel_reach_cells=7".into(),
    ];
    let loaded = load_scene(Path::new(BOX), &sets).unwrap();
    let Err(e) = Model::from_scene(&loaded) else {
        panic!("a reach wider than the lumen was accepted");
    };
    let e = e.to_string();
    assert!(e.contains("regions.kernel_reach_cells"), "{e}");
}
