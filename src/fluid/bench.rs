//! Timing of a full fluid step (convection, Crank–Nicolson viscosity, projection) on a
//! periodic grid, with the multigrid and with the FFT pressure solve, in rayon pools of a
//! given size. Used by `ibvessel bench` and `cargo bench`; never by tests.

use super::{
    ConvectionScheme, FluidParams, FluidSolver, PressureSolver, SolverParams, ViscousTreatment,
};
use crate::analysis::exact::sample_velocity;
use crate::analysis::exact::TaylorGreen;
use crate::grid::{BoundaryConditions, Grid};
use std::time::Instant;

/// One measured configuration.
#[derive(Clone, Debug)]
pub struct StepBenchRow {
    pub nx: usize,
    pub ny: usize,
    pub threads: usize,
    pub pressure: &'static str,
    /// Median wall time per step (ms).
    pub ms_per_step: f64,
    pub ns_per_cell: f64,
    /// Mean pressure cycles per step (multigrid).
    pub cycles: f64,
}

/// Times `steps` steps (after `warmup`) of a Taylor–Green flow at blood-like parameters.
pub fn bench_step(
    nx: usize,
    ny: usize,
    threads: usize,
    pressure: PressureSolver,
    warmup: usize,
    steps: usize,
) -> StepBenchRow {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    pool.install(|| {
        let (lx, ly) = (4.0, 4.0 * ny as f64 / nx as f64);
        let grid = Grid::new([-2.0, 2.0], [0.0, ly], [nx, ny], [true, true]);
        let bc = BoundaryConditions::periodic(nx, ny);
        let params = FluidParams {
            density: 1.05,
            viscosity: 0.04,
            convection: Some(ConvectionScheme::Upwind),
            viscous: ViscousTreatment::CrankNicolson,
        };
        let solver = SolverParams {
            pressure,
            ..SolverParams::default()
        };
        let mut fluid =
            FluidSolver::new(grid.clone(), bc.clone(), params, solver).expect("bench solver");
        let tg = TaylorGreen::new(50.0, 2.0, [-2.0, 2.0], [0.0, ly], 0.04 / 1.05, 1.05);
        let _ = lx;
        fluid.set_velocity(&sample_velocity(&grid, &tg, 0.0));
        let dt = 5e-5;
        for _ in 0..warmup {
            fluid.step(dt, None, &bc).expect("bench step");
        }
        let mut times = Vec::with_capacity(steps);
        let mut cycles = 0usize;
        for _ in 0..steps {
            let t0 = Instant::now();
            let st = fluid.step(dt, None, &bc).expect("bench step");
            times.push(t0.elapsed().as_secs_f64() * 1e3);
            cycles += st.pressure_cycles;
        }
        times.sort_by(f64::total_cmp);
        let ms = times[times.len() / 2];
        StepBenchRow {
            nx,
            ny,
            threads,
            pressure: pressure.name(),
            ms_per_step: ms,
            ns_per_cell: ms * 1e6 / (nx * ny) as f64,
            cycles: cycles as f64 / steps as f64,
        }
    })
}

pub fn format_table(rows: &[StepBenchRow]) -> String {
    let mut s = format!(
        "{:>10} {:>7} {:>10} {:>12} {:>10} {:>14}\n",
        "grid", "threads", "pressure", "ms/step", "ns/cell", "MG cycles/step"
    );
    for r in rows {
        s.push_str(&format!(
            "{:>10} {:>7} {:>10} {:>12.2} {:>10.1} {:>14.2}\n",
            format!("{}x{}", r.nx, r.ny),
            r.threads,
            r.pressure,
            r.ms_per_step,
            r.ns_per_cell,
            r.cycles
        ));
    }
    s
}
