//! Interpolation `J` and spreading `S` between Lagrangian points and the MAC grid.
//!
//! `δ_h(x) = φ(x/hx) φ(y/hy) / (hx hy)`. Interpolation `U_k = Σ u(x) δ_h(x − X_k) hx hy` and
//! spreading `f(x) += Σ_k F_k δ_h(x − X_k) Δs_k` use *the same* list of (storage index, weight)
//! pairs per point and component, so `⟨S F, u⟩_h = ⟨F, J u⟩_Δs` holds to round-off whatever the
//! boundary treatment is (`u` on x-faces, `v` on y-faces, each with its own node positions).
//!
//! Boundaries, per axis and component:
//! - periodic: node indices wrap modulo `n`; only the `n` distinct nodes are used (on a face
//!   axis the face `n` is the same as face `0`; spreading writes to face `0` and then copies it
//!   into face `n` so the array keeps the solver's "two equal copies" convention).
//! - non-periodic: the caller gives the active index range `[lo, hi]` (the faces/cells whose
//!   values are unknowns). A stencil node outside the range is *folded* onto the nearest active
//!   index (clamp). Weights still sum to one, so spreading neither loses nor invents force, and
//!   interpolation uses the folded weights too, so adjointness is kept. Folding moves force
//!   towards the wall, so the torque (first moment) is not exactly conserved for a point within
//!   half a support of a non-periodic side.
//!
//! Ghost entries are never written.

use super::kernels::{stencil_start, Kernel, MAX_SUPPORT};
use crate::grid::Grid;
use ndarray::ArrayView2;
use rayon::prelude::*;

mod bench;
mod footprint;
mod spread;
pub use bench::bench_transfer;
pub use footprint::SpreadFootprint;

/// Which face array a stencil refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Component {
    U,
    V,
}

/// How spreading avoids write conflicts between points.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SpreadStrategy {
    /// Stencils in parallel, accumulation on one thread (no conflicts possible). The default:
    /// it measured faster than the strips for 2000 points on 256×1024 (docs/ib.md §6).
    #[default]
    Serial,
    /// Points binned into strips of rows at least one support wide; the strips of one colour
    /// (even, then odd) touch disjoint rows and are accumulated in parallel.
    ColouredStrips,
}

/// The geometry the transfer operators need: grid, periodicity and active index ranges.
///
/// Ranges are inclusive node indices along each axis for each component: for `u` the x-range
/// is in face indices (`0..=nx`) and the y-range in cell indices (`0..ny`); for `v` the other
/// way round. On a periodic axis the range is ignored (indices wrap).
#[derive(Clone, Debug, PartialEq)]
pub struct TransferGrid {
    pub nx: usize,
    pub ny: usize,
    pub x0: f64,
    pub y0: f64,
    pub hx: f64,
    pub hy: f64,
    pub periodic_x: bool,
    pub periodic_y: bool,
    pub u_active_x: (isize, isize),
    pub u_active_y: (isize, isize),
    pub v_active_x: (isize, isize),
    pub v_active_y: (isize, isize),
}

/// One axis of one component: node positions `origin + i h`, and the index map.
#[derive(Clone, Copy, Debug)]
struct Axis {
    origin: f64,
    h: f64,
    n: isize,
    periodic: bool,
    lo: isize,
    hi: isize,
}

impl Axis {
    /// Canonical node index for a (possibly out-of-range) stencil node.
    #[inline]
    fn map(&self, i: isize) -> isize {
        if self.periodic {
            i.rem_euclid(self.n)
        } else {
            i.clamp(self.lo, self.hi)
        }
    }

    /// Storage indices (canonical + ghost offset) of the `w` consecutive nodes from `i0`.
    /// One `rem_euclid` per stencil instead of one per node: the division dominated the cost.
    #[inline]
    fn fill(&self, i0: isize, w: usize, out: &mut [u32]) {
        if self.periodic {
            // Most stencils start inside the axis: the division only for those that wrap.
            let mut i = if (0..self.n).contains(&i0) {
                i0
            } else {
                i0.rem_euclid(self.n)
            };
            for o in out.iter_mut().take(w) {
                *o = (i + 1) as u32;
                i += 1;
                if i == self.n {
                    i = 0;
                }
            }
        } else {
            for (m, o) in out.iter_mut().take(w).enumerate() {
                *o = ((i0 + m as isize).clamp(self.lo, self.hi) + 1) as u32;
            }
        }
    }
}

/// The stencil of one point for one component: storage indices and 1-D weights.
#[derive(Clone, Copy, Debug, Default)]
pub struct Stencil {
    rows: [u32; MAX_SUPPORT],
    cols: [u32; MAX_SUPPORT],
    wy: [f64; MAX_SUPPORT],
    wx: [f64; MAX_SUPPORT],
    /// Canonical index of the lowest row written (the strip key).
    key: u32,
}

/// Reusable buffers so that spreading does not allocate once warmed up.
#[derive(Clone, Debug, Default)]
pub struct TransferScratch {
    stencils: Vec<[Stencil; 2]>,
    order: Vec<u32>,
    strip_offsets: Vec<usize>,
    cursors: Vec<usize>,
}

impl TransferScratch {
    pub fn new() -> Self {
        Self::default()
    }
}

/// `Σ_a wy[a] Σ_b wx[b] f[row a, col b]`: one component at one point. The 4-point kernels
/// (the scenes' default) take a copy with the support fixed at compile time, whose loops
/// unroll; the sums run in the same order, so the value is the same bit for bit.
fn gather(st: &Stencil, f: &ArrayView2<f64>, w: usize) -> f64 {
    if w == 4 {
        gather_n(st, f, 4)
    } else {
        gather_n(st, f, w)
    }
}

#[inline(always)]
fn gather_n(st: &Stencil, f: &ArrayView2<f64>, w: usize) -> f64 {
    let mut acc = 0.0;
    for a in 0..w {
        let row = st.rows[a] as usize;
        let mut line = 0.0;
        for b in 0..w {
            line += st.wx[b] * f[[row, st.cols[b] as usize]];
        }
        acc += st.wy[a] * line;
    }
    acc
}

/// How many points ahead interpolation and spreading prefetch a stencil's rows. A wall's
/// points step along the grid, each new stencil reaching rows the last ones did not, which
/// are far apart in memory and out of cache after the fluid's passes: before this, the first
/// load of each point's rows took ≈ 2/3 of the interpolation (docs/benchmarks.md, fourteenth
/// session).
const PREFETCH_AHEAD: usize = 16;

/// Asks the cache for the rows of stencil `st` in the field at `base` (row stride `rs`,
/// column stride `cs`, support `w`): the first and last column of each row, so a row that
/// straddles two cache lines is fetched whole. A hint only: it changes no value.
#[inline(always)]
fn prefetch_stencil(st: &Stencil, base: *const f64, rs: isize, cs: isize, w: usize) {
    #[cfg(target_arch = "x86_64")]
    for a in 0..w {
        let row = st.rows[a] as isize * rs;
        for col in [st.cols[0], st.cols[w - 1]] {
            let at = base.wrapping_offset(row + col as isize * cs);
            // SAFETY: a prefetch never faults nor reads into the program; any address is sound.
            unsafe {
                std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(
                    at as *const i8,
                )
            };
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (st, base, rs, cs, w);
}

/// [`prefetch_stencil`] on an array view.
#[inline(always)]
fn prefetch_in(st: &Stencil, f: &ArrayView2<f64>, w: usize) {
    prefetch_stencil(st, f.as_ptr(), f.strides()[0], f.strides()[1], w);
}

/// The stencil of a point for a component on its axes `(ax, ay)`, kernel support `w`,
/// written in place (a `Stencil` is 148 bytes: returning pairs of them by value showed up as
/// `memmove` in the profile). Only the first `w` entries of each array are written and read.
#[inline]
fn stencil_on(
    (ax, ay): (Axis, Axis),
    kernel: &dyn Kernel,
    w: usize,
    c: Component,
    p: [f64; 2],
    st: &mut Stencil,
) {
    let (i0, rx) = stencil_start((p[0] - ax.origin) / ax.h, w);
    let (j0, ry) = stencil_start((p[1] - ay.origin) / ay.h, w);
    let x_is_normal = c == Component::U;
    kernel.component_weights(x_is_normal, rx, &mut st.wx);
    kernel.component_weights(!x_is_normal, ry, &mut st.wy);
    place((ax, ay), (i0, j0), w, st);
}

/// A stencil's storage indices and strip key from its first nodes `(i0, j0)`.
#[inline]
fn place((ax, ay): (Axis, Axis), (i0, j0): (isize, isize), w: usize, st: &mut Stencil) {
    ax.fill(i0, w, &mut st.cols);
    ay.fill(j0, w, &mut st.rows);
    st.key = if ay.periodic {
        st.rows[0] - 1
    } else {
        (ay.map(j0) - ay.lo) as u32
    };
}

impl TransferGrid {
    /// Geometry from a grid. `normal_faces_active = [[west, east], [south, north]]`: whether the
    /// boundary face on that side carries an unknown normal velocity (an outlet: `true`) or a
    /// prescribed one (a wall or inlet: `false`). Ignored on periodic axes. Tangential
    /// components always use the cells `0..n`.
    pub fn new(grid: &Grid, normal_faces_active: [[bool; 2]; 2]) -> Self {
        let nx = grid.nx as isize;
        let ny = grid.ny as isize;
        let face_range = |n: isize, periodic: bool, sides: [bool; 2]| {
            if periodic {
                (0, n - 1)
            } else {
                (
                    if sides[0] { 0 } else { 1 },
                    if sides[1] { n } else { n - 1 },
                )
            }
        };
        TransferGrid {
            nx: grid.nx,
            ny: grid.ny,
            x0: grid.x0,
            y0: grid.y0,
            hx: grid.hx,
            hy: grid.hy,
            periodic_x: grid.periodic_x,
            periodic_y: grid.periodic_y,
            u_active_x: face_range(nx, grid.periodic_x, normal_faces_active[0]),
            u_active_y: (0, ny - 1),
            v_active_x: (0, nx - 1),
            v_active_y: face_range(ny, grid.periodic_y, normal_faces_active[1]),
        }
    }

    fn axes(&self, c: Component) -> (Axis, Axis) {
        let (nx, ny) = (self.nx as isize, self.ny as isize);
        let (ax, ay) = match c {
            Component::U => (self.u_active_x, self.u_active_y),
            Component::V => (self.v_active_x, self.v_active_y),
        };
        let (ox, oy) = match c {
            Component::U => (self.x0, self.y0 + 0.5 * self.hy),
            Component::V => (self.x0 + 0.5 * self.hx, self.y0),
        };
        (
            Axis {
                origin: ox,
                h: self.hx,
                n: nx,
                periodic: self.periodic_x,
                lo: ax.0,
                hi: ax.1,
            },
            Axis {
                origin: oy,
                h: self.hy,
                n: ny,
                periodic: self.periodic_y,
                lo: ay.0,
                hi: ay.1,
            },
        )
    }

    /// Storage shape (with ghosts) of a component's array.
    pub fn shape(&self, c: Component) -> (usize, usize) {
        match c {
            Component::U => (self.ny + 2, self.nx + 3),
            Component::V => (self.ny + 3, self.nx + 2),
        }
    }

    /// The (x, y) axes of u and of v, made once per batch of points rather than per stencil.
    fn component_axes(&self) -> [(Axis, Axis); 2] {
        [self.axes(Component::U), self.axes(Component::V)]
    }

    /// The stencil of a point for a component (storage indices include the ghost offset).
    pub fn stencil(&self, kernel: &dyn Kernel, c: Component, p: [f64; 2]) -> Stencil {
        let mut st = Stencil::default();
        stencil_on(self.axes(c), kernel, kernel.support(), c, p, &mut st);
        st
    }

    /// The u and v stencils of one point, into `out`.
    #[inline]
    fn stencil_pair(
        axes: &[(Axis, Axis); 2],
        kernel: &dyn Kernel,
        w: usize,
        p: [f64; 2],
        out: &mut [Stencil; 2],
    ) {
        // Along each axis one component's nodes are half a cell from the other's (`axes`), so
        // the kernel may derive both sets of weights at once (`Kernel::staggered_weights`).
        let [su, sv] = out;
        let [(ux, uy), (vx, vy)] = *axes;
        let (iu, rxu) = stencil_start((p[0] - ux.origin) / ux.h, w);
        let (iv, rxv) = stencil_start((p[0] - vx.origin) / vx.h, w);
        let (ju, ryu) = stencil_start((p[1] - uy.origin) / uy.h, w);
        let (jv, ryv) = stencil_start((p[1] - vy.origin) / vy.h, w);
        kernel.staggered_weights((true, rxu, &mut su.wx), (false, rxv, &mut sv.wx));
        kernel.staggered_weights((true, ryv, &mut sv.wy), (false, ryu, &mut su.wy));
        place((ux, uy), (iu, ju), w, su);
        place((vx, vy), (iv, jv), w, sv);
    }

    /// `out[k] = (J u)(X_k)`: the velocity at each point (parallel over points).
    pub fn interpolate(
        &self,
        kernel: &dyn Kernel,
        u: ArrayView2<f64>,
        v: ArrayView2<f64>,
        points: &[[f64; 2]],
        out: &mut [[f64; 2]],
    ) {
        assert_eq!(u.dim(), self.shape(Component::U), "u array shape");
        assert_eq!(v.dim(), self.shape(Component::V), "v array shape");
        assert_eq!(points.len(), out.len());
        let w = kernel.support();
        let axes = self.component_axes();
        points
            .par_iter()
            .zip(out.par_iter_mut())
            .with_min_len(64)
            .for_each_init(
                || [Stencil::default(); 2],
                |st, (p, o)| {
                    Self::stencil_pair(&axes, kernel, w, *p, st);
                    *o = [gather(&st[0], &u, w), gather(&st[1], &v, w)];
                },
            );
    }

    /// The u and v stencils of each point, for points used more than once in a step (the
    /// step interpolates twice and spreads once at X^{n+½}: the weights are computed once).
    pub fn stencils_into(
        &self,
        kernel: &dyn Kernel,
        points: &[[f64; 2]],
        out: &mut Vec<[Stencil; 2]>,
    ) {
        out.resize(points.len(), Default::default());
        let (axes, w) = (self.component_axes(), kernel.support());
        out.par_iter_mut()
            .zip(points.par_iter())
            .with_min_len(64)
            .for_each(|(s, p)| Self::stencil_pair(&axes, kernel, w, *p, s));
    }

    /// [`Self::interpolate`] at points whose stencils [`Self::stencils_into`] made (same
    /// numbers, bit for bit).
    pub fn interpolate_with(
        &self,
        kernel: &dyn Kernel,
        stencils: &[[Stencil; 2]],
        u: ArrayView2<f64>,
        v: ArrayView2<f64>,
        out: &mut [[f64; 2]],
    ) {
        assert_eq!(u.dim(), self.shape(Component::U), "u array shape");
        assert_eq!(v.dim(), self.shape(Component::V), "v array shape");
        assert_eq!(stencils.len(), out.len());
        let w = kernel.support();
        stencils
            .par_iter()
            .zip(out.par_iter_mut())
            .enumerate()
            .with_min_len(64)
            .for_each(|(k, ([su, sv], o))| {
                if let Some([au, av]) = stencils.get(k + PREFETCH_AHEAD) {
                    prefetch_in(au, &u, w);
                    prefetch_in(av, &v, w);
                }
                *o = [gather(su, &u, w), gather(sv, &v, w)];
            });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ib::kernels::KernelKind;

    /// The composite B-spline kernel interpolates a discretely divergence-free field (u = D_y ψ,
    /// v = −D_x ψ from a stream function at the cell corners) into a continuously
    /// divergence-free one; Peskin's 4-point kernel does not (the check can fail).
    #[test]
    fn composite_bspline_interpolates_divergence_free() {
        let n = 32;
        let h = 1.0 / n as f64;
        let grid = Grid::new([0.0, 1.0], [0.0, 1.0], [n, n], [true, true]);
        let tg = TransferGrid::new(&grid, [[false, true], [true, false]]);
        let tau = std::f64::consts::TAU;
        let psi = |i: usize, j: usize| {
            let (x, y) = (i as f64 * h, j as f64 * h);
            (tau * x).sin() * (2.0 * tau * y).cos() + 0.3 * (tau * (x + 2.0 * y)).cos()
        };
        let (mut u, mut v) = (grid.u_array(), grid.v_array());
        for j in 0..n {
            for i in 0..=n {
                u[[j + 1, i + 1]] = (psi(i, j + 1) - psi(i, j)) / h;
            }
        }
        for j in 0..=n {
            for i in 0..n {
                v[[j + 1, i + 1]] = -(psi(i + 1, j) - psi(i, j)) / h;
            }
        }
        let divergence = |kind: KernelKind| {
            let k = kind.kernel();
            let eps = 1e-4 * h;
            let mut worst = 0.0f64;
            for m in 0..50 {
                let p = [
                    0.3 + 0.4 * (m as f64 * 0.37).fract(),
                    0.3 + 0.4 * (m as f64 * 0.61).fract(),
                ];
                let at = |q: [f64; 2]| {
                    let mut o = [[0.0; 2]];
                    tg.interpolate(k, u.view(), v.view(), &[q], &mut o);
                    o[0]
                };
                let dudx = (at([p[0] + eps, p[1]])[0] - at([p[0] - eps, p[1]])[0]) / (2.0 * eps);
                let dvdy = (at([p[0], p[1] + eps])[1] - at([p[0], p[1] - eps])[1]) / (2.0 * eps);
                worst = worst.max((dudx + dvdy).abs());
            }
            // Relative to the velocity gradients' scale, ≈ 2π·2π.
            worst / (tau * tau)
        };
        let composite = divergence(KernelKind::CompositeBspline);
        let peskin = divergence(KernelKind::Peskin4);
        assert!(composite < 1e-6, "composite_bspline: {composite:e}");
        assert!(peskin > 1e-4, "peskin4: {peskin:e}");
    }
}
