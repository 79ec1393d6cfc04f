//! Regularised delta kernels φ(r) (r in mesh widths) and their discrete moment conditions.
//!
//! Every kernel is evaluated through [`Kernel::weights`], which fills the whole stencil of a
//! point at once: the kernels whose pieces share a square root (Peskin's 4-point, the 3-point,
//! the 6-point) compute it once per point instead of once per stencil node.
//!
//! Stencil convention (shared with `transfer`): a point at `s` (grid units, measured from grid
//! node 0 of the axis) touches the nodes `i0, i0 + 1, …, i0 + w − 1` with
//! `i0 = floor(s − w/2) + 1`, and the weights are `φ(r0 − m)`, `r0 = s − i0`,
//! `m = 0..w`. For even `w` this is `r0 ∈ [w/2 − 1, w/2)`, for odd `w` `r0 ∈ [(w−1)/2 − ½, (w−1)/2 + ½)`.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::sync::OnceLock;

/// The largest support of any kernel here; stencils live in fixed arrays of this size so that
/// interpolation and spreading never allocate.
pub const MAX_SUPPORT: usize = 6;

/// Which discrete conditions a kernel satisfies for every offset `r`.
///
/// Sums run over all integers `j`: `Σ_j φ(r − j)` etc.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelProperties {
    /// `Σ φ(r − j) = 1`: spreading conserves total force, a constant field interpolates exactly.
    pub partition_of_unity: bool,
    /// `Σ_{j even} φ(r − j) = Σ_{j odd} φ(r − j) = ½`: decouples the odd/even sub-grids, which
    /// otherwise see a checkerboard-blind kernel on a staggered/centred grid.
    pub even_odd: bool,
    /// `Σ (r − j) φ(r − j) = 0`: torque conservation and exact interpolation of linear fields.
    pub first_moment: bool,
    /// `Σ (r − j)² φ(r − j) = K` for this `K` (independent of `r`).
    pub second_moment: Option<f64>,
    /// `Σ (r − j)³ φ(r − j) = 0`.
    pub third_moment: bool,
    /// `Σ φ(r − j)² = C` for this `C` (independent of `r`): approximate translation invariance
    /// of the interaction between two points.
    pub sum_of_squares: Option<f64>,
}

/// A one-dimensional regularised delta function in mesh units.
pub trait Kernel: Send + Sync {
    fn name(&self) -> &'static str;
    /// Width of the support in cells (`φ(r) = 0` for `|r| ≥ support/2`).
    fn support(&self) -> usize;
    /// The kernel at `r` (mesh widths).
    fn phi(&self, r: f64) -> f64;
    /// The conditions this kernel satisfies (verified by the unit tests).
    fn moments(&self) -> KernelProperties;
    /// `out[m] = φ(r0 − m)` for `m = 0..support()`; `r0` as in the module docs.
    fn weights(&self, r0: f64, out: &mut [f64]) {
        for (m, w) in out.iter_mut().take(self.support()).enumerate() {
            *w = self.phi(r0 - m as f64);
        }
    }
    /// The weights for one velocity component along one axis: `normal` when the axis is the
    /// component's own (x for u, y for v). The same kernel on every axis unless a kernel says
    /// otherwise ([`CompositeBspline`]).
    fn component_weights(&self, normal: bool, r0: f64, out: &mut [f64]) {
        let _ = normal;
        self.weights(r0, out);
    }
    /// Both velocity components' weights along one axis for the same point, whose stencils
    /// sit on nodes half a cell apart: `a` and `b` are `(normal, r0, out)` as for
    /// [`Self::component_weights`], with `b`'s `r0` = `a`'s ± ½ up to round-off (the sign
    /// tells which: `b`'s first node is then the same as `a`'s or one lower). By default two
    /// evaluations; [`Cosine4`] turns one angle's sine and cosine into both.
    fn staggered_weights(&self, a: (bool, f64, &mut [f64]), b: (bool, f64, &mut [f64])) {
        self.component_weights(a.0, a.1, a.2);
        self.component_weights(b.0, b.1, b.2);
    }
    /// `1/Σφ²` at its worst (largest Σφ²) over the position and over the components'
    /// weights: the width in cells of the fluid a wall point is coupled to, which the explicit
    /// time-step estimates take as the mass the wall's forces accelerate (`stability.rs`).
    fn coupled_width_cells(&self) -> f64 {
        effective_width_cells(self.support())
    }
}

/// `1/Σφ²` of the kernel with this support (cells): 8/3 for the 4-point kernels (Σφ² = 3/8),
/// 2 for the 3-point, 1/0.3257776 for the 6-point; the hat's Σφ² varies from ½ to 1, so its
/// worst case 1. Unknown supports get two thirds of the support (the 4-point ratio).
pub fn effective_width_cells(support: usize) -> f64 {
    match support {
        2 => 1.0,
        3 => 2.0,
        4 => 8.0 / 3.0,
        6 => 1.0 / 0.325_777_615_390_186,
        s => 2.0 * s as f64 / 3.0,
    }
}

/// First stencil node and `r0` for a point at `s` grid units from node 0 (module docs).
#[inline]
pub fn stencil_start(s: f64, support: usize) -> (isize, f64) {
    let i0 = floor_to_isize(s - 0.5 * support as f64) + 1;
    (i0, s - i0 as f64)
}

/// `x.floor() as isize`, exactly, without the libm call that `floor` becomes on the baseline
/// x86-64 target (no SSE4.1 `roundsd`): it was ≈ 1 % of the default scene's profile. The
/// truncation saturates as `as` does, and NaN gives 0 in both forms.
#[inline]
fn floor_to_isize(x: f64) -> isize {
    let t = x as isize;
    if (t as f64) > x {
        t.saturating_sub(1)
    } else {
        t
    }
}

/// The kernels available to a scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum KernelKind {
    /// Peskin's original 4-point cosine kernel.
    Cosine4,
    /// The standard 4-point kernel (Peskin 2002).
    #[default]
    Peskin4,
    /// The 3-point kernel of Roma, Peskin and Berger (1999).
    Roma3,
    /// The 6-point C³ kernel of Bao, Kaye and Peskin (2016).
    Bao6,
    /// The piecewise-linear hat (2-point).
    Linear,
    /// Composite B-splines (Gruninger and Griffith 2025): cubic along each velocity
    /// component's own axis, quadratic across it.
    CompositeBspline,
}

impl KernelKind {
    /// The kernels the studies and validation suites sweep (`composite_bspline` is not yet
    /// among them: its unit tests are its own).
    pub const ALL: [KernelKind; 5] = [
        KernelKind::Cosine4,
        KernelKind::Peskin4,
        KernelKind::Roma3,
        KernelKind::Bao6,
        KernelKind::Linear,
    ];
    /// Every kernel a scene may name.
    pub const SCENE: [KernelKind; 6] = [
        KernelKind::Cosine4,
        KernelKind::Peskin4,
        KernelKind::Roma3,
        KernelKind::Bao6,
        KernelKind::Linear,
        KernelKind::CompositeBspline,
    ];

    pub fn kernel(self) -> &'static dyn Kernel {
        match self {
            KernelKind::Cosine4 => &Cosine4,
            KernelKind::Peskin4 => &Peskin4,
            KernelKind::Roma3 => &Roma3,
            KernelKind::Bao6 => bao6(),
            KernelKind::Linear => &Linear,
            KernelKind::CompositeBspline => &CompositeBspline,
        }
    }
}

/// The cubic B-spline, `|r| < 2`.
fn bspline3(r: f64) -> f64 {
    let a = r.abs();
    if a < 1.0 {
        2.0 / 3.0 - a * a + 0.5 * a * a * a
    } else if a < 2.0 {
        (2.0 - a).powi(3) / 6.0
    } else {
        0.0
    }
}

/// The quadratic B-spline, `|r| < 3/2`.
fn bspline2(r: f64) -> f64 {
    let a = r.abs();
    if a < 0.5 {
        0.75 - a * a
    } else if a < 1.5 {
        0.5 * (1.5 - a) * (1.5 - a)
    } else {
        0.0
    }
}

/// Composite B-spline kernel (Gruninger and Griffith, J. Comput. Phys. 546:114472, 2025): each
/// velocity component is interpolated with the cubic B-spline B₃ along its own axis and the
/// quadratic B₂ across it (u: B₃(x) B₂(y); v: B₂(x) B₃(y)). As B₃′(t) = B₂(t + ½) − B₂(t − ½),
/// the interpolated field's continuous divergence is Σ B₂ B₂ (D·u) over the cells, zero for a
/// discretely divergence-free u, and spreading (the adjoint) turns the force of a uniform
/// pressure jump into a discrete gradient: a pressurised wall oblique to the grid does not leak
/// through the transfer. Support 4 (B₂ is zero on the stencil's far node); `phi` is B₃, used
/// where a scalar kernel is asked for.
pub struct CompositeBspline;

impl Kernel for CompositeBspline {
    fn name(&self) -> &'static str {
        "composite_bspline"
    }
    fn support(&self) -> usize {
        4
    }
    fn phi(&self, r: f64) -> f64 {
        bspline3(r)
    }
    fn moments(&self) -> KernelProperties {
        KernelProperties {
            partition_of_unity: true,
            even_odd: false,
            first_moment: true,
            second_moment: Some(1.0 / 3.0),
            third_moment: true,
            sum_of_squares: None,
        }
    }
    /// The quadratic B₂ across a component's axis has the larger Σφ², 3/4² + 2(1/8)² = 19/32
    /// at r = 0 (B₃: ½ at most), so its width 32/19 ≈ 1.68 cells, not the 8/3 of the 4-point
    /// kernels, sets the coupled mass: dt estimates √(1.68/2.67) ≈ 0.79 × theirs.
    fn coupled_width_cells(&self) -> f64 {
        32.0 / 19.0
    }
    fn component_weights(&self, normal: bool, r0: f64, out: &mut [f64]) {
        let b = if normal { bspline3 } else { bspline2 };
        for (m, w) in out.iter_mut().take(4).enumerate() {
            *w = b(r0 - m as f64);
        }
    }
}

/// Peskin's cosine kernel `φ(r) = (1 + cos(πr/2))/4`, `|r| < 2`.
pub struct Cosine4;

impl Kernel for Cosine4 {
    fn name(&self) -> &'static str {
        "cosine4"
    }
    fn support(&self) -> usize {
        4
    }
    fn phi(&self, r: f64) -> f64 {
        if r.abs() < 2.0 {
            0.25 * (1.0 + (0.5 * PI * r).cos())
        } else {
            0.0
        }
    }
    fn moments(&self) -> KernelProperties {
        // The cosine kernel has no first moment: Σ(r−j)φ = (2r−1 + cos(πr/2) − sin(πr/2))/2 on
        // r∈[0,1), zero only at r = 0, ½. Its cosines cancel in pairs in Σφ and Σφ², hence 3/8.
        KernelProperties {
            partition_of_unity: true,
            even_odd: true,
            first_moment: false,
            second_moment: None,
            third_moment: false,
            sum_of_squares: Some(3.0 / 8.0),
        }
    }
    fn weights(&self, r0: f64, out: &mut [f64]) {
        // One sin/cos pair serves the whole stencil (`cosine4_from`).
        let (s, c) = (0.5 * PI * r0).sin_cos();
        cosine4_from(s, c, out);
    }
    /// Half a cell turns the angle πr/2 by π/4, so `b`'s sine and cosine are sums of `a`'s
    /// over √2: one `sin_cos` for both components instead of two (within a few ulps of `b`'s
    /// own; the test `the_staggered_pair_matches_two_evaluations` bounds it). The stencils'
    /// `sin_cos` were ≈ 6 % of the paper-grid step (docs/benchmarks.md).
    fn staggered_weights(&self, a: (bool, f64, &mut [f64]), b: (bool, f64, &mut [f64])) {
        let (s, c) = (0.5 * PI * a.1).sin_cos();
        cosine4_from(s, c, a.2);
        let k = std::f64::consts::FRAC_1_SQRT_2;
        let (sb, cb) = if b.1 < a.1 {
            ((s - c) * k, (c + s) * k)
        } else {
            ((s + c) * k, (c - s) * k)
        };
        cosine4_from(sb, cb, b.2);
    }
}

/// The cosine kernel's four weights from the sine and cosine of `πr0/2`, `r0 ∈ [1, 2)`: the
/// arguments r0, r0−1, r0−2, r0−3 turn the angle by quarter turns, cos(π(r−1)/2) = sin(πr/2)
/// etc.
#[inline]
fn cosine4_from(s: f64, c: f64, out: &mut [f64]) {
    out[0] = 0.25 * (1.0 + c);
    out[1] = 0.25 * (1.0 + s);
    out[2] = 0.25 * (1.0 - c);
    out[3] = 0.25 * (1.0 - s);
}

/// Peskin's standard 4-point kernel (Acta Numerica 2002).
pub struct Peskin4;

impl Kernel for Peskin4 {
    fn name(&self) -> &'static str {
        "peskin4"
    }
    fn support(&self) -> usize {
        4
    }
    fn phi(&self, r: f64) -> f64 {
        let a = r.abs();
        if a < 1.0 {
            (3.0 - 2.0 * a + (1.0 + 4.0 * a - 4.0 * a * a).sqrt()) / 8.0
        } else if a < 2.0 {
            (5.0 - 2.0 * a - (-7.0 + 12.0 * a - 4.0 * a * a).max(0.0).sqrt()) / 8.0
        } else {
            0.0
        }
    }
    fn moments(&self) -> KernelProperties {
        KernelProperties {
            partition_of_unity: true,
            even_odd: true,
            first_moment: true,
            second_moment: None,
            third_moment: false,
            sum_of_squares: Some(3.0 / 8.0),
        }
    }
    fn weights(&self, r0: f64, out: &mut [f64]) {
        // With q = r0 − 1 ∈ [0, 1) all four pieces share the root √(1 + 4q − 4q²).
        let q = r0 - 1.0;
        let sq = (1.0 + 4.0 * q - 4.0 * q * q).max(0.0).sqrt();
        out[0] = (3.0 - 2.0 * q - sq) / 8.0; // φ(q + 1)
        out[1] = (3.0 - 2.0 * q + sq) / 8.0; // φ(q)
        out[2] = (1.0 + 2.0 * q + sq) / 8.0; // φ(q − 1)
        out[3] = (1.0 + 2.0 * q - sq) / 8.0; // φ(q − 2)
    }
}

/// The 3-point kernel of Roma, Peskin and Berger (J. Comput. Phys. 1999).
pub struct Roma3;

impl Kernel for Roma3 {
    fn name(&self) -> &'static str {
        "roma3"
    }
    fn support(&self) -> usize {
        3
    }
    fn phi(&self, r: f64) -> f64 {
        let a = r.abs();
        if a <= 0.5 {
            (1.0 + (1.0 - 3.0 * a * a).sqrt()) / 3.0
        } else if a < 1.5 {
            (5.0 - 3.0 * a - (-2.0 + 6.0 * a - 3.0 * a * a).max(0.0).sqrt()) / 6.0
        } else {
            0.0
        }
    }
    fn moments(&self) -> KernelProperties {
        // An odd support cannot satisfy the even/odd condition (one parity holds two nodes).
        KernelProperties {
            partition_of_unity: true,
            even_odd: false,
            first_moment: true,
            second_moment: None,
            third_moment: false,
            sum_of_squares: Some(0.5),
        }
    }
    fn weights(&self, r0: f64, out: &mut [f64]) {
        // q = r0 − 1 ∈ [−½, ½): the three pieces share √(1 − 3q²).
        let q = r0 - 1.0;
        let sq = (1.0 - 3.0 * q * q).max(0.0).sqrt();
        out[0] = (2.0 - 3.0 * q - sq) / 6.0; // φ(q + 1)
        out[1] = (1.0 + sq) / 3.0; // φ(q)
        out[2] = (2.0 + 3.0 * q - sq) / 6.0; // φ(q − 1)
    }
}

/// The piecewise-linear hat `φ(r) = 1 − |r|`, `|r| < 1`.
pub struct Linear;

impl Kernel for Linear {
    fn name(&self) -> &'static str {
        "linear"
    }
    fn support(&self) -> usize {
        2
    }
    fn phi(&self, r: f64) -> f64 {
        (1.0 - r.abs()).max(0.0)
    }
    fn moments(&self) -> KernelProperties {
        KernelProperties {
            partition_of_unity: true,
            even_odd: false,
            first_moment: true,
            second_moment: None,
            third_moment: false,
            sum_of_squares: None,
        }
    }
    fn weights(&self, r0: f64, out: &mut [f64]) {
        out[0] = 1.0 - r0;
        out[1] = r0;
    }
}

/// The 6-point kernel of Bao, Kaye and Peskin (J. Comput. Phys. 2016), derived here from its
/// defining conditions rather than transcribed.
///
/// For `r ∈ [0, 1)` the six values `p_k = φ(r − k)`, `k = −2..=3`, must satisfy five linear
/// conditions — even sum ½, total sum 1, and the moments `Σ k p_k = r`, `Σ k² p_k = K + r²`,
/// `Σ k³ p_k = r³ + 3rK` (these are the moments about `r` rewritten about 0: first 0, second
/// `K`, third 0) — and one quadratic one, `Σ p_k² = C`. The linear system has the one-dimensional
/// null space `n = (1, −3, 2, 2, −3, 1)` (the sum of two fourth differences, which kills cubics
/// and has zero even sum), so `p = p⁰(r) + t n` with `p⁰` the minimum-norm solution (orthogonal
/// to `n`), and the quadratic gives `t = +√((C − |p⁰|²)/|n|²)`.
///
/// `C` is fixed by continuity at the edge of the support: at `r = 0`, `φ(−3) = 0` and symmetry
/// leave `φ(±1) = ¼` (odd sum), `φ(±2) = (K − ½)/8` (second moment), `φ(0) = ½ − 2φ(2)` (even
/// sum), so `C = φ(0)² + 2φ(1)² + 2φ(2)²`. The positive root is the one that reproduces these
/// values at `r = 0`; the discriminant stays positive on `[0, 1]` (≈4.4e−4 … 1.04e−3), so the
/// sign never switches. `K = 59/60 − √29/20` is the value Bao et al. give for three continuous
/// derivatives; the tests check the C³ joins numerically.
pub struct Bao6 {
    k2: f64,
    c: f64,
    /// Minimum-norm solution operator `Aᵀ(AAᵀ)⁻¹` (6×5) of the linear conditions.
    pinv: [[f64; 5]; 6],
}

const BAO6_NULL: [f64; 6] = [1.0, -3.0, 2.0, 2.0, -3.0, 1.0];
const BAO6_NULL_NORM2: f64 = 28.0;

fn bao6() -> &'static Bao6 {
    static CELL: OnceLock<Bao6> = OnceLock::new();
    CELL.get_or_init(Bao6::derive)
}

impl Bao6 {
    fn derive() -> Bao6 {
        let k2 = 59.0 / 60.0 - 29f64.sqrt() / 20.0;
        let phi2 = (k2 - 0.5) / 8.0;
        let phi1 = 0.25;
        let phi0 = 0.5 - 2.0 * phi2;
        let c = phi0 * phi0 + 2.0 * phi1 * phi1 + 2.0 * phi2 * phi2;
        // Rows of A: even-node indicator, ones, k, k², k³ over k = −2..=3.
        let mut a = [[0.0; 6]; 5];
        #[allow(clippy::needless_range_loop)] // column-wise fill of five rows
        for col in 0..6 {
            let k = col as f64 - 2.0;
            a[0][col] = if col % 2 == 0 { 1.0 } else { 0.0 };
            a[1][col] = 1.0;
            a[2][col] = k;
            a[3][col] = k * k;
            a[4][col] = k * k * k;
        }
        let mut g = [[0.0; 5]; 5];
        for (i, gi) in g.iter_mut().enumerate() {
            for (j, gij) in gi.iter_mut().enumerate() {
                *gij = (0..6).map(|c| a[i][c] * a[j][c]).sum();
            }
        }
        let ginv = invert5(g);
        let mut pinv = [[0.0; 5]; 6];
        for (col, row) in pinv.iter_mut().enumerate() {
            for (j, pj) in row.iter_mut().enumerate() {
                *pj = (0..5).map(|i| a[i][col] * ginv[i][j]).sum();
            }
        }
        Bao6 { k2, c, pinv }
    }

    /// The second-moment constant `K` and the sum-of-squares constant `C`.
    pub fn constants(&self) -> (f64, f64) {
        (self.k2, self.c)
    }
}

/// Gauss–Jordan inverse with partial pivoting; only used once for a well-conditioned 5×5.
fn invert5(mut m: [[f64; 5]; 5]) -> [[f64; 5]; 5] {
    let mut inv = [[0.0; 5]; 5];
    for (i, row) in inv.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for c in 0..5 {
        let p = (c..5)
            .max_by(|&x, &y| m[x][c].abs().total_cmp(&m[y][c].abs()))
            .unwrap_or(c);
        m.swap(c, p);
        inv.swap(c, p);
        let d = m[c][c];
        for k in 0..5 {
            m[c][k] /= d;
            inv[c][k] /= d;
        }
        for r in 0..5 {
            if r != c {
                let f = m[r][c];
                for k in 0..5 {
                    m[r][k] -= f * m[c][k];
                    inv[r][k] -= f * inv[c][k];
                }
            }
        }
    }
    inv
}

impl Kernel for Bao6 {
    fn name(&self) -> &'static str {
        "bao6"
    }
    fn support(&self) -> usize {
        6
    }
    fn phi(&self, r: f64) -> f64 {
        if r.abs() >= 3.0 {
            return 0.0;
        }
        // φ(r) is node 0's weight for a point at s = r.
        let (i0, r0) = stencil_start(r, 6);
        let m = -i0;
        if (0..6).contains(&m) {
            let mut w = [0.0; 6];
            self.weights(r0, &mut w);
            w[m as usize]
        } else {
            0.0
        }
    }
    fn moments(&self) -> KernelProperties {
        KernelProperties {
            partition_of_unity: true,
            even_odd: true,
            first_moment: true,
            second_moment: Some(self.k2),
            third_moment: true,
            sum_of_squares: Some(self.c),
        }
    }
    fn weights(&self, r0: f64, out: &mut [f64]) {
        // r0 ∈ [2, 3): out[m] = φ(r0 − m) = p_{m−2}(r) with r = r0 − 2 (see the type docs).
        let r = r0 - 2.0;
        let b = [0.5, 1.0, r, self.k2 + r * r, r * (r * r + 3.0 * self.k2)];
        let mut norm2 = 0.0;
        for (o, row) in out.iter_mut().zip(self.pinv.iter()) {
            let v = row[0] * b[0] + row[1] * b[1] + row[2] * b[2] + row[3] * b[3] + row[4] * b[4];
            norm2 += v * v;
            *o = v;
        }
        let t = ((self.c - norm2) / BAO6_NULL_NORM2).max(0.0).sqrt();
        for (o, n) in out.iter_mut().zip(BAO6_NULL.iter()) {
            *o += t * n;
        }
    }
}

#[cfg(test)]
mod tests;
