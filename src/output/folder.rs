//! The layout of a run folder: one place that knows where every output file lives, so the
//! writers, `compare`, `sweep --collect` and the plots agree on it (docs/outputs.md).
//!
//! ```text
//! OUT/scene.toml  series.csv  summary.json  log.txt  regions.vtp  walls_cycle.vtp
//! OUT/velocity_profiles.csv
//! OUT/fields.pvd  OUT/fields/NNNNNN.vtr
//! OUT/walls.pvd   OUT/walls/NNNNNN.vtp
//! OUT/plots/*.png
//! ```

use std::path::{Path, PathBuf};

/// The paths of one run's output folder (nothing is created until [`RunFolder::create`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunFolder {
    root: PathBuf,
}

impl RunFolder {
    /// The folder at `root` (which need not exist yet).
    pub fn new(root: impl Into<PathBuf>) -> Self {
        RunFolder { root: root.into() }
    }

    /// Creates the folder (its subfolders are made by the writers that fill them, so a run
    /// without frames or plots has none).
    pub fn create(root: impl Into<PathBuf>) -> std::io::Result<Self> {
        let folder = RunFolder::new(root);
        std::fs::create_dir_all(folder.root())?;
        Ok(folder)
    }

    pub fn root(&self) -> &Path {
        &self.root
    }

    /// The scene as resolved (file + overrides): rerunning it repeats the run.
    pub fn scene(&self) -> PathBuf {
        self.root.join("scene.toml")
    }

    pub fn series(&self) -> PathBuf {
        self.root.join("series.csv")
    }

    /// Written only by a run that finished.
    pub fn summary(&self) -> PathBuf {
        self.root.join("summary.json")
    }

    pub fn log(&self) -> PathBuf {
        self.root.join("log.txt")
    }

    /// Driving regions, probes, inlet and outlet faces (written once).
    pub fn regions(&self) -> PathBuf {
        self.root.join("regions.vtp")
    }

    /// The velocity profiles across the channel at eight phases of the last period (scenes
    /// with a channel exact solution).
    pub fn velocity_profiles(&self) -> PathBuf {
        self.root.join("velocity_profiles.csv")
    }

    /// The walls at the end with the last cycle's wall shear stress statistics.
    pub fn walls_cycle(&self) -> PathBuf {
        self.root.join("walls_cycle.vtp")
    }

    pub fn fields_pvd(&self) -> PathBuf {
        self.root.join("fields.pvd")
    }

    pub fn fields_dir(&self) -> PathBuf {
        self.root.join(FIELDS)
    }

    pub fn walls_pvd(&self) -> PathBuf {
        self.root.join("walls.pvd")
    }

    pub fn walls_dir(&self) -> PathBuf {
        self.root.join(WALLS)
    }

    pub fn plots_dir(&self) -> PathBuf {
        self.root.join(PLOTS)
    }

    /// `checkpoints/step_NNNNNNNNN.ckpt` (`crate::simulation::checkpoint`).
    pub fn checkpoints_dir(&self) -> PathBuf {
        self.root.join(CHECKPOINTS)
    }

    /// `plots/<name>.png`.
    pub fn plot(&self, name: &str) -> PathBuf {
        self.plots_dir().join(format!("{name}.png"))
    }

    /// Frame `k` of the field series, relative to the root (as the `.pvd` lists it).
    pub fn field_frame(k: usize) -> String {
        format!("{FIELDS}/{k:06}.vtr")
    }

    /// Frame `k` of the wall series, relative to the root (as the `.pvd` lists it).
    pub fn wall_frame(k: usize) -> String {
        format!("{WALLS}/{k:06}.vtp")
    }

    /// Whether `dir` holds a finished run (its series and summary).
    pub fn is_finished_run(dir: &Path) -> bool {
        let f = RunFolder::new(dir);
        f.series().is_file() && f.summary().is_file()
    }
}

/// Whether `name` can name a folder of its own (`out/<name>/`, a sweep's variant): not empty,
/// no path separator, not `.` or `..`, and no control character (a line break in a folder
/// name breaks every listing and script that meets it).
pub fn is_folder_name(name: &str) -> bool {
    !name.trim().is_empty()
        && !name.contains(['/', '\\'])
        && !name.chars().any(char::is_control)
        && name != "."
        && name != ".."
}

const FIELDS: &str = "fields";
const WALLS: &str = "walls";
const PLOTS: &str = "plots";
const CHECKPOINTS: &str = "checkpoints";

/// Whether `name` is frame number `NNNNNN` with extension `ext`.
fn is_frame(name: &str, ext: &str) -> bool {
    name.strip_suffix(ext)
        .is_some_and(|stem| stem.len() == 6 && stem.bytes().all(|b| b.is_ascii_digit()))
}

/// A subfolder of a run and the test of a file name in it that the run owns.
type OwnedSubfolder = (&'static str, fn(&str) -> bool);

/// The subfolders whose files a run owns, each with the test of a name it owns.
const OWNED_SUBFOLDERS: [OwnedSubfolder; 4] = [
    (FIELDS, |n| is_frame(n, ".vtr")),
    (WALLS, |n| is_frame(n, ".vtp")),
    (CHECKPOINTS, |n| {
        n.starts_with("step_") && (n.ends_with(".ckpt") || n.ends_with(".ckpt.tmp"))
    }),
    (PLOTS, |n| n.ends_with(".png") || n.ends_with(".png.tmp")),
];

impl RunFolder {
    /// The files a run writes at the root (and an earlier run's of which a new run removes).
    fn root_files(&self) -> [PathBuf; 9] {
        [
            self.scene(),
            self.series(),
            self.summary(),
            self.log(),
            self.regions(),
            self.walls_cycle(),
            self.velocity_profiles(),
            self.fields_pvd(),
            self.walls_pvd(),
        ]
    }

    /// Whether a run into this folder would overwrite or remove `file` (both paths given in
    /// the same form, e.g. resolved by `crate::cli`): a root file of the run or its `.tmp`, or
    /// a file of the run's kind in one of its subfolders.
    pub fn owns(&self, file: &Path) -> bool {
        let (Some(parent), Some(name)) = (file.parent(), file.file_name()) else {
            return false;
        };
        if parent == self.root {
            return self
                .root_files()
                .iter()
                .any(|p| p == file || super::temporary_name(p) == file);
        }
        let name = name.to_str().unwrap_or("");
        OWNED_SUBFOLDERS
            .iter()
            .any(|(sub, ours)| parent == self.root.join(sub) && ours(name))
    }

    /// What stands where this run would write: a folder (or a link to one) at one of its
    /// files' names, or something other than a folder at one of its subfolders'. A run would
    /// fail on each only when it got there, so callers refuse them before it starts.
    pub fn obstacles(&self) -> Vec<PathBuf> {
        let is_dir = |p: &Path| std::fs::metadata(p).is_ok_and(|m| m.is_dir());
        let mut found: Vec<PathBuf> = self
            .root_files()
            .into_iter()
            .flat_map(|p| [super::temporary_name(&p), p])
            .filter(|p| is_dir(p))
            .collect();
        for (sub, ours) in OWNED_SUBFOLDERS {
            let dir = self.root.join(sub);
            if dir.exists() && !dir.is_dir() {
                found.push(dir);
                continue;
            }
            let Ok(entries) = std::fs::read_dir(&dir) else {
                continue;
            };
            found.extend(
                entries.flatten().map(|e| e.path()).filter(|p| {
                    is_dir(p) && p.file_name().and_then(|n| n.to_str()).is_some_and(ours)
                }),
            );
        }
        found
    }

    /// Removes what an earlier run wrote into this folder, so that after a run it holds that
    /// run's outputs only (no frames of an older, longer run beside a shorter `.pvd`). Only the
    /// program's own names go: the files at the root listed here and their `.tmp` leftovers,
    /// numbered frames in `fields/` and `walls/`, `step_*.ckpt` in `checkpoints/`, PNGs in
    /// `plots/`; a subfolder left empty goes too. Anything else (a user's notes, their own
    /// subfolders) stays.
    pub fn clear_previous(&self) -> std::io::Result<()> {
        for path in self.root_files() {
            remove_if_present(&super::temporary_name(&path))?;
            remove_if_present(&path)?;
        }
        for (sub, ours) in OWNED_SUBFOLDERS {
            self.clear_subfolder(sub, ours)?;
        }
        Ok(())
    }

    /// Removes the files of `root/sub` whose names `ours` recognises, then the folder if empty.
    fn clear_subfolder(&self, sub: &str, ours: impl Fn(&str) -> bool) -> std::io::Result<()> {
        let dir = self.root.join(sub);
        let Ok(entries) = std::fs::read_dir(&dir) else {
            return Ok(());
        };
        for entry in entries {
            let path = entry?.path();
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
            // Recognised by name and a plain file: a folder or link of the user's stays.
            let plain = std::fs::symlink_metadata(&path).is_ok_and(|m| m.is_file());
            if plain && ours(name) {
                remove_if_present(&path)?;
            }
        }
        // Fails, harmlessly, when something of the user's is still inside.
        let _ = std::fs::remove_dir(&dir);
        Ok(())
    }
}

fn remove_if_present(path: &Path) -> std::io::Result<()> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(super::naming(path)(e)),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_numbered_in_their_subfolders() {
        assert_eq!(RunFolder::field_frame(12), "fields/000012.vtr");
        assert_eq!(RunFolder::wall_frame(0), "walls/000000.vtp");
        let f = RunFolder::new("out/x");
        assert_eq!(f.plot("diameter"), Path::new("out/x/plots/diameter.png"));
        assert_eq!(f.fields_pvd(), Path::new("out/x/fields.pvd"));
    }

    #[test]
    fn create_makes_only_the_root() {
        let dir = tempfile::tempdir().unwrap();
        let f = RunFolder::create(dir.path().join("run")).unwrap();
        assert!(f.root().is_dir() && !f.fields_dir().exists());
        assert!(!RunFolder::is_finished_run(f.root()));
    }

    #[test]
    fn a_run_owns_its_files_only_and_finds_what_is_in_their_way() {
        let dir = tempfile::tempdir().unwrap();
        let f = RunFolder::new(dir.path());
        assert!(f.owns(&f.scene()) && f.owns(&super::super::temporary_name(&f.series())));
        assert!(f.owns(&f.root().join(RunFolder::field_frame(7))));
        assert!(!f.owns(&f.root().join("notes.toml")));
        assert!(!f.owns(&f.fields_dir().join("mine.toml")));
        assert!(f.obstacles().is_empty());
        std::fs::create_dir_all(f.summary()).unwrap();
        std::fs::write(f.walls_dir(), "").unwrap();
        assert_eq!(f.obstacles(), [f.summary(), f.walls_dir()]);
    }

    #[test]
    fn clearing_removes_only_the_programs_own_files() {
        let dir = tempfile::tempdir().unwrap();
        let f = RunFolder::create(dir.path().join("run")).unwrap();
        std::fs::create_dir_all(f.fields_dir()).unwrap();
        std::fs::create_dir_all(f.walls_dir()).unwrap();
        for p in [
            f.series(),
            f.summary(),
            f.root().join(RunFolder::field_frame(3)),
        ] {
            std::fs::write(p, "old").unwrap();
        }
        let mine = [f.root().join("notes.txt"), f.walls_dir().join("mine.vtp")];
        for p in &mine {
            std::fs::write(p, "keep").unwrap();
        }
        f.clear_previous().unwrap();
        assert!(!f.series().exists() && !f.summary().exists() && !f.fields_dir().exists());
        assert!(mine.iter().all(|p| p.exists()));
    }
}
