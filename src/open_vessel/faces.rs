//! Which boundary faces of the upstream (north) and downstream (south) sides an open vessel
//! gives to its inlet, outlets and open exterior. Pure geometry.
//!
//! ```text
//!  north:  exterior (open) | stub | inlet across the lumen | stub | exterior (open)
//!  south:  exterior (open) | stub | outlet(s) ............ | stub | exterior (open)
//! ```
//!
//! The inlet's faces are those overlapping (x_c − R, x_c + R) at the side, so the profile,
//! which vanishes at ±R, is carried entirely by them. A no-slip stub of `gap` faces on each side
//! of the lumen continues the wall to the boundary. No *pressure* face may lie within the wall
//! end's kernel reach (half the support, 2h for the 4-point kernels): the end points' stencils
//! are clamped at the side, so a flow in the first rows of cells that they cannot see exists,
//! and a pressure face within reach drives the lumen–tissue pressure difference through it
//! (measured: 172 cm²/s through the exterior with the outlet's first face 0.03 cm from the wall
//! end, docs/boundaries.md). The outlets therefore keep the reach from the wall on the lumen
//! side, and the stub must be at least as wide on the tissue side.

use crate::vessel::shape::{Side as WallSide, VesselSpec};
use std::ops::Range;

/// Face ranges (indices along x) on the north and south sides.
#[derive(Clone, Debug, PartialEq)]
pub struct OpenFaces {
    /// Lumen centre and half-width at the upstream side (y = domain_length).
    pub inlet_lumen: [f64; 2],
    /// Lumen centre and half-width at the downstream side (y = 0).
    pub outlet_lumen: [f64; 2],
    pub inlet: Range<usize>,
    /// One range per outlet, in the scene's order.
    pub outlets: Vec<Range<usize>>,
    /// Open exterior faces, north then south (at most two ranges each).
    pub exterior_north: Vec<Range<usize>>,
    pub exterior_south: Vec<Range<usize>>,
}

fn lumen_at(spec: &VesselSpec, y: f64) -> [f64; 2] {
    let (l, r) = (
        spec.wall_x(WallSide::Left, y),
        spec.wall_x(WallSide::Right, y),
    );
    [0.5 * (l + r), 0.5 * (r - l)]
}

/// Faces lying entirely within [a, b].
fn inside(x0: f64, h: f64, n: usize, a: f64, b: f64) -> Range<usize> {
    let eps = 1e-9;
    let first = ((a - x0) / h - eps).ceil().max(0.0) as usize;
    let end = (((b - x0) / h + eps).floor().max(0.0) as usize).min(n);
    first..end.max(first)
}

/// Faces overlapping the open interval (a, b).
fn overlapping(x0: f64, h: f64, n: usize, a: f64, b: f64) -> Range<usize> {
    let first = ((a - x0) / h).floor().max(0.0) as usize;
    let end = (((b - x0) / h).ceil().max(0.0) as usize).min(n);
    first..end.max(first)
}

/// The faces; `outlets[k]` is the k-th outlet's `(from, to)` or `None` for the whole lumen
/// less the wall's reach; `reach_cells` is the kernel's half support. Errors are messages for
/// the scene key they name.
pub fn open_faces(
    spec: &VesselSpec,
    x0: f64,
    h: f64,
    nx: usize,
    outlets: &[Option<(f64, f64)>],
    gap_cells: f64,
    reach_cells: f64,
) -> Result<OpenFaces, (String, String)> {
    if gap_cells < reach_cells {
        return Err((
            "exterior.gap_cells".into(),
            format!(
                "= {gap_cells}: the no-slip stub must cover the wall's kernel reach, {reach_cells} cells (an open face within it lets the lumen pressure leak around the wall end)"
            ),
        ));
    }
    let [inlet_lumen, outlet_lumen] =
        match crate::vessel::centerline::open_lumens(spec, h, reach_cells) {
            Some(lumens) => lumens.map_err(|e| ("vessel.centerline".to_string(), e.to_string()))?,
            None => [lumen_at(spec, spec.domain_length), lumen_at(spec, 0.0)],
        };
    let lumen_faces = |[c, r]: [f64; 2]| overlapping(x0, h, nx, c - r, c + r);
    let inlet = lumen_faces(inlet_lumen);
    let south = lumen_faces(outlet_lumen);
    // Outlet faces lie inside the lumen by the wall's reach (module docs). Merely overlapping
    // faces let half the mean flow bypass the outlet at h = 1/8; faces wholly inside the lumen
    // but within the reach let the full lumen pressure through the end points' blind rows.
    let [c, r] = outlet_lumen;
    let reach = reach_cells * h;
    let south_inside = inside(x0, h, nx, c - r + reach, c + r - reach);
    let gap = gap_cells.ceil().max(0.0) as usize;
    let exterior = |lumen: &Range<usize>| -> Vec<Range<usize>> {
        let mut out = Vec::new();
        if lumen.start > gap {
            out.push(0..lumen.start - gap);
        }
        if lumen.end + gap < nx {
            out.push(lumen.end + gap..nx);
        }
        out
    };
    let (exterior_north, exterior_south) = (exterior(&inlet), exterior(&south));
    if exterior_north.is_empty() || exterior_south.is_empty() {
        return Err((
            "exterior.gap_cells".into(),
            format!(
                "no open exterior face is left beside the lumen with a {gap}-cell stub: the tissue could not give way"
            ),
        ));
    }
    let mut ranges: Vec<Range<usize>> = Vec::new();
    for (k, o) in outlets.iter().enumerate() {
        let range = match o {
            None => south_inside.clone(),
            Some((a, b)) => crate::scene::validate::segment_faces(x0, h, nx, *a, *b),
        };
        if range.is_empty() || range.start < south_inside.start || range.end > south_inside.end {
            return Err((
                format!("outlets.{k}.from"),
                format!(
                    "the outlet must hold at least one face, all within x ∈ [{}, {}] cm (the lumen less the wall's kernel reach)",
                    x0 + south_inside.start as f64 * h,
                    x0 + south_inside.end as f64 * h
                ),
            ));
        }
        if let Some(j) = ranges
            .iter()
            .position(|r| r.start < range.end && range.start < r.end)
        {
            return Err((
                format!("outlets.{k}.from"),
                format!("overlaps outlets.{j}: expected non-overlapping outlets"),
            ));
        }
        ranges.push(range);
    }
    Ok(OpenFaces {
        inlet_lumen,
        outlet_lumen,
        inlet,
        outlets: ranges,
        exterior_north,
        exterior_south,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lumen_stub_and_exterior_tile_the_sides() {
        let spec = VesselSpec {
            layout: crate::vessel::VesselLayout::Open,
            artery_bottom_y: 1.0,
            artery_top_y: 11.0,
            domain_length: 12.0,
            ..VesselSpec::default()
        };
        let f = open_faces(&spec, -2.0, 0.125, 32, &[None], 3.0, 2.0).unwrap();
        // R_up = 0.925: faces overlapping (−0.925, 0.925) are 8..24 (x from −1 to 1).
        assert_eq!(f.inlet, 8..24);
        assert_eq!(f.exterior_north, vec![0..5, 27..32]);
        // R_dw = 0.78 less the reach 2h = 0.25: faces wholly inside [−0.53, 0.53] are 12..20
        // (x from −0.5 to 0.5); the stub counts from the faces overlapping the lumen, 9..23.
        assert_eq!(f.outlets, vec![12..20]);
        assert_eq!(f.exterior_south, vec![0..6, 26..32]);
        assert!(open_faces(&spec, -2.0, 0.125, 32, &[None], 9.0, 2.0).is_err());
        // A stub narrower than the kernel's reach is refused.
        let err = open_faces(&spec, -2.0, 0.125, 32, &[None], 1.0, 2.0).unwrap_err();
        assert_eq!(err.0, "exterior.gap_cells");
        let two = [Some((-0.5, 0.0)), Some((0.0, 0.5))];
        let f = open_faces(&spec, -2.0, 0.125, 32, &two, 3.0, 2.0).unwrap();
        assert_eq!(f.outlets, vec![12..16, 16..20]);
        // An outlet reaching into the wall's reach is refused.
        let wide = [Some((-0.75, 0.75))];
        assert!(open_faces(&spec, -2.0, 0.125, 32, &wide, 3.0, 2.0).is_err());
        // The 2-point kernel reaches one cell: the outlet may come closer.
        let f = open_faces(&spec, -2.0, 0.125, 32, &[None], 3.0, 1.0).unwrap();
        assert_eq!(f.outlets, vec![11..21]);
    }
}
