//! `log.txt`: what the terminal showed during a run, plus solver statistics, as whole lines
//! (written like `series.csv`, so a killed run leaves whole lines only).

use super::SeriesWriter;
use std::io::Write;
use std::path::Path;

/// Which of the log's lines also go to standard error.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Echo {
    /// Every line [`RunLog::say`] or [`RunLog::warn`] writes (`ibvessel run`).
    Everything,
    /// Warnings only (`ibvessel run --quiet`).
    Warnings,
    /// Nothing: the runs of `sweep` and `compare`, which report on the terminal themselves.
    Nothing,
}

/// The run's log; lines also go to standard error as `echo` says.
pub struct RunLog {
    out: SeriesWriter,
    echo: Echo,
}

impl RunLog {
    pub fn create(path: &Path, echo: Echo) -> std::io::Result<Self> {
        Ok(RunLog {
            out: SeriesWriter::create(path)?,
            echo,
        })
    }

    /// Continues an existing log (a resumed run); a missing one is started.
    pub fn append(path: &Path, echo: Echo) -> std::io::Result<Self> {
        let out = match std::fs::metadata(path) {
            Ok(m) => SeriesWriter::resume(path, m.len())?,
            Err(_) => SeriesWriter::create(path)?,
        };
        Ok(RunLog { out, echo })
    }

    /// A line the terminal shows too (unless quiet), e.g. the run's header.
    pub fn say(&mut self, text: &str) -> std::io::Result<()> {
        if self.echo == Echo::Everything {
            crate::say_stderr!("{text}");
        }
        self.note(text)
    }

    /// A warning: shown on the terminal also when quiet.
    pub fn warn(&mut self, text: &str) -> std::io::Result<()> {
        if self.echo != Echo::Nothing {
            crate::say_stderr!("{text}");
        }
        self.note(text)
    }

    /// A line for the log only (solver statistics, timings).
    pub fn note(&mut self, text: &str) -> std::io::Result<()> {
        for line in text.lines() {
            writeln!(self.out, "{line}")?;
        }
        Ok(())
    }

    /// A run's summary: its scalar figures, one `key: value` line each, then the table of
    /// the solver statistics per block of steps ([`super::solver_stats::log_table`]).
    pub fn summary_statistics(&mut self, summary: &serde_json::Value) -> std::io::Result<()> {
        self.note("run figures (summary.json):")?;
        if let Some(obj) = summary.as_object() {
            for (k, v) in obj {
                if !v.is_object() && !v.is_array() {
                    self.note(&format!("  {k}: {v}"))?;
                }
            }
        }
        for line in super::solver_stats::log_table(summary) {
            self.note(&line)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_and_statistics_reach_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("log.txt");
        let mut log = RunLog::create(&path, Echo::Nothing).unwrap();
        log.say("ibvessel: box").unwrap();
        log.note("two\nlines").unwrap();
        log.summary_statistics(&serde_json::json!({"steps": 10, "effects": ["a"]}))
            .unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            text,
            "ibvessel: box\ntwo\nlines\nrun figures (summary.json):\n  steps: 10\n"
        );
    }
}
