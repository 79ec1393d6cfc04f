//! Output paths checked before anything runs (docs/outputs.md): every place a command will
//! write must be writable and free of anything in the way, and no output may overwrite or
//! remove an input the same command reads. Each refusal is bad input (exit 2) naming the flag
//! and the file; found at the end of a long run it would cost the run, or the input.

use std::path::{Path, PathBuf};

use super::CliError;
use crate::output::RunFolder;

/// `path` made absolute with its links resolved in the part that exists (the rest appended as
/// given), so that two spellings of one file compare equal.
pub(super) fn resolved(path: &Path) -> PathBuf {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut head = absolute.as_path();
    let mut tail = Vec::new();
    loop {
        if let Ok(mut real) = head.canonicalize() {
            real.extend(tail.iter().rev());
            return real;
        }
        match (head.parent(), head.file_name()) {
            (Some(parent), Some(name)) => {
                tail.push(name.to_os_string());
                head = parent;
            }
            _ => return absolute,
        }
    }
}

/// Whether the folder `dir` exists or could be made, without making it: what exists of the
/// path must be a folder one can write into (a probe file finds out). `run` asks before its
/// resource guard, so that a path like /proc/x is named as what it is, not as a full disk.
pub(super) fn can_make_folder(dir: &Path, flag: &str) -> Result<(), CliError> {
    let cannot = |what: &str, e: std::io::Error| {
        CliError::input(format!(
            "{}: cannot {what} the output folder ({flag}): {e}",
            dir.display()
        ))
    };
    let mut existing = dir;
    while !existing.exists() {
        match existing.parent() {
            Some(p) if !p.as_os_str().is_empty() => existing = p,
            _ => {
                existing = Path::new(".");
                break;
            }
        }
    }
    if existing == dir && !dir.is_dir() {
        let e = std::io::Error::new(std::io::ErrorKind::AlreadyExists, "not a folder");
        return Err(cannot("create", e));
    }
    if !existing.is_dir() {
        // Below a file: the system's own words ("Not a directory"); nothing can be made.
        if let Err(e) = std::fs::create_dir(dir) {
            return Err(cannot("create", e));
        }
    }
    let verb = if existing == dir {
        "write into"
    } else {
        "create"
    };
    let probe = existing.join(format!(".ibvessel-probe-{}", std::process::id()));
    std::fs::File::create(&probe).map_err(|e| cannot(verb, e))?;
    std::fs::remove_file(&probe).map_err(|e| cannot(verb, e))
}

/// The output file `path` (in a folder `flag` names) can be written: no folder sits at its
/// name or at its temporary name.
pub(super) fn output_file(path: &Path, flag: &str) -> Result<(), CliError> {
    for p in [crate::output::temporary_name(path), path.to_path_buf()] {
        if p.is_dir() {
            return Err(CliError::input(format!(
                "{}: a folder where this command writes a file ({flag}); move it away or choose another folder",
                p.display()
            )));
        }
    }
    Ok(())
}

/// The folder `dir` a run will write (a sweep's variant, a compared scene's run, `run --out`)
/// is a folder or absent, and nothing stands where the run writes its files
/// ([`RunFolder::obstacles`]).
pub(super) fn run_folder(dir: &Path, flag: &str) -> Result<(), CliError> {
    if dir.exists() && !dir.is_dir() {
        return Err(CliError::input(format!(
            "{}: a file where a run's output folder goes ({flag}); move it away or choose another folder",
            dir.display()
        )));
    }
    match RunFolder::new(dir).obstacles().first() {
        None => Ok(()),
        Some(p) => {
            let what = if p.is_dir() {
                "a folder where the run writes a file"
            } else {
                "a file where the run makes a folder"
            };
            Err(CliError::input(format!(
                "{}: {what} ({flag}); move it away or choose another folder",
                p.display()
            )))
        }
    }
}

/// Refuses when the run into `dir` would overwrite or remove the input file `input`.
pub(super) fn keeps_input_file(input: &Path, dir: &Path, flag: &str) -> Result<(), CliError> {
    if RunFolder::new(resolved(dir)).owns(&resolved(input)) {
        return Err(CliError::input(format!(
            "{}: this input would be overwritten or removed by the run into {} ({flag}); choose another output folder, or copy the file elsewhere first",
            input.display(),
            dir.display()
        )));
    }
    Ok(())
}

/// Refuses when an output file is the input file `input`.
pub(super) fn keeps_input_as(input: &Path, output: &Path, flag: &str) -> Result<(), CliError> {
    if resolved(input) == resolved(output) {
        return Err(CliError::input(format!(
            "{}: this input is the output {} ({flag}); choose another output folder",
            input.display(),
            output.display()
        )));
    }
    Ok(())
}

/// Refuses when the input run folder `input` is the folder `dir` a run will replace.
pub(super) fn keeps_input_folder(input: &Path, dir: &Path, flag: &str) -> Result<(), CliError> {
    if resolved(input) == resolved(dir) {
        return Err(CliError::input(format!(
            "{}: this input run folder is where a scene would run ({flag} gives {}), replacing its files; choose another output folder",
            input.display(),
            dir.display()
        )));
    }
    Ok(())
}
