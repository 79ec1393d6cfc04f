//! One sparse LU factorisation (faer) of a matrix assembled with sprs, with its solve
//! workspace sized once so a solve does not allocate: the multigrid's coarsest level and the
//! stiff wall's banded bending operator both use it.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::lu::{factorize_symbolic_lu, LuRef, NumericLu, SymbolicLu};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par};

pub struct SparseLu {
    n: usize,
    symbolic: SymbolicLu<usize>,
    numeric: NumericLu<usize, f64>,
    /// Solve workspace for `columns` right-hand sides.
    mem: MemBuffer,
    columns: usize,
}

impl SparseLu {
    /// Factors the square matrix `csc` for solves with up to `columns` right-hand sides.
    /// Sequential: on two cores it beats the parallel factorisation, and it is done once.
    pub fn factor(csc: &sprs::CsMat<f64>, columns: usize) -> Result<Self, String> {
        let n = csc.rows();
        let (indptr, indices, data) = (csc.indptr(), csc.indices(), csc.data());
        let indptr = indptr.to_proper();
        let sym = SymbolicSparseColMatRef::new_checked(n, n, &indptr, None, indices);
        let mat = SparseColMatRef::new(sym, data);
        let fe = |e: &dyn std::fmt::Debug| format!("{e:?}");
        let symbolic = factorize_symbolic_lu(sym, Default::default()).map_err(|e| fe(&e))?;
        let mut numeric = NumericLu::new();
        let par = Par::Seq;
        let mut fmem = MemBuffer::try_new(
            symbolic.factorize_numeric_lu_scratch::<f64>(par, Default::default()),
        )
        .map_err(|e| fe(&e))?;
        symbolic
            .factorize_numeric_lu(
                &mut numeric,
                mat,
                par,
                MemStack::new(&mut fmem),
                Default::default(),
            )
            .map_err(|e| fe(&e))?;
        let mem = MemBuffer::try_new(symbolic.solve_in_place_scratch::<f64>(columns, par))
            .map_err(|e| fe(&e))?;
        Ok(SparseLu {
            n,
            symbolic,
            numeric,
            mem,
            columns,
        })
    }

    /// Solves in place for the `buf.len() / n` right-hand sides stored column after column.
    pub fn solve_in_place(&mut self, buf: &mut [f64]) {
        let columns = buf.len() / self.n;
        debug_assert!(columns <= self.columns, "workspace sized for fewer columns");
        let lu = LuRef::new_unchecked(&self.symbolic, &self.numeric);
        lu.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(buf, self.n, columns),
            Par::Seq,
            MemStack::new(&mut self.mem),
        );
    }
}
