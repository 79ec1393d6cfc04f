//! Scene edges (issue round of 2026-12-25): errors the assembled model finds carry the line of
//! their key; errors inside nested tables name the nested key; a centerline whose splined
//! radius rings between its samples is warned about, or refused where the ring closes the
//! lumen; an inward preload that crosses the walls is refused before anything runs.

mod common;
use common::*;

/// An open vessel on a coarse grid (the shipped open_pressure.toml, small), with its
/// `[inlet]` and `[wall]` keys on known lines.
fn open_scene(inlet: &str, initial_pressure: f64) -> String {
    format!(
        r#"name = "open_edges"
[domain]
x = [-2.0, 2.0]
y = [0.0, 12.0]
cells = [32, 96]
[fluid]
convection = "upwind"
viscous = "crank_nicolson"
[time]
dt = 1e-4
end = 0.002
[ib]
kernel = "cosine4"
[vessel]
layout = "open"
domain_length = 12.0
artery_bottom_y = 1.0
artery_top_y = 11.0
[wall]
stiffness = 7e5
initial_pressure = {initial_pressure:?}
[boundary.west]
kind = "wall"
[boundary.east]
kind = "wall"
[inlet]
{inlet}
[[outlets]]
name = "distal"
kind = "pressure"
[exterior]
kind = "open"
"#
    )
}

/// The 1-based line of the first line of `text` that starts with `start`.
fn line_of(text: &str, start: &str) -> usize {
    text.lines()
        .position(|l| l.trim_start().starts_with(start))
        .expect("the line is in the scene")
        + 1
}

/// `text` written to DIR/name; the path as an argument.
fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> String {
    let file = dir.path().join(name);
    std::fs::write(&file, text).unwrap();
    path(&file).to_string()
}

/// `ibvessel ARGS`: exit 2 and the first stderr line, which must start with `start`.
fn refused(args: &[&str], start: &str) -> String {
    let out = ibvessel(args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    let first = err.lines().next().unwrap_or_default().to_string();
    assert!(
        first.starts_with(start),
        "{args:?}: wanted the error to start with {start:?}, got {err}"
    );
    first
}

#[test]
fn an_error_the_model_finds_names_the_line_of_its_key() {
    let dir = tempfile::tempdir().unwrap();
    let text = open_scene("profile = \"womersley\"\nharmonics = 1000", 0.0);
    let file = write(&dir, "harmonics.toml", &text);
    let line = line_of(&text, "harmonics");
    let first = refused(
        &["check", &file],
        &format!("error: {file}:{line}:1: inlet.harmonics = 1000: more than the 100 harmonics"),
    );
    assert!(first.contains("aorta_velocity.csv"), "{first}");
    // Given on the command line, the key is named by its --set.
    let text = open_scene("profile = \"womersley\"", 0.0);
    let file = write(&dir, "womersley.toml", &text);
    refused(
        &["check", &file, "--set", "inlet.harmonics=1000"],
        "error: --set inlet.harmonics=1000: inlet.harmonics = 1000",
    );
    // A waveform the model loads: the line of the outlet's key.
    let text = open_scene("", 0.0).replace(
        "kind = \"pressure\"\n",
        "kind = \"pressure\"\npressure_waveform = \"no_such.csv\"\n",
    );
    let file = write(&dir, "waveform.toml", &text);
    let line = line_of(&text, "pressure_waveform");
    refused(
        &["check", &file],
        &format!("error: {file}:{line}:1: outlets.0.pressure_waveform: "),
    );
}

/// A box whose south side is segmented, each segment on a line of its own.
const SEGMENTED: &str = r#"name = "segments"
[domain]
x = [0.0, 2.0]
y = [0.0, 2.0]
cells = [16, 16]
[time]
dt = 1e-3
end = 0.01
[boundary.west]
kind = "wall"
[boundary.east]
kind = "wall"
[boundary.south]
kind = "segmented"
segments = [
  { from = 0.0, to = 1.0, condition = { kind = "wall" } },
  SEGMENT_1
]
[boundary.north]
kind = "inlet"
velocity = 1.0
"#;

#[test]
fn an_error_inside_a_segment_names_the_segment_not_its_side() {
    let dir = tempfile::tempdir().unwrap();
    for (segment, start) in [
        // The side's own kind took this for its value ("segmented" is a side kind).
        (
            r#"{ from = 1.0, to = 2.0, condition = { kind = "segmented" } },"#,
            "boundary.south.segments.1.condition.kind: unknown value \"segmented\"",
        ),
        // Put in [boundary.south] before.
        (
            r#"{ from = 1.0, to = 2.0, condition = { kind = "inlet" } },"#,
            "missing key \"velocity\" in [boundary.south.segments.1.condition]",
        ),
        (
            r#"{ from = 1.0, condition = { kind = "wall" } },"#,
            "missing key \"to\" in [boundary.south.segments.1]",
        ),
        // Segment 0's `kind = "wall"` was named before.
        (
            r#"{ from = 1.0, to = 2.0, condition = { kind = "outlet", condition = "wall" } },"#,
            "boundary.south.segments.1.condition.condition: unknown value \"wall\"",
        ),
        (
            r#"{ from = 1.0, to = 2.0, condition = { kind = "outlet", velocity = 1.0 } },"#,
            "unknown key \"velocity\" in [boundary.south.segments.1.condition]",
        ),
    ] {
        let text = SEGMENTED.replace("SEGMENT_1", segment);
        let file = write(&dir, "segments.toml", &text);
        let line = line_of(&text, segment);
        let first = refused(&["check", &file], &format!("error: {file}:{line}:"));
        assert!(
            first.contains(start),
            "{segment}: wanted {start:?} in {first}"
        );
    }
    // The side's own problems are still the side's.
    let text = SEGMENTED
        .replace("SEGMENT_1", "")
        .replace("\"segmented\"", "\"segmentd\"");
    let file = write(&dir, "side.toml", &text);
    let line = line_of(&text, "kind = \"segmentd\"");
    refused(
        &["check", &file],
        &format!("error: {file}:{line}:1: boundary.south.kind: unknown value \"segmentd\""),
    );
}

#[test]
fn a_kind_that_takes_no_keys_refuses_any_other_key() {
    // Accepted silently before: serde lets an internally tagged unit variant ignore the rest.
    let dir = tempfile::tempdir().unwrap();
    let text = SEGMENTED.replace("SEGMENT_1", "");
    let walls = "[boundary.west]\nkind = \"wall\"\n[boundary.east]\nkind = \"wall\"\n";
    let periodic = text.replace(
        walls,
        "[boundary.west]\nkind = \"periodic\"\nvelocity = 1.0\n",
    );
    let rest = text.replace("[time]", "[initial]\nkind = \"rest\"\nprofile = 1\n[time]");
    for (text, key, table) in [
        (periodic, "velocity", "boundary.west"),
        (rest, "profile", "initial"),
    ] {
        let file = write(&dir, "unit.toml", &text);
        let line = line_of(&text, key);
        refused(
            &["check", &file],
            &format!("error: {file}:{line}:1: unknown key \"{key}\" in [{table}]"),
        );
    }
    refused(
        &[
            "check",
            "cases/normal_quick.toml",
            "--set",
            "driving.desired={ kind = \"waveform\", amplitude = 1.0 }",
        ],
        "error: --set driving.desired={ kind = \"waveform\", amplitude = 1.0 }: unknown key \"amplitude\" in [driving.desired]",
    );
}

/// cases/centerline_s_bend.toml on `jump.csv` beside it, on `cells` cells.
fn centerline_scene(cells: [usize; 2]) -> String {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/centerline_s_bend.toml"),
    )
    .unwrap();
    text.replace("\"../geometry/s_bend.csv\"", "\"jump.csv\"")
        .replace("[64, 192]", &format!("[{}, {}]", cells[0], cells[1]))
}

/// A straight vertical centerline whose radius steps from 0.5 to 1.5 cm half-way (points 0–5
/// at 0.5, 6–10 at 1.5, 1 cm apart): the not-a-knot spline dips to 0.3922 cm between points 4
/// and 5 and swells past both radii beside the step.
fn radius_step() -> String {
    let mut csv = String::from("x_cm,y_cm,radius_cm\n");
    for k in 0..=10 {
        let r = if k <= 5 { 0.5 } else { 1.5 };
        csv += &format!("0.0,{}.0,{r}\n", 11 - k);
    }
    csv
}

#[test]
fn a_splined_radius_that_rings_between_samples_is_warned_about_or_refused() {
    let dir = tempfile::tempdir().unwrap();
    write(&dir, "jump.csv", &radius_step());
    let csv = path(&dir.path().join("jump.csv")).to_string();
    // h = 1/16 cm: the 0.39 cm neck is 6 cells, a warning at the line of point 5 (line 7).
    let file = write(&dir, "jump.toml", &centerline_scene([64, 192]));
    let out = ibvessel(&["check", &file]);
    let (so, err) = (stdout(&out), stderr(&out));
    assert_eq!(out.status.code(), Some(0), "{err}");
    let warnings = format!("{so}{err}");
    assert!(
        warnings.contains(&format!(
            "warning: {csv}:7: the splined radius dips to 0.3922 cm between points 4 and 5 (radii 0.5000 and 0.5000 cm)"
        )),
        "{warnings}"
    );
    assert!(
        warnings.contains("the splined radius swells to 1.6079 cm between points 6 and 7"),
        "{warnings}"
    );
    // h = 0.2 cm: the samples are 2.5 cells, the neck under the kernel's 2h = 0.4 cm.
    let file = write(&dir, "coarse.toml", &centerline_scene([20, 60]));
    let first = refused(&["check", &file], &format!("error: {file}:"));
    assert!(
        first.contains(&format!(
            "vessel.centerline: {csv}:7 (column radius): the splined radius dips to 0.3922 cm between points 4 and 5"
        )) && first.contains("under the kernel's reach 2h = 0.4000 cm"),
        "{first}"
    );
    // A smooth radius (the shipped S-bend) rings nowhere.
    let out = ibvessel(&["check", "cases/centerline_s_bend.toml"]);
    let all = format!("{}{}", stdout(&out), stderr(&out));
    assert_eq!(out.status.code(), Some(0), "{all}");
    assert!(!all.contains("splined radius"), "{all}");
}

#[test]
fn an_inward_preload_that_crosses_the_walls_is_refused_up_front() {
    let dir = tempfile::tempdir().unwrap();
    // −600 mmHg on c_s = 7×10⁵: 1.14 cm inward, past the 0.78–0.925 cm radius. It ran and
    // stopped at step 4 as a "penalty stretch".
    let text = open_scene("", -600.0);
    let file = write(&dir, "preload.toml", &text);
    let line = line_of(&text, "initial_pressure");
    let start = format!(
        "error: {file}:{line}:1: wall.initial_pressure: -600 mmHg moves the walls inward by up to 1.1428 cm (p₀/c_s): the left and right walls would cross near ("
    );
    refused(&["check", &file], &start);
    let out_dir = dir.path().join("out");
    refused(&["run", &file, "--out", path(&out_dir)], &start);
    assert!(!out_dir.exists(), "nothing is written");
    // The centerline vessel's preload along its normals: the S-bend's 0.4 cm radius.
    refused(
        &[
            "check",
            "cases/centerline_s_bend.toml",
            "--set",
            "wall.initial_pressure=-300",
        ],
        "error: --set wall.initial_pressure=-300: wall.initial_pressure: -300 mmHg moves the walls inward by up to 0.5714 cm",
    );
    // A milder inward preload leaves a lumen and is accepted.
    let text = open_scene("", -100.0);
    let file = write(&dir, "mild.toml", &text);
    let out = ibvessel(&["check", &file]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}
