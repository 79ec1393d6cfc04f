//! `ibvessel bench step`: the wall time of [`Simulation::advance`], the step a run takes, with
//! its breakdown by phase ([`crate::phase_times`]).

use std::fmt::Write;
use std::time::Instant;

use super::{RunError, Simulation};
use crate::phase_times::{Phase, PhaseTimes};

/// What [`time_steps`] measured over the timed steps (the warm-up excluded).
#[derive(Clone, Debug)]
pub struct StepTiming {
    pub steps: usize,
    /// Wall time of all timed `advance` calls (s).
    pub seconds: f64,
    /// The same steps by phase.
    pub phases: PhaseTimes,
    /// Mean multigrid cycles of the pressure solve per step.
    pub pressure_cycles: f64,
    /// Mean Helmholtz cycles (or Jacobi sweeps) per step, u and v added.
    pub helmholtz_cycles: f64,
}

impl StepTiming {
    pub fn ms_per_step(&self) -> f64 {
        1e3 * self.seconds / self.steps.max(1) as f64
    }
}

/// Advances `sim` by `warmup` untimed steps, then by `steps` steps with the phase timers on.
pub fn time_steps(
    sim: &mut Simulation,
    warmup: usize,
    steps: usize,
) -> Result<StepTiming, RunError> {
    for _ in 0..warmup {
        sim.advance()?;
    }
    sim.time_phases(true);
    let (mut pressure, mut helmholtz) = (0usize, 0usize);
    let started = Instant::now();
    for _ in 0..steps {
        sim.advance()?;
        pressure += sim.last_stats.pressure_cycles;
        helmholtz += sim.last_stats.helmholtz_cycles.iter().sum::<usize>();
    }
    let seconds = started.elapsed().as_secs_f64();
    let phases = sim.phase_times().unwrap_or_default();
    sim.time_phases(false);
    let n = steps.max(1) as f64;
    Ok(StepTiming {
        steps,
        seconds,
        phases,
        pressure_cycles: pressure as f64 / n,
        helmholtz_cycles: helmholtz as f64 / n,
    })
}

/// The phase table: ms per step and share of the step for every phase that took any time,
/// the untimed remainder, the total and the FFT yardstick; the last line is
/// `ms_per_step=<ms> fft_ratio=<step / FFT solve>`.
pub fn format_table(t: &StepTiming, fft_ms: f64) -> String {
    let per_step = |s: f64| 1e3 * s / t.steps.max(1) as f64;
    let total = t.ms_per_step();
    let share = |ms: f64| if total > 0.0 { 100.0 * ms / total } else { 0.0 };
    let mut out = String::new();
    let _ = writeln!(out, "{:<46} {:>10} {:>7}", "phase", "ms/step", "share");
    for phase in Phase::ALL {
        let s = t.phases.seconds(phase);
        if s > 0.0 {
            let ms = per_step(s);
            let _ = writeln!(out, "{:<46} {ms:>10.3} {:>6.1}%", phase.label(), share(ms));
        }
    }
    let other = total - per_step(t.phases.total());
    let _ = writeln!(
        out,
        "{:<46} {other:>10.3} {:>6.1}%",
        "untimed rest of the step",
        share(other)
    );
    let _ = writeln!(
        out,
        "{:<46} {total:>10.3} {:>6.1}%",
        "Simulation::advance", 100.0
    );
    let _ = writeln!(
        out,
        "pressure multigrid cycles per step {:.2}, Helmholtz cycles/sweeps per step (u + v) {:.2}",
        t.pressure_cycles, t.helmholtz_cycles
    );
    let _ = writeln!(
        out,
        "{:<46} {fft_ms:>10.3}",
        "FFT Poisson solve, same grid (best)"
    );
    let _ = writeln!(
        out,
        "ms_per_step={total:.4} fft_ratio={:.3}",
        total / fft_ms
    );
    out
}
