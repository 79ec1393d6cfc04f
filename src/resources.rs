//! Will a scene fit in memory? An estimate from the grid, checked by `check` and `run` before
//! anything large is allocated, so an oversized grid is refused with numbers instead of ending
//! in an allocation abort with a half-made output folder (issue 17).

use crate::model::Model;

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

/// `MemAvailable` of /proc/meminfo in bytes; `None` where there is no such file.
pub fn available_bytes() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// `Err` with the numbers and the key to change when `needed` exceeds `available`.
pub fn fits(origin: &str, cells: [usize; 2], needed: f64, available: f64) -> Result<(), String> {
    if needed <= available {
        return Ok(());
    }
    let gb = 1e-9;
    Err(format!(
        "{origin}: domain.cells = [{}, {}] needs about {:.1} GB of memory ({} cells × {:.0} values × 8 B), \
         more than the {:.1} GB available (MemAvailable): use fewer cells (domain.cells) or pass --force",
        cells[0],
        cells[1],
        needed * gb,
        cells[0] * cells[1],
        FIELDS_PER_CELL * MULTIGRID_FACTOR,
        available * gb
    ))
}

/// The guard `check` and `run` call: refuses a model that would not fit unless `force`.
pub fn guard(model: &Model, force: bool) -> Result<(), String> {
    let Some(available) = available_bytes() else {
        return Ok(());
    };
    let (nx, ny) = (model.grid.nx, model.grid.ny);
    match fits(&model.origin, [nx, ny], estimate_bytes(nx, ny), available) {
        Err(_) if force => Ok(()),
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grid_larger_than_memory_is_refused_with_the_numbers() {
        let needed = estimate_bytes(4096, 16384);
        assert!(needed > 30e9, "{needed}");
        let e = fits("s.toml", [4096, 16384], needed, 8e9).unwrap_err();
        assert!(
            e.starts_with("s.toml: domain.cells = [4096, 16384] needs about 31.6 GB"),
            "{e}"
        );
        assert!(
            e.contains("8.0 GB available") && e.contains("--force"),
            "{e}"
        );
        assert!(fits("s.toml", [32, 128], estimate_bytes(32, 128), 8e9).is_ok());
    }
}
