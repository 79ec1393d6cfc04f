//! Walls from a planar centerline: spline ([`CenterlineSpline`]), walls offset by ∓r along
//! the normal (left wall −, right wall +, the normal being the tangent turned by +90°: for a
//! vessel running down the domain the left wall is at smaller x, as the built-in vessel's),
//! each piece resampled by arclength at ds, placed in the domain, then checked.
//!
//! Each wall runs from the first point's end to the last's, in up to five pieces:
//!
//! ```text
//!  side ─ anchor ─ extension ─ spline through the file's points ─ extension ─ anchor ─ side
//! ```
//!
//! The *extensions* (`extend_ends = L`) are straight, compliant continuations of length L
//! along the end tangents, with the end radius. The *anchors* continue them straight to half
//! a spacing inside the side the end meets, like the built-in open vessel's stiff anchors
//! (`SegmentKind::Anchor` in the open layout, `Bridge` in the periodic box). An end meets a
//! side when the ray along its outward tangent leaves the domain through that side squarely:
//! its two wall ends then lie within h/2 of each other across the side (2r·|tan θ| ≤ h/2).

use super::checks;
use super::spline::{linear, CenterlineSpline};
use super::{err, key_err, PlanarCenterline, MAX_LENGTH_CM};
use crate::vessel::geometry::{dist, resample_parameters, SegmentKind, WallCurve};
use crate::vessel::shape::VesselLayout;
use crate::vessel::VesselError;

pub use super::build_io::{
    BuildOptions, CenterlineMid, CenterlineWalls, DomainSide, EndPlacement, GeometryReport,
};

/// One straight or splined piece of the centerline: σ ∈ [0, 1] ↦ (centre, normal, r, t).
#[derive(Clone, Copy, Debug)]
enum Piece {
    /// From `from` along the unit `direction` for `length`, radius r, chord parameter t.
    Straight {
        from: [f64; 2],
        direction: [f64; 2],
        length: f64,
        r: f64,
        t: f64,
        kind: SegmentKind,
    },
    Spline,
}

fn check_options(o: &BuildOptions, source: &str) -> Result<(), VesselError> {
    let key = |k: &str, v: f64, what: &str| {
        key_err(source, k, format!("= {}: {what}", crate::units::compact(v)))
    };
    if !(o.ds.is_finite() && o.ds > 0.0) {
        return Err(key("ds", o.ds, "must be finite and > 0"));
    }
    if !(o.h.is_finite() && o.h > 0.0) {
        return Err(err(
            source,
            0,
            None,
            format!("mesh width h = {}: must be finite and > 0", o.h),
        ));
    }
    if !(o.radius_scale.is_finite() && o.radius_scale > 0.0 && o.radius_scale <= MAX_LENGTH_CM) {
        return Err(key(
            "radius_scale",
            o.radius_scale,
            &format!(
                "must be finite, > 0 and ≤ {}",
                crate::units::compact(MAX_LENGTH_CM)
            ),
        ));
    }
    if !(o.extend_ends.is_finite() && o.extend_ends >= 0.0 && o.extend_ends <= MAX_LENGTH_CM) {
        return Err(key(
            "extend_ends",
            o.extend_ends,
            &format!(
                "must be finite, ≥ 0 and ≤ {} (cm)",
                crate::units::compact(MAX_LENGTH_CM)
            ),
        ));
    }
    Ok(())
}

/// Consecutive points closer than this fraction of the centerline's extent are duplicates.
const DUPLICATE: f64 = 1e-9;

fn check_points(c: &PlanarCenterline) -> Result<(), VesselError> {
    let n = c.points.len();
    if n < 2 {
        return Err(err(
            &c.source,
            0,
            None,
            format!("{n} centerline points; need at least 2"),
        ));
    }
    for (i, p) in c.points.iter().enumerate() {
        if p.iter().any(|v| !v.is_finite()) {
            return Err(err(
                &c.source,
                c.lines[i],
                None,
                format!("point {i} is not finite"),
            ));
        }
        let r = c.radius[i];
        if !(r.is_finite() && r > 0.0) {
            return Err(err(
                &c.source,
                c.lines[i],
                Some("radius"),
                format!("radius {r}: must be finite and > 0"),
            ));
        }
    }
    for col in &c.columns {
        if !super::COEFFICIENT_COLUMNS.contains(&col.name.as_str()) {
            continue;
        }
        if let Some(i) = col
            .values
            .iter()
            .position(|v| !(v.is_finite() && *v >= 0.0))
        {
            return Err(err(
                &c.source,
                c.lines[i],
                Some(&col.name),
                format!(
                    "{} {} at point {i}: a wall coefficient must be finite and ≥ 0",
                    col.name, col.values[i]
                ),
            ));
        }
    }
    let extent = c
        .points
        .iter()
        .map(|p| dist(*p, c.points[0]))
        .fold(0.0, f64::max);
    for i in 1..n {
        if dist(c.points[i], c.points[i - 1]) <= DUPLICATE * extent {
            return Err(err(
                &c.source,
                c.lines[i],
                None,
                format!("point {i} repeats the point before it: remove one of the two"),
            ));
        }
    }
    Ok(())
}

/// Builds and checks the walls of a planar centerline.
pub fn build_walls(
    centerline: &PlanarCenterline,
    o: &BuildOptions,
) -> Result<CenterlineWalls, VesselError> {
    let source = centerline.source.as_str();
    check_options(o, source)?;
    check_points(centerline)?;
    let mut points = centerline.points.clone();
    let mut radius: Vec<f64> = centerline
        .radius
        .iter()
        .map(|r| r * o.radius_scale)
        .collect();
    o.placement
        .apply(&mut points, &mut radius, o.domain, source)?;
    checks::points_inside(&points, &centerline.lines, o.domain, source)?;
    let spline = CenterlineSpline::new(&points, &radius);
    let mut warnings = centerline.warnings.clone();
    let (ratio, at, min_radius) = checks::curvature(&spline, &centerline.lines, source)?;
    let lines = &centerline.lines;
    checks::radius_between_samples(&spline, &radius, lines, (o.h, source), &mut warnings)?;
    checks::resolution(min_radius, o.h, source, &mut warnings)?;
    // Crossings of the file's own span first: a vessel that comes back onto itself is named
    // as such, before its ends are judged.
    let (l0, _) = resample_wall(&spline, &[Piece::Spline], o.ds, "left", -1.0);
    let (r0, _) = resample_wall(&spline, &[Piece::Spline], o.ds, "right", 1.0);
    checks::crossings([&l0, &r0], source)?;
    let ends = end_pieces(&spline, o, source)?;
    let pieces = pieces(&spline, &ends, o);
    let (mut left, tl) = resample_wall(&spline, &pieces, o.ds, "left", -1.0);
    let (mut right, tr) = resample_wall(&spline, &pieces, o.ds, "right", 1.0);
    let params = [tl, tr];
    let centre = resample_centre(&spline, &pieces, o.ds);
    let placements = [ends[0].1, ends[1].1];
    if o.layout == VesselLayout::PeriodicBox {
        let period = checks::ends_line_up(&placements, o, source)?;
        left.closed_periodic_y = Some(period);
        right.closed_periodic_y = Some(period);
    }
    let walls = [&left, &right];
    checks::crossings(walls, source)?;
    let side_gap = checks::side_gaps(walls, &placements, o, source)?;
    let wall_gap = checks::wall_gap(walls) / o.h;
    let columns = centerline
        .columns
        .iter()
        .map(|c| {
            let at = |ts: &Vec<f64>| {
                ts.iter()
                    .map(|&t| linear(&spline.t, &c.values, t))
                    .collect()
            };
            (c.name.clone(), [at(&params[0]), at(&params[1])])
        })
        .collect();
    let spacings: Vec<f64> = walls.iter().flat_map(|w| w.spacings()).collect();
    let mean = spacings.iter().sum::<f64>() / spacings.len().max(1) as f64;
    let report = GeometryReport {
        length: centre.windows(2).map(|w| dist(w[0], w[1])).sum(),
        file_points: points.len(),
        wall_points: [left.len(), right.len()],
        spacing: [
            mean,
            spacings.iter().copied().fold(f64::INFINITY, f64::min),
            spacings.iter().copied().fold(0.0, f64::max),
        ],
        min_curvature_ratio: ratio,
        min_curvature_at: at,
        min_radius,
        wall_gap_cells: wall_gap,
        side_gap_cells: side_gap,
    };
    Ok(CenterlineWalls {
        left,
        right,
        ds: o.ds,
        centerline: centre,
        ends: placements,
        columns,
        mid: {
            let m = spline.at(0.5 * spline.length());
            CenterlineMid {
                p: m.p,
                tangent: m.tangent(),
                r: m.r,
            }
        },
        warnings,
        report,
    })
}

/// For each end (first, last): its outward tangent and where it meets the domain.
fn end_pieces(
    spline: &CenterlineSpline,
    o: &BuildOptions,
    source: &str,
) -> Result<[([f64; 2], EndPlacement); 2], VesselError> {
    let mut out = Vec::with_capacity(2);
    for (k, t) in [0.0, spline.length()].into_iter().enumerate() {
        let s = spline.at(t);
        let tan = s.tangent();
        let out_dir = if k == 0 { [-tan[0], -tan[1]] } else { tan };
        let tip = [
            s.p[0] + o.extend_ends * out_dir[0],
            s.p[1] + o.extend_ends * out_dir[1],
        ];
        let which = ["first", "last"][k];
        let fail = |m: String| err(source, 0, None, format!("the {which} point's end {m}"));
        // The side the outward ray leaves through: the smallest positive exit distance.
        let mut best: Option<(f64, DomainSide, f64)> = None;
        for side in DomainSide::ALL {
            let cos = out_dir[0] * side.outward()[0] + out_dir[1] * side.outward()[1];
            if cos <= 0.0 {
                continue;
            }
            let d = side.inside_distance(tip, o.domain);
            let along = d / cos;
            if best.is_none_or(|b| along < b.0) {
                best = Some((along, side, cos));
            }
        }
        let Some((_, side, cos)) = best else {
            return Err(fail("has no direction".into()));
        };
        let d = side.inside_distance(tip, o.domain);
        let inside = DomainSide::ALL
            .iter()
            .all(|s| s.inside_distance(tip, o.domain) > 0.0);
        if !inside || d < 0.5 * o.ds {
            return Err(fail(format!(
                "at ({:.4}, {:.4}) cm lies outside the domain or within ds/2 of its {} side: move it inside (placement) or shorten the centerline",
                tip[0], tip[1], side.name()
            )));
        }
        let tan_theta = (1.0 - cos * cos).max(0.0).sqrt() / cos;
        if 2.0 * s.r * tan_theta > 0.5 * o.h {
            return Err(fail(format!(
                "does not meet a side squarely: it leaves through the {} side at {:.2}° from its normal, so its wall ends differ by {:.3} cells across it (at most 0.5): rotate the vessel (placement.rotate) or end the centerline with a straight run towards the side",
                side.name(),
                cos.clamp(-1.0, 1.0).acos().to_degrees(),
                2.0 * s.r * tan_theta / o.h
            )));
        }
        let anchor_length = (d - 0.5 * o.ds) / cos;
        let bridge_length = match o.layout {
            VesselLayout::Open => anchor_length,
            VesselLayout::PeriodicBox => o.bridge_length.min(anchor_length),
        };
        let end = [
            tip[0] + anchor_length * out_dir[0],
            tip[1] + anchor_length * out_dir[1],
        ];
        out.push((
            out_dir,
            EndPlacement {
                side,
                center: end,
                half_width: s.r,
                anchor_length,
                bridge_length,
            },
        ));
    }
    Ok([out[0], out[1]])
}

/// The pieces, first end to last.
fn pieces(
    spline: &CenterlineSpline,
    ends: &[([f64; 2], EndPlacement); 2],
    o: &BuildOptions,
) -> Vec<Piece> {
    let anchor = match o.layout {
        VesselLayout::Open => SegmentKind::Anchor,
        VesselLayout::PeriodicBox => SegmentKind::Bridge,
    };
    let (a, b) = (spline.at(0.0), spline.at(spline.length()));
    let ([d0, e0], d1) = ([ends[0].0, ends[0].1.center], ends[1].0);
    let back = |d: [f64; 2]| [-d[0], -d[1]];
    let mut out = Vec::new();
    let straight = |from, direction, length, r, t, kind| Piece::Straight {
        from,
        direction,
        length,
        r,
        t,
        kind,
    };
    let ext0 = [
        a.p[0] + o.extend_ends * d0[0],
        a.p[1] + o.extend_ends * d0[1],
    ];
    // In the box an anchor is a soft reservoir wall from the side, then the stiff bridge
    // (the driving region's lumen) up to the artery: the reservoir is the compliance that
    // takes up the difference of the two pumps' fluxes, without which the lumen would be a
    // sealed rigid loop through the wrap with Ω_up and Ω_dw fighting across it.
    let reservoir = |e: &EndPlacement| e.anchor_length - e.bridge_length;
    let at = |p: [f64; 2], d: [f64; 2], l: f64| [p[0] + l * d[0], p[1] + l * d[1]];
    let r0 = reservoir(&ends[0].1);
    out.push(straight(e0, back(d0), r0, a.r, 0.0, SegmentKind::Reservoir));
    out.push(straight(
        at(e0, back(d0), r0),
        back(d0),
        ends[0].1.bridge_length,
        a.r,
        0.0,
        anchor,
    ));
    out.push(straight(
        ext0,
        back(d0),
        o.extend_ends,
        a.r,
        0.0,
        SegmentKind::Artery,
    ));
    out.push(Piece::Spline);
    let t1 = spline.length();
    out.push(straight(
        b.p,
        d1,
        o.extend_ends,
        b.r,
        t1,
        SegmentKind::Artery,
    ));
    let ext1 = [
        b.p[0] + o.extend_ends * d1[0],
        b.p[1] + o.extend_ends * d1[1],
    ];
    let bridge1 = ends[1].1.bridge_length;
    out.push(straight(ext1, d1, bridge1, b.r, t1, anchor));
    let r1 = reservoir(&ends[1].1);
    out.push(straight(
        at(ext1, d1, bridge1),
        d1,
        r1,
        b.r,
        t1,
        SegmentKind::Reservoir,
    ));
    out.retain(|p| !matches!(p, Piece::Straight { length, .. } if *length <= 1e-12));
    out
}

/// Samples of one piece at σ: (wall point for `sign`, centre, chord parameter).
fn piece_at(
    spline: &CenterlineSpline,
    piece: &Piece,
    sign: f64,
    s: f64,
) -> ([f64; 2], [f64; 2], f64) {
    match *piece {
        Piece::Straight {
            from,
            direction,
            length,
            r,
            t,
            ..
        } => {
            let c = [
                from[0] + length * s * direction[0],
                from[1] + length * s * direction[1],
            ];
            let n = [-direction[1], direction[0]];
            ([c[0] + sign * r * n[0], c[1] + sign * r * n[1]], c, t)
        }
        Piece::Spline => {
            let t = spline.length() * s;
            let p = spline.at(t);
            let n = p.normal();
            (
                [p.p[0] + sign * p.r * n[0], p.p[1] + sign * p.r * n[1]],
                p.p,
                t,
            )
        }
    }
}

fn kind_of(piece: &Piece) -> SegmentKind {
    match piece {
        Piece::Straight { kind, .. } => *kind,
        Piece::Spline => SegmentKind::Artery,
    }
}

/// Sample parameters of each piece at spacing ds for `curve` (the last piece keeps its end).
fn piece_samples(
    spline: &CenterlineSpline,
    pieces: &[Piece],
    ds: f64,
    curve: impl Fn(([f64; 2], [f64; 2], f64)) -> [f64; 2],
    sign: f64,
) -> Vec<Vec<f64>> {
    pieces
        .iter()
        .enumerate()
        .map(|(k, piece)| {
            let c = |s: f64| curve(piece_at(spline, piece, sign, s));
            let mut sigma = resample_parameters(&c, ds);
            if k + 1 == pieces.len() {
                sigma.push(1.0);
            }
            sigma
        })
        .collect()
}

/// One wall and each of its points' chord parameter.
fn resample_wall(
    spline: &CenterlineSpline,
    pieces: &[Piece],
    ds: f64,
    name: &str,
    sign: f64,
) -> (WallCurve, Vec<f64>) {
    let mut curve = WallCurve {
        name: name.to_string(),
        points: Vec::new(),
        segment_of_point: Vec::new(),
        segments: Vec::new(),
        closed_periodic_y: None,
    };
    let mut ts = Vec::new();
    let samples = piece_samples(spline, pieces, ds, |(w, _, _)| w, sign);
    for (piece, sigma) in pieces.iter().zip(samples) {
        let kind = kind_of(piece);
        let start = curve.points.len();
        for s in sigma {
            let (p, _, t) = piece_at(spline, piece, sign, s);
            curve.points.push(p);
            curve.segment_of_point.push(kind);
            ts.push(t);
        }
        match curve.segments.last_mut() {
            Some((last, range)) if *last == kind => range.end = curve.points.len(),
            _ => curve.segments.push((kind, start..curve.points.len())),
        }
    }
    (curve, ts)
}

/// The centerline itself at spacing ds.
fn resample_centre(spline: &CenterlineSpline, pieces: &[Piece], ds: f64) -> Vec<[f64; 2]> {
    let samples = piece_samples(spline, pieces, ds, |(_, c, _)| c, 0.0);
    pieces
        .iter()
        .zip(samples)
        .flat_map(|(piece, sigma)| {
            sigma
                .into_iter()
                .map(move |s| piece_at(spline, piece, 0.0, s).1)
        })
        .collect()
}
