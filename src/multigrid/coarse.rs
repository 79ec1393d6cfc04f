//! Direct solve on the coarsest level: the folded homogeneous operator assembled with sprs
//! and factored once by faer's sparse LU. Fixed positions become identity rows; a singular
//! problem pins its first unknown to 0 and removes the mean afterwards.

use super::level::Level;
use super::spec::MgError;
use crate::sparse_lu::SparseLu;
use ndarray::{ArrayView2, ArrayViewMut2};
use sprs::TriMat;

pub(crate) struct CoarseSolver {
    nx: usize,
    ny: usize,
    lu: SparseLu,
    /// Right-hand side / solution vector, reused every solve.
    buf: Vec<f64>,
    pin: Option<usize>,
    active: Vec<bool>,
}

impl std::fmt::Debug for CoarseSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CoarseSolver")
            .field("nx", &self.nx)
            .field("ny", &self.ny)
            .field("pin", &self.pin)
            .finish_non_exhaustive()
    }
}

impl CoarseSolver {
    pub fn new(lv: &Level) -> Result<CoarseSolver, MgError> {
        let (nx, ny) = (lv.nx, lv.ny);
        let n = nx * ny;
        let idx = |r: usize, c: usize| (r - 1) * nx + (c - 1);
        let pin = if lv.singular { Some(0) } else { None };
        let mut tri = TriMat::<f64>::with_capacity((n, n), 5 * n);
        for j in 0..ny {
            for i in 0..nx {
                let p = j * nx + i;
                if lv.is_fixed(i, j) || pin == Some(p) {
                    tri.add_triplet(p, p, 1.0);
                    continue;
                }
                let (d, nb) = lv.stencil(i, j);
                tri.add_triplet(p, p, d);
                for (r, c, w) in nb {
                    // Weight 0 marks a folded neighbour; fixed neighbours hold 0.
                    if w != 0.0 && !lv.is_fixed(c - 1, r - 1) {
                        tri.add_triplet(p, idx(r, c), -w);
                    }
                }
            }
        }
        let active: Vec<bool> = (0..n).map(|p| !lv.is_fixed(p % nx, p / nx)).collect();
        // sprs sums duplicate triplets (a 2-cell periodic axis couples a cell to one
        // neighbour twice), which is the operator we want.
        let csc: sprs::CsMat<f64> = tri.to_csc();
        let lu = SparseLu::factor(&csc, 1).map_err(MgError::Factorisation)?;
        Ok(CoarseSolver {
            nx,
            ny,
            lu,
            buf: vec![0.0; n],
            pin,
            active,
        })
    }

    pub fn unknowns(&self) -> usize {
        self.nx * self.ny
    }

    /// `x += A⁻¹ r` (interior only); with `x = 0` and `r = rhs` this is the plain solve.
    pub fn solve_add(&mut self, rhs: ArrayView2<f64>, mut x: ArrayViewMut2<f64>) {
        let nx = self.nx;
        for (p, v) in self.buf.iter_mut().enumerate() {
            let (i, j) = (p % nx, p / nx);
            *v = if self.active[p] && self.pin != Some(p) {
                rhs[[j + 1, i + 1]]
            } else {
                0.0
            };
        }
        let n = self.buf.len();
        self.lu.solve_in_place(&mut self.buf);
        // The pinned problem's solution differs from a mean-free one by a constant.
        let shift = if self.pin.is_some() {
            self.buf.iter().sum::<f64>() / n as f64
        } else {
            0.0
        };
        for (p, v) in self.buf.iter().enumerate() {
            x[[p / nx + 1, p % nx + 1]] += v - shift;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::multigrid::spec::{AxisKind, Closure, ProblemSpec};
    use ndarray::Array2;

    fn check(spec: &ProblemSpec) {
        let lv = Level::from_spec(spec);
        let mut cs = CoarseSolver::new(&lv).expect("factorises");
        let (nx, ny) = (spec.nx, spec.ny);
        let mut rhs = Array2::zeros((ny + 2, nx + 2));
        for j in 0..ny {
            for i in 0..nx {
                rhs[[j + 1, i + 1]] = ((i * 7 + j * 3) % 5) as f64 - 1.3;
            }
        }
        lv.zero_fixed(rhs.view_mut());
        if lv.singular {
            let m = lv.mean(rhs.view());
            lv.add_constant(rhs.view_mut(), -m);
        }
        let mut x = Array2::zeros((ny + 2, nx + 2));
        cs.solve_add(rhs.view(), x.view_mut());
        let mut res = Array2::zeros((ny + 2, nx + 2));
        let r = lv.residual(x.view(), rhs.view(), res.view_mut(), true);
        assert!(r < 1e-10, "residual {r}");
        if lv.singular {
            assert!(lv.mean(x.view()).abs() < 1e-12);
        }
    }

    #[test]
    fn direct_solve_satisfies_the_operator() {
        use Closure::*;
        check(&ProblemSpec::cell_uniform(
            5,
            7,
            0.1,
            0.2,
            0.0,
            1.0,
            [false, false],
            [Dirichlet, Neumann, Neumann, Dirichlet],
        ));
        check(&ProblemSpec::cell_uniform(
            6,
            4,
            0.1,
            0.1,
            0.0,
            1.0,
            [false, false],
            [Neumann; 4],
        ));
        check(&ProblemSpec::cell_uniform(
            6,
            4,
            0.1,
            0.1,
            0.0,
            1.0,
            [true, true],
            [Neumann; 4],
        ));
        let mut s =
            ProblemSpec::cell_uniform(7, 5, 0.1, 0.1, 1.0, 0.01, [false, false], [Dirichlet; 4]);
        s.axis_x = AxisKind::Node;
        check(&s);
    }
}
