//! Blocks of memory rows, visited in parallel, that both velocity components' predictors
//! share: one block assembles its rows of u and then the same rows of v, so the fields both
//! read (uⁿ, vⁿ, the pressure) come from cache the second time, and the upwind fluxes between
//! rows live in a per-block scratch of a few rows instead of two whole arrays written by one
//! pass and read by the next (docs/benchmarks.md, fourteenth session).

use crate::grid::par_min_rows;
use rayon::prelude::*;
use std::ops::Range;

/// What one block's rows of each component should fit in: half the L2 of this machine's
/// cores (1 MiB), leaving room for the stencils' neighbour rows and the other core's share
/// of the L3.
const BLOCK_BYTES: usize = 512 * 1024;

/// Full-width arrays one block row touches, both components: uⁿ, vⁿ, p, the histories, the
/// right-hand sides, the forces and the cross fluxes.
const ARRAYS_PER_ROW: usize = 11;

/// One component's share of a block: its memory rows `rows` of the output and the side array
/// (a history), and scratch for `rows.len() + 1` rows.
pub struct BlockRows<'s> {
    pub rows: Range<usize>,
    pub out: &'s mut [f64],
    pub side: &'s mut [f64],
    pub scratch: &'s mut [f64],
}

pub struct RowBlocks {
    widths: [usize; 2],
    rows: [usize; 2],
    rows_per_block: usize,
    /// Blocks per rayon task: a grid too small to pay for a thread's wake-up is one task.
    min_blocks_per_task: usize,
    /// Per block: `(rows_per_block + 1) × width` for u then for v (one value if unused).
    scratch: Vec<f64>,
    scratch_per_block: [usize; 2],
}

impl RowBlocks {
    /// Blocks for a u array of `rows[0]` memory rows of `widths[0]` values and a v array of
    /// `rows[1] ≥ rows[0]` rows of `widths[1]`; `needs_scratch`: whether the kernel uses the
    /// per-block scratch (the upwind convection's fluxes between rows).
    pub fn new(widths: [usize; 2], rows: [usize; 2], needs_scratch: bool) -> Self {
        let row_bytes = ARRAYS_PER_ROW * 8 * widths[0].max(widths[1]);
        let rows_per_block = (BLOCK_BYTES / row_bytes).clamp(4, 64);
        Self::with_rows_per_block(widths, rows, needs_scratch, rows_per_block)
    }

    fn with_rows_per_block(
        widths: [usize; 2],
        rows: [usize; 2],
        needs_scratch: bool,
        rows_per_block: usize,
    ) -> Self {
        // v's extra row comes as a block of its own, in the first block's scratch.
        assert!(
            rows[1] >= rows[0] && rows[1] - rows[0] <= 1,
            "v has as many memory rows as u or one more"
        );
        let rows_per_block = rows_per_block.clamp(1, rows[0].max(1));
        let blocks = rows[0].div_ceil(rows_per_block).max(1);
        let scratch_per_block = if needs_scratch {
            widths.map(|w| (rows_per_block + 1) * w)
        } else {
            [1, 1]
        };
        let min_rows = par_min_rows(widths[0]);
        RowBlocks {
            widths,
            rows,
            rows_per_block,
            min_blocks_per_task: min_rows.div_ceil(rows_per_block).max(1),
            scratch: vec![0.0; blocks * (scratch_per_block[0] + scratch_per_block[1])],
            scratch_per_block,
        }
    }

    /// `kernel(u_block, v_block)` over the blocks in parallel; `u` and `v` are each a pair of
    /// flat arrays (output, side) of the shapes given to [`Self::new`]. The memory rows of v
    /// beyond u's last come as one more block, with an empty u share.
    pub fn for_each<K>(&mut self, u: [&mut [f64]; 2], v: [&mut [f64]; 2], kernel: K)
    where
        K: Fn(BlockRows, BlockRows) + Sync,
    {
        let [wu, wv] = self.widths;
        let [rows_u, rows_v] = self.rows;
        let b = self.rows_per_block;
        let [su, sv] = self.scratch_per_block;
        let [u_out, u_side] = u;
        let [v_out, v_side] = v;
        assert_eq!(u_out.len(), rows_u * wu);
        assert_eq!(v_out.len(), rows_v * wv);
        let (v_out, v_out_tail) = v_out.split_at_mut(rows_u * wv);
        let (v_side, v_side_tail) = v_side.split_at_mut(rows_u * wv);
        u_out
            .par_chunks_mut(b * wu)
            .zip(u_side.par_chunks_mut(b * wu))
            .zip(v_out.par_chunks_mut(b * wv))
            .zip(v_side.par_chunks_mut(b * wv))
            .zip(self.scratch.par_chunks_mut(su + sv))
            .enumerate()
            .with_min_len(self.min_blocks_per_task)
            .for_each(|(k, ((((uo, us), vo), vs), scratch))| {
                let rows = k * b..(k * b + uo.len() / wu);
                let (scratch_u, scratch_v) = scratch.split_at_mut(su);
                kernel(
                    BlockRows {
                        rows: rows.clone(),
                        out: uo,
                        side: us,
                        scratch: scratch_u,
                    },
                    BlockRows {
                        rows,
                        out: vo,
                        side: vs,
                        scratch: scratch_v,
                    },
                );
            });
        if rows_v > rows_u {
            let (scratch_u, scratch_v) = self.scratch[..su + sv].split_at_mut(su);
            kernel(
                BlockRows {
                    rows: rows_u..rows_u,
                    out: &mut [],
                    side: &mut [],
                    scratch: scratch_u,
                },
                BlockRows {
                    rows: rows_u..rows_v,
                    out: v_out_tail,
                    side: v_side_tail,
                    scratch: scratch_v,
                },
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::RowBlocks;
    use std::sync::Mutex;

    /// Every memory row of both components is handed out exactly once, with its own slice of
    /// each array and scratch for one row more, whatever the block size (including blocks
    /// that do not divide the rows, one block, and one row per block).
    #[test]
    fn every_row_is_visited_once_with_its_own_slices() {
        let (wu, wv) = (7, 6);
        for (rows_u, per_block) in [(10, 3), (10, 5), (10, 64), (9, 1), (1, 4)] {
            let rows = [rows_u, rows_u + 1];
            let mut blocks = RowBlocks::with_rows_per_block([wu, wv], rows, true, per_block);
            let mut u = [vec![0.0; rows[0] * wu], vec![0.0; rows[0] * wu]];
            let mut v = [vec![0.0; rows[1] * wv], vec![0.0; rows[1] * wv]];
            let seen = Mutex::new(Vec::new());
            let [uo, us] = &mut u;
            let [vo, vs] = &mut v;
            blocks.for_each([uo, us], [vo, vs], |bu, bv| {
                for (b, w, name) in [(bu, wu, 'u'), (bv, wv, 'v')] {
                    assert_eq!(b.out.len(), b.rows.len() * w);
                    assert_eq!(b.side.len(), b.rows.len() * w);
                    assert!(b.rows.is_empty() || b.scratch.len() >= (b.rows.len() + 1) * w);
                    for (q, r) in b.rows.clone().enumerate() {
                        b.out[q * w..(q + 1) * w].fill(r as f64);
                        b.side[q * w..(q + 1) * w].fill(-(r as f64));
                        seen.lock().unwrap().push((name, r));
                    }
                }
            });
            let mut seen = seen.into_inner().unwrap();
            seen.sort();
            let want: Vec<_> = (0..rows[0])
                .map(|r| ('u', r))
                .chain((0..rows[1]).map(|r| ('v', r)))
                .collect();
            assert_eq!(seen, want, "{rows_u} rows, {per_block} per block");
            for (arrays, w) in [(&u, wu), (&v, wv)] {
                for (k, (o, s)) in arrays[0].iter().zip(&arrays[1]).enumerate() {
                    assert_eq!((*o, *s), ((k / w) as f64, -((k / w) as f64)));
                }
            }
        }
    }
}
