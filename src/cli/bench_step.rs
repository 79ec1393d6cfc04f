//! `ibvessel bench step [SCENE]`: the wall time of a scene's real coupled step, by phase,
//! against one FFT Poisson solve on the same grid (docs/benchmarks.md).

use std::path::Path;

use super::{BenchStepArgs, CliError};
use crate::model::Model;
use crate::scene::load_scene;
use crate::simulation::bench::{format_table, time_steps};
use crate::simulation::Simulation;

/// The scene timed when none is given: the paper's normal artery.
pub const DEFAULT_BENCH_SCENE: &str = "cases/normal.toml";

/// `--grid NXxNY`, e.g. `128x512`.
pub fn parse_grid(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("expected NXxNY with positive integers, e.g. 128x512; got \"{s}\"");
    let (a, b) = s.split_once(['x', 'X', '×']).ok_or_else(bad)?;
    let n = |t: &str| t.trim().parse::<usize>().ok().filter(|&n| n > 0);
    Ok((n(a).ok_or_else(bad)?, n(b).ok_or_else(bad)?))
}

pub fn bench_step(args: &BenchStepArgs) -> Result<u8, CliError> {
    let scene = args
        .scene
        .clone()
        .unwrap_or_else(|| DEFAULT_BENCH_SCENE.into());
    let mut overrides = args.set.clone();
    let grid_set = args
        .grid
        .map(|(nx, ny)| format!("domain.cells=[{nx},{ny}]"));
    overrides.extend(grid_set.clone());
    // No frames: the bench calls `advance` only, but the model should not plan output.
    overrides.push("output.fields=false".into());
    let loaded = load_scene(Path::new(&scene), &overrides).map_err(|mut e| {
        // The user typed --grid, not the override it becomes.
        if let (Some(set), Some((nx, ny))) = (&grid_set, args.grid) {
            let typed = format!("--set {set}");
            for d in &mut e.diagnostics {
                if d.source == typed {
                    d.source = format!("--grid {nx}x{ny}");
                }
                if let Some(hint) = &mut d.hint {
                    *hint = hint.replace(&typed, &format!("--grid {nx}x{ny}"));
                }
            }
        }
        CliError::input(e)
    })?;
    let mut model = Model::from_scene(&loaded).map_err(CliError::input)?;
    // A short end: the timed steps are all the run there is.
    let (warmup, steps) = (args.warmup as usize, args.steps as usize);
    model.steps = warmup + steps;
    model.t_end = model.steps as f64 * model.dt;
    if let Some(n) = args.threads {
        super::threads::warn_oversubscribed("--threads", n);
    }
    let threads = args.threads.unwrap_or_else(super::threads::cores);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CliError::failed(format!("cannot start {threads} threads: {e}")))?;
    let g = &model.grid;
    let points: usize = model.ib_structures().iter().map(|s| s.curve.len()).sum();
    println!(
        "bench step: {} ({}), {} × {} cells, {} wall points, dt = {:e} s, {} thread(s), {} warm-up + {} timed steps",
        model.name,
        scene.display(),
        g.nx,
        g.ny,
        points,
        model.dt,
        threads,
        warmup,
        steps
    );
    // The whole bench on a pool thread, as `ibvessel run` does: with one thread every
    // parallel loop then runs inline.
    let (timing, fft_ms) = pool.install(|| {
        let mut sim = Simulation::new(&model, 2).map_err(|e| CliError::failed(e.to_string()))?;
        let timing =
            time_steps(&mut sim, warmup, steps).map_err(|e| CliError::failed(e.to_string()))?;
        let fft_ms = crate::bench::fft_poisson_ms(g.nx, g.ny, g.hx, g.hy, 5);
        Ok::<_, CliError>((timing, fft_ms))
    })?;
    let ns_per_cell = timing.ms_per_step() * 1e6 / (g.nx * g.ny) as f64;
    println!("cost per cell: {ns_per_cell:.1} ns");
    print!("{}", format_table(&timing, fft_ms));
    Ok(0)
}

#[cfg(test)]
mod tests {
    use super::parse_grid;

    #[test]
    fn grid_argument() {
        assert_eq!(parse_grid("128x512"), Ok((128, 512)));
        assert_eq!(parse_grid("32X96"), Ok((32, 96)));
        for bad in ["128", "0x512", "ax512", "128x", "-1x2"] {
            assert!(parse_grid(bad).is_err(), "{bad}");
        }
    }
}
