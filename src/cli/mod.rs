//! The command line: argument definitions and dispatch. Each subcommand lives in its own file;
//! `main.rs` only calls [`main`].
//!
//! Exit codes: 0 success, 1 a run or verification that failed, 2 bad input or usage (clap's
//! own usage errors also exit with 2).

mod batch;
mod bench_step;
pub mod check;
mod compare;
mod geometry;
mod output_paths;
mod progress;
mod run;
mod run_files;
mod study;
mod sweep;
mod threads;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

pub use check::{check, describe_model};
pub use compare::compare;
pub use progress::Bar;
pub use run::run;
pub use sweep::sweep;

/// Exit code of a run or verification that failed.
pub const EXIT_FAILED: u8 = 1;
/// Exit code of bad input: an invalid scene, override or argument.
pub const EXIT_INPUT: u8 = 2;

#[derive(Debug, Parser)]
#[command(
    name = "ibvessel",
    version,
    about = "Blood flow in a compliant artery: 2D Navier–Stokes on a staggered grid with an immersed-boundary wall",
    long_about = "Blood flow in a compliant artery: 2D incompressible Navier–Stokes on a staggered \
                  (MAC) grid with an immersed-boundary wall, in CGS units. A simulation is described \
                  by a scene file (TOML); see docs/scenes.md for every key."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scene and write its output (the embedded default scene when none is given)
    Run(RunArgs),
    /// Run one variant of a scene per combination of --vary values, in parallel, and tabulate
    /// the run summaries in sweep.csv; or write a Slurm job array (--emit-slurm) and gather its
    /// runs (--collect)
    Sweep(SweepArgs),
    /// Run scenes or read finished output folders and compare them: comparison.md,
    /// comparison.csv (one row per treatment) and overlay plots of diameter, transmural
    /// pressure and outlet flow (PNG)
    Compare(CompareArgs),
    /// Build a centerline vessel without running it: print its length, spacing, curvature and
    /// gaps; write its walls and centerline (.vtp) and optionally an IB2d structure
    Geometry(GeometryArgs),
    /// Parse and validate a scene; print the grid, time stepping, the effects that will be
    /// computed and the time-step limit of each
    Check(CheckArgs),
    /// Run a designed study: `study accuracy` measures error against wall time over grids,
    /// time steps, kernels and schemes (accuracy.csv, pareto.png, accuracy.md; docs/accuracy.md)
    Study {
        #[command(subcommand)]
        what: StudyCommand,
    },
    /// Run a verification suite against exact solutions; exit 1 if any bound is missed
    Validate {
        #[command(subcommand)]
        suite: Suite,
    },
    /// Time the solvers: multigrid against the FFT, and a full fluid step, with 1 and 2
    /// threads (numbers for docs/benchmarks.md; nothing is asserted); `bench step` times a
    /// scene's coupled step by phase
    Bench {
        /// Only the 256×1024 grid and fewer repetitions
        #[arg(long)]
        quick: bool,
        #[command(subcommand)]
        what: Option<BenchCommand>,
    },
}

#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// Time a scene's coupled step (`Simulation::advance`, as `run` takes it) by phase after a
    /// warm-up, against one FFT Poisson solve on the same grid; the last line is
    /// `ms_per_step=<ms> fft_ratio=<ratio>`
    Step(BenchStepArgs),
}

#[derive(Debug, Args)]
pub struct BenchStepArgs {
    /// Scene file (TOML) [default: cases/normal.toml]
    pub scene: Option<PathBuf>,
    /// Cells NXxNY (sets domain.cells; wall points follow when the scene leaves ds at h/2)
    #[arg(long, value_name = "NXxNY", value_parser = bench_step::parse_grid)]
    pub grid: Option<(usize, usize)>,
    /// Timed steps
    #[arg(long, value_name = "N", default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..))]
    pub steps: u32,
    /// Untimed steps before the timed ones
    #[arg(long, value_name = "N", default_value_t = 3)]
    pub warmup: u32,
    /// Worker threads for the solver, 1 to 256 (more than the cores is warned about)
    /// [default: one per core]
    #[arg(long, value_name = "N", value_parser = threads::parse_count)]
    pub threads: Option<usize>,
    /// Override a scene value by its dotted path, e.g. --set ib.scheme=stiff (repeatable)
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

#[derive(Debug, Subcommand)]
pub enum StudyCommand {
    /// Womersley flow against the exact solution, the normal artery and an open-boundary
    /// artery against their finest runs: one-at-a-time variations of grid, dt, kernel, IB
    /// scheme, convection, viscous treatment, tolerance and wall spacing around a base, plus
    /// refinement ladders; writes accuracy.csv, pareto.png and accuracy.md
    Accuracy(AccuracyArgs),
}

#[derive(Debug, Args)]
pub struct AccuracyArgs {
    /// The small set CI runs (the Womersley ladders, one coarse pair per scene)
    #[arg(long)]
    pub quick: bool,
    /// Output folder (the scene runs go into DIR/runs/)
    #[arg(long, value_name = "DIR", default_value = "out/study-accuracy")]
    pub out: PathBuf,
    /// Runs at the same time, each on one solver thread, 1 to 256 (more than
    /// the cores is warned about) [default: one per core]
    #[arg(long, value_name = "N", value_parser = threads::parse_count)]
    pub jobs: Option<usize>,
    /// No line per finished run
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scene file (TOML); without it the embedded default scene (cases/default.toml) runs
    #[arg(conflicts_with = "resume")]
    pub scene: Option<PathBuf>,
    /// Output folder [default: [output].dir of the scene, else out/<scene name>/]
    #[arg(long, value_name = "DIR", conflicts_with = "resume")]
    pub out: Option<PathBuf>,
    /// Write a checkpoint every T simulated seconds into OUT/checkpoints/ (the last two are
    /// kept; sets [output] checkpoint_every)
    #[arg(long, value_name = "T", conflicts_with = "resume")]
    pub checkpoint_every: Option<f64>,
    /// Continue the run in this output folder from its newest checkpoint, with the scene it
    /// was started with (OUT/scene.toml); the results equal the uninterrupted run's
    #[arg(long, value_name = "OUT", conflicts_with = "set")]
    pub resume: Option<PathBuf>,
    /// Worker threads for the solver, 1 to 256 (more than the cores is warned about)
    /// [default: one per core]
    #[arg(long, value_name = "N", value_parser = threads::parse_count)]
    pub threads: Option<usize>,
    /// Override a scene value by its dotted path, e.g. --set fluid.viscosity=0.25 (repeatable)
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// No progress bar or summary lines
    #[arg(long, short)]
    pub quiet: bool,
    /// Run even when the grid looks too large for the available memory, or a fixed dt is
    /// more than twice the binding limit
    #[arg(long)]
    pub force: bool,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Scene file (TOML); without it the embedded default scene (cases/default.toml)
    pub scene: Option<PathBuf>,
    /// A key and its values, e.g. --vary wall.damping=0,500,1000 (repeatable: the variants are
    /// every combination). Values are TOML; commas inside [..], {..} or quotes do not split
    #[arg(
        long,
        value_name = "KEY=V1,V2,...",
        required_unless_present = "collect"
    )]
    pub vary: Vec<String>,
    /// Override a scene value in every variant, e.g. --set time.cycles=3 (repeatable)
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Variants run at the same time, each on one solver thread, 1 to 256 (more than
    /// the cores is warned about) [default: one per core]
    #[arg(long, value_name = "N", value_parser = threads::parse_count)]
    pub jobs: Option<usize>,
    /// Output folder: one subfolder per variant and sweep.csv [default: out/<scene name>-sweep/]
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Run nothing: write the resolved scenes, variants.txt, sweep.json and a Slurm job-array
    /// script sweep.slurm into DIR
    #[arg(long, value_name = "DIR", conflicts_with_all = ["jobs", "out"])]
    pub emit_slurm: Option<PathBuf>,
    /// Gather the finished runs of an --emit-slurm folder (DIR/runs/*/summary.json) into
    /// DIR/sweep.csv
    #[arg(long, value_name = "DIR", conflicts_with_all = ["scene", "vary", "set", "jobs", "out", "emit_slurm"])]
    pub collect: Option<PathBuf>,
    /// Only warnings, errors and unsuccessful variants on stderr
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Scene files (.toml: run into DIR/<scene name>/) or finished run folders (holding
    /// series.csv and summary.json: read). The first is the reference of the RMS difference
    #[arg(required = true, value_name = "SCENE_OR_DIR")]
    pub inputs: Vec<PathBuf>,
    /// Output folder: comparison.md, comparison.csv, the PNG plots and the scenes' runs
    #[arg(long, value_name = "DIR", default_value = "out/compare")]
    pub out: PathBuf,
    /// Override a value in every scene given, e.g. --set time.cycles=2 (repeatable)
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Scenes run at the same time, each on one solver thread, 1 to 256 (more than
    /// the cores is warned about) [default: one per core]
    #[arg(long, value_name = "N", value_parser = threads::parse_count)]
    pub jobs: Option<usize>,
    /// Only warnings, errors and unsuccessful runs on stderr
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct GeometryArgs {
    /// Centerline file (.csv, .vtp, .vtk, .dat, .pth; geometry/README.md)
    pub file: PathBuf,
    /// Scene giving the domain, grid, kernel, layout and centerline keys [default: the
    /// embedded default scene, open layout]
    #[arg(long, value_name = "SCENE")]
    pub scene: Option<PathBuf>,
    /// Write walls.vtp and centerline.vtp (and the export) into DIR
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Also write the walls in another code's format into --out DIR
    #[arg(long, value_name = "FORMAT", value_parser = ["ib2d"])]
    pub export: Option<String>,
}

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Scene file (TOML)
    pub scene: PathBuf,
    /// Override a scene value by its dotted path, e.g. --set fluid.viscosity=0.25 (repeatable)
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Accept a grid that looks too large for the available memory, or a fixed dt more than
    /// twice the binding limit
    #[arg(long)]
    pub force: bool,
}

#[derive(Debug, Subcommand)]
pub enum Suite {
    /// Fluid solver: Taylor–Green, Poiseuille, Womersley, inflow/outflow
    Flows {
        /// Coarser grids and shorter runs (for CI)
        #[arg(long)]
        quick: bool,
    },
    /// Immersed boundary: kernels, spreading, membranes, Womersley in an IB channel
    Ib {
        /// Coarser grids and shorter runs (for CI)
        #[arg(long)]
        quick: bool,
    },
}

/// Makes the output folder `dir` that `flag` names (or finds the existing one writable) before
/// anything runs or is written: a path that is a file, lies below one, or is read-only is bad
/// input (exit 2), not a failure found halfway.
pub(crate) fn output_folder(dir: &std::path::Path, flag: &str) -> Result<(), CliError> {
    output_paths::can_make_folder(dir, flag)?;
    if dir.is_dir() {
        return Ok(());
    }
    std::fs::create_dir_all(dir).map_err(|e| {
        CliError::input(format!(
            "{}: cannot create the output folder ({flag}): {e}",
            dir.display()
        ))
    })?;
    // The new folder itself may still be unwritable (an ACL, a read-only mount below).
    output_paths::can_make_folder(dir, flag)
}

/// An error that ends the program: printed as `error: {message}`, exit with `code`.
#[derive(Debug)]
pub struct CliError {
    pub code: u8,
    pub message: String,
}

impl CliError {
    pub fn input(e: impl std::fmt::Display) -> Self {
        CliError {
            code: EXIT_INPUT,
            message: e.to_string(),
        }
    }

    pub fn failed(e: impl std::fmt::Display) -> Self {
        CliError {
            code: EXIT_FAILED,
            message: e.to_string(),
        }
    }
}

/// The program: parse arguments, dispatch, map the outcome to an exit code.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match dispatch(cli) {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            crate::say_stderr!("error: {}", e.message);
            ExitCode::from(e.code)
        }
    }
}

/// `ibvessel bench`: the solver table and the full-step table, measured in one run.
fn bench(quick: bool) {
    use crate::fluid::bench::{bench_step, format_table as step_table};
    use crate::fluid::PressureSolver;
    use crate::multigrid::bench::{format_table, run_solver_bench, BenchConfig};
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|c| {
            c.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    println!(
        "machine: {cpu}, {} logical cores",
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    for threads in [1, 2] {
        if let Ok(pool) = rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
            let bw = pool.install(|| crate::bench::memory_bandwidth(5));
            println!(
                "memory bandwidth (STREAM triad, 3 × 64 MiB): {:.1} GB/s at {} thread(s)",
                bw.gb_per_s, bw.threads
            );
        }
    }
    let mut cfg = BenchConfig::default();
    if quick {
        cfg.sizes = vec![(256, 1024)];
        cfg.repeats = cfg.repeats.min(3);
    }
    println!("\npressure Poisson solve (periodic unless noted):");
    print!("{}", format_table(&run_solver_bench(&cfg)));
    let sizes: &[(usize, usize)] = if quick {
        &[(256, 1024)]
    } else {
        &[(128, 512), (256, 1024)]
    };
    let mut rows = Vec::new();
    for &(nx, ny) in sizes {
        for threads in [1, 2] {
            for p in [PressureSolver::Multigrid, PressureSolver::Fft] {
                rows.push(bench_step(
                    nx,
                    ny,
                    threads,
                    p,
                    3,
                    if quick { 5 } else { 11 },
                ));
            }
        }
    }
    println!("\nfull fluid step (upwind convection, Crank–Nicolson viscosity, projection):");
    print!("{}", step_table(&rows));
    for r in rows.iter().filter(|r| r.threads == 1) {
        if let Some(r2) = rows
            .iter()
            .find(|q| q.threads == 2 && q.nx == r.nx && q.pressure == r.pressure)
        {
            println!(
                "speed-up 1→2 threads {}x{} {}: {:.2}×",
                r.nx,
                r.ny,
                r.pressure,
                r.ms_per_step / r2.ms_per_step
            );
        }
    }
}

/// Runs a parsed command; `Ok` carries the exit code of a command that completed.
pub fn dispatch(cli: Cli) -> Result<u8, CliError> {
    match cli.command {
        Command::Run(args) => run(&args),
        Command::Sweep(args) => sweep(&args),
        Command::Compare(args) => compare(&args),
        Command::Check(args) => {
            let mut out = std::io::stdout().lock();
            check(&args, &mut out)?;
            Ok(0)
        }
        Command::Geometry(args) => {
            let mut out = std::io::stdout().lock();
            geometry::geometry(&args, &mut out)?;
            Ok(0)
        }
        Command::Bench {
            what: Some(BenchCommand::Step(args)),
            ..
        } => bench_step::bench_step(&args),
        Command::Bench { quick, what: None } => {
            bench(quick);
            Ok(0)
        }
        Command::Study { what } => study::study(&what),
        Command::Validate { suite } => {
            let (name, quick) = match suite {
                Suite::Flows { quick } => ("flows", quick),
                Suite::Ib { quick } => ("ib", quick),
            };
            match crate::validate::run(name, quick) {
                Ok(true) => Ok(0),
                Ok(false) => Err(CliError::failed(format!(
                    "the {name} suite missed at least one bound (see the table above)"
                ))),
                Err(e) => Err(CliError::failed(e)),
            }
        }
    }
}
