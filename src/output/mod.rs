//! Writers: VTK XML files for ParaView, the `.pvd` collection that makes them a time series,
//! and atomic file writes so that a failed run never leaves a half-written file behind.

pub mod clock;
pub mod csv;
pub mod curves;
pub mod fields;
pub mod folder;
pub mod frames;
pub mod log;
pub mod profiles;
pub mod pvd;
pub mod regions;
pub mod series;
pub mod solver_stats;
pub mod vtk;
pub mod walls;

pub use clock::FrameClock;
pub use folder::RunFolder;
pub use frames::Frames;
pub use log::{Echo, RunLog};
pub use profiles::ProfileSampler;
pub use series::SeriesWriter;

use std::io::Write;
use std::path::{Path, PathBuf};

/// `name.ext.tmp` beside `path`: what a file is written as before its rename (a run killed
/// mid-write can leave one; no reader lists it).
pub fn temporary_name(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp");
    path.with_file_name(name)
}

/// An I/O error with `path` in front: an error such as "No space left on device" deep in a
/// run must say which file it hit.
pub fn naming(path: &Path) -> impl Fn(std::io::Error) -> std::io::Error + '_ {
    move |e| std::io::Error::new(e.kind(), format!("{}: {e}", path.display()))
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so a
/// reader never sees a partial file; a failed write or rename removes the temporary file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = temporary_name(path);
    let written = write_new(&tmp, bytes).and_then(|()| std::fs::rename(&tmp, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// Writes a whole file at `path` (created or truncated), synced to disk where possible.
pub fn write_new(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut f = std::fs::File::create(path)?;
    f.write_all(bytes)?;
    f.sync_data().ok();
    Ok(())
}

/// Writes every `(path, bytes)` all or nothing: each to its temporary name first, renamed into
/// place only when all were written; a failure removes every temporary file left. (A rename
/// can still fail after others succeeded; callers check the targets first, see
/// `crate::cli::output_paths`.) Errors name the file.
pub fn write_all_or_none(files: &[(PathBuf, &[u8])]) -> std::io::Result<()> {
    let tmp: Vec<PathBuf> = files.iter().map(|(p, _)| temporary_name(p)).collect();
    let cleanup = |from: usize| {
        for t in &tmp[from..] {
            let _ = std::fs::remove_file(t);
        }
    };
    for (k, (path, bytes)) in files.iter().enumerate() {
        if let Err(e) = write_new(&tmp[k], bytes) {
            cleanup(0);
            return Err(naming(path)(e));
        }
    }
    for (k, (path, _)) in files.iter().enumerate() {
        if let Err(e) = std::fs::rename(&tmp[k], path) {
            cleanup(k);
            return Err(naming(path)(e));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_set_that_cannot_be_renamed_into_place_leaves_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.csv"), dir.path().join("b.md"));
        std::fs::create_dir(&b).unwrap();
        let e = write_all_or_none(&[(a.clone(), b"1"), (b.clone(), b"2")]).unwrap_err();
        assert!(e.to_string().contains("b.md"), "{e}");
        assert!(!temporary_name(&a).exists() && !temporary_name(&b).exists());
        write_all_or_none(&[(a.clone(), b"3")]).unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), b"3");
        assert!(!temporary_name(&a).exists());
    }
}
