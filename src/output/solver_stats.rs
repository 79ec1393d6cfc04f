//! The linear solvers' statistics over a run: per step the pressure solve's multigrid cycles
//! and the Crank–Nicolson Helmholtz iterations (both components), their final residuals and
//! whether they converged, gathered over the whole run and over at most [`BLOCKS`] blocks of
//! consecutive steps (so a log shows when a solve started to struggle). Reported as
//! `solver_statistics` in `summary.json` and as a table in `log.txt`.

use crate::fluid::StepStats;

/// How many blocks of steps the run is cut into.
pub const BLOCKS: usize = 10;

/// Minimum, sum and maximum of a count over steps.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Spread {
    pub min: usize,
    pub max: usize,
    pub sum: usize,
}

impl Spread {
    fn add(&mut self, value: usize, first: bool) {
        self.min = if first { value } else { self.min.min(value) };
        self.max = self.max.max(value);
        self.sum += value;
    }
}

/// The statistics of a run of consecutive steps.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepsTally {
    pub first_step: usize,
    pub last_step: usize,
    pub steps: usize,
    pub pressure_cycles: Spread,
    pub helmholtz_iterations: Spread,
    pub pressure_residual_max: f64,
    pub helmholtz_residual_max: f64,
    pub pressure_unconverged: usize,
    pub helmholtz_unconverged: usize,
}

impl StepsTally {
    fn add(&mut self, step: usize, s: &StepStats) {
        let first = self.steps == 0;
        if first {
            self.first_step = step;
        }
        self.last_step = step;
        self.steps += 1;
        self.pressure_cycles.add(s.pressure_cycles, first);
        self.helmholtz_iterations
            .add(s.helmholtz_cycles[0] + s.helmholtz_cycles[1], first);
        self.pressure_residual_max = self.pressure_residual_max.max(s.pressure_residual);
        let h = s.helmholtz_residual[0].max(s.helmholtz_residual[1]);
        self.helmholtz_residual_max = self.helmholtz_residual_max.max(h);
        self.pressure_unconverged += usize::from(!s.pressure_converged);
        self.helmholtz_unconverged += usize::from(!s.helmholtz_converged);
    }

    /// The readable form: counts as `{min, mean, max}`.
    pub fn to_json(&self) -> serde_json::Value {
        let spread = |s: &Spread| {
            serde_json::json!({
                "min": s.min,
                "mean": s.sum as f64 / self.steps.max(1) as f64,
                "max": s.max,
            })
        };
        serde_json::json!({
            "first_step": self.first_step,
            "last_step": self.last_step,
            "steps": self.steps,
            "pressure_cycles": spread(&self.pressure_cycles),
            "helmholtz_iterations": spread(&self.helmholtz_iterations),
            "pressure_residual_max": self.pressure_residual_max,
            "helmholtz_residual_max": self.helmholtz_residual_max,
            "pressure_unconverged": self.pressure_unconverged,
            "helmholtz_unconverged": self.helmholtz_unconverged,
        })
    }
}

/// The whole run's statistics and its blocks of `block_steps` steps.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolverStatistics {
    pub block_steps: usize,
    pub run: StepsTally,
    pub blocks: Vec<StepsTally>,
}

impl SolverStatistics {
    /// For a run of `steps` steps.
    pub fn new(steps: usize) -> Self {
        SolverStatistics {
            block_steps: steps.div_ceil(BLOCKS).max(1),
            run: StepsTally::default(),
            blocks: Vec::with_capacity(BLOCKS),
        }
    }

    /// Adds step `step` (1-based) with its solver statistics.
    pub fn add(&mut self, step: usize, s: &StepStats) {
        self.run.add(step, s);
        let block = (step.max(1) - 1) / self.block_steps;
        while self.blocks.len() <= block {
            self.blocks.push(StepsTally::default());
        }
        self.blocks[block].add(step, s);
    }

    /// `summary.json`'s `solver_statistics` object.
    pub fn to_json(&self) -> serde_json::Value {
        let mut run = self.run.to_json();
        if let Some(obj) = run.as_object_mut() {
            obj.insert(
                "blocks".into(),
                self.blocks
                    .iter()
                    .filter(|b| b.steps > 0)
                    .map(StepsTally::to_json)
                    .collect(),
            );
        }
        run
    }
}

/// The `log.txt` table of a summary's `solver_statistics` (one line per block, then the
/// run); empty when the summary has none.
pub fn log_table(summary: &serde_json::Value) -> Vec<String> {
    let stats = &summary["solver_statistics"];
    if !stats.is_object() {
        return Vec::new();
    }
    let line = |label: &str, b: &serde_json::Value| {
        let spread = |s: &serde_json::Value| {
            format!(
                "{}/{:.2}/{}",
                s["min"],
                s["mean"].as_f64().unwrap_or(f64::NAN),
                s["max"]
            )
        };
        let res = |v: &serde_json::Value| format!("{:.2e}", v.as_f64().unwrap_or(f64::NAN));
        format!(
            "  {label:<6} {:>17}  {:>14}  {:>9}  {:>14}  {:>9}  {:>5}/{}",
            format!("{}–{}", b["first_step"], b["last_step"]),
            spread(&b["pressure_cycles"]),
            res(&b["pressure_residual_max"]),
            spread(&b["helmholtz_iterations"]),
            res(&b["helmholtz_residual_max"]),
            b["pressure_unconverged"],
            b["helmholtz_unconverged"],
        )
    };
    let mut out = vec![
        "solver statistics per block of steps (pressure: multigrid cycles per step min/mean/max, largest final residual; Helmholtz: iterations of both components per step, largest residual; unconverged solves pressure/Helmholtz):".to_string(),
        format!(
            "  {:<6} {:>17}  {:>14}  {:>9}  {:>14}  {:>9}  {:>7}",
            "", "steps", "pressure", "residual", "Helmholtz", "residual", "unconv."
        ),
    ];
    for b in stats["blocks"].as_array().into_iter().flatten() {
        out.push(line("block", b));
    }
    out.push(line("run", stats));
    if let (Some(wall), Some(steps)) = (
        summary["wall_seconds"].as_f64(),
        stats["steps"].as_u64().filter(|&n| n > 0),
    ) {
        out.push(format!(
            "  wall time {:.3} ms per step ({wall:.2} s for {steps} steps)",
            1e3 * wall / steps as f64
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stats(p: usize, h: usize, converged: bool) -> StepStats {
        StepStats {
            pressure_cycles: p,
            pressure_residual: p as f64 * 1e-10,
            pressure_converged: converged,
            helmholtz_cycles: [h, h + 1],
            helmholtz_residual: [1e-12, 2e-12],
            helmholtz_converged: true,
            rhs_mean_removed: 0.0,
            max_velocity: 1.0,
        }
    }

    #[test]
    fn tallies_the_run_and_its_blocks() {
        let mut s = SolverStatistics::new(25);
        assert_eq!(s.block_steps, 3);
        for step in 1..=25 {
            s.add(step, &stats(step % 4 + 2, 3, step != 7));
        }
        assert_eq!(s.blocks.len(), 9);
        assert_eq!(
            (s.run.steps, s.run.first_step, s.run.last_step),
            (25, 1, 25)
        );
        assert_eq!(s.run.pressure_cycles.min, 2);
        assert_eq!(s.run.pressure_cycles.max, 5);
        assert_eq!(s.run.helmholtz_iterations.sum, 25 * 7);
        assert_eq!(s.run.pressure_unconverged, 1);
        assert_eq!((s.blocks[2].first_step, s.blocks[2].last_step), (7, 9));
        assert_eq!(s.blocks[2].pressure_unconverged, 1);
        assert_eq!(s.blocks[8].steps, 1);
        assert!((s.run.pressure_residual_max - 5e-10).abs() < 1e-20);
        let json = s.to_json();
        assert_eq!(json["blocks"].as_array().unwrap().len(), 9);
        assert_eq!(json["helmholtz_iterations"]["mean"], 7.0);
        let table = log_table(&serde_json::json!({
            "solver_statistics": json, "wall_seconds": 0.5
        }));
        assert_eq!(table.len(), 2 + 9 + 1 + 1, "{table:#?}");
        assert!(table[2].contains("1–3") && table[11].contains("1–25"));
        assert!(table[11].contains("2/3.48/5") && table[11].ends_with("1/0"));
        assert!(table[12].contains("20.000 ms per step"));
    }
}
