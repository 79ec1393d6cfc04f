//! What can be wrong with a waveform file or sample set, each variant naming the file and,
//! where there is one, the line.

use thiserror::Error;

/// Everything that can be wrong with a waveform file or sample set.
#[derive(Debug, Error)]
pub enum WaveformError {
    #[error("{file}: cannot read: {source}")]
    Io {
        file: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}:{line}: {message}")]
    Csv {
        file: String,
        line: usize,
        message: String,
    },
    #[error("{file}:{line}: expected a header line like `t_s,velocity_cm_s` before the data, found `{found}`")]
    MissingHeader {
        file: String,
        line: usize,
        found: String,
    },
    #[error("{file}:{line}: header column 1 must be time (`t` or `t_<unit>`), found `{found}`")]
    BadTimeHeader {
        file: String,
        line: usize,
        found: String,
    },
    #[error("{file}:{line}: column {column} (`{name}`): {message}")]
    Unit {
        file: String,
        line: usize,
        column: usize,
        name: String,
        message: String,
    },
    #[error("{file}:{line}: expected {expected} comma-separated columns, found {found}")]
    WrongColumnCount {
        file: String,
        line: usize,
        expected: usize,
        found: usize,
    },
    #[error("{file}:{line}: column {column} (`{name}`): `{text}` is not a number")]
    NotANumber {
        file: String,
        line: usize,
        column: usize,
        name: String,
        text: String,
    },
    #[error("{file}:{line}: column {column} (`{name}`): value {value} is not finite")]
    NotFinite {
        file: String,
        line: usize,
        column: usize,
        name: String,
        value: f64,
    },
    #[error("{file}:{line}: time {t} s does not increase (previous sample at {previous} s)")]
    NonIncreasingTime {
        file: String,
        line: usize,
        t: f64,
        previous: f64,
    },
    #[error("{file}: {found} samples; a periodic spline needs at least 4")]
    TooFewSamples { file: String, found: usize },
    #[error("{file}: period {period} s is invalid: {reason}")]
    BadPeriod {
        file: String,
        period: f64,
        reason: String,
    },
    #[error("{file}: sampling is not uniform (step {first} s at the start, {other} s at line {line}); give the period explicitly")]
    NonUniformSampling {
        file: String,
        line: usize,
        first: f64,
        other: f64,
    },
}
