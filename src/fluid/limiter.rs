//! The upwind convection's hot loop: van Leer–limited fluxes through interfaces whose far
//! values all exist, for a run of consecutive interfaces.
//!
//! Written once portably (selects instead of branches, so it vectorises at SSE2's two lanes)
//! and once with AVX intrinsics (four lanes), chosen at run time. The two give the same values
//! bit for bit: the same IEEE operations in the same order on every lane (a vector division is
//! exact, Rust never fuses a multiply and an add, and the comparisons treat NaN as Rust's `>=`
//! and `<=` do). LLVM compiled the portable loop, even with AVX enabled, into per-lane loads
//! of selected addresses with a branch per lane; the intrinsics select values instead, which
//! took ≈ 30 % off the predictor (docs/benchmarks.md, fifteenth session).

/// `out[i] = vel·limited(qm, q0, q1, q2, vel)` with `vel = ½(t_lo + t_hi)` (`q = [qm, q0,
/// q1, q2]`, `t = [t_lo, t_hi]`, slices at least as long as `out`): the convection's
/// `limited` for interfaces whose far values all exist, the same values bit for bit, NaN
/// included.
#[inline(always)]
pub fn interior_fluxes(t: [&[f64]; 2], q: [&[f64]; 4], out: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU has the feature the function is compiled for.
        return unsafe { avx::interior_fluxes(t, q, out) };
    }
    interior_fluxes_portable(t, q, out)
}

#[inline(always)]
fn interior_fluxes_portable(t: [&[f64]; 2], q: [&[f64]; 4], out: &mut [f64]) {
    let n = out.len();
    let (t_lo, t_hi) = (&t[0][..n], &t[1][..n]);
    let (qm, q0, q1, q2) = (&q[0][..n], &q[1][..n], &q[2][..n], &q[3][..n]);
    for i in 0..n {
        out[i] = flux(t_lo[i], t_hi[i], qm[i], q0[i], q1[i], q2[i]);
    }
}

/// One interface: the upwind value plus van Leer's half slope in its harmonic form,
/// `product / (back + jump)`, zero unless the two differences share a sign.
#[inline(always)]
fn flux(t_lo: f64, t_hi: f64, qm: f64, q0: f64, q1: f64, q2: f64) -> f64 {
    let vel = 0.5 * (t_lo + t_hi);
    let forward = vel >= 0.0;
    let up = if forward { q0 } else { q1 };
    let down = if forward { q1 } else { q0 };
    let far = if forward { qm } else { q2 };
    let (back, jump) = (up - far, down - up);
    let product = back * jump;
    let sloped = up + product / (back + jump);
    vel * if product <= 0.0 { up } else { sloped }
}

#[cfg(target_arch = "x86_64")]
mod avx {
    use std::arch::x86_64::*;

    /// [`super::interior_fluxes_portable`] four interfaces at a time; the tail of fewer than
    /// four by the portable loop.
    #[target_feature(enable = "avx")]
    pub fn interior_fluxes(t: [&[f64]; 2], q: [&[f64]; 4], out: &mut [f64]) {
        let n = out.len();
        let (t_lo, t_hi) = (&t[0][..n], &t[1][..n]);
        let (qm, q0, q1, q2) = (&q[0][..n], &q[1][..n], &q[2][..n], &q[3][..n]);
        let (half, zero) = (_mm256_set1_pd(0.5), _mm256_setzero_pd());
        let whole = n - n % 4;
        for i in (0..whole).step_by(4) {
            // SAFETY: i + 4 ≤ n, and every slice has n values.
            let load = |s: &[f64]| unsafe { _mm256_loadu_pd(s.as_ptr().add(i)) };
            let vel = _mm256_mul_pd(half, _mm256_add_pd(load(t_lo), load(t_hi)));
            // `vel >= 0.0`, false for NaN (ordered, quiet).
            let forward = _mm256_cmp_pd::<_CMP_GE_OQ>(vel, zero);
            let (a0, a1) = (load(q0), load(q1));
            // blendv(x, y, m) takes y where m is set.
            let up = _mm256_blendv_pd(a1, a0, forward);
            let down = _mm256_blendv_pd(a0, a1, forward);
            let far = _mm256_blendv_pd(load(q2), load(qm), forward);
            let (back, jump) = (_mm256_sub_pd(up, far), _mm256_sub_pd(down, up));
            let product = _mm256_mul_pd(back, jump);
            let sloped = _mm256_add_pd(up, _mm256_div_pd(product, _mm256_add_pd(back, jump)));
            // `product <= 0.0`, false for NaN: NaN takes the sloped value, as in `flux`.
            let flat = _mm256_cmp_pd::<_CMP_LE_OQ>(product, zero);
            let value = _mm256_blendv_pd(sloped, up, flat);
            // SAFETY: as for the loads.
            unsafe { _mm256_storeu_pd(out.as_mut_ptr().add(i), _mm256_mul_pd(vel, value)) };
        }
        let (t, q) = ([t_lo, t_hi], [qm, q0, q1, q2]);
        super::interior_fluxes_portable(
            t.map(|s| &s[whole..]),
            q.map(|s| &s[whole..]),
            &mut out[whole..],
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values that exercise every branch of the limiter: both flow directions, ±0, equal
    /// neighbours (a zero jump), extrema, a zero denominator with a non-zero product cannot
    /// happen, but NaN and ±∞ can reach it from a blown-up step.
    fn awkward(i: usize) -> f64 {
        const SPECIAL: [f64; 10] = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            1e-300,
            -3.5,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            2.0,
        ];
        let hash = (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 40;
        if hash.is_multiple_of(7) {
            SPECIAL[(hash / 7) as usize % SPECIAL.len()]
        } else {
            (hash as f64 / (1u64 << 24) as f64) * 2.0 - 1.0
        }
    }

    #[test]
    fn every_path_gives_the_scalar_limiter_bit_for_bit() {
        let n = 1003; // not a multiple of any vector width: the tails run too
        let field = |seed: usize| -> Vec<f64> { (0..n).map(|i| awkward(i * 6 + seed)).collect() };
        let (t_lo, t_hi) = (field(0), field(1));
        let (qm, q0, q1, q2) = (field(2), field(3), field(4), field(5));
        let expected: Vec<u64> = (0..n)
            .map(|i| flux(t_lo[i], t_hi[i], qm[i], q0[i], q1[i], q2[i]).to_bits())
            .collect();
        for offset in 0..4 {
            let t = [&t_lo[offset..], &t_hi[offset..]];
            let q = [&qm[offset..], &q0[offset..], &q1[offset..], &q2[offset..]];
            let (mut fast, mut portable) = (vec![0.0; n - offset], vec![0.0; n - offset]);
            interior_fluxes(t, q, &mut fast);
            interior_fluxes_portable(t, q, &mut portable);
            for (path, out) in [("dispatched", fast), ("portable", portable)] {
                let got: Vec<u64> = out.iter().map(|x| x.to_bits()).collect();
                assert_eq!(got, expected[offset..], "{path}, offset {offset}");
            }
        }
    }

    #[test]
    fn the_flux_is_upwind_plus_the_van_leer_half_slope() {
        // Forward flow: up = q0 = 1, far = qm = 0, down = q1 = 3: back 1, jump 2,
        // ψ(r = ½) = 2/3 and the half slope ½ψ·jump = 2/3.
        let f = flux(1.0, 1.0, 0.0, 1.0, 3.0, 9.0);
        assert!((f - (1.0 + 2.0 / 3.0)).abs() < 1e-15, "{f}");
        // Backward flow mirrors it: up = q1, far = q2.
        let b = flux(-1.0, -1.0, 9.0, 3.0, 1.0, 0.0);
        assert!((b + (1.0 + 2.0 / 3.0)).abs() < 1e-15, "{b}");
        // An extremum (differences of opposite sign) transports the upwind value.
        assert_eq!(flux(2.0, 2.0, 2.0, 1.0, 3.0, 0.0), 2.0 * 1.0);
    }
}
