//! Where curves come near each other: the closest pair of points on different curves
//! (the lumen guard, the vessel builder's wall gap) and the first pair of segments that meet
//! (the builder's crossing check), by sorting into square cells so that only neighbouring
//! cells are compared, or an R*-tree queried — a quadratic search over 10⁵ wall points
//! took minutes.

use rstar::primitives::GeomWithData;
use rstar::RTree;

/// A point `k` of curve `curve`.
pub type PointRef = (usize, usize);

/// A point and where it is.
type Located = (PointRef, [f64; 2]);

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
    keys.sort_unstable_by_key(|e| (e.0, e.1));
    let cell_of = |from: usize| {
        let cell = keys[from].0;
        from + keys[from..].partition_point(|e| e.0 == cell)
    };
    // The smallest squared distance: one square root for the answer, not one per pair.
    let mut best: Option<(f64, Located, Located)> = None;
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
/// [`closest_between`] returns a pair: each curve's points in an R*-tree, queried for the
/// nearest point of every later curve's tree (O(N log N)). Cells of one size for an unknown
/// distance compare every pair within it: 8 million distances for the paper grid's 4 096
/// wall points, minutes for walls of 10⁵ points. Non-finite points are skipped.
pub fn smallest_distance_between(curves: &[&[[f64; 2]]]) -> Option<(f64, PointRef, PointRef)> {
    let finite = |p: &&[f64; 2]| p[0].is_finite() && p[1].is_finite();
    let trees: Vec<RTree<GeomWithData<[f64; 2], usize>>> = curves
        .iter()
        .map(|pts| {
            let indexed = pts.iter().enumerate().filter(|(_, p)| finite(p));
            RTree::bulk_load(indexed.map(|(k, p)| GeomWithData::new(*p, k)).collect())
        })
        .collect();
    let mut best: Option<(f64, Located, Located)> = None;
    for (a, pts) in curves.iter().enumerate() {
        for (b, tree) in trees.iter().enumerate().skip(a + 1) {
            for (k, p) in pts.iter().enumerate().filter(|(_, p)| finite(p)) {
                let Some(near) = tree.nearest_neighbor(p) else {
                    continue;
                };
                let q = *near.geom();
                let d2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
                if best.is_none_or(|(m, _, _)| d2 < m) {
                    best = Some((d2, ((a, k), *p), ((b, near.data), q)));
                }
            }
        }
    }
    best.map(|(_, (a, p), (b, q))| ((p[0] - q[0]).hypot(p[1] - q[1]), a, b))
}

/// A cell and its eight neighbours.
fn neighbour_cells(cell: [i64; 2]) -> impl Iterator<Item = [i64; 2]> {
    (-1..=1).flat_map(move |dx| (-1..=1).map(move |dy| [cell[0] + dx, cell[1] + dy]))
}

/// The first pair of segments of `curves` that meet (closed segments sharing a point),
/// adjacent segments of one curve excepted, as `((a, i), (b, j))`: segment `i` (points i and
/// i + 1) of curve `a` and segment `j` of curve `b`, the smallest `(a, b, i, j)` — the pair
/// a search over every pair in that order finds first. Segments are listed in the cells of
/// side the longest segment that their bounding boxes cover, so segments that meet share a
/// cell; segments with a non-finite point are skipped.
pub fn first_meeting_segments(curves: &[&[[f64; 2]]]) -> Option<(PointRef, PointRef)> {
    let finite = |p: &[f64; 2]| p[0].is_finite() && p[1].is_finite();
    let segments = || {
        curves.iter().enumerate().flat_map(move |(c, pts)| {
            pts.windows(2)
                .enumerate()
                .filter(move |(_, w)| finite(&w[0]) && finite(&w[1]))
                .map(move |(k, w)| ((c, k), [w[0], w[1]]))
        })
    };
    let longest = segments()
        .map(|(_, [p, q])| (p[0] - q[0]).abs().max((p[1] - q[1]).abs()))
        .fold(0.0, f64::max);
    // Every segment of zero length: any positive cell will do.
    let cell = if longest > 0.0 { longest } else { 1.0 };
    let at = |x: f64| (x / cell).floor() as i64;
    let mut listed: Vec<([i64; 2], PointRef)> = Vec::new();
    for (r, [p, q]) in segments() {
        for cx in at(p[0].min(q[0]))..=at(p[0].max(q[0])) {
            for cy in at(p[1].min(q[1]))..=at(p[1].max(q[1])) {
                listed.push(([cx, cy], r));
            }
        }
    }
    listed.sort_unstable();
    let point = |(c, k): PointRef| curves[c][k];
    let mut first: Option<(usize, usize, usize, usize)> = None;
    for group in listed.chunk_by(|x, y| x.0 == y.0) {
        for (n, &(_, (a, i))) in group.iter().enumerate() {
            // Sorted by (curve, segment): every later entry has (b, j) > (a, i).
            for &(_, (b, j)) in &group[n + 1..] {
                if a == b && j < i + 2 {
                    continue;
                }
                let key = (a, b, i, j);
                if first.is_some_and(|f| f <= key) {
                    continue;
                }
                if segments_meet(
                    point((a, i)),
                    point((a, i + 1)),
                    point((b, j)),
                    point((b, j + 1)),
                ) {
                    first = Some(key);
                }
            }
        }
    }
    first.map(|(a, b, i, j)| ((a, i), (b, j)))
}

fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Whether the closed segments pq and rs share a point.
pub fn segments_meet(p: [f64; 2], q: [f64; 2], r: [f64; 2], s: [f64; 2]) -> bool {
    let boxes = p[0].min(q[0]) <= r[0].max(s[0])
        && r[0].min(s[0]) <= p[0].max(q[0])
        && p[1].min(q[1]) <= r[1].max(s[1])
        && r[1].min(s[1]) <= p[1].max(q[1]);
    if !boxes {
        return false;
    }
    let (d1, d2) = (orient(p, q, r), orient(p, q, s));
    let (d3, d4) = (orient(r, s, p), orient(r, s, q));
    d1 * d2 <= 0.0 && d3 * d4 <= 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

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

    /// Reproducible uniform numbers in [0, 1) (a linear congruential generator).
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        }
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
    fn the_tree_finds_the_smallest_distance_a_quadratic_search_finds() {
        let mut next = uniform(12345);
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
            let (d, a, b) = smallest_distance_between(&refs).unwrap();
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
        assert!(smallest_distance_between(&refs).is_none());
    }

    /// The search over every pair in the order (a, b ≥ a, i, j) that the cells replace.
    fn first_by_every_pair(curves: &[&[[f64; 2]]]) -> Option<(PointRef, PointRef)> {
        for (a, pa) in curves.iter().enumerate() {
            for (b, pb) in curves.iter().enumerate().skip(a) {
                for i in 0..pa.len().saturating_sub(1) {
                    let start = if a == b { i + 2 } else { 0 };
                    for j in start..pb.len().saturating_sub(1) {
                        if segments_meet(pa[i], pa[i + 1], pb[j], pb[j + 1]) {
                            return Some(((a, i), (b, j)));
                        }
                    }
                }
            }
        }
        None
    }

    #[test]
    fn the_cells_find_the_first_meeting_pair_every_pair_finds() {
        let mut next = uniform(99);
        let mut met = 0;
        for trial in 0..200 {
            // Two random walks with steps of random length (some zero), negative coordinates
            // included: some cross themselves or each other, some do not.
            let walk = |next: &mut dyn FnMut() -> f64, x0: f64| {
                let mut p = [x0, 0.0];
                let step = 0.05 + 0.5 * next();
                (0..8 + trial % 13)
                    .map(|k| {
                        if k > 0 && (trial % 10 != 0 || k % 5 != 3) {
                            p = [p[0] + step * (next() - 0.5), p[1] + step * next()];
                        }
                        p
                    })
                    .collect::<Vec<_>>()
            };
            let (l, r) = (walk(&mut next, -0.3), walk(&mut next, 0.3));
            let curves: [&[[f64; 2]]; 2] = [&l, &r];
            let want = first_by_every_pair(&curves);
            met += usize::from(want.is_some());
            assert_eq!(first_meeting_segments(&curves), want, "trial {trial}");
        }
        assert!(
            met > 20 && met < 180,
            "both outcomes are exercised: {met} of 200 met"
        );
        // Two parallel lines never meet; a shared end point does.
        let (a, b) = ([[0.0, 0.0], [0.0, 1.0]], [[1.0, 0.0], [1.0, 1.0]]);
        assert_eq!(first_meeting_segments(&[&a, &b]), None);
        let c = [[0.0, 1.0], [1.0, 2.0]];
        assert_eq!(first_meeting_segments(&[&a, &c]), Some(((0, 0), (1, 0))));
    }
}
