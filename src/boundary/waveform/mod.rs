//! Periodic waveforms read from CSV and interpolated by a periodic cubic spline.
//!
//! File format (see `cases/data/README.md`): lines starting with `#` are comments (they may
//! contain commas), blank lines are skipped, the first other line is a header naming the two
//! columns with their units (`t_s,velocity_cm_s`, `t_s,pressure_mmhg`; any first column named
//! `t` or `t_*` is accepted), then one numeric row per sample.
//!
//! Why a periodic cubic spline: the solver evaluates the waveform at every time step and the
//! pressure feedback and the Womersley inlet use its derivative and Fourier modes, so the
//! interpolant must be C² *across the period boundary* too; linear interpolation would put kinks
//! (and slow 1/k² Fourier decay) into the driving. The spline's second derivatives solve a
//! cyclic tridiagonal system, which we solve with the Sherman–Morrison correction of the Thomas
//! algorithm (the matrix is strictly diagonally dominant, so no pivoting is needed).
//!
//! The files: `read.rs` (CSV text and computed samples → checked samples, every error naming
//! its line), `spline.rs` (the spline's second derivatives and the cyclic solver),
//! `evaluate.rs` (the interpolant, its derivatives, mean, extrema and Fourier modes), and this
//! file, the `Waveform` built from checked samples. Readers and evaluation are apart because
//! the run only evaluates, while only the readers meet user input.

mod error;
mod evaluate;
mod read;
mod spline;
mod units;

pub use error::WaveformError;
pub use units::Quantity;

use spline::periodic_spline_second_derivatives;

/// A periodic signal given by samples and interpolated by a C² periodic cubic spline.
#[derive(Clone, Debug, PartialEq)]
pub struct Waveform {
    source: String,
    time_column: String,
    column: String,
    times: Vec<f64>,
    values: Vec<f64>,
    /// Spline second derivatives at the knots.
    second: Vec<f64>,
    period: f64,
}

impl Waveform {
    /// The waveform through checked samples, once the period is known: at least 4 samples
    /// and a period beyond their span.
    fn build(
        file: String,
        time_column: String,
        column: String,
        times: Vec<f64>,
        values: Vec<f64>,
        period: f64,
    ) -> Result<Self, WaveformError> {
        let n = times.len();
        if n < 4 {
            return Err(WaveformError::TooFewSamples { file, found: n });
        }
        let span = times[n - 1] - times[0];
        if !period.is_finite() || period <= span {
            return Err(WaveformError::BadPeriod {
                file,
                period,
                reason: format!(
                    "it must be finite and exceed the sampled span {span} s (the sample at t0 + period is implied, not listed)"
                ),
            });
        }
        let second = periodic_spline_second_derivatives(&times, &values, period);
        Ok(Self {
            source: file,
            time_column,
            column,
            times,
            values,
            second,
            period,
        })
    }

    /// Where the data came from (file name), for messages.
    pub fn source(&self) -> &str {
        &self.source
    }
    /// Header of the value column, e.g. `velocity_cm_s`.
    pub fn column(&self) -> &str {
        &self.column
    }
    /// Quantity part of the value header (`velocity` of `velocity_cm_s`).
    pub fn quantity(&self) -> &str {
        self.column.split_once('_').map_or(&self.column, |(q, _)| q)
    }
    /// Unit part of the value header (`cm_s` of `velocity_cm_s`, `` if none).
    pub fn unit(&self) -> &str {
        self.column.split_once('_').map_or("", |(_, u)| u)
    }
    /// Header of the time column (`t_s`).
    pub fn time_column(&self) -> &str {
        &self.time_column
    }
    pub fn period(&self) -> f64 {
        self.period
    }
    pub fn times(&self) -> &[f64] {
        &self.times
    }
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// A copy with every value multiplied by `factor` (e.g. mmHg → dyn/cm², or centre
    /// velocity → 2D flux (4/3)R). Exact: the spline is linear in the data.
    pub fn scaled(&self, factor: f64) -> Self {
        let mut w = self.clone();
        w.values.iter_mut().for_each(|v| *v *= factor);
        w.second.iter_mut().for_each(|v| *v *= factor);
        w
    }
}
