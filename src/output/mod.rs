//! Writers: VTK XML files for ParaView, the `.pvd` collection that makes them a time series,
//! and atomic file writes so that a failed run never leaves a half-written file behind.

pub mod csv;
pub mod curves;
pub mod fields;
pub mod pvd;
pub mod vtk;

use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so a
/// reader never sees a partial file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = path.with_extension(format!(
        "{}.tmp",
        path.extension().and_then(|e| e.to_str()).unwrap_or("")
    ));
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_data().ok();
    }
    std::fs::rename(&tmp, path)
}
