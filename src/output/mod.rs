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
/// reader never sees a partial file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = temporary_name(path);
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_data().ok();
    }
    std::fs::rename(&tmp, path)
}
