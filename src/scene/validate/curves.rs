//! The size of the immersed curves against the grid, checked before any curve is built: a
//! spacing far below h or a curve of millions of points would otherwise allocate without limit
//! while being built (before the memory guard sees it), and a curve smaller than a cell or of
//! zero length gives NaN spacings and time-step limits.

use super::Problems;
use crate::scene::*;
use crate::units::compact;
use crate::vessel::geometry::dist;

/// The smallest wall spacing accepted, as a fraction of h. The method wants ds ≈ h/2 (docs/ib.md:
/// closer than that adds nothing the kernel, 4h wide, can see; farther leaks); h/100 already puts
/// 400 points under one kernel, so anything finer is a typo, not a resolution study.
pub const MIN_DS_PER_H: f64 = 0.01;
/// Most points accepted on one curve: 2.5 GB at the stiff scheme's 2.5 KB per point
/// (src/resources.rs), over a hundred times the paper's vessel at 256×1024 and ds = h/2.
pub const MAX_CURVE_POINTS: f64 = 1e7;

/// Length (cm) and extent (the larger side of the bounding box, cm) of a shape; `None` when a
/// dimension is not a finite positive number (the build reports that, naming it).
pub fn shape_size(shape: &CurveShapeSpec) -> Option<(f64, f64)> {
    let ok = |v: f64| v.is_finite() && v > 0.0;
    match shape {
        CurveShapeSpec::Circle { radius, .. } => {
            ok(*radius).then(|| (std::f64::consts::TAU * radius, 2.0 * radius))
        }
        CurveShapeSpec::Ellipse { a, b, .. } => (ok(*a) && ok(*b)).then(|| {
            // Ramanujan's perimeter, within 0.04 % at any aspect ratio: enough for a count.
            let (a, b) = (*a, *b);
            let perimeter =
                std::f64::consts::PI * (3.0 * (a + b) - ((3.0 * a + b) * (a + 3.0 * b)).sqrt());
            (perimeter, 2.0 * a.max(b))
        }),
        CurveShapeSpec::Polyline { points, closed } => {
            if points.len() < 2 || points.iter().flatten().any(|v| !v.is_finite()) {
                return None;
            }
            let mut length: f64 = points.windows(2).map(|w| dist(w[0], w[1])).sum();
            if *closed {
                length += dist(points[points.len() - 1], points[0]);
            }
            let span = |k: usize| {
                let (lo, hi) = points
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                        (lo.min(p[k]), hi.max(p[k]))
                    });
                hi - lo
            };
            Some((length, span(0).max(span(1))))
        }
    }
}

/// The mesh width of a sound domain (square cells already checked), else `None`.
pub(super) fn mesh_width(d: &DomainSpec) -> Option<f64> {
    let h = (d.x[1] - d.x[0]) / d.cells[0] as f64;
    (h.is_finite() && h > 0.0).then_some(h)
}

/// `ds` (the scene's, or h/2) against h, and the point count of a curve `length` cm long;
/// whether the curve can be built (a bad value's range error is reported elsewhere).
pub(super) fn spacing(key: &str, ds: Option<f64>, h: f64, length: f64, p: &mut Problems) -> bool {
    let spacing = ds.unwrap_or(0.5 * h);
    if !(spacing.is_finite() && spacing > 0.0) {
        return false;
    }
    if spacing < MIN_DS_PER_H * h {
        p.push(
            key,
            format!(
                "{key} = {} cm is below h/{} = {:e} cm (h = {h} cm): the kernel cannot use points that close; expected about h/2 = {} cm",
                compact(spacing),
                1.0 / MIN_DS_PER_H,
                MIN_DS_PER_H * h,
                0.5 * h
            ),
        );
        return false;
    }
    let points = length / spacing;
    if points > MAX_CURVE_POINTS {
        p.push(
            key,
            format!(
                "{key} = {} cm puts about {points:.3e} points on a curve {} cm long: expected at most {MAX_CURVE_POINTS:e}",
                compact(spacing),
                compact(length)
            ),
        );
        return false;
    }
    true
}

/// Whether a shape is a closed curve.
fn closed(shape: &CurveShapeSpec) -> bool {
    match shape {
        CurveShapeSpec::Polyline { closed, .. } => *closed,
        _ => true,
    }
}

/// A structure's shape (and reference) of non-zero length and at least a cell across, and a
/// spacing that gives it a sane number of points. A reference of another kind or length is
/// resampled to the shape's point count (a pre-stressed wall), but it must be closed or open
/// as the shape is: point k of a closed curve has no partner on an open one.
pub(super) fn structure(k: usize, s: &StructureSpec, h: f64, p: &mut Problems) {
    if let Some(r) = &s.reference {
        if closed(r) != closed(&s.shape) {
            let what = |c: bool| if c { "closed" } else { "open" };
            p.push(
                format!("structures.{k}.reference"),
                format!(
                    "structures.{k}.reference is {} but structures.{k}.shape is {}: expected both closed or both open",
                    what(closed(r)),
                    what(closed(&s.shape))
                ),
            );
        }
    }
    let shapes = [
        ("shape", Some(&s.shape)),
        ("reference", s.reference.as_ref()),
    ];
    for (field, shape) in shapes {
        let Some(shape) = shape else { continue };
        let key = format!("structures.{k}.{field}");
        if !dimensions(&key, shape, p) {
            continue;
        }
        let Some((length, extent)) = shape_size(shape) else {
            continue;
        };
        if !(length.is_finite() && length > 0.0) {
            p.push(
                &key,
                format!("{key}: the curve has length {length} cm: expected a curve of positive length (distinct points)"),
            );
        } else if extent < h {
            p.push(
                &key,
                format!(
                    "{key}: the curve is {extent:e} cm across, smaller than one grid cell (h = {h} cm): the kernel cannot resolve it"
                ),
            );
        } else if field == "shape" {
            // The reference is resampled to the shape's point count: only the shape's counts.
            spacing(&format!("structures.{k}.ds"), s.ds, h, length, p);
        }
    }
}

/// A shape's centre finite and its radii positive (polyline points: finite, at least two);
/// whether they are.
fn dimensions(key: &str, shape: &CurveShapeSpec, p: &mut Problems) -> bool {
    let before = p.0.len();
    let center = |c: &[f64; 2], p: &mut Problems| {
        for (i, v) in c.iter().enumerate() {
            p.finite(&format!("{key}.center.{i}"), *v, "in cm");
        }
    };
    match shape {
        CurveShapeSpec::Circle { center: c, radius } => {
            center(c, p);
            p.positive(&format!("{key}.radius"), *radius, "in cm");
        }
        CurveShapeSpec::Ellipse { center: c, a, b } => {
            center(c, p);
            p.positive(&format!("{key}.a"), *a, "in cm");
            p.positive(&format!("{key}.b"), *b, "in cm");
        }
        CurveShapeSpec::Polyline { points, .. } => {
            if points.len() < 2 {
                p.push(
                    format!("{key}.points"),
                    format!(
                        "{key}.points: a polyline needs at least two points, found {}",
                        points.len()
                    ),
                );
            }
            for (i, pt) in points.iter().enumerate() {
                for (j, v) in pt.iter().enumerate() {
                    p.finite(&format!("{key}.points.{i}.{j}"), *v, "in cm");
                }
            }
        }
    }
    p.0.len() == before
}
