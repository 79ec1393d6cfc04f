//! ibvessel: blood flow in a compliant vessel by the penalty immersed boundary method,
//! on a staggered (MAC) grid with a geometric multigrid pressure solver.
//!
//! See `docs/architecture.md` for the layout and `docs/model.md` for the equations.

/// `eprintln!` that ignores a closed or failing stderr (`ibvessel run … 2>&1 | head -1`):
/// `eprintln!` panics when its write fails, which would end a run mid-way (exit 101, a
/// half-written folder) over a message to a terminal that is gone.
#[macro_export]
macro_rules! say_stderr {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

pub mod analysis;
pub mod bench;
pub mod boundary;
pub mod cli;
pub mod compare;
pub mod csv_lines;
pub mod diagnostics;
pub mod error;
pub mod fluid;
pub mod forcing;
pub mod grid;
pub mod ib;
pub mod input_file;
pub mod model;
pub mod multigrid;
pub mod open_vessel;
pub mod output;
pub mod periodic_box;
pub mod phase_times;
pub mod plots;
pub mod poisson_fft;
pub mod proximity;
pub mod resources;
pub mod scenario;
pub mod scene;
pub mod simulation;
pub mod sparse_lu;
pub mod structures;
pub mod study;
pub mod units;
pub mod validate;
pub mod vessel;
pub mod waveforms;
