//! A short normal-artery run at 32×128 (cases/normal_quick.toml, 0.3 s: the systolic
//! rise and fall of the first beat): it stays stable, the lumen area between the driving
//! regions changes as the measured fluxes say (mass balance), and the diameter follows the
//! transmural pressure. Runs in ≈ 15 s in release.

use ibvessel::model::Model;
use ibvessel::scene::load_scene;
use ibvessel::simulation::{run, NoProgress, RunOptions};
use std::path::Path;

struct Series {
    cols: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Series {
    fn read(path: &Path) -> Series {
        let text = std::fs::read_to_string(path).expect("series.csv");
        let mut lines = text.lines();
        let cols = lines
            .next()
            .expect("header")
            .split(',')
            .map(str::to_string)
            .collect();
        let rows = lines
            .map(|l| {
                l.split(',')
                    .map(|v| v.parse::<f64>().unwrap_or(f64::NAN))
                    .collect()
            })
            .collect();
        Series { cols, rows }
    }
    fn col(&self, name: &str) -> Vec<f64> {
        let k = self
            .cols
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        self.rows.iter().map(|r| r[k]).collect()
    }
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

#[test]
fn normal_artery_short_run() {
    let dir = tempfile::tempdir().unwrap();
    let overrides = [
        "time.cycles=0.3".to_string(),
        "output.fields=false".to_string(),
        "output.series_every=5".to_string(),
    ];
    let loaded = load_scene(Path::new("cases/normal_quick.toml"), &overrides).expect("scene loads");
    let model = Model::from_scene(&loaded).expect("model builds");
    let opts = RunOptions {
        out_dir: dir.path().to_path_buf(),
        quiet: true,
    };
    let report = run(&model, &opts, &mut NoProgress).expect("the run stays stable");
    assert!(report.steps >= 3000);
    let s = Series::read(&dir.path().join("series.csv"));
    let t = s.col("t");
    let d = s.col("diameter");
    let p = s.col("p_transmural");
    let area = s.col("lumen_area");
    let (q_up, q_dw) = (s.col("q_up"), s.col("q_dw"));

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
            s.col(name).iter().all(|v| v.is_finite()),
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
    let mut int_q = 0.0;
    let mut worst: f64 = 0.0;
    let mut swing: f64 = 0.0;
    for k in 1..t.len() {
        let dt = t[k] - t[k - 1];
        int_q += 0.5 * dt * ((q_up[k] - q_dw[k]) + (q_up[k - 1] - q_dw[k - 1]));
        let da = area[k] - area[0];
        worst = worst.max((da - int_q).abs());
        swing = swing.max(da.abs()).max(int_q.abs());
    }
    // Bound: NOT the "equal within discretisation error". At h = 1/8 cm the IB walls
    // leak ≈ 0.06 cm²/s per mmHg of transmural pressure (docs/validation.md); this run measured
    // 0.51 cm² after 0.3 s. The bound 0.6 cm² guards against the leak getting worse; tighten it
    // when the leak is fixed.
    assert!(
        worst < 0.6,
        "mass balance: |ΔA − ∫(Q_up − Q_dw)dt| reached {worst} cm² (largest |ΔA| or |∫Q| {swing})"
    );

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
