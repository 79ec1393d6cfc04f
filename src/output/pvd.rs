//! The ParaView collection file (`.pvd`) that turns numbered VTK files into a time series.

use std::path::{Path, PathBuf};

/// Collects `(time, file)` entries and rewrites the `.pvd` after each addition, so the series
/// is loadable at any moment of a run.
pub struct PvdSeries {
    path: PathBuf,
    entries: Vec<(f64, String)>,
}

impl PvdSeries {
    pub fn new(path: PathBuf) -> Self {
        PvdSeries {
            path,
            entries: Vec::new(),
        }
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Adds a file (a path relative to the `.pvd`'s folder) at simulated time `t`.
    pub fn push(&mut self, t: f64, file: &str) -> std::io::Result<()> {
        self.entries.push((t, file.to_string()));
        super::write_atomic(&self.path, self.render().as_bytes()).map_err(super::naming(&self.path))
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The `(time, file)` entries so far (checkpoints).
    pub fn entries(&self) -> &[(f64, String)] {
        &self.entries
    }

    /// Replaces the entries (a resumed run) and rewrites the `.pvd` to list just them.
    pub fn restore(&mut self, entries: Vec<(f64, String)>) -> std::io::Result<()> {
        self.entries = entries;
        if self.entries.is_empty() && !self.path.exists() {
            return Ok(());
        }
        super::write_atomic(&self.path, self.render().as_bytes()).map_err(super::naming(&self.path))
    }

    fn render(&self) -> String {
        let mut s = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for (t, f) in &self.entries {
            s.push_str(&format!(
                "    <DataSet timestep=\"{t:.9e}\" group=\"\" part=\"0\" file=\"{f}\"/>\n"
            ));
        }
        s.push_str("  </Collection>\n</VTKFile>\n");
        s
    }
}
