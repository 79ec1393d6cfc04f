//! Machine yardsticks for the roofline in `docs/benchmarks.md`: a STREAM-like triad for the
//! memory bandwidth, and the bytes each kernel must move per call.

use rayon::prelude::*;
use std::time::Instant;

/// Elements per triad array: 8 Mi doubles = 64 MiB each, 192 MiB in all, well beyond the
/// per-core L2 (the VM's reported L3 is shared with every other tenant).
const TRIAD_LEN: usize = 8 << 20;
/// Elements per rayon task of the triad.
const TRIAD_CHUNK: usize = 1 << 16;

/// Result of [`memory_bandwidth`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bandwidth {
    pub threads: usize,
    /// Best of the repetitions, GB/s (10⁹ bytes), counting 24 bytes per element as STREAM
    /// does (two loads and one store; the write-allocate read of the store is not counted).
    pub gb_per_s: f64,
}

/// STREAM triad `a = b + s·c` on the current rayon pool, best of `repeats` (after one warm-up).
/// The buffers are allocated here and freed on return: call it outside the time loop.
pub fn memory_bandwidth(repeats: usize) -> Bandwidth {
    let b = vec![1.0f64; TRIAD_LEN];
    let c = vec![2.0f64; TRIAD_LEN];
    let mut a = vec![0.0f64; TRIAD_LEN];
    let s = 3.0;
    let mut best = f64::INFINITY;
    for rep in 0..=repeats.max(1) {
        let t = Instant::now();
        a.par_chunks_mut(TRIAD_CHUNK)
            .zip(b.par_chunks(TRIAD_CHUNK))
            .zip(c.par_chunks(TRIAD_CHUNK))
            .for_each(|((a, b), c)| {
                for ((a, b), c) in a.iter_mut().zip(b).zip(c) {
                    *a = b + s * c;
                }
            });
        let dt = t.elapsed().as_secs_f64();
        if rep > 0 {
            best = best.min(dt);
        }
    }
    assert!(a[TRIAD_LEN / 2] == 7.0, "triad result");
    Bandwidth {
        threads: rayon::current_num_threads(),
        gb_per_s: 24.0 * TRIAD_LEN as f64 / best / 1e9,
    }
}

/// The yardstick of `ibvessel bench step`: the fastest of `repeats` periodic FFT Poisson solves
/// (after one warm-up) on an `nx × ny` grid of spacing `hx × hy`, in ms, on the current rayon
/// pool. The right-hand side is a smooth mode; the FFT's cost does not depend on it.
pub fn fft_poisson_ms(nx: usize, ny: usize, hx: f64, hy: f64, repeats: usize) -> f64 {
    let mut fft = crate::poisson_fft::FftPoisson::new(nx, ny, hx, hy);
    let (kx, ky) = (
        2.0 * std::f64::consts::PI / nx as f64,
        2.0 * std::f64::consts::PI / ny as f64,
    );
    let rhs = ndarray::Array2::from_shape_fn((ny + 2, nx + 2), |(j, i)| {
        (kx * i as f64).sin() * (ky * j as f64).cos()
    });
    let mut x = ndarray::Array2::zeros((ny + 2, nx + 2));
    let mut best = f64::INFINITY;
    for rep in 0..=repeats.max(1) {
        let t = Instant::now();
        fft.solve(rhs.view(), x.view_mut());
        if rep > 0 {
            best = best.min(t.elapsed().as_secs_f64() * 1e3);
        }
    }
    best
}

/// Bytes one call of a kernel moves per finest-level position (8-byte values, every array
/// streamed once per pass; reads of neighbours in cache not counted again).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelBytes {
    pub name: &'static str,
    pub bytes_per_cell: f64,
}

/// The multigrid kernels' traffic per call, per position of the level they run on.
pub const MULTIGRID_KERNEL_BYTES: [KernelBytes; 5] = [
    // Fused red-black sweep: x read and written, rhs read.
    KernelBytes {
        name: "smoother sweep (red+black)",
        bytes_per_cell: 24.0,
    },
    // x and rhs read, res written.
    KernelBytes {
        name: "residual",
        bytes_per_cell: 24.0,
    },
    // Fine residual read, a quarter as many coarse values written.
    KernelBytes {
        name: "restriction",
        bytes_per_cell: 10.0,
    },
    // Fine x read and written, the coarse values (a quarter) read.
    KernelBytes {
        name: "prolongation + add",
        bytes_per_cell: 18.0,
    },
    // rhs read, shifted copy written (singular problems).
    KernelBytes {
        name: "mean-free rhs copy",
        bytes_per_cell: 16.0,
    },
];

/// Bytes per finest-level position of one V(pre, post) cycle: on each level `pre + post`
/// sweeps, one residual, one restriction and one prolongation; the coarser levels add about
/// a third (a quarter, a sixteenth, …).
pub fn v_cycle_bytes_per_cell(pre: usize, post: usize) -> f64 {
    let b = |name: &str| {
        MULTIGRID_KERNEL_BYTES
            .iter()
            .find(|k| k.name.starts_with(name))
            .map_or(0.0, |k| k.bytes_per_cell)
    };
    let level =
        (pre + post) as f64 * b("smoother") + b("residual") + b("restriction") + b("prolongation");
    level * 4.0 / 3.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn v22_cycle_traffic() {
        // 4 sweeps · 24 + 24 + 10 + 18 = 148 bytes on the finest level, times 4/3.
        assert!((v_cycle_bytes_per_cell(2, 2) - 148.0 * 4.0 / 3.0).abs() < 1e-12);
    }
}
