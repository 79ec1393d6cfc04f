//! Reading a run's `series.csv` by column name.
//!
//! Runs of different scene kinds (periodic box, open boundaries) write different sets of
//! columns, so nothing here depends on positions: a column is looked up by its header name.
//! Every value is a number or empty (e.g. `rel_l2_error` without an exact solution); empty
//! becomes NaN, anything else that is not a number is an error naming file, line and column.

use std::path::{Path, PathBuf};

use super::CompareError;

/// The numeric table of one `series.csv`.
#[derive(Clone, Debug)]
pub struct Series {
    pub path: PathBuf,
    pub columns: Vec<String>,
    /// `data[c][r]`: column `c`, row `r`.
    data: Vec<Vec<f64>>,
}

impl Series {
    /// Reads and parses `path`. Only whole lines count: a run killed inside the write of its
    /// last row can leave that row without its line break ([`crate::output::series`]).
    pub fn read(path: &Path) -> Result<Series, CompareError> {
        let text = crate::input_file::read_text(path)
            .map_err(|e| CompareError::new(format!("{}: cannot read: {e}", path.display())))?;
        Series::parse(crate::output::series::complete_lines(&text), path)
    }

    /// Parses the text of a `series.csv`; `path` only names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Series, CompareError> {
        let at =
            |line: usize, m: String| CompareError::new(format!("{}:{line}: {m}", path.display()));
        let mut lines = text.lines().enumerate().map(|(k, l)| (k + 1, l));
        let (_, header) = lines
            .find(|(_, l)| !l.trim().is_empty())
            .ok_or_else(|| CompareError::new(format!("{}: empty file", path.display())))?;
        let columns: Vec<String> = header.split(',').map(|c| c.trim().to_string()).collect();
        for (k, c) in columns.iter().enumerate() {
            if c.is_empty() {
                return Err(at(1, format!("column {} has no name", k + 1)));
            }
            if columns[..k].contains(c) {
                return Err(at(1, format!("the column {c} appears twice")));
            }
        }
        let mut data = vec![Vec::new(); columns.len()];
        for (line, text) in lines {
            if text.trim().is_empty() {
                continue;
            }
            let fields: Vec<&str> = text.split(',').collect();
            if fields.len() != columns.len() {
                return Err(at(
                    line,
                    format!(
                        "{} fields, but the header has {} columns",
                        fields.len(),
                        columns.len()
                    ),
                ));
            }
            for (k, f) in fields.iter().enumerate() {
                let f = f.trim();
                let value = if f.is_empty() {
                    f64::NAN
                } else {
                    f.parse::<f64>().map_err(|_| {
                        at(
                            line,
                            format!("column {} ({}): \"{f}\" is not a number", k + 1, columns[k]),
                        )
                    })?
                };
                data[k].push(value);
            }
        }
        Ok(Series {
            path: path.to_path_buf(),
            columns,
            data,
        })
    }

    /// A run's series (`series.csv`, one row per output time): its times `t` must be finite
    /// and increase row by row — the cycle window, the time averages and the plots take the
    /// rows in time. An error names the line (the header is line 1; blank lines are skipped,
    /// which no run writes).
    pub fn times_increase(&self) -> Result<(), CompareError> {
        let Some(t) = self.column("t") else {
            return Ok(());
        };
        for (r, &now) in t.iter().enumerate() {
            let before = r.checked_sub(1).map(|b| t[b]);
            // `before` passed this test itself: finite, so `<=` is the negation of `>`.
            if !now.is_finite() || before.is_some_and(|b| now <= b) {
                let after = before
                    .map(|b| format!(" after t = {b}"))
                    .unwrap_or_default();
                return Err(CompareError::new(format!(
                    "{}:{}: t = {now}{after}: the times must be finite and increase",
                    self.path.display(),
                    r + 2
                )));
            }
        }
        Ok(())
    }

    /// Number of data rows.
    pub fn len(&self) -> usize {
        self.data.first().map_or(0, Vec::len)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The column named `name`, if the run wrote it.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .position(|c| c == name)
            .map(|k| self.data[k].as_slice())
    }

    /// The column named `name`, or an error naming the file and the column.
    pub fn required(&self, name: &str) -> Result<&[f64], CompareError> {
        self.column(name).ok_or_else(|| {
            CompareError::new(format!(
                "{}: no column \"{name}\" (a vessel run writes it; the header has: {})",
                self.path.display(),
                self.columns.join(", ")
            ))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_by_name_and_locates_errors() {
        let p = Path::new("x/series.csv");
        let s = Series::parse("t,a,b\n0,1,\n1,2,3\n", p).unwrap();
        assert_eq!(s.len(), 2);
        assert_eq!(s.column("a").unwrap(), [1.0, 2.0]);
        assert!(s.column("b").unwrap()[0].is_nan());
        assert!(s.column("c").is_none());
        let e = s.required("c").unwrap_err().to_string();
        assert!(e.contains("x/series.csv") && e.contains("\"c\""), "{e}");
        for (text, line) in [
            ("t,a\n0,1\n0,2\n", 3),
            ("t,a\n0,1\n1,2\n0.5,3\n", 4),
            ("t,a\n,1\n", 2),
        ] {
            let s = Series::parse(text, p).unwrap();
            let e = s.times_increase().unwrap_err().to_string();
            let at = format!("x/series.csv:{line}: t = ");
            assert!(
                e.contains(&at) && e.contains("must be finite and increase"),
                "{e}"
            );
        }
        let e = Series::parse("t,a\n0,1\n1,zz\n", p)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("x/series.csv:3: column 2 (a)"), "{e}");
        let e = Series::parse("t,a\n0,1,2\n", p).unwrap_err().to_string();
        assert!(e.starts_with("x/series.csv:2: 3 fields"), "{e}");
        assert!(Series::parse("", p).is_err());
    }
}
