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
/// side `reach` (`keys`, reused between calls), so only neighbouring cells are compared, and
/// a cell's points only with the points of later curves in them: the points of one wall fill
/// their cells, and visiting them to skip them cost more than the few pairs across a lumen.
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
    // By cell, then by curve within a cell: a neighbour cell's later curves are a suffix.
    keys.sort_unstable_by(|a, b| (a.0, a.1).cmp(&(b.0, b.1)));
    let cell_of = |from: usize| {
        let cell = keys[from].0;
        from + keys[from..].partition_point(|e| e.0 == cell)
    };
    // The smallest squared distance: one square root for the answer, not one per pair.
    let mut best: Option<(f64, (PointRef, [f64; 2]), (PointRef, [f64; 2]))> = None;
    let mut start = 0;
    while start < keys.len() {
        let end = cell_of(start);
        let (cell, lowest_curve) = (keys[start].0, keys[start].1 .0);
        for near in neighbour_cells(cell) {
            let from = keys.partition_point(|e| e.0 < near);
            let to = if from < keys.len() && keys[from].0 == near {
                cell_of(from)
            } else {
                from
            };
            let others = &keys[from..to];
            if others.last().is_none_or(|e| e.1 .0 <= lowest_curve) {
                continue;
            }
            for &(_, a, p) in &keys[start..end] {
                let later = others.partition_point(|e| e.1 .0 <= a.0);
                for &(_, b, q) in &others[later..] {
                    let d2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
                    if d2 < reach * reach && best.is_none_or(|(m, _, _)| d2 < m) {
                        best = Some((d2, (a, p), (b, q)));
                    }
                }
            }
        }
        start = end;
    }
    best.map(|(_, (a, p), (b, q))| ((p[0] - q[0]).hypot(p[1] - q[1]), a, b))
}

/// The smallest distance between points of different curves anywhere, as
/// [`closest_between`]: its reach doubled from `first_reach` (up to `largest_reach`) until a
/// pair is within it (the first pair found is the closest: every pair within the reach is
/// compared), instead of
/// one cell for the whole domain, where every pair is compared (O(N²): 8 million distances
/// for the paper grid's 4 096 wall points, ≈ 50 ms of its set-up).
pub fn smallest_distance_between(
    curves: &[&[[f64; 2]]],
    first_reach: f64,
    largest_reach: f64,
    keys: &mut Vec<Key>,
) -> Option<(f64, PointRef, PointRef)> {
    let mut reach = first_reach;
    loop {
        let r = reach.min(largest_reach);
        if let Some(found) = closest_between(curves.iter().copied(), r, keys) {
            return Some(found);
        }
        if !(r < largest_reach) {
            return None;
        }
        reach *= 2.0;
    }
}

/// A cell and its eight neighbours.
fn neighbour_cells(cell: [i64; 2]) -> impl Iterator<Item = [i64; 2]> {
    (-1..=1).flat_map(move |dx| (-1..=1).map(move |dy| [cell[0] + dx, cell[1] + dy]))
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

    /// Brute force over every pair of different curves.
    fn brute(curves: &[Vec<[f64; 2]>]) -> f64 {
        let mut best = f64::INFINITY;
        for (i, a) in curves.iter().enumerate() {
            for b in &curves[i + 1..] {
                for p in a {
                    for q in b {
                        best = best.min((p[0] - q[0]).hypot(p[1] - q[1]));
                    }
                }
            }
        }
        best
    }

    #[test]
    fn the_doubled_reach_finds_the_smallest_distance_a_quadratic_search_finds() {
        let mut seed = 12345u64;
        let mut next = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for trial in 0..40 {
            // Three curves of random points, some spread, some clustered, at random offsets;
            // negative coordinates included (cells on both sides of zero).
            let curves: Vec<Vec<[f64; 2]>> = (0..3)
                .map(|c| {
                    let spread = if (trial + c) % 3 == 0 { 0.05 } else { 3.0 };
                    let (ox, oy) = (4.0 * next() - 2.0, 4.0 * next() - 2.0);
                    (0..30 + trial)
                        .map(|_| [ox + spread * (next() - 0.5), oy + spread * (next() - 0.5)])
                        .collect()
                })
                .collect();
            let refs: Vec<&[[f64; 2]]> = curves.iter().map(|c| &c[..]).collect();
            let mut keys = Vec::new();
            let (d, a, b) = smallest_distance_between(&refs, 1e-3, 20.0, &mut keys).unwrap();
            assert_eq!(d, brute(&curves), "trial {trial}");
            let (p, q) = (curves[a.0][a.1], curves[b.0][b.1]);
            assert!(a.0 < b.0 && (p[0] - q[0]).hypot(p[1] - q[1]) == d);
            // Within a reach below the answer there is no pair; within one above, the answer.
            assert!(closest_between(refs.iter().copied(), 0.99 * d, &mut keys).is_none());
            let (within, _, _) =
                closest_between(refs.iter().copied(), 1.01 * d, &mut keys).unwrap();
            assert_eq!(within, d);
        }
        // One curve: no pair at any reach.
        let one = [vec![[0.0, 0.0], [1.0, 0.0]]];
        let refs: Vec<&[[f64; 2]]> = one.iter().map(|c| &c[..]).collect();
        assert!(smallest_distance_between(&refs, 1e-3, 20.0, &mut Vec::new()).is_none());
    }
}
