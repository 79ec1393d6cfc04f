//! Reading a waveform: CSV text (comments and blank lines skipped, a header naming the columns,
//! then one numeric row per sample) or computed samples, checked into increasing, finite
//! samples with a period, every error naming the file and line.

use std::path::Path;

use super::{units, Quantity, Waveform, WaveformError};
use crate::csv_lines::DataLines;

/// Relative tolerance for "uniform" sampling: decimal times like 0.005 k carry parse
/// round-off of ~1e-16, far below this, while a genuinely irregular grid is far above it.
const UNIFORM_TOL: f64 = 1e-6;

impl Waveform {
    /// Reads a waveform file. `period`: `None` takes the span implied by uniform sampling
    /// (last t + Δt − first t), which is how the shipped files omit the repeated end sample.
    pub fn from_file(path: impl AsRef<Path>, period: Option<f64>) -> Result<Self, WaveformError> {
        Self::from_file_as(path, period, None)
    }

    /// [`Self::from_file`], converting the header's units to those of `quantity` (s, and cm/s
    /// or mmHg) when one is given; a unit unknown or of another quantity is an error.
    pub fn from_file_as(
        path: impl AsRef<Path>,
        period: Option<f64>,
        quantity: Option<Quantity>,
    ) -> Result<Self, WaveformError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = crate::input_file::read_text(path).map_err(|source| WaveformError::Io {
            file: file.clone(),
            source,
        })?;
        Self::parse_as(&text, &file, period, quantity)
    }

    /// Parses CSV text; `source` names it in error messages (a file name or `<string>`).
    pub fn parse(text: &str, source: &str, period: Option<f64>) -> Result<Self, WaveformError> {
        Self::parse_as(text, source, period, None)
    }

    /// [`Self::parse`], with the units of [`Self::from_file_as`].
    pub fn parse_as(
        text: &str,
        source: &str,
        period: Option<f64>,
        quantity: Option<Quantity>,
    ) -> Result<Self, WaveformError> {
        let file = source.to_string();
        // Factors to s and the quantity's unit; exactly 1 (numbers unchanged) for s, cm/s, mmHg.
        let mut scale = [1.0, 1.0];
        let mut header: Option<(String, String)> = None;
        let mut times = Vec::new();
        let mut values = Vec::new();
        let mut lines_of_samples = Vec::new();
        let rows = DataLines::new(text);
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .trim(csv::Trim::All)
            .from_reader(rows.text.as_bytes());
        for record in reader.records() {
            let record = record.map_err(|e| WaveformError::Csv {
                file: file.clone(),
                line: rows.line(e.position()),
                message: e.to_string(),
            })?;
            let (line, trimmed) = rows.row(record.position());
            let fields: Vec<&str> = record.iter().collect();
            if fields.len() != 2 {
                return Err(WaveformError::WrongColumnCount {
                    file,
                    line,
                    expected: 2,
                    found: fields.len(),
                });
            }
            let Some(names) = &header else {
                let names = header_names(&fields, &file, line, trimmed)?;
                if let Some(q) = quantity {
                    scale =
                        units::factors(&names.0, &names.1, q).map_err(|(column, message)| {
                            WaveformError::Unit {
                                file: file.clone(),
                                line,
                                column,
                                name: fields[column - 1].to_string(),
                                message,
                            }
                        })?;
                }
                header = Some(names);
                continue;
            };
            let [t, v] = sample(&fields, names, &file, line)?;
            let (t, v) = (t * scale[0], v * scale[1]);
            if let Some(&previous) = times.last() {
                if t <= previous {
                    return Err(WaveformError::NonIncreasingTime {
                        file,
                        line,
                        t,
                        previous,
                    });
                }
            }
            times.push(t);
            values.push(v);
            lines_of_samples.push(line);
        }
        let Some((time_column, column)) = header else {
            return Err(WaveformError::TooFewSamples { file, found: 0 });
        };
        let period = match period {
            Some(p) => p,
            None => uniform_period(&times, &lines_of_samples, &file)?,
        };
        Self::build(file, time_column, column, times, values, period)
    }

    /// Builds a waveform from samples (e.g. computed ones). `period: None` as in [`Self::parse`].
    pub fn from_samples(
        name: &str,
        times: Vec<f64>,
        values: Vec<f64>,
        period: Option<f64>,
    ) -> Result<Self, WaveformError> {
        let file = format!("<{name}>");
        if times.len() != values.len() {
            return Err(WaveformError::WrongColumnCount {
                file,
                line: 0,
                expected: times.len(),
                found: values.len(),
            });
        }
        for (i, (&t, &v)) in times.iter().zip(&values).enumerate() {
            for (column, value) in [(1, t), (2, v)] {
                if !value.is_finite() {
                    return Err(WaveformError::NotFinite {
                        file,
                        line: i + 1,
                        column,
                        name: name.to_string(),
                        value,
                    });
                }
            }
            if i > 0 && t <= times[i - 1] {
                return Err(WaveformError::NonIncreasingTime {
                    file,
                    line: i + 1,
                    t,
                    previous: times[i - 1],
                });
            }
        }
        let lines: Vec<usize> = (1..=times.len()).collect();
        let period = match period {
            Some(p) => p,
            None => uniform_period(&times, &lines, &file)?,
        };
        Self::build(file, "t".into(), name.to_string(), times, values, period)
    }
}

/// The header line's two column names. It must not be numeric (a file without one would
/// silently lose its first sample and its units) and must name time first.
fn header_names(
    fields: &[&str],
    file: &str,
    line: usize,
    trimmed: &str,
) -> Result<(String, String), WaveformError> {
    if fields[0].parse::<f64>().is_ok() {
        return Err(WaveformError::MissingHeader {
            file: file.to_string(),
            line,
            found: trimmed.to_string(),
        });
    }
    let t = fields[0];
    if !(t == "t" || t.starts_with("t_")) {
        return Err(WaveformError::BadTimeHeader {
            file: file.to_string(),
            line,
            found: t.to_string(),
        });
    }
    Ok((t.to_string(), fields[1].to_string()))
}

/// One data row's time and value, each a finite number; an error names the column by its
/// header.
fn sample(
    fields: &[&str],
    (tname, vname): &(String, String),
    file: &str,
    line: usize,
) -> Result<[f64; 2], WaveformError> {
    let mut nums = [0.0; 2];
    for (column, (text, name)) in fields.iter().zip([tname, vname]).enumerate() {
        let value: f64 = text.parse().map_err(|_| WaveformError::NotANumber {
            file: file.to_string(),
            line,
            column: column + 1,
            name: name.clone(),
            text: text.to_string(),
        })?;
        if !value.is_finite() {
            return Err(WaveformError::NotFinite {
                file: file.to_string(),
                line,
                column: column + 1,
                name: name.clone(),
                value,
            });
        }
        nums[column] = value;
    }
    Ok(nums)
}

/// Period implied by uniform sampling: last t + Δt − first t.
fn uniform_period(times: &[f64], lines: &[usize], file: &str) -> Result<f64, WaveformError> {
    if times.len() < 4 {
        return Err(WaveformError::TooFewSamples {
            file: file.to_string(),
            found: times.len(),
        });
    }
    let dt = times[1] - times[0];
    for (k, w) in times.windows(2).enumerate() {
        let step = w[1] - w[0];
        if (step - dt).abs() > UNIFORM_TOL * dt {
            return Err(WaveformError::NonUniformSampling {
                file: file.to_string(),
                line: lines[k + 1],
                first: dt,
                other: step,
            });
        }
    }
    Ok(times[times.len() - 1] + dt - times[0])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_errors_name_the_line() {
        let e = Waveform::parse("# c, d\nt_s,v_cm_s\n0,1\n0.1,x\n", "f.csv", None).unwrap_err();
        assert!(e.to_string().contains("f.csv:4"), "{e}");
        let e = Waveform::parse("t_s,v\n0,1\n0.1,2,3\n", "f.csv", None).unwrap_err();
        assert!(matches!(e, WaveformError::WrongColumnCount { line: 3, .. }));
        let e = Waveform::parse("t_s,v\n0,1\n0.1,2\n0.1,3\n0.3,1\n", "f.csv", None).unwrap_err();
        assert!(matches!(
            e,
            WaveformError::NonIncreasingTime { line: 4, .. }
        ));
        let e = Waveform::parse("t_s,v\n0,1\n0.1,2\n0.2,3\n", "f.csv", None).unwrap_err();
        assert!(matches!(e, WaveformError::TooFewSamples { found: 3, .. }));
        let e = Waveform::parse("t_s,v\n0,1\n0.1,inf\n", "f.csv", None).unwrap_err();
        assert!(matches!(e, WaveformError::NotFinite { line: 3, .. }));
        let e = Waveform::parse("t_s,v\n0,1\n0.1,NaN\n", "f.csv", None).unwrap_err();
        assert!(matches!(e, WaveformError::NotFinite { line: 3, .. }));
        let e = Waveform::parse("0,1\n0.1,2\n", "f.csv", None).unwrap_err();
        assert!(matches!(e, WaveformError::MissingHeader { line: 1, .. }));
        let e = Waveform::parse("t_s,v\n0,1\n0.1,2\n0.3,1\n0.4,1\n", "f.csv", None).unwrap_err();
        assert!(matches!(
            e,
            WaveformError::NonUniformSampling { line: 4, .. }
        ));
        let e =
            Waveform::parse("t_s,v\n0,1\n0.1,2\n0.2,1\n0.3,1\n", "f.csv", Some(0.2)).unwrap_err();
        assert!(matches!(e, WaveformError::BadPeriod { .. }));
    }

    #[test]
    fn units_in_the_header_are_converted_or_refused() {
        let ms = "t_ms,velocity_mm_s\n0,10\n250,10\n500,20\n750,10\n";
        let w = Waveform::parse_as(ms, "f.csv", None, Some(Quantity::Velocity)).unwrap();
        assert_eq!(w.period(), 1.0);
        assert_eq!(w.times()[1], 0.25);
        assert_eq!(w.values()[2], 2.0);
        // Without a quantity the numbers are taken as they are (the generic reader).
        assert_eq!(Waveform::parse(ms, "f.csv", None).unwrap().period(), 1000.0);
        let p = "t_s,pressure_mmhg\n0,1\n0.25,1\n0.5,2\n0.75,1\n";
        let e = Waveform::parse_as(p, "f.csv", None, Some(Quantity::Velocity)).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("f.csv:1: column 2 (`pressure_mmhg`): a pressure unit"),
            "{e}"
        );
    }
}
