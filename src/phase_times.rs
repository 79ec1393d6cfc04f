//! Wall time per phase of a step, for `ibvessel bench step`.
//!
//! The fluid solver, the IB system and the simulation each carry a [`PhaseTimer`] that is off
//! in normal runs: its calls are then a branch on `None` and read no clock, so a run's cost
//! and numbers do not change. A bench switches the timers on and adds up their
//! [`PhaseTimes`]. Each owner times only its own phases and skips the time spent inside a
//! callee that has its own timer, so the totals do not count anything twice.

use std::time::Instant;

/// The phases of one coupled step, in the order a step runs them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    BoundaryValues,
    Forcing,
    Interpolation,
    IbForces,
    Spreading,
    HalfStepFluid,
    ExplicitTerms,
    PredictorRhs,
    FluidBoundaryData,
    ViscousSolve,
    Projection,
    PressureSolve,
    PressureUpdate,
    Structures,
    AfterStep,
    Diagnostics,
}

impl Phase {
    pub const ALL: [Phase; 16] = [
        Phase::BoundaryValues,
        Phase::Forcing,
        Phase::Interpolation,
        Phase::IbForces,
        Phase::Spreading,
        Phase::HalfStepFluid,
        Phase::ExplicitTerms,
        Phase::PredictorRhs,
        Phase::FluidBoundaryData,
        Phase::ViscousSolve,
        Phase::Projection,
        Phase::PressureSolve,
        Phase::PressureUpdate,
        Phase::Structures,
        Phase::AfterStep,
        Phase::Diagnostics,
    ];

    /// What the phase does, for the bench table.
    pub fn label(self) -> &'static str {
        match self {
            Phase::BoundaryValues => "boundary values (inlets, outlets, scenario)",
            Phase::Forcing => "forcing (body force, driving regions)",
            Phase::Interpolation => "IB interpolation J(X)u (+ stencils at Xⁿ)",
            Phase::IbForces => "IB wall forces (+ penalty, stiff filter, stencils at X^{n+½})",
            Phase::Spreading => "IB spreading S(X)F",
            Phase::HalfStepFluid => "preliminary fluid half step (two-step)",
            Phase::ExplicitTerms => "explicit terms (velocity ghosts)",
            Phase::PredictorRhs => "predictor right-hand side (+ convection, Laplacian)",
            Phase::FluidBoundaryData => "fluid boundary data (outlets, slip)",
            Phase::ViscousSolve => "viscous solve",
            Phase::Projection => "projection (divergence but with FFT, gradient, finite check)",
            Phase::PressureSolve => "pressure solve (with FFT: + divergence)",
            Phase::PressureUpdate => "pressure update, history",
            Phase::Structures => "IB positions, massive points, checks",
            Phase::AfterStep => "after-step hooks (feedback, outlet models, pumps' force)",
            Phase::Diagnostics => "blow-up check (max |u|)",
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// Seconds accumulated per [`Phase`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PhaseTimes {
    seconds: [f64; Phase::ALL.len()],
}

impl PhaseTimes {
    pub fn seconds(&self, phase: Phase) -> f64 {
        self.seconds[phase.index()]
    }

    pub fn total(&self) -> f64 {
        self.seconds.iter().sum()
    }

    /// Adds another owner's times.
    pub fn add(&mut self, other: &PhaseTimes) {
        for (a, b) in self.seconds.iter_mut().zip(&other.seconds) {
            *a += b;
        }
    }
}

/// A lap timer that is off (`None`) unless a bench switches it on.
#[derive(Debug, Default)]
pub struct PhaseTimer(Option<Running>);

#[derive(Debug)]
struct Running {
    times: PhaseTimes,
    last: Instant,
}

impl PhaseTimer {
    /// A timer that records.
    pub fn on() -> Self {
        PhaseTimer(Some(Running {
            times: PhaseTimes::default(),
            last: Instant::now(),
        }))
    }

    /// Starts a lap now (at the start of a step, or after a callee that times itself).
    #[inline]
    pub fn begin(&mut self) {
        if let Some(r) = self.0.as_mut() {
            r.last = Instant::now();
        }
    }

    /// Charges the time since the last lap to `phase` and starts the next lap.
    #[inline]
    pub fn lap(&mut self, phase: Phase) {
        if let Some(r) = self.0.as_mut() {
            let now = Instant::now();
            r.times.seconds[phase.index()] += (now - r.last).as_secs_f64();
            r.last = now;
        }
    }

    /// The times so far (`None` when off).
    pub fn times(&self) -> Option<&PhaseTimes> {
        self.0.as_ref().map(|r| &r.times)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_off_timer_records_nothing() {
        let mut t = PhaseTimer::default();
        t.begin();
        t.lap(Phase::PressureSolve);
        assert!(t.times().is_none());
    }

    #[test]
    fn laps_charge_only_their_phase_and_skipped_time_is_not_charged() {
        let pause = std::time::Duration::from_millis(2);
        let mut t = PhaseTimer::on();
        let outer = Instant::now();
        t.begin();
        std::thread::sleep(pause);
        t.lap(Phase::ViscousSolve);
        std::thread::sleep(pause);
        t.begin();
        t.lap(Phase::Projection);
        let wall = outer.elapsed().as_secs_f64();
        let times = t.times().expect("on");
        assert!(times.seconds(Phase::ViscousSolve) >= 2e-3);
        // The second pause lies between a lap and a begin: charged to nothing.
        assert!(times.total() <= wall - 2e-3);
        assert_eq!(times.seconds(Phase::Forcing), 0.0);
        let mut sum = PhaseTimes::default();
        sum.add(times);
        sum.add(times);
        assert!((sum.total() - 2.0 * times.total()).abs() < 1e-15);
    }
}
