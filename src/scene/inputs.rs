//! The files a scene reads besides itself: the centerline and the waveforms. A run writes
//! their paths absolute, as it found them, into `OUT/scene.toml` (and `sweep --emit-slurm`
//! into its scenes), so a rerun from another folder reads the same files; and it records each
//! file's length and CRC-32, so `run --resume` can refuse files changed since (docs/outputs.md).

use super::Scene;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One input file as a run read it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct InputPrint {
    /// The scene key naming the file (`vessel.centerline`, `outlets.0.pressure_waveform`, …).
    pub key: String,
    /// The absolute path read.
    pub path: String,
    pub bytes: u64,
    pub crc32: u32,
}

/// Every input-file key of `scene` that is read, with its value: `None` for an outlet's
/// pressure waveform left to its default name. Keys the scene does not read (the driving
/// waveform of a scene driven otherwise) are not listed, so they never refuse a resume.
fn keys(scene: &mut Scene) -> Vec<(String, InputName<'_>)> {
    let mut out: Vec<(String, InputName<'_>)> = Vec::new();
    if let Some(c) = scene.vessel.as_mut().and_then(|v| v.centerline.as_mut()) {
        out.push(("vessel.centerline".into(), InputName::Centerline(c)));
    }
    if let Some(d) = scene.driving.as_mut() {
        if matches!(d.desired, super::DesiredVelocity::Waveform {}) {
            let w = InputName::Waveform(&mut d.inlet_waveform);
            out.push(("driving.inlet_waveform".into(), w));
        }
    }
    if let Some(f) = scene.feedback.as_mut() {
        let w = InputName::Waveform(&mut f.pressure_waveform);
        out.push(("feedback.pressure_waveform".into(), w));
    }
    if let Some(i) = scene.inlet.as_mut() {
        out.push((
            "inlet.waveform".into(),
            InputName::Waveform(&mut i.waveform),
        ));
    }
    for (k, o) in scene.outlets.iter_mut().enumerate() {
        if let Some((default, _)) = o.target() {
            let key = format!("outlets.{k}.pressure_waveform");
            out.push((key, InputName::Outlet(&mut o.pressure_waveform, default)));
        }
    }
    out
}

/// A key's value, by how the run finds its file.
enum InputName<'a> {
    /// Read as it stands (already made relative to the scene file by the loader).
    Centerline(&'a mut String),
    /// Looked for beside the scene, then in the working directory, then built in.
    Waveform(&'a mut String),
    /// Like a waveform; `None` in the scene means the default name (the `String`).
    Outlet(&'a mut Option<String>, String),
}

impl InputName<'_> {
    /// The file on disk the run reads for this key (absolute), `None` for a built-in copy or
    /// a file not found (the run refuses those itself).
    fn file(&self, origin: &str) -> Option<PathBuf> {
        match self {
            InputName::Centerline(c) => {
                let p = Path::new(c.as_str());
                Some(std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf()))
            }
            InputName::Waveform(w) => crate::waveforms::file_read(w, origin),
            InputName::Outlet(w, default) => {
                crate::waveforms::file_read(w.as_deref().unwrap_or(default), origin)
            }
        }
    }

    fn set(&mut self, path: &Path) {
        let text = path.display().to_string();
        match self {
            InputName::Centerline(c) | InputName::Waveform(c) => **c = text,
            InputName::Outlet(w, _) => **w = Some(text),
        }
    }
}

/// `scene` (loaded from `origin`) with every input file it reads from disk named by its
/// absolute path; a waveform taken from the built-in copies keeps its name (it is built in
/// wherever the run is repeated). Applying it again changes nothing.
pub fn with_absolute_paths(scene: &Scene, origin: &str) -> Scene {
    let mut scene = scene.clone();
    for (_, mut name) in keys(&mut scene) {
        if let Some(path) = name.file(origin) {
            name.set(&path);
        }
    }
    scene
}

/// The length and CRC-32 of every input file `scene` reads from disk; a file that cannot be
/// read is an error naming it and its key.
pub fn fingerprints(scene: &Scene, origin: &str) -> Result<Vec<InputPrint>, String> {
    let mut scene = scene.clone();
    let mut prints = Vec::new();
    for (key, name) in keys(&mut scene) {
        let Some(path) = name.file(origin) else {
            continue;
        };
        let bytes = std::fs::read(&path)
            .map_err(|e| format!("{}: cannot read ({key}): {e}", path.display()))?;
        prints.push(InputPrint {
            key,
            path: path.display().to_string(),
            bytes: bytes.len() as u64,
            crc32: crc32fast::hash(&bytes),
        });
    }
    Ok(prints)
}

/// `Err` naming the first input file (and its key) that differs between the prints a run
/// `recorded` and what `scene` reads now: changed, gone, or read where the run read another
/// file or a built-in copy. How to proceed is part of the message.
pub fn unchanged(recorded: &[InputPrint], scene: &Scene, origin: &str) -> Result<(), String> {
    let how =
        "resume needs the files the run read: restore it, or start the run afresh without --resume";
    let mut scene = scene.clone();
    for (key, name) in keys(&mut scene) {
        let was = recorded.iter().find(|r| r.key == key);
        let now = name.file(origin).filter(|p| p.is_file());
        let Some(was) = was else {
            // The shipped file (`cases/data/` in the working directory) reads as the built-in
            // copy the run used.
            if let Some(now) = now.filter(|p| !crate::waveforms::is_builtin_copy(p)) {
                return Err(format!(
                    "{}: {key} now reads this file; the run used the built-in copy: {how}",
                    now.display()
                ));
            }
            continue;
        };
        if now.as_deref() != Some(Path::new(&was.path)) {
            return Err(format!(
                "{}: the {key} file the run read is gone: {how}",
                was.path
            ));
        }
        let bytes = std::fs::read(&was.path)
            .map_err(|e| format!("{}: cannot read the {key} file the run read: {e}", was.path))?;
        let (len, crc) = (bytes.len() as u64, crc32fast::hash(&bytes));
        if (len, crc) != (was.bytes, was.crc32) {
            return Err(format!(
                "{}: the {key} file changed since the run started ({} bytes, CRC-32 {:08x}; now {len} bytes, CRC-32 {crc:08x}): {how}",
                was.path, was.bytes, was.crc32
            ));
        }
    }
    Ok(())
}
