//! Will a scene fit? Estimates of its memory (from the grid) and of the output it writes (frames,
//! wall frames, series rows, checkpoints), checked by `check` and `run` before anything large
//! is allocated or written, so an oversized scene is refused with numbers and the key to change
//! instead of ending in an allocation abort or a full disk with a half-made folder (issue 17).

use crate::model::Model;
use std::path::Path;

/// f64 values the solver holds per fine-grid cell: velocity, pressure, their histories, forces,
/// right-hand sides and the implicit-viscosity and projection work arrays.
const FIELDS_PER_CELL: f64 = 42.0;
/// The multigrid hierarchy's coarser levels and its per-level work arrays on top of the fine grid.
const MULTIGRID_FACTOR: f64 = 1.4;
// 42 × 1.4 ≈ 59 values per cell: what the resident memory grows by between 128×512 and
// 256×1024 in `/usr/bin/time -f %M ibvessel run --threads 1 --set domain.cells=[N,4N]
// --set time.cycles=0.0003 --set time.dt=1e-5` (39 MB and 130 MB: 59 × 8 B per cell).

/// Bytes a run of `nx × ny` cells needs, about.
pub fn estimate_bytes(nx: usize, ny: usize) -> f64 {
    (nx as f64) * (ny as f64) * FIELDS_PER_CELL * MULTIGRID_FACTOR * 8.0
}

/// Bytes per immersed-boundary point: positions, targets, forces, velocities, the kernel
/// stencils and the stiff scheme's work arrays. Measured with `/usr/bin/time -f %M` on a ring of
/// 10⁵ points (ds = h/2500) in a 32×32 box run for 3 steps: 1.0 KB per point under `midpoint`,
/// 2.5 KB with mass under `stiff`; the larger is taken.
const BYTES_PER_POINT: f64 = 2500.0;

/// Bytes a run of `model` needs, about: its grid and its immersed points.
pub fn estimate_model_bytes(model: &Model) -> f64 {
    estimate_bytes(model.grid.nx, model.grid.ny) + points(model) as f64 * BYTES_PER_POINT
}

/// Immersed points of the model, all curves.
fn points(model: &Model) -> usize {
    model.structures.curves.iter().map(|c| c.len()).sum()
}

/// `MemAvailable` of /proc/meminfo in bytes; `None` where there is no such file.
pub fn available_bytes() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// `Err` with the numbers and the key to change when `needed` (for the grid of `cells` and
/// `points` immersed points) exceeds `available`.
pub fn fits(
    origin: &str,
    cells: [usize; 2],
    points: usize,
    needed: f64,
    available: f64,
) -> Result<(), String> {
    if needed <= available {
        return Ok(());
    }
    let gb = 1e-9;
    let (walls, fewer) = if points > 0 {
        (
            format!(" + {points} wall points × {:.1} KB", BYTES_PER_POINT * 1e-3),
            " or wall points (a larger ds),",
        )
    } else {
        (String::new(), "")
    };
    Err(format!(
        "{origin}: domain.cells = [{}, {}] needs about {:.1} GB of memory ({} cells × {:.0} values × 8 B{walls}), \
         more than the {:.1} GB available (MemAvailable): use fewer cells (domain.cells){fewer} or pass --force",
        cells[0],
        cells[1],
        needed * gb,
        cells[0] * cells[1],
        FIELDS_PER_CELL * MULTIGRID_FACTOR,
        available * gb
    ))
}

/// The guard `check` and `run` call: refuses a model that would not fit in memory, or whose
/// output would not fit on the file system of `out_dir`, unless `force`.
pub fn guard(model: &Model, out_dir: &Path, force: bool) -> Result<(), String> {
    if force {
        return Ok(());
    }
    let (nx, ny) = (model.grid.nx, model.grid.ny);
    if let Some(available) = available_bytes() {
        let needed = estimate_model_bytes(model);
        fits(&model.origin, [nx, ny], points(model), needed, available)?;
    }
    if let Some(free) = free_disk_bytes(out_dir) {
        disk_fits(&model.origin, &OutputEstimate::of(model), free, out_dir)?;
    }
    Ok(())
}

/// What a run writes, about (uncompressed sizes: zlib saves little on doubles).
#[derive(Clone, Debug, PartialEq)]
pub struct OutputEstimate {
    pub frames: usize,
    pub field_bytes: f64,
    pub wall_bytes: f64,
    pub series_bytes: f64,
    pub checkpoint_bytes: f64,
}

/// f64 values per wall point in a wall frame (position, target, stretch, forces, segment...).
const WALL_VALUES_PER_POINT: f64 = 16.0;
/// f64 values per cell in a checkpoint: velocity, pressure, increment, multistep history.
const CHECKPOINT_VALUES_PER_CELL: f64 = 10.0;
/// Bytes per series row and column (`-1.234567890e-1,`).
const SERIES_BYTES_PER_VALUE: f64 = 16.0;

impl OutputEstimate {
    pub fn of(model: &Model) -> Self {
        let plan = &model.output;
        let cells = (model.grid.nx * model.grid.ny) as f64;
        let frames = if !plan.fields.any() {
            0
        } else if plan.fields_every > 0.0 {
            // At most one frame per step and the initial one: an interval below Δt writes
            // every step (in f64: t_end/1e-20 is past usize and wrapped to one frame).
            let scheduled = (model.t_end / plan.fields_every).floor() + 2.0;
            scheduled.min(model.steps as f64 + 1.0) as usize
        } else {
            1
        };
        let per_cell: f64 = [("velocity", 3.0), ("force", 3.0), ("divergence", 1.0)]
            .iter()
            .chain(&[
                ("pressure", 1.0),
                ("pressure_mmHg", 1.0),
                ("vorticity", 1.0),
            ])
            .filter(|(name, _)| plan.fields.wants(name))
            .map(|(_, n)| n)
            .sum();
        let points = points(model);
        let rows = (model.steps / plan.series_every.max(1) + 2) as f64;
        let checkpoints = if plan.checkpoint_every > 0.0 {
            2.0
        } else {
            1.0
        };
        OutputEstimate {
            frames,
            field_bytes: frames as f64 * cells * per_cell * 8.0,
            wall_bytes: frames as f64 * points as f64 * WALL_VALUES_PER_POINT * 8.0,
            series_bytes: rows * 40.0 * SERIES_BYTES_PER_VALUE,
            // One is written on an interruption even without a schedule.
            checkpoint_bytes: checkpoints * cells * CHECKPOINT_VALUES_PER_CELL * 8.0,
        }
    }

    pub fn total(&self) -> f64 {
        self.field_bytes + self.wall_bytes + self.series_bytes + self.checkpoint_bytes
    }
}

/// Free bytes (for this user) on the file system that `dir`, or its nearest existing ancestor,
/// is on; `None` when it cannot be told.
pub fn free_disk_bytes(dir: &Path) -> Option<f64> {
    let mut at = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    while !at.exists() {
        at = match at.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
    }
    fs4::available_space(at).ok().map(|b| b as f64)
}

/// `Err` with the numbers and the keys to change when the output exceeds `free`.
pub fn disk_fits(origin: &str, e: &OutputEstimate, free: f64, dir: &Path) -> Result<(), String> {
    if e.total() <= free {
        return Ok(());
    }
    let gb = 1e-9;
    Err(format!(
        "{origin}: the run would write about {:.1} GB to {} ({} frames: {:.1} GB of fields, {:.1} GB of walls; checkpoints {:.1} GB), \
         more than the {:.1} GB free there: write fewer frames (output.fields_every, output.fields) or fewer cells, use another --out, or pass --force",
        e.total() * gb,
        dir.display(),
        e.frames,
        e.field_bytes * gb,
        e.wall_bytes * gb,
        e.checkpoint_bytes * gb,
        free * gb
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grid_larger_than_memory_is_refused_with_the_numbers() {
        let needed = estimate_bytes(4096, 16384);
        assert!(needed > 30e9, "{needed}");
        let e = fits("s.toml", [4096, 16384], 0, needed, 8e9).unwrap_err();
        assert!(
            e.starts_with("s.toml: domain.cells = [4096, 16384] needs about 31.6 GB"),
            "{e}"
        );
        assert!(
            e.contains("8.0 GB available") && e.contains("--force"),
            "{e}"
        );
        assert!(fits("s.toml", [32, 128], 0, estimate_bytes(32, 128), 8e9).is_ok());
        let e = fits("s.toml", [32, 32], 4_000_000, 1e10, 8e9).unwrap_err();
        assert!(e.contains("+ 4000000 wall points × 2.5 KB"), "{e}");
    }

    #[test]
    fn output_larger_than_the_free_disk_is_refused_with_the_numbers() {
        let e = OutputEstimate {
            frames: 3001,
            field_bytes: 3001.0 * 262144.0 * 6.0 * 8.0,
            wall_bytes: 1e8,
            series_bytes: 1e6,
            checkpoint_bytes: 2e7,
        };
        assert!((e.total() - 37.88e9).abs() < 0.01e9, "{}", e.total());
        let msg = disk_fits("s.toml", &e, 10e9, Path::new("out/x")).unwrap_err();
        assert!(
            msg.starts_with("s.toml: the run would write about 37.9 GB to out/x (3001 frames"),
            "{msg}"
        );
        assert!(
            msg.contains("10.0 GB free") && msg.contains("output.fields_every"),
            "{msg}"
        );
        assert!(disk_fits("s.toml", &e, 40e9, Path::new("out/x")).is_ok());
    }

    #[test]
    fn free_space_is_read_at_the_nearest_existing_folder() {
        let dir = tempfile::tempdir().unwrap();
        let deep = dir.path().join("a/b/c");
        let free = free_disk_bytes(&deep).expect("free space of a temp folder");
        assert!(free > 0.0);
    }
}
