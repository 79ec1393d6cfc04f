//! The builder's checks: folding walls, resolution, crossings, walls near the sides, and the
//! periodic wrap. Each failure is an error naming the file and, where it applies, the line.

use super::build_io::{BuildOptions, DomainSide, EndPlacement};
use super::spline::CenterlineSpline;
use super::{err, key_err};
use crate::vessel::geometry::{first_crossing, WallCurve};
use crate::vessel::VesselError;

/// Samples per spline interval for the curvature scan.
const SCAN: usize = 32;

/// Scans the spline: (min radius of curvature / r, where (t), min r). A radius at or above
/// the local radius of curvature folds the inner wall: an error at the interval's line.
pub(super) fn curvature(
    spline: &CenterlineSpline,
    lines: &[usize],
    source: &str,
) -> Result<(f64, f64, f64), VesselError> {
    let (mut ratio, mut at, mut min_r) = (f64::INFINITY, 0.0, f64::INFINITY);
    for i in 0..spline.t.len() - 1 {
        let (a, b) = (spline.t[i], spline.t[i + 1]);
        for k in 0..=SCAN {
            let t = a + (b - a) * k as f64 / SCAN as f64;
            let p = spline.at(t);
            if !(p.r.is_finite() && p.r > 0.0) {
                return Err(err(
                    source,
                    lines[i + 1],
                    Some("radius"),
                    format!("the splined radius falls to {:.4} cm between points {i} and {}: smooth the radius or add points", p.r, i + 1),
                ));
            }
            min_r = min_r.min(p.r);
            let kappa = p.curvature().abs();
            let q = if kappa > 0.0 {
                1.0 / (kappa * p.r)
            } else {
                f64::INFINITY
            };
            if !q.is_finite() && kappa.is_nan() {
                return Err(err(
                    source,
                    lines[i + 1],
                    None,
                    "the centerline's curvature is not finite here",
                ));
            }
            if q < ratio {
                (ratio, at) = (q, t);
            }
            if q <= 1.0 {
                return Err(err(
                    source,
                    lines[i + 1],
                    Some("radius"),
                    format!(
                        "radius {:.4} cm exceeds the centerline's radius of curvature {:.4} cm between points {i} and {}: the inner wall would fold; reduce the radius (radius_scale) or smooth the bend",
                        p.r,
                        1.0 / kappa,
                        i + 1
                    ),
                ));
            }
        }
    }
    Ok((ratio, at, min_r))
}

/// How far the splined radius may leave the range of the two samples it runs between before
/// a warning, relative to the nearer end of that range: a cubic through a radius step rings
/// (0.5 → 1.5 cm over 1 cm spacing dips to a 0.39 cm neck), and 5 % is beyond any smooth
/// profile's interpolation error at the spacings files use.
const RADIUS_OVERSHOOT: f64 = 0.05;
/// The narrowest radius the grid can hold, in cells: the 4-point kernels' reach.
const MIN_RADIUS_CELLS: f64 = 2.0;

/// The splined radius against the file's radii: where it leaves the range of the two samples
/// of an interval by more than [`RADIUS_OVERSHOOT`], a warning naming the interval's line and
/// the extreme; where the spline dips under the kernel's reach (2h) between samples that are
/// not, an error (the neck is the spline's, not the file's).
pub(super) fn radius_between_samples(
    spline: &CenterlineSpline,
    radius: &[f64],
    lines: &[usize],
    (h, source): (f64, &str),
    warnings: &mut Vec<String>,
) -> Result<(), VesselError> {
    for i in 0..spline.t.len() - 1 {
        let (a, b) = (spline.t[i], spline.t[i + 1]);
        let (lo, hi) = (radius[i].min(radius[i + 1]), radius[i].max(radius[i + 1]));
        let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..=SCAN {
            let r = spline.at(a + (b - a) * k as f64 / SCAN as f64).r;
            (min, max) = (min.min(r), max.max(r));
        }
        let between = format!(
            "between points {i} and {} (radii {:.4} and {:.4} cm)",
            i + 1,
            radius[i],
            radius[i + 1]
        );
        let under = min < lo * (1.0 - RADIUS_OVERSHOOT);
        // Samples under 2h themselves are `resolution`'s to refuse; here the spline's own dip.
        let reach = MIN_RADIUS_CELLS * h;
        if min < reach && lo >= reach {
            return Err(err(
                source,
                lines[i + 1],
                Some("radius"),
                format!("the splined radius dips to {min:.4} cm {between}, under the kernel's reach {MIN_RADIUS_CELLS}h = {reach:.4} cm: the cubic spline rings at a radius step; add points across the step or smooth the radius"),
            ));
        }
        let (extreme, what) = if under {
            (min, "dips")
        } else if max > hi * (1.0 + RADIUS_OVERSHOOT) {
            (max, "swells")
        } else {
            continue;
        };
        warnings.push(format!(
            "{source}:{}: the splined radius {what} to {extreme:.4} cm {between}, outside their range by more than {} %: the cubic spline rings at a radius step; add points across the step or smooth the radius",
            lines[i + 1],
            RADIUS_OVERSHOOT * 100.0
        ));
    }
    Ok(())
}

/// The grid must resolve the lumen: r < 2h is an error, r < 4h a warning.
pub(super) fn resolution(
    min_r: f64,
    h: f64,
    source: &str,
    warnings: &mut Vec<String>,
) -> Result<(), VesselError> {
    let cells = min_r / h;
    if cells < MIN_RADIUS_CELLS {
        return Err(err(
            source,
            0,
            Some("radius"),
            format!("the narrowest radius {min_r:.4} cm is {cells:.2} cells (< 2): the grid cannot resolve the lumen; refine the grid or scale the vessel up"),
        ));
    }
    if cells < 4.0 {
        warnings.push(format!(
            "{source}: the narrowest radius {min_r:.4} cm is only {cells:.2} cells (< 4): the lumen is barely resolved"
        ));
    }
    Ok(())
}

/// In the periodic box both ends must continue each other through the wrap in y: the first
/// on the north side, the last on the south, at the same x and radius. Returns the period.
pub(super) fn ends_line_up(
    ends: &[EndPlacement; 2],
    o: &BuildOptions,
    source: &str,
) -> Result<f64, VesselError> {
    let fail = |m: String| {
        key_err(
            source,
            "layout",
            format!("{m}: in the periodic box the ends must line up through the wrap; use layout = \"open\" for a vessel with an inlet and an outlet"),
        )
    };
    let [a, b] = ends;
    if a.side != DomainSide::North || b.side != DomainSide::South {
        return Err(fail(format!(
            "the ends meet the {} and {} sides (need the first on north, the last on south)",
            a.side.name(),
            b.side.name()
        )));
    }
    let tol = 0.1 * o.ds;
    if (a.center[0] - b.center[0]).abs() > tol || (a.half_width - b.half_width).abs() > tol {
        return Err(fail(format!(
            "the ends are at x = {:.4} and {:.4} cm with radii {:.4} and {:.4} cm (need equal within {tol:.2e})",
            a.center[0], b.center[0], a.half_width, b.half_width
        )));
    }
    Ok(o.domain[1][1] - o.domain[1][0])
}

/// Walls that cross each other or themselves anywhere (non-adjacent segments that meet).
pub(super) fn crossings(walls: [&WallCurve; 2], source: &str) -> Result<(), VesselError> {
    let Some((a, b, p)) = first_crossing([&walls[0].points, &walls[1].points]) else {
        return Ok(());
    };
    let what = if a == b {
        format!("the {} wall crosses itself", walls[a].name)
    } else {
        "the left and right walls cross".to_string()
    };
    Err(err(
        source,
        0,
        None,
        format!(
            "{what} near ({:.4}, {:.4}) cm: the vessel comes back onto itself; reduce the radius or separate the bends",
            p[0], p[1]
        ),
    ))
}

/// Walls within the kernel's reach of a side away from the ends are an error. Returns the
/// narrowest wall-to-side gap in cells to the sides no end meets.
pub(super) fn side_gaps(
    walls: [&WallCurve; 2],
    ends: &[EndPlacement; 2],
    o: &BuildOptions,
    source: &str,
) -> Result<f64, VesselError> {
    let reach = o.reach_cells * o.h;
    let mut narrowest = f64::INFINITY;
    for w in walls {
        let n = w.points.len();
        for side in DomainSide::ALL {
            let d = |k: usize| side.inside_distance(w.points[k], o.domain);
            // The ends meeting this side come within reach of it by design.
            let mut lo = 0;
            if ends[0].side == side {
                while lo < n && d(lo) < reach {
                    lo += 1;
                }
            }
            let mut hi = n;
            if ends[1].side == side {
                while hi > lo && d(hi - 1) < reach {
                    hi -= 1;
                }
            }
            let met = ends.iter().any(|e| e.side == side);
            for k in lo..hi {
                let gap = d(k);
                if !met {
                    // Beside the ends' own sides the walls necessarily come near: the
                    // narrowest gap reported is to the other sides.
                    narrowest = narrowest.min(gap / o.h);
                }
                if gap < reach {
                    return Err(err(
                        source,
                        0,
                        None,
                        format!(
                            "the {} wall comes within {:.3} cells of the {} side at ({:.4}, {:.4}) cm, inside the kernel's reach ({} cells): move the vessel (placement) or enlarge the domain",
                            w.name,
                            gap / o.h,
                            side.name(),
                            w.points[k][0],
                            w.points[k][1],
                            o.reach_cells
                        ),
                    ));
                }
            }
        }
    }
    Ok(narrowest)
}

/// The narrowest distance between a left and a right wall point (cm).
pub(super) fn wall_gap(walls: [&WallCurve; 2]) -> f64 {
    let curves = walls.map(|w| &w.points[..]);
    crate::proximity::smallest_distance_between(&curves).map_or(f64::INFINITY, |(d, _, _)| d)
}

/// Every placed centerline point within the domain widened by its own size on each side: the
/// walls around a point farther out are far outside, and resampling and crossing-checking
/// walls thousands of domains long (`placement.scale = 1000`) took minutes and gigabytes
/// before the end checks refused them. (Nearer points are left to those checks, which say
/// more: a wall crossing itself, an end outside the domain.)
pub(super) fn points_inside(
    points: &[[f64; 2]],
    lines: &[usize],
    domain: [[f64; 2]; 2],
    source: &str,
) -> Result<(), VesselError> {
    let inside = |p: &[f64; 2]| {
        (0..2).all(|a| {
            let size = domain[a][1] - domain[a][0];
            p[a] >= domain[a][0] - size && p[a] <= domain[a][1] + size
        })
    };
    match points.iter().position(|p| !inside(p)) {
        Some(i) => Err(err(
            source,
            lines[i],
            None,
            format!(
                "point {i} lies at ({}, {}) cm after units and placement, far outside the domain [{}, {}] × [{}, {}] cm: the vessel must lie inside it (check units, placement, or the domain)",
                crate::units::compact(points[i][0]),
                crate::units::compact(points[i][1]),
                domain[0][0],
                domain[0][1],
                domain[1][0],
                domain[1][1]
            ),
        )),
        None => Ok(()),
    }
}
