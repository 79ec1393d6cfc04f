//! `series.csv` written so that a run stopped at any instant leaves only whole rows.
//!
//! The file is created empty through a temporary name and a rename, then every row (header
//! included) is collected in memory and appended with one `write` call once its line break
//! arrives. A process killed between rows leaves whole lines only; a kill *inside* that one
//! call (Linux may stop a write to the page cache at a page boundary on a fatal signal) can at
//! most leave the last row without its line break. So the guarantee readers rely on is: every
//! line that ends in `\n` is a whole row; a final unterminated fragment is not a row
//! ([`complete_lines`]).

use std::fs::File;
use std::io::Write;
use std::path::Path;

/// Appends whole lines to a table file; use it with `write!` and end each row with
/// `writeln!`.
pub struct SeriesWriter {
    file: File,
    /// For error messages.
    path: std::path::PathBuf,
    pending: Vec<u8>,
    /// Bytes in the file: whole rows only (a checkpoint records it).
    written: u64,
}

impl SeriesWriter {
    /// Creates (or replaces) `path` as an empty file, atomically.
    pub fn create(path: &Path) -> std::io::Result<Self> {
        let tmp = super::temporary_name(path);
        let file = File::create(&tmp)
            .map_err(|e| std::io::Error::new(e.kind(), format!("{}: {e}", tmp.display())))?;
        std::fs::rename(&tmp, path).map_err(super::naming(path))?;
        Ok(SeriesWriter {
            file,
            path: path.to_path_buf(),
            pending: Vec::with_capacity(1024),
            written: 0,
        })
    }

    /// Opens an existing `path` to continue it after its first `len` bytes (a resumed run:
    /// rows written after the checkpoint by the run that stopped are dropped, as the resumed
    /// run writes them again). A file shorter than `len` is an error.
    pub fn resume(path: &Path, len: u64) -> std::io::Result<Self> {
        let named =
            |e: std::io::Error| std::io::Error::new(e.kind(), format!("{}: {e}", path.display()));
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(named)?;
        let have = file.metadata().map_err(named)?.len();
        if have < len {
            return Err(named(std::io::Error::new(
                std::io::ErrorKind::UnexpectedEof,
                format!("holds {have} bytes, the checkpoint recorded {len}"),
            )));
        }
        file.set_len(len).map_err(named)?;
        Ok(SeriesWriter {
            file,
            path: path.to_path_buf(),
            pending: Vec::with_capacity(1024),
            written: len,
        })
    }

    /// Bytes of whole rows in the file so far.
    pub fn written(&self) -> u64 {
        self.written
    }

    /// Appends the complete lines gathered so far in one call.
    fn write_complete_lines(&mut self) -> std::io::Result<()> {
        if let Some(end) = self.pending.iter().rposition(|&b| b == b'\n') {
            self.file
                .write_all(&self.pending[..=end])
                .map_err(super::naming(&self.path))?;
            self.written += end as u64 + 1;
            self.pending.drain(..=end);
        }
        Ok(())
    }
}

impl Write for SeriesWriter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.pending.extend_from_slice(buf);
        if buf.contains(&b'\n') {
            self.write_complete_lines()?;
        }
        Ok(buf.len())
    }

    /// Writes the complete lines; an unfinished row stays in memory until its line break.
    fn flush(&mut self) -> std::io::Result<()> {
        self.write_complete_lines()?;
        self.file.flush().map_err(super::naming(&self.path))
    }
}

/// The part of a table file's text that holds whole rows: up to and including its last line
/// break (what [`SeriesWriter`] guarantees after any interruption).
pub fn complete_lines(text: &str) -> &str {
    match text.rfind('\n') {
        Some(end) => &text[..=end],
        None => "",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_reach_the_file_only_when_whole() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("series.csv");
        let mut w = SeriesWriter::create(&path).unwrap();
        writeln!(w, "t,a").unwrap();
        write!(w, "0.1").unwrap();
        w.flush().unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "t,a\n");
        write!(w, ",2").unwrap();
        writeln!(w).unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "t,a\n0.1,2\n");
        assert!(!dir.path().join("series.csv.tmp").exists());
    }

    #[test]
    fn an_unterminated_tail_is_not_a_row() {
        assert_eq!(complete_lines("t,a\n1,2\n3,"), "t,a\n1,2\n");
        assert_eq!(complete_lines("t,a"), "");
        assert_eq!(complete_lines("t,a\n"), "t,a\n");
    }
}
