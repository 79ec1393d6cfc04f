//! The two wall curves of the paper's Fig. 2 (layout of docs/model.md A3).
//!
//! Each curve (left, x < 0, and right, x > 0) runs from the top of the domain to the bottom in
//! five segments; defaults in cm:
//!
//! ```text
//!  y = 16 ≡ 0 ─ ─ ─ ─ ─ ─ ─ ─ ─ ─ ─ ─ ─ ─ ─   periodic wrap
//!        :  )                    (  :        reservoir wall (top piece), y ∈ [14, 16):
//!        :  )                    (  :        radius blends r_dw → r_up (C²) down the wrap
//!  y = 14 ┃ ┃   Ω_up (drive)       ┃ ┃        rigid bridge, y ∈ [13, 14), radius r_up = 0.925
//!  y = 13 ╲ │                      │ ╱
//!           │                      │          arterial wall, y ∈ [3, 13), tapered
//!           │   ▭ Ω_in (y 7.5–8.5) │  ▭ Ω_ex  0.925 → 0.78 (+ bump for the other shapes)
//!           │        y = 8: mid     │         
//!           │                      │
//!  y = 3  ┃ ┃   Ω_dw (feedback)    ┃ ┃        rigid bridge, y ∈ [2, 3), radius r_dw = 0.78
//!  y = 2  :  )                    (  :        reservoir wall (bottom piece), y ∈ [0, 2)
//!  y = 0 ≡ 16 ─ ─ ─ ─ ─ ─ ─ ─ ─ ─ ─ ─ ─ ─ ─
//!        x = −2                      x = 2  (periodic in x as well)
//! ```
//!
//! Why this layout: the bridges continue the artery's end radii, so the driving regions
//! between them are straight rigid channels with a known half-width (the parabolic profile of
//! Eq. 16 fits them exactly), and the soft reservoir walls (the 4 cm through the wrap) give up
//! the area the artery gains (A3). `reservoir_radius` optionally widens the reservoir half-way
//! round the wrap (C² bulge) if a run needs a larger reservoir cross-section.
//!
//! **Closure through the wrap.** Points are ordered from the top (largest y) to the bottom, all
//! with y ∈ [0, L) (L = 16). The curve is closed: the neighbour after the last point (just above
//! y = 0) is the first point shifted by −L in y (the first point lies just below y = L). The
//! reservoir is sampled as *one* curve from the lower bridge's end down through y = 0 to the
//! upper bridge's start, so the spacing across the wrap is as uniform as anywhere else.
//!
//! **Spacing.** Each segment is resampled by arclength with N = round(ℓ/ds) equal intervals, so
//! every spacing is within ½/N of ds (0.4% for a 1 cm bridge at ds = h/2 on the paper's grid)
//! and segment ends fall on points: each segment owns its first point, not its last.

use super::shape::{Side, VesselLayout, VesselSpec};
use super::VesselError;
use std::ops::Range;

/// What a wall point belongs to (each kind has its own coefficients in the solver).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SegmentKind {
    /// Soft artificial wall of the reservoir (through the periodic wrap).
    Reservoir,
    /// Stiff target bridge between the artery and the reservoir.
    Bridge,
    /// The compliant arterial wall.
    Artery,
    /// Stiff end piece of an open vessel, from the artery's end to the domain's side: it holds
    /// the wall end in place (target springs of the bridges' stiffness, no mass).
    Anchor,
}

/// One wall as plain data: Lagrangian points with their segment labels.
#[derive(Clone, Debug, PartialEq)]
pub struct WallCurve {
    /// `left` or `right` (or the centerline file's walls).
    pub name: String,
    /// Reference positions Z_k = [x, y] in cm.
    pub points: Vec<[f64; 2]>,
    /// Segment of each point.
    pub segment_of_point: Vec<SegmentKind>,
    /// Consecutive segments, top to bottom, with their point index ranges.
    pub segments: Vec<(SegmentKind, Range<usize>)>,
    /// `Some(L)`: the curve is closed through the periodic boundary in y with period L; the
    /// point after the last is `points[0]` shifted by −L in y. `None`: an open curve.
    pub closed_periodic_y: Option<f64>,
}

impl WallCurve {
    pub fn len(&self) -> usize {
        self.points.len()
    }
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Distances between consecutive points, including the wrap from last to first if closed.
    pub fn spacings(&self) -> Vec<f64> {
        let mut out: Vec<f64> = self.points.windows(2).map(|w| dist(w[0], w[1])).collect();
        if let (Some(period), Some(first), Some(last)) = (
            self.closed_periodic_y,
            self.points.first(),
            self.points.last(),
        ) {
            out.push(dist(*last, [first[0], first[1] - period]));
        }
        out
    }

    /// Point index ranges of every segment of one kind.
    pub fn ranges_of(&self, kind: SegmentKind) -> impl Iterator<Item = Range<usize>> + '_ {
        self.segments
            .iter()
            .filter(move |(k, _)| *k == kind)
            .map(|(_, r)| r.clone())
    }

    fn push_segment(&mut self, kind: SegmentKind, pts: Vec<[f64; 2]>) {
        if pts.is_empty() {
            return;
        }
        let start = self.points.len();
        self.segment_of_point
            .extend(std::iter::repeat_n(kind, pts.len()));
        self.points.extend(pts);
        self.segments.push((kind, start..self.points.len()));
    }
}

pub(crate) fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The first place two polylines cross each other or themselves (non-adjacent segments that
/// meet, [`crate::proximity::first_meeting_segments`]): `(a, b, point)` with a, b the indices
/// of the polylines (equal for one crossing itself) and the start of the first polyline's
/// segment there.
pub(crate) fn first_crossing(walls: [&[[f64; 2]]; 2]) -> Option<(usize, usize, [f64; 2])> {
    let ((a, i), (b, _)) = crate::proximity::first_meeting_segments(&walls)?;
    Some((a, b, walls[a][i]))
}

/// Both reference walls of the vessel.
#[derive(Clone, Debug, PartialEq)]
pub struct VesselWalls {
    pub left: WallCurve,
    pub right: WallCurve,
    /// The Lagrangian spacing used.
    pub ds: f64,
}

/// Dense samples per resampled interval: the arclength table is piecewise linear, so its error
/// is O((ds/oversampling)² κ), negligible at 32.
const OVERSAMPLING: usize = 32;

/// Resamples the curve `c(σ)`, σ ∈ [0, 1], at N = round(ℓ/ds) ≥ 1 equal arclength intervals;
/// returns the N points σ_0 = 0 … σ_{N−1} (the end point belongs to the next segment).
pub(crate) fn resample(c: impl Fn(f64) -> [f64; 2], ds: f64) -> Vec<[f64; 2]> {
    resample_parameters(&c, ds).into_iter().map(c).collect()
}

/// The parameters σ_0 = 0 … σ_{N−1} of [`resample`]'s points.
pub(crate) fn resample_parameters(c: &impl Fn(f64) -> [f64; 2], ds: f64) -> Vec<f64> {
    // First a coarse length estimate to size the table.
    let coarse = 256;
    let mut approx = 0.0;
    for i in 0..coarse {
        approx += dist(
            c(i as f64 / coarse as f64),
            c((i + 1) as f64 / coarse as f64),
        );
    }
    let m = ((approx / ds).ceil() as usize * OVERSAMPLING).clamp(coarse, 50_000_000);
    let mut arclength = Vec::with_capacity(m + 1);
    arclength.push(0.0);
    let mut prev = c(0.0);
    for i in 1..=m {
        let p = c(i as f64 / m as f64);
        arclength.push(arclength[i - 1] + dist(prev, p));
        prev = p;
    }
    let total = arclength[m];
    let n = ((total / ds).round() as usize).max(1);
    let mut out = Vec::with_capacity(n);
    let mut j = 0;
    for k in 0..n {
        let target = total * k as f64 / n as f64;
        while j + 1 < m && arclength[j + 1] < target {
            j += 1;
        }
        let seg = arclength[j + 1] - arclength[j];
        let f = if seg > 0.0 {
            (target - arclength[j]) / seg
        } else {
            0.0
        };
        out.push((j as f64 + f) / m as f64);
    }
    out
}

/// Builds both reference walls of `spec` with Lagrangian spacing `ds` (use
/// [`VesselSpec::spacing`] for the h/2 default).
pub fn build_walls(spec: &VesselSpec, ds: f64) -> Result<VesselWalls, VesselError> {
    spec.validate()?;
    if !(ds.is_finite() && ds > 0.0) {
        return Err(VesselError::InvalidSpec {
            key: "vessel.ds".into(),
            value: ds,
            reason: "must be finite and > 0".into(),
        });
    }
    let artery = spec.artery_top_y - spec.artery_bottom_y;
    let shortest = match spec.layout {
        VesselLayout::PeriodicBox => spec.bridge_length.min(spec.reservoir_length()).min(artery),
        VesselLayout::Open => spec.anchor_lengths()[0]
            .min(spec.anchor_lengths()[1])
            .min(artery),
    };
    if shortest / ds < 4.0 {
        return Err(VesselError::InvalidSpec {
            key: "vessel.ds".into(),
            value: ds,
            reason: format!("too coarse for the shortest segment ({shortest} cm): need ≥ 4 points"),
        });
    }
    let build = match spec.layout {
        VesselLayout::PeriodicBox => build_side,
        VesselLayout::Open => build_open_side,
    };
    Ok(VesselWalls {
        left: build(spec, Side::Left, ds),
        right: build(spec, Side::Right, ds),
        ds,
    })
}

/// The wall x(y) of `side` as a curve σ ∈ [0, 1] ↦ point, from y = a to y = b.
fn wall_graph(spec: &VesselSpec, side: Side, a: f64, b: f64) -> impl Fn(f64) -> [f64; 2] + '_ {
    move |s: f64| {
        let y = a + (b - a) * s;
        [spec.wall_x(side, y), y]
    }
}

impl WallCurve {
    /// A wall with no points yet, named after its side.
    fn empty(side: Side, closed_periodic_y: Option<f64>) -> Self {
        WallCurve {
            name: match side {
                Side::Left => "left".into(),
                Side::Right => "right".into(),
            },
            points: Vec::new(),
            segment_of_point: Vec::new(),
            segments: Vec::new(),
            closed_periodic_y,
        }
    }
}

/// The open layout: one open curve from y = L − ds/2 down to y = ds/2 — upper anchor, artery,
/// lower anchor. The end points stay half a spacing inside the domain so that no point sits on
/// a side; their kernel stencils are folded at the side (src/ib/transfer.rs), and the stiff
/// anchors keep them there.
fn build_open_side(spec: &VesselSpec, side: Side, ds: f64) -> WallCurve {
    let top = spec.artery_top_y;
    let bottom = spec.artery_bottom_y;
    let l = spec.domain_length;
    let graph = |a, b| wall_graph(spec, side, a, b);
    let end = 0.5 * ds;
    let anchor_top = resample(graph(l - end, top), ds);
    let artery = resample(graph(top, bottom), ds);
    // `resample` leaves out the end point: the lower anchor adds it at y = ds/2.
    let mut anchor_bottom = resample(graph(bottom, end), ds);
    anchor_bottom.push([spec.wall_x(side, end), end]);
    let mut curve = WallCurve::empty(side, None);
    curve.push_segment(SegmentKind::Anchor, anchor_top);
    curve.push_segment(SegmentKind::Artery, artery);
    curve.push_segment(SegmentKind::Anchor, anchor_bottom);
    curve
}

fn build_side(spec: &VesselSpec, side: Side, ds: f64) -> WallCurve {
    let period = spec.domain_length;
    let sign = side.sign();
    let top = spec.artery_top_y;
    let bottom = spec.artery_bottom_y;
    let lb = spec.bridge_length;
    let graph = |a, b| wall_graph(spec, side, a, b);
    let bridge_top = resample(graph(top + lb, top), ds);
    let artery = resample(graph(top, bottom), ds);
    let bridge_bottom = resample(graph(bottom, bottom - lb), ds);
    let res_len = spec.reservoir_length();
    let y_start = bottom - lb;
    let reservoir = resample(
        |tau: f64| {
            [
                sign * spec.reservoir_radius_at(tau),
                y_start - res_len * tau,
            ]
        },
        ds,
    );
    let (res_bottom, res_top_unshifted): (Vec<_>, Vec<_>) =
        reservoir.into_iter().partition(|p| p[1] >= 0.0);
    let res_top: Vec<[f64; 2]> = res_top_unshifted
        .into_iter()
        .map(|p| [p[0], p[1] + period])
        .collect();
    let mut curve = WallCurve::empty(side, Some(period));
    curve.push_segment(SegmentKind::Reservoir, res_top);
    curve.push_segment(SegmentKind::Bridge, bridge_top);
    curve.push_segment(SegmentKind::Artery, artery);
    curve.push_segment(SegmentKind::Bridge, bridge_bottom);
    curve.push_segment(SegmentKind::Reservoir, res_bottom);
    curve
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resample_a_circle_arc_uniformly() {
        let pts = resample(|s| [(s * 1.5).cos(), (s * 1.5).sin()], 0.01);
        assert_eq!(pts.len(), 150);
        for w in pts.windows(2) {
            assert!((dist(w[0], w[1]) - 0.01).abs() < 1e-6);
        }
    }

    #[test]
    fn open_layout_runs_side_to_side_in_three_segments() {
        let spec = VesselSpec {
            layout: VesselLayout::Open,
            artery_bottom_y: 1.0,
            artery_top_y: 11.0,
            domain_length: 12.0,
            ..VesselSpec::default()
        };
        let ds = 0.125 / 2.0;
        let walls = build_walls(&spec, ds).unwrap();
        let kinds: Vec<SegmentKind> = walls.right.segments.iter().map(|(k, _)| *k).collect();
        use SegmentKind::*;
        assert_eq!(kinds, vec![Anchor, Artery, Anchor]);
        assert!(walls.right.closed_periodic_y.is_none());
        let (first, last) = (walls.right.points[0], *walls.right.points.last().unwrap());
        assert!((first[1] - (12.0 - ds / 2.0)).abs() < 1e-12);
        assert!((last[1] - ds / 2.0).abs() < 1e-12);
        // The anchors continue the artery's end radii.
        assert!((first[0] - 0.925).abs() < 1e-12 && (last[0] - 0.78).abs() < 1e-12);
        for w in walls.right.spacings() {
            assert!((w - ds).abs() < 0.05 * ds, "{w}");
        }
    }

    #[test]
    fn five_segments_in_order() {
        let walls = build_walls(&VesselSpec::default(), 4.0 / 256.0 / 2.0).unwrap();
        let kinds: Vec<SegmentKind> = walls.left.segments.iter().map(|(k, _)| *k).collect();
        use SegmentKind::*;
        assert_eq!(kinds, vec![Reservoir, Bridge, Artery, Bridge, Reservoir]);
        assert!(walls
            .left
            .points
            .iter()
            .all(|p| (0.0..16.0).contains(&p[1])));
    }
}
