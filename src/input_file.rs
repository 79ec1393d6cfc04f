//! Reading a file the user named (a scene, a centerline, a waveform, a checkpoint, a run
//! folder's series and summary): every such read goes through here.
//!
//! A path that is not a regular file (`/dev/zero`, a FIFO, a folder) could be read forever or
//! block forever, and a huge file would be read until memory runs out, so both are refused
//! before a byte is read; the caller names the file in its own error.

use std::io::{self, Read};
use std::path::Path;

/// The largest input file read, in bytes. A scene, centerline or waveform is kilobytes and a
/// checkpoint of the paper's largest grid tens of megabytes; 1 GiB only stops runaway reads.
pub const MAX_INPUT_BYTES: u64 = 1 << 30;

/// The bytes of the regular file at `path`, at most [`MAX_INPUT_BYTES`] of them; any other
/// path is an error of kind `InvalidInput` whose message says why.
pub fn read_bytes(path: impl AsRef<Path>) -> io::Result<Vec<u8>> {
    read_bytes_capped(path.as_ref(), MAX_INPUT_BYTES)
}

/// [`read_bytes`] as UTF-8 text.
pub fn read_text(path: impl AsRef<Path>) -> io::Result<String> {
    String::from_utf8(read_bytes(path)?).map_err(|_| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    })
}

fn read_bytes_capped(path: &Path, cap: u64) -> io::Result<Vec<u8>> {
    // The type is checked before opening: opening a FIFO blocks until a writer appears.
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(refused("not a regular file".to_string()));
    }
    if meta.len() > cap {
        return Err(too_large(meta.len(), cap));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // A file growing while it is read is still stopped at the cap.
    std::fs::File::open(path)?
        .take(cap + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > cap {
        return Err(too_large(bytes.len() as u64, cap));
    }
    Ok(bytes)
}

fn refused(message: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, message)
}

fn too_large(len: u64, cap: u64) -> io::Error {
    refused(format!(
        "the file is {}, larger than the {} input files may be",
        human_bytes(len),
        human_bytes(cap)
    ))
}

/// `512 B`, `3.0 MiB`, `1.0 GiB`.
fn human_bytes(n: u64) -> String {
    const UNITS: [&str; 4] = ["KiB", "MiB", "GiB", "TiB"];
    if n < 1024 {
        return format!("{n} B");
    }
    let mut value = n as f64 / 1024.0;
    let mut unit = 0;
    while value >= 1024.0 && unit + 1 < UNITS.len() {
        value /= 1024.0;
        unit += 1;
    }
    format!("{value:.1} {}", UNITS[unit])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn special_and_oversized_files_are_refused() {
        let e = read_bytes(Path::new("/dev/zero")).unwrap_err();
        assert_eq!(e.to_string(), "not a regular file");
        let dir = std::env::temp_dir().join(format!("ibvessel-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        assert!(read_bytes(&dir).is_err());
        let file = dir.join("f.txt");
        std::fs::write(&file, "0123456789").unwrap();
        assert_eq!(read_text(&file).unwrap(), "0123456789");
        let e = read_bytes_capped(&file, 4).unwrap_err();
        assert!(e.to_string().contains("10 B, larger than the 4 B"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn sizes_read_as_units() {
        assert_eq!(human_bytes(MAX_INPUT_BYTES), "1.0 GiB");
        assert_eq!(human_bytes(3 << 20), "3.0 MiB");
    }
}
