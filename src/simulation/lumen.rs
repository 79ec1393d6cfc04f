//! The `lumen closed` guard: two different walls come closer than a third of their smallest
//! distance in their reference shapes (and at least the kernels' reach 2h). A pump too strong for its
//! loop sucked soft reservoir walls from 1.85 cm apart to 0.32 cm (|x| = 0.07 for one of
//! them) while the run reported "ok" (docs/validation.md, "The five shapes"); every shipped
//! scene that runs sensibly keeps its walls at ≥ 0.49 of that distance.

/// Steps between two checks: a lumen closes over hundreds of steps (≈ 0.1 s), and the check
/// sorts every wall point (≈ 0.4 % of the default scene's step at this cadence).
pub const CHECK_EVERY: usize = 50;

/// The distance under which two walls that start `initial` apart count as closed: a third
/// of it, but never below 2h (their kernels overlap there) unless they start closer than 4h,
/// then half of it.
pub fn closing_bound(initial: f64, h: f64) -> f64 {
    (initial / 3.0).max((2.0 * h).min(0.5 * initial))
}

/// A point `k` of curve `curve`.
pub type PointRef = (usize, usize);

/// One sorted entry: the point's cell, which point, and where it is.
pub type Key = ([i64; 2], PointRef, [f64; 2]);

/// The closest pair of points on different curves that are less than `reach` apart, as
/// `(distance, a, b)`; `None` when no such pair exists. Points are sorted into square cells of
/// side `reach` (`keys`, reused between calls), so only neighbouring cells are compared.
pub fn closest_between<'a>(
    curves: impl IntoIterator<Item = &'a [[f64; 2]]>,
    reach: f64,
    keys: &mut Vec<Key>,
) -> Option<(f64, PointRef, PointRef)> {
    keys.clear();
    for (c, pts) in curves.into_iter().enumerate() {
        for (k, p) in pts.iter().enumerate() {
            if p[0].is_finite() && p[1].is_finite() {
                let cell = [(p[0] / reach).floor() as i64, (p[1] / reach).floor() as i64];
                keys.push((cell, (c, k), *p));
            }
        }
    }
    keys.sort_unstable_by_key(|e| e.0);
    let mut best: Option<(f64, PointRef, PointRef)> = None;
    for &(cell, a, p) in keys.iter() {
        for dx in -1..=1 {
            for dy in -1..=1 {
                let near = [cell[0] + dx, cell[1] + dy];
                let from = keys.partition_point(|e| e.0 < near);
                for &(_, b, q) in keys[from..].iter().take_while(|e| e.0 == near) {
                    if b.0 <= a.0 {
                        continue;
                    }
                    let d = (p[0] - q[0]).hypot(p[1] - q[1]);
                    if d < reach && best.is_none_or(|(m, _, _)| d < m) {
                        best = Some((d, a, b));
                    }
                }
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bound_is_a_third_of_the_initial_distance_and_at_least_the_kernel_reach() {
        let h = 0.125;
        assert_eq!(closing_bound(1.85, h), 1.85 / 3.0);
        assert_eq!(closing_bound(0.6, h), 0.25);
        assert_eq!(closing_bound(0.3, h), 0.15);
    }

    #[test]
    fn finds_the_closest_pair_of_different_curves_only() {
        let left: Vec<[f64; 2]> = (0..50).map(|k| [-0.5, 0.02 * k as f64]).collect();
        let mut right: Vec<[f64; 2]> = (0..50).map(|k| [0.5, 0.02 * k as f64]).collect();
        let mut keys = Vec::new();
        // Points of one curve are 0.02 apart: never a pair.
        let both = |l: &[[f64; 2]], r: &[[f64; 2]], keys: &mut Vec<Key>| {
            closest_between([l, r], 0.25, keys)
        };
        assert!(both(&left, &right, &mut keys).is_none());
        right[17] = [-0.4, 0.33];
        let (d, a, b) = both(&left, &right, &mut keys).unwrap();
        assert_eq!((a.0, b), (0, (1, 17)));
        assert!((d - 0.1f64.hypot(0.01)).abs() < 1e-12, "{d}");
        // Against a quadratic search.
        let brute = left
            .iter()
            .flat_map(|p| right.iter().map(move |q| (p[0] - q[0]).hypot(p[1] - q[1])))
            .fold(f64::INFINITY, f64::min);
        assert_eq!(d, brute);
    }
}
