//! Probes, the mid cross-section and the end regions of a centerline vessel, placed from its
//! own walls (the built-in vessel's [`crate::vessel::build_regions`] places them from the
//! paper's straight shape, which a custom vessel need not resemble: a fusiform aneurysm's
//! tissue probe at |x| = 1.2 cm would sit next to its 1 cm wall, an S-bend's lumen probe
//! would straddle its wall).
//!
//! * the mid cross-section and Ω_in are centred on the centerline half-way along the file's
//!   span; Ω_in is `probe_half_length` long along the vessel and at most `probe_in_half_width`
//!   across, shrunk until every wall point keeps `probe_clearance` from it;
//! * Ω_ex is one rectangle on each side at `probe_ex_x` from the centerline (as the built-in
//!   vessel's |x| range), pushed outward until every wall point keeps `probe_ex_clearance`;
//! * `up`/`dw` are the lumens of the first and last ends' anchors (the driving regions of the
//!   periodic box, the v_up/v_dw probes of the open layout).
//!
//! "Along" and "across" are the domain axes nearest the centerline's tangent and normal there.

use super::build::{CenterlineWalls, EndPlacement};
use crate::vessel::regions::{CrossSection, DrivingRegion, Rect, RegionSpec, VesselRegions};
use crate::vessel::{SegmentKind, VesselError};

fn region_error(key: &str, value: f64, reason: impl Into<String>) -> VesselError {
    VesselError::InvalidSpec {
        key: format!("regions.{key}"),
        value,
        reason: reason.into(),
    }
}

/// The regions of a built centerline vessel in `domain` = [[x0, x1], [y0, y1]].
pub fn centerline_regions(
    w: &CenterlineWalls,
    rs: &RegionSpec,
    h: f64,
    domain: [[f64; 2]; 2],
) -> Result<VesselRegions, VesselError> {
    rs.validate(h)?;
    let gap = rs.wall_clearance_cells * h;
    let frame = Frame::at(w);
    let points: Vec<[f64; 2]> = w
        .left
        .points
        .iter()
        .chain(&w.right.points)
        .copied()
        .collect();
    let local: Vec<[f64; 2]> = points.iter().map(|p| frame.local(*p)).collect();
    let b = rs.probe_half_length;
    let clearance_in = rs.probe_clearance.max(gap);
    let half_in = local
        .iter()
        .filter_map(|&[u, v]| limit_across(u, v.abs(), b, clearance_in))
        .fold(rs.probe_in_half_width, f64::min);
    if half_in < h {
        return Err(region_error(
            "probe_clearance",
            rs.probe_clearance,
            "the lumen is too narrow for Ω_in at the centerline's middle",
        ));
    }
    let probe_in = frame.rect([-b, b], [-half_in, half_in]);
    let clearance_ex = rs.probe_ex_clearance.max(gap);
    let probe_ex = [-1.0, 1.0]
        .into_iter()
        .map(|side| tissue_probe(&frame, &local, side, rs, clearance_ex, h, gap, domain))
        .collect::<Result<Vec<_>, _>>()?;
    // Driven (periodic box) regions keep the kernel's reach from the artery; the open
    // layout's anchor lumens are only probes.
    let clearance = if w.left.closed_periodic_y.is_some() {
        rs.kernel_reach_cells * h
    } else {
        0.0
    };
    Ok(VesselRegions {
        up: end_region(&w.ends[0], h, clearance, rs)?,
        dw: end_region(&w.ends[1], h, clearance, rs)?,
        probe_in,
        probe_ex,
        mid: mid_cross_section(w),
    })
}

/// The largest half-width across that keeps a point at (u along, |v| across) `c` away from
/// the rectangle |u| ≤ b; `None`: the point is no constraint.
fn limit_across(u: f64, v_abs: f64, b: f64, c: f64) -> Option<f64> {
    let du = (u.abs() - b).max(0.0);
    (du < c).then(|| v_abs - (c * c - du * du).sqrt())
}

/// Ω_ex on one side (`side` = ±1 across).
#[allow(clippy::too_many_arguments)]
fn tissue_probe(
    frame: &Frame,
    local: &[[f64; 2]],
    side: f64,
    rs: &RegionSpec,
    c: f64,
    h: f64,
    gap: f64,
    domain: [[f64; 2]; 2],
) -> Result<Rect, VesselError> {
    let b = rs.probe_half_length;
    let [ex0, ex1] = rs.probe_ex_x;
    let outer = ex1.min(frame.room(side, domain) - gap);
    // The wall between the lumen and the probe pushes it out; a wall beyond the probe's outer
    // edge (a vessel coming back) is checked below.
    let inner = local
        .iter()
        .filter(|[_, v]| side * v < outer + c)
        .filter_map(|&[u, v]| {
            let du = (u.abs() - b).max(0.0);
            (du < c).then(|| side * v + (c * c - du * du).sqrt())
        })
        .fold(ex0, f64::max);
    let no_room = |why: String| region_error("probe_ex_x", ex1, why);
    if inner > outer - h {
        return Err(no_room(format!(
            "no room for Ω_ex on the {} side of the centerline's middle between the wall (+ probe_ex_clearance, {inner:.3} cm out) and {outer:.3} cm",
            frame.side_name(side)
        )));
    }
    let across = if side > 0.0 {
        [inner, outer]
    } else {
        [-outer, -inner]
    };
    let rect = frame.rect([-b, b], across);
    if let Some(p) = local.iter().find(|&&[u, v]| {
        let du = (u.abs() - b).max(0.0);
        let dv = (across[0] - v).max(v - across[1]).max(0.0);
        // The inner edge was placed at exactly c from the nearest wall point: round-off.
        du.hypot(dv) < c * (1.0 - 1e-9)
    }) {
        return Err(no_room(format!(
            "the wall comes back within probe_ex_clearance of Ω_ex on the {} side (at {:.3}, {:.3} in the probe's frame): lower probe_ex_x or probe_ex_clearance",
            frame.side_name(side),
            p[0],
            p[1]
        )));
    }
    Ok(rect)
}

/// The lumen of an end's bridge (the stiff part of its anchor next to the artery), at least h
/// long, starting `clearance` beyond the artery's end in the periodic box (`RegionSpec::
/// kernel_reach_cells`; the open layout's anchor lumens are probes, not driven).
fn end_region(
    e: &EndPlacement,
    h: f64,
    clearance: f64,
    rs: &RegionSpec,
) -> Result<DrivingRegion, VesselError> {
    if e.half_width - clearance < h {
        return Err(region_error(
            "kernel_reach_cells",
            rs.kernel_reach_cells,
            format!(
                "leaves no room for a driving region's profile in an end lumen of half-width {}",
                e.half_width
            ),
        ));
    }
    let n = e.side.outward();
    let length = e.anchor_length.max(h);
    let bridge = e.bridge_length.max(h).min(length);
    let clear = clearance.min(bridge - h).max(0.0);
    let inner = [
        e.center[0] - (length - clear) * n[0],
        e.center[1] - (length - clear) * n[1],
    ];
    let outer = [
        inner[0] + (bridge - clear) * n[0],
        inner[1] + (bridge - clear) * n[1],
    ];
    let across = [n[1].abs(), n[0].abs()];
    let corner = |s: f64, p: [f64; 2]| {
        [
            p[0] + s * e.half_width * across[0],
            p[1] + s * e.half_width * across[1],
        ]
    };
    let (a, b) = (corner(-1.0, inner), corner(1.0, outer));
    Ok(DrivingRegion {
        rect: Rect {
            x: [a[0].min(b[0]), a[0].max(b[0])],
            y: [a[1].min(b[1]), a[1].max(b[1])],
        },
        x_center: e.center[0],
        // The profile vanishes the stencils' reach from the bridges (driven regions only).
        half_width: e.half_width - clearance,
    })
}

/// The walls' first crossings of y = mid.y within their arterial segments.
fn mid_cross_section(w: &CenterlineWalls) -> CrossSection {
    let y = w.mid.p[1];
    let crossing = |c: &crate::vessel::WallCurve| {
        let range = c
            .ranges_of(SegmentKind::Artery)
            .next()
            .unwrap_or(0..c.len());
        c.points[range]
            .windows(2)
            .find(|s| (s[0][1] - y) * (s[1][1] - y) <= 0.0 && s[0][1] != s[1][1])
            .map_or(f64::NAN, |s| {
                s[0][0] + (y - s[0][1]) / (s[1][1] - s[0][1]) * (s[1][0] - s[0][0])
            })
    };
    CrossSection {
        y,
        x_left: crossing(&w.left),
        x_right: crossing(&w.right),
    }
}

/// Local coordinates at the centerline's middle: u along the domain axis nearest the
/// tangent, v across it.
struct Frame {
    origin: [f64; 2],
    /// The vessel runs along y there (else along x).
    along_y: bool,
}

impl Frame {
    fn at(w: &CenterlineWalls) -> Self {
        let t = w.mid.tangent;
        Frame {
            origin: w.mid.p,
            along_y: t[1].abs() >= t[0].abs(),
        }
    }
    fn local(&self, p: [f64; 2]) -> [f64; 2] {
        let d = [p[0] - self.origin[0], p[1] - self.origin[1]];
        if self.along_y {
            [d[1], d[0]]
        } else {
            [d[0], d[1]]
        }
    }
    fn rect(&self, u: [f64; 2], v: [f64; 2]) -> Rect {
        let [ox, oy] = self.origin;
        if self.along_y {
            Rect {
                x: [ox + v[0], ox + v[1]],
                y: [oy + u[0], oy + u[1]],
            }
        } else {
            Rect {
                x: [ox + u[0], ox + u[1]],
                y: [oy + v[0], oy + v[1]],
            }
        }
    }
    /// Distance from the origin to the domain side on `side` (±1) across.
    fn room(&self, side: f64, d: [[f64; 2]; 2]) -> f64 {
        let (axis, o) = if self.along_y {
            (d[0], self.origin[0])
        } else {
            (d[1], self.origin[1])
        };
        if side > 0.0 {
            axis[1] - o
        } else {
            o - axis[0]
        }
    }
    fn side_name(&self, side: f64) -> &'static str {
        match (self.along_y, side > 0.0) {
            (true, true) => "east",
            (true, false) => "west",
            (false, true) => "north",
            (false, false) => "south",
        }
    }
}

/// Whether p lies inside the lumen: the polygon of the left wall, first end to last, closed
/// by the right wall back (even–odd rule).
pub fn in_lumen(w: &CenterlineWalls, p: [f64; 2]) -> bool {
    let Some(&last) = w.right.points.first() else {
        return false;
    };
    let mut inside = false;
    let mut prev = last;
    for &q in w.left.points.iter().chain(w.right.points.iter().rev()) {
        if (q[1] > p[1]) != (prev[1] > p[1])
            && p[0] < q[0] + (p[1] - q[1]) / (prev[1] - q[1]) * (prev[0] - q[0])
        {
            inside = !inside;
        }
        prev = q;
    }
    inside
}
