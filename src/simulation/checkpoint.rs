//! Checkpoints: the complete state of a run between two steps, written so that `ibvessel run
//! --resume OUT` continues it with the very numbers the uninterrupted run computes.
//!
//! File layout (`OUT/checkpoints/step_NNNNNNNNN.ckpt`, little-endian):
//! the 8-byte magic `IBVCKPT\n`, the format version (u32), the payload length (u64), the
//! CRC-32 of the payload (u32), then the payload: a [`Checkpoint`] encoded by `postcard`
//! (floats as their 8 bytes, so the state comes back bit for bit). Each file is written under
//! a temporary name and renamed; the last two are kept, so a checkpoint cut by a crash still
//! leaves the one before it. What is in the state and why is in docs/outputs.md.

use super::recorder::RecorderState;
use super::step::SimulationState;
use crate::output::{naming, write_atomic, FrameClock, RunFolder};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

const MAGIC: &[u8; 8] = b"IBVCKPT\n";
/// Bumped whenever the payload's layout changes; older files are then refused by name.
pub const FORMAT_VERSION: u32 = 3;
const HEADER_BYTES: usize = 8 + 4 + 8 + 4;
/// How many checkpoints a run keeps (the newest, and the one before in case it is cut).
const KEEP: usize = 2;

/// The program that writes a checkpoint; another one refuses to resume it (its step may
/// compute other numbers).
pub fn program() -> String {
    format!("ibvessel {}", env!("CARGO_PKG_VERSION"))
}

/// Everything a resumed run needs.
#[derive(Serialize, Deserialize)]
pub struct Checkpoint {
    /// [`program`] of the run that wrote it.
    pub program: String,
    /// The resolved scene (`OUT/scene.toml` as the run wrote it).
    pub scene: String,
    /// The scene's name and where it came from, as the first run showed them.
    pub name: String,
    pub origin: String,
    /// The input files the run read (centerline, waveforms): a resume refuses changed ones.
    pub inputs: Vec<crate::scene::inputs::InputPrint>,
    /// Completed steps and the time they reached.
    pub step: usize,
    pub t: f64,
    /// Wall-clock seconds the run had taken when the checkpoint was written.
    pub wall_seconds: f64,
    /// When the next checkpoint is due.
    pub clock: FrameClock,
    pub simulation: SimulationState,
    pub recorder: RecorderState,
}

/// Why a checkpoint cannot be used; every variant names the file or folder.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    #[error("{0}: no checkpoint to resume from (the run was started without --checkpoint-every or [output] checkpoint_every, and was not interrupted)")]
    Missing(PathBuf),
    #[error("{path}: cannot resume: {why}")]
    Corrupt { path: PathBuf, why: String },
    #[error("{path}: written by {found}, this is {expected}: resume it with the program that wrote it, or start the run again")]
    OtherProgram {
        path: PathBuf,
        found: String,
        expected: String,
    },
    #[error("{path}: {why}")]
    OtherScene { path: PathBuf, why: String },
    #[error("{0}")]
    Io(#[from] std::io::Error),
}

impl CheckpointError {
    pub fn corrupt(path: &Path, why: impl Into<String>) -> Self {
        CheckpointError::Corrupt {
            path: path.to_path_buf(),
            why: why.into(),
        }
    }
}

/// `OUT/checkpoints/`.
pub fn folder_of(run: &RunFolder) -> PathBuf {
    run.checkpoints_dir()
}

fn file_name(step: usize) -> String {
    format!("step_{step:09}.ckpt")
}

/// The step a checkpoint file name holds (`None`: not a checkpoint's name).
fn step_of(path: &Path) -> Option<usize> {
    let name = path.file_name()?.to_str()?;
    name.strip_prefix("step_")?
        .strip_suffix(".ckpt")?
        .parse()
        .ok()
}

/// Writes `c` atomically into the run folder and removes all but the newest [`KEEP`];
/// returns its path.
pub fn write(run: &RunFolder, c: &Checkpoint) -> Result<PathBuf, CheckpointError> {
    let payload = postcard::to_stdvec(c)
        .map_err(|e| std::io::Error::other(format!("cannot encode the checkpoint: {e}")))?;
    let mut bytes = Vec::with_capacity(HEADER_BYTES + payload.len());
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
    bytes.extend_from_slice(&payload);
    let dir = folder_of(run);
    std::fs::create_dir_all(&dir).map_err(naming(&dir))?;
    let path = dir.join(file_name(c.step));
    write_atomic(&path, &bytes).map_err(naming(&path))?;
    let files = listed(&dir)?;
    for old in files.iter().rev().skip(KEEP) {
        std::fs::remove_file(old)?;
    }
    Ok(path)
}

/// The checkpoint files of `dir`, oldest first.
fn listed(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut files: Vec<(usize, PathBuf)> = std::fs::read_dir(dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter_map(|p| step_of(&p).map(|s| (s, p)))
        .collect();
    files.sort();
    Ok(files.into_iter().map(|(_, p)| p).collect())
}

/// Reads one checkpoint file, checking its magic, format, length and checksum.
pub fn read(path: &Path) -> Result<Checkpoint, CheckpointError> {
    let bytes = crate::input_file::read_bytes(path)
        .map_err(|e| CheckpointError::corrupt(path, e.to_string()))?;
    if bytes.len() < HEADER_BYTES || &bytes[..8] != MAGIC {
        return Err(CheckpointError::corrupt(path, "not an ibvessel checkpoint"));
    }
    let word = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes"));
    let version = word(8);
    if version != FORMAT_VERSION {
        return Err(CheckpointError::OtherProgram {
            path: path.to_path_buf(),
            found: format!("checkpoint format {version}"),
            expected: format!("{} (format {FORMAT_VERSION})", program()),
        });
    }
    let len = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
    let payload = &bytes[HEADER_BYTES..];
    if payload.len() as u64 != len {
        return Err(CheckpointError::corrupt(
            path,
            format!("truncated: {} of {len} payload bytes", payload.len()),
        ));
    }
    if crc32fast::hash(payload) != word(20) {
        return Err(CheckpointError::corrupt(path, "checksum mismatch"));
    }
    let c: Checkpoint = postcard::from_bytes(payload)
        .map_err(|e| CheckpointError::corrupt(path, format!("cannot decode: {e}")))?;
    if c.program != program() {
        return Err(CheckpointError::OtherProgram {
            path: path.to_path_buf(),
            found: c.program,
            expected: program(),
        });
    }
    Ok(c)
}

/// The newest usable checkpoint of a run folder: a newest one that is cut or corrupt is
/// reported (in the returned note) and the one before it is used.
pub fn latest(run: &Path) -> Result<(Checkpoint, PathBuf, Option<String>), CheckpointError> {
    if !run.is_dir() {
        return Err(CheckpointError::corrupt(run, "no such run folder"));
    }
    let dir = run.join("checkpoints");
    let files = listed(&dir).unwrap_or_default();
    let mut newest_error: Option<CheckpointError> = None;
    for path in files.iter().rev() {
        match read(path) {
            Ok(c) => {
                let note = newest_error.map(|e| {
                    format!(
                        "warning: {e}; using the checkpoint before it, {}",
                        path.display()
                    )
                });
                return Ok((c, path.clone(), note));
            }
            Err(e @ CheckpointError::Corrupt { .. }) if newest_error.is_none() => {
                newest_error = Some(e);
            }
            Err(e) => return Err(newest_error.unwrap_or(e)),
        }
    }
    Err(newest_error.unwrap_or_else(|| CheckpointError::Missing(run.to_path_buf())))
}

/// When checkpoints are due: checkpoint k at the first step with t ≥ k·every (k ≥ 1).
pub fn clock(every: f64, dt: f64) -> FrameClock {
    let mut c = FrameClock::new(every, dt);
    // Consume k = 0 (the initial state needs no checkpoint).
    c.due(0.0, false);
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_sort_by_step_and_parse_back() {
        assert_eq!(step_of(Path::new("a/step_000000042.ckpt")), Some(42));
        assert_eq!(step_of(Path::new("a/step_42.ckpt.tmp")), None);
        assert_eq!(step_of(Path::new("a/other.ckpt")), None);
        assert!(file_name(9) < file_name(10));
    }

    #[test]
    fn checkpoint_clock_skips_the_initial_state() {
        let mut c = clock(0.5, 0.1);
        let due: Vec<usize> = (1..=12).filter(|&n| c.due(n as f64 * 0.1, false)).collect();
        assert_eq!(due, vec![5, 10]);
        let mut none = clock(0.0, 0.1);
        assert!(!(1..100).any(|n| none.due(n as f64 * 0.1, false)));
    }
}
