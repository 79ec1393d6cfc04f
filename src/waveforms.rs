//! Finding and loading the waveform files a scene names.
//!
//! A relative path is looked up beside the scene file, then in the working directory; the
//! waveforms shipped in `cases/data/` are also built into the binary, so a scene naming them
//! (or the embedded default scene) runs from any folder.

use crate::boundary::waveform::{Quantity, Waveform};
use std::path::{Path, PathBuf};

/// The shipped waveforms, by file name.
const BUILTIN: [(&str, &str); 2] = [
    (
        "aorta_velocity.csv",
        include_str!("../cases/data/aorta_velocity.csv"),
    ),
    (
        "aorta_pressure.csv",
        include_str!("../cases/data/aorta_pressure.csv"),
    ),
];

/// The places `name` is looked for, in order, for the scene at `origin`: an absolute path as
/// it is; a relative one beside the scene file (not for `<default>`), then in the working
/// directory.
fn candidates(name: &str, origin: &str) -> Vec<PathBuf> {
    let given = Path::new(name);
    let mut tried: Vec<PathBuf> = Vec::new();
    if given.is_absolute() {
        tried.push(given.to_path_buf());
    } else {
        if let Some(dir) = Path::new(origin).parent() {
            if !origin.starts_with('<') {
                tried.push(dir.join(given));
            }
        }
        tried.push(given.to_path_buf());
    }
    tried
}

/// The first candidate that exists: anything that exists is read, so a folder or a device is
/// refused as such by the reader rather than reported missing.
fn found(tried: &[PathBuf]) -> Option<&PathBuf> {
    tried.iter().find(|p| p.exists())
}

/// The file [`load`] reads for `name` in the scene at `origin`, made absolute (so another
/// working directory reads the same file); `None` when it would take the built-in copy or
/// find nothing. Only a regular file counts: a folder or a device found is refused by the
/// reader under the name the scene gave.
pub fn file_read(name: &str, origin: &str) -> Option<PathBuf> {
    let tried = candidates(name, origin);
    found(&tried)
        .filter(|p| p.is_file())
        .map(|p| std::path::absolute(p).unwrap_or_else(|_| p.clone()))
}

/// Whether `path` holds exactly the built-in copy of the waveform of its file name.
pub fn is_builtin_copy(path: &Path) -> bool {
    let file_name = path.file_name().and_then(|f| f.to_str()).unwrap_or("");
    let same = |text: &str| std::fs::read(path).is_ok_and(|b| b == text.as_bytes());
    BUILTIN
        .iter()
        .any(|(n, text)| *n == file_name && same(text))
}

/// Loads `name` for the scene at `origin` (a path, or `<default>`) as a `quantity`, in s and
/// cm/s or mmHg whatever units its header names. Errors name the file and line (from the
/// waveform parser) or every place that was searched.
pub fn load(name: &str, origin: &str, quantity: Quantity) -> Result<Waveform, String> {
    let given = Path::new(name);
    let tried = candidates(name, origin);
    if let Some(path) = found(&tried) {
        return Waveform::from_file_as(path, None, Some(quantity)).map_err(|e| e.to_string());
    }
    let file_name = given.file_name().and_then(|f| f.to_str()).unwrap_or("");
    if let Some((_, text)) = BUILTIN.iter().find(|(n, _)| *n == file_name) {
        return Waveform::parse_as(
            text,
            &format!("<built-in {file_name}>"),
            None,
            Some(quantity),
        )
        .map_err(|e| e.to_string());
    }
    Err(format!(
        "waveform file {name} not found (looked in {})",
        tried
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_waveforms_are_found_from_anywhere() {
        let w = load(
            "nowhere/aorta_velocity.csv",
            "<default>",
            Quantity::Velocity,
        )
        .unwrap();
        assert!((w.max().1 - 100.0).abs() < 5.0);
        let p = load("aorta_pressure.csv", "/tmp/x.toml", Quantity::Pressure).unwrap();
        assert!(p.max().1 > 50.0 && p.min().1 < 40.0);
        let e = load("missing.csv", "cases/x.toml", Quantity::Velocity).unwrap_err();
        assert!(e.contains("missing.csv") && e.contains("cases"), "{e}");
    }
}
