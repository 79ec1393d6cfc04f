//! Geometric multigrid for the homogeneous 5-point operator
//! `(A e)_c = shift·e_c − scale·[(e_W − 2e_c + e_E)/hx² + (e_S − 2e_c + e_N)/hy²]`
//! with folded boundary closures, on cell- or node-centred axes (pressure Poisson problem
//! and the Crank–Nicolson Helmholtz problems on the face grids).
//!
//! Arrays have shape `(ny + 2, nx + 2)`, position `(i, j)` at `[[j + 1, i + 1]]`. Ghosts need
//! not be valid on entry; on exit from `solve`/`v_cycle`/`fmg` they hold the closure values
//! (ghost = s·adjacent, periodic copies). Fixed positions (node-axis Dirichlet) are set to 0:
//! the caller has moved their data into the right-hand side. See `docs/multigrid.md`.

pub mod bench;
mod coarse;
mod cycle;
mod level;
mod quality;
mod smoother;
mod spec;
mod stats;
mod transfer;

pub use cycle::CycleKind;
pub use quality::{cell_hierarchy, grid_quality, GridSuggestion};
pub use spec::{AxisKind, Closure, MgError, MgParams, ProblemSpec};
pub use stats::SolveStats;

use coarse::CoarseSolver;
use cycle::{Bufs, Hierarchy};
use level::Level;
use ndarray::{ArrayView2, ArrayViewMut2};
use transfer::Transfer;

/// Coarsening stops once a level has at most this many unknowns.
pub const COARSEST_TARGET_UNKNOWNS: usize = 64;
/// A coarsest level larger than this is flagged in [`SolveStats::coarse_too_large`].
pub const COARSE_WARN_UNKNOWNS: usize = 1024;

/// A multigrid solver for one fixed problem; all work arrays are allocated in [`Multigrid::new`].
pub struct Multigrid {
    levels: Vec<Level>,
    transfers: Vec<Transfer>,
    bufs: Vec<Bufs>,
    halos: Vec<ndarray::Array2<f64>>,
    coarse: CoarseSolver,
    params: MgParams,
    kind: CycleKind,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Op {
    VCycle,
    Fmg,
    Solve,
}

fn rows_contiguous(shape: &[usize], strides: &[isize]) -> bool {
    shape[1] <= 1 || strides[1] == 1
}

impl Multigrid {
    pub fn new(spec: &ProblemSpec, params: MgParams) -> Result<Multigrid, MgError> {
        spec.validate()?;
        let mut levels = vec![Level::from_spec(spec)];
        while let Some(c) = levels
            .last()
            .expect("at least one level")
            .coarsen(COARSEST_TARGET_UNKNOWNS)
        {
            levels.push(c);
        }
        let transfers = levels
            .windows(2)
            .map(|w| Transfer::new(&w[0], &w[1]))
            .collect();
        let bufs = levels.iter().map(Bufs::new).collect();
        let halos = levels.iter().map(smoother::halo_buffer).collect();
        let coarse = CoarseSolver::new(levels.last().expect("at least one level"))?;
        // V-cycles lose their coarse-level accuracy when a side mixes closures (measured
        // 0.44 per cycle with an outlet segment) or a node axis has free (first-order
        // Neumann) boundary nodes (0.17); F-cycles restore 0.05-0.08 (docs/multigrid.md).
        let sides = [&spec.west, &spec.east, &spec.south, &spec.north];
        let periodic = [
            spec.periodic_x,
            spec.periodic_x,
            spec.periodic_y,
            spec.periodic_y,
        ];
        let node =
            [spec.axis_x, spec.axis_x, spec.axis_y, spec.axis_y].map(|k| k == AxisKind::Node);
        let needs_f = (0..4).any(|s| {
            let v = sides[s];
            !periodic[s]
                && (v.iter().any(|&c| c != v[0]) || (node[s] && v.contains(&Closure::Neumann)))
        });
        let kind = if needs_f { CycleKind::F } else { CycleKind::V };
        Ok(Multigrid {
            levels,
            transfers,
            bufs,
            halos,
            coarse,
            params,
            kind,
        })
    }

    pub fn levels(&self) -> usize {
        self.levels.len()
    }

    pub fn params(&self) -> MgParams {
        self.params
    }

    pub fn set_params(&mut self, p: MgParams) {
        self.params = p;
    }

    /// The cycle used by `solve`, `v_cycle` and within `fmg` (default: V; F when a side
    /// has segments of different closures or a node axis has free boundary nodes).
    pub fn cycle_kind(&self) -> CycleKind {
        self.kind
    }

    pub fn set_cycle_kind(&mut self, kind: CycleKind) {
        self.kind = kind;
    }

    /// `(nx, ny)` of every level, finest first.
    pub fn level_shapes(&self) -> Vec<(usize, usize)> {
        self.levels.iter().map(|l| (l.nx, l.ny)).collect()
    }

    /// Whether the problem is singular (shift 0, no Dirichlet closure).
    pub fn is_singular(&self) -> bool {
        self.levels[0].singular
    }

    /// `out = A x` on the interior (0 at fixed positions); ghosts of `x` are not read.
    pub fn apply(&self, x: ArrayView2<f64>, out: ArrayViewMut2<f64>) {
        self.check_shape(x.shape());
        self.check_shape(out.shape());
        self.levels[0].apply(x, out);
    }

    /// Max-norm residual `‖rhs − A x‖∞` over the unknowns; for a singular problem against the
    /// mean-free right-hand side (the one `solve` works with).
    pub fn residual_norm(&mut self, rhs: ArrayView2<f64>, x: ArrayView2<f64>) -> f64 {
        self.check_shape(rhs.shape());
        self.check_shape(x.shape());
        let lv = &self.levels[0];
        let b0 = &mut self.bufs[0];
        let rhs = if lv.singular || !rows_contiguous(rhs.shape(), rhs.strides()) {
            let m = if lv.singular { lv.mean(rhs) } else { 0.0 };
            lv.copy_shifted(rhs, b0.rhs.view_mut(), m);
            b0.rhs.view()
        } else {
            rhs
        };
        let x = if rows_contiguous(x.shape(), x.strides()) {
            x
        } else {
            b0.x.assign(&x);
            b0.x.view()
        };
        lv.residual(x, rhs, b0.res.view_mut(), true)
    }

    /// V-cycles from the warm start `x` until `‖r‖∞ ≤ max(abs_tol, rel_tol·‖rhs‖∞)` or
    /// `max_cycles`; with `fmg_first` and a zero `x`, the first cycle is an FMG pass. The only
    /// allocation is the returned history.
    pub fn solve(&mut self, rhs: ArrayView2<f64>, x: ArrayViewMut2<f64>) -> SolveStats {
        self.drive(rhs, x, Op::Solve)
    }

    /// One cycle on the finest level (warm start from `x`); a V-cycle unless
    /// [`Multigrid::set_cycle_kind`] chose otherwise.
    pub fn v_cycle(&mut self, rhs: ArrayView2<f64>, x: ArrayViewMut2<f64>) {
        self.drive(rhs, x, Op::VCycle);
    }

    /// One full-multigrid pass; `x` is overwritten (its content is ignored).
    pub fn fmg(&mut self, rhs: ArrayView2<f64>, x: ArrayViewMut2<f64>) {
        self.drive(rhs, x, Op::Fmg);
    }

    fn check_shape(&self, shape: &[usize]) {
        let lv = &self.levels[0];
        assert_eq!(
            shape,
            &[lv.ny + 2, lv.nx + 2],
            "multigrid arrays must have shape (ny + 2, nx + 2)"
        );
    }

    // Long by design: the cycle loop with its stopping test, the mean fixing of singular problems and the statistics in one place, so the stopping logic reads as one piece.
    fn drive(&mut self, rhs: ArrayView2<f64>, mut x: ArrayViewMut2<f64>, op: Op) -> SolveStats {
        self.check_shape(rhs.shape());
        self.check_shape(x.shape());
        let params = self.params;
        let kind = self.kind;
        let Multigrid {
            levels,
            transfers,
            bufs,
            halos,
            coarse,
            ..
        } = self;
        let lv = &levels[0];
        let (b0, deeper) = bufs.split_first_mut().expect("finest buffers");
        let Bufs {
            x: bx,
            rhs: brhs,
            res: bres,
        } = b0;
        let mut rhs_mean_removed = 0.0;
        // The kernels want contiguous rows, and a singular problem needs a mean-free rhs:
        // in either case work on the preallocated copy.
        let rhs = if lv.singular || !rows_contiguous(rhs.shape(), rhs.strides()) {
            if lv.singular {
                rhs_mean_removed = lv.mean(rhs);
            }
            lv.copy_shifted(rhs, brhs.view_mut(), rhs_mean_removed);
            brhs.view()
        } else {
            rhs
        };
        let copy_x = !rows_contiguous(x.shape(), x.strides());
        if copy_x {
            bx.assign(&x);
        }
        let mut h = Hierarchy {
            levels,
            transfers,
            coarse,
            params: &params,
            kind,
            halos,
        };
        let mut history = Vec::new();
        let mut cycles = 0;
        let mut fmg_used = false;
        // Stopping tolerance (only `solve` needs it; the other operations report no stats).
        let mut tol = f64::NAN;
        {
            let mut xv = if copy_x { bx.view_mut() } else { x.view_mut() };
            lv.zero_fixed(xv.view_mut());
            let start_is_zero = xv
                .slice(ndarray::s![1..=lv.ny, 1..=lv.nx])
                .iter()
                .all(|&v| v == 0.0);
            // A singular problem fixes the solution's mean at that of the initial guess.
            let target_mean = if lv.singular && op != Op::Fmg {
                lv.mean(xv.view())
            } else {
                0.0
            };
            let fix_mean = |xv: &mut ArrayViewMut2<f64>| {
                if lv.singular {
                    let m = lv.mean(xv.view());
                    lv.add_constant(xv.view_mut(), target_mean - m);
                }
            };
            match op {
                Op::VCycle => {
                    cycle::cycle(&mut h, 0, kind, xv.view_mut(), rhs, bres, deeper);
                    fix_mean(&mut xv);
                }
                Op::Fmg => {
                    cycle::fmg(&mut h, xv.view_mut(), rhs, bres, deeper);
                    fix_mean(&mut xv);
                }
                Op::Solve => {
                    history.reserve_exact(params.max_cycles + 1);
                    let bnorm = lv.residual_norm_of(rhs);
                    tol = params.abs_tol.max(params.rel_tol * bnorm);
                    let mut r = lv.residual(xv.view(), rhs, bres.view_mut(), true);
                    history.push(r);
                    while r > tol && cycles < params.max_cycles {
                        if cycles == 0 && params.fmg_first && start_is_zero {
                            cycle::fmg(&mut h, xv.view_mut(), rhs, bres, deeper);
                            fmg_used = true;
                        } else {
                            cycle::cycle(&mut h, 0, kind, xv.view_mut(), rhs, bres, deeper);
                        }
                        fix_mean(&mut xv);
                        cycles += 1;
                        r = lv.residual(xv.view(), rhs, bres.view_mut(), true);
                        history.push(r);
                    }
                }
            }
            lv.fill_ghosts(xv.view_mut());
        }
        if copy_x {
            x.assign(bx);
        }
        let initial_residual = history.first().copied().unwrap_or(f64::NAN);
        let final_residual = history.last().copied().unwrap_or(f64::NAN);
        let coarse_unknowns = h.coarse.unknowns();
        SolveStats {
            cycles,
            initial_residual,
            final_residual,
            converged: final_residual <= tol,
            history,
            rhs_mean_removed,
            fmg_used,
            coarse_unknowns,
            coarse_too_large: coarse_unknowns > COARSE_WARN_UNKNOWNS,
        }
    }
}
