//! `ibvessel bench step` as a user meets it: the phase table and the last line's format, the
//! wall points following `--grid`, and bad arguments exiting 2. No timing is asserted.

mod common;
use common::*;

/// The numbers of the last line `ms_per_step=<a> fft_ratio=<b>`.
fn last_line_numbers(text: &str) -> (f64, f64) {
    let last = text.lines().last().expect("some output");
    let (a, b) = last
        .strip_prefix("ms_per_step=")
        .and_then(|r| r.split_once(" fft_ratio="))
        .unwrap_or_else(|| panic!("last line is not `ms_per_step=.. fft_ratio=..`: {last:?}"));
    let num = |s: &str| s.parse::<f64>().unwrap_or_else(|e| panic!("{s:?}: {e}"));
    (num(a), num(b))
}

/// The ms/step column (the one before the share) of the table row that starts with `label`.
fn row_ms(text: &str, label: &str) -> Option<f64> {
    let line = text.lines().find(|l| l.starts_with(label))?;
    let mut cols = line.split_whitespace().rev();
    let share = cols.next()?;
    share.ends_with('%').then_some(())?;
    cols.next()?.parse().ok()
}

/// `N wall points` from the header line.
fn wall_points(text: &str) -> usize {
    let head = text.lines().next().expect("a header");
    let before = head
        .split(" wall points")
        .next()
        .expect("wall points in the header");
    before.rsplit(' ').next().unwrap().parse().expect("a count")
}

#[test]
fn bench_step_prints_the_phases_and_the_last_line() {
    let out = ibvessel(&[
        "bench",
        "step",
        "--grid",
        "32x128",
        "--steps",
        "3",
        "--threads",
        "1",
    ]);
    let text = stdout(&out);
    assert_eq!(out.status.code(), Some(0), "{text}{}", stderr(&out));
    assert!(text.contains("32 × 128 cells"), "{text}");
    let (ms, ratio) = last_line_numbers(&text);
    assert!(
        ms > 0.0 && ms.is_finite() && ratio > 0.0 && ratio.is_finite(),
        "{text}"
    );
    // Every phase the normal artery's midpoint step goes through has a row.
    let phases = [
        "boundary values",
        "forcing",
        "IB interpolation",
        "IB wall forces",
        "IB spreading",
        "explicit terms",
        "predictor right-hand side",
        "viscous solve",
        "projection",
        "pressure solve",
        "pressure update",
        "IB positions",
        "after-step hooks",
        "blow-up check",
        "untimed rest of the step",
    ];
    let rows: Vec<f64> = phases
        .iter()
        .map(|p| row_ms(&text, p).unwrap_or_else(|| panic!("no row {p:?} in\n{text}")))
        .collect();
    assert!(!text.contains("preliminary fluid half step"), "{text}");
    // The rows add up to the step (printed to 3 decimals): nothing counted twice.
    let total = row_ms(&text, "Simulation::advance").expect("a total row");
    let sum: f64 = rows.iter().sum();
    let rounding = 0.0005 * (rows.len() + 1) as f64;
    assert!(
        (sum - total).abs() <= rounding,
        "rows {sum} vs total {total}\n{text}"
    );
    // The same number printed to 3 and to 4 decimals: they differ by at most 0.0005 + 0.00005.
    assert!((total - ms).abs() <= 0.00055 + 1e-12, "{text}");
}

#[test]
fn bench_step_wall_points_follow_the_grid() {
    let points = |grid: &str| {
        let out = ibvessel(&[
            "bench", "step", "--grid", grid, "--steps", "1", "--warmup", "0",
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        wall_points(&stdout(&out))
    };
    // ds defaults to h/2: halving h doubles the wall points (up to the segments' rounding).
    let ratio = points("32x128") as f64 / points("16x64") as f64;
    assert!((1.9..=2.1).contains(&ratio), "{ratio}");
}

#[test]
fn bench_step_help() {
    let out = ibvessel(&["bench", "step", "--help"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(stdout(&out).contains("--grid <NXxNY>"), "{}", stdout(&out));
}

#[test]
fn bench_step_bad_arguments_exit_2() {
    for args in [
        vec!["bench", "step", "--grid", "32"],
        vec!["bench", "step", "--grid", "0x128"],
        vec!["bench", "step", "--steps", "0"],
        vec!["bench", "step", "no/such/scene.toml"],
        vec!["bench", "step", "--set", "fluid.viscosity=-1"],
    ] {
        let out = ibvessel(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains("error"), "{args:?}");
    }
}
