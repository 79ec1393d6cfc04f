//! Which boundary faces of the upstream (north) and downstream (south) sides an open vessel
//! gives to its inlet, outlets and open exterior. Pure geometry.
//!
//! ```text
//!  north:  exterior (open) | stub | inlet across the lumen | stub | exterior (open)
//!  south:  exterior (open) | stub | outlet(s) ............ | stub | exterior (open)
//! ```
//!
//! The lumen's faces are those overlapping (x_c − R, x_c + R) at the side, so the profile,
//! which vanishes at ±R, is carried entirely by them. A no-slip stub of `gap` faces on each side
//! of the lumen continues the wall to the boundary: the wall's kernel support (±2h) then lies
//! on faces with the wall's own (zero) velocity, not on open ones.

use super::shape::{Side as WallSide, VesselSpec};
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

/// The faces; `outlets[k]` is the k-th outlet's `(from, to)` or `None` for the whole lumen.
/// Errors are messages for the scene key they name.
pub fn open_faces(
    spec: &VesselSpec,
    x0: f64,
    h: f64,
    nx: usize,
    outlets: &[Option<(f64, f64)>],
    gap_cells: f64,
) -> Result<OpenFaces, (String, String)> {
    let inlet_lumen = lumen_at(spec, spec.domain_length);
    let outlet_lumen = lumen_at(spec, 0.0);
    let lumen_faces = |[c, r]: [f64; 2]| overlapping(x0, h, nx, c - r, c + r);
    let inlet = lumen_faces(inlet_lumen);
    let south = lumen_faces(outlet_lumen);
    // Outlet faces lie wholly inside the lumen: a pressure face straddling the wall would hold
    // the lumen pressure on the tissue side of the wall end and drive a leak around it
    // (measured: half the mean flow bypassed the outlet at h = 1/8 before this).
    let [c, r] = outlet_lumen;
    let south_inside = inside(x0, h, nx, c - r, c + r);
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
                    "the outlet must hold at least one face within the lumen's faces x ∈ [{}, {}] cm",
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
        let f = open_faces(&spec, -2.0, 0.125, 32, &[None], 3.0).unwrap();
        // R_up = 0.925: faces overlapping (−0.925, 0.925) are 8..24 (x from −1 to 1).
        assert_eq!(f.inlet, 8..24);
        assert_eq!(f.exterior_north, vec![0..5, 27..32]);
        // R_dw = 0.78: faces wholly inside [−0.78, 0.78] are 10..22 (x from −0.75 to 0.75);
        // the stub counts from the faces overlapping the lumen, 9..23.
        assert_eq!(f.outlets, vec![10..22]);
        assert_eq!(f.exterior_south, vec![0..6, 26..32]);
        assert!(open_faces(&spec, -2.0, 0.125, 32, &[None], 9.0).is_err());
        let two = [Some((-0.75, 0.0)), Some((0.0, 0.75))];
        let f = open_faces(&spec, -2.0, 0.125, 32, &two, 3.0).unwrap();
        assert_eq!(f.outlets, vec![10..16, 16..22]);
        let wide = [Some((-0.78, 0.78))];
        assert!(open_faces(&spec, -2.0, 0.125, 32, &wide, 3.0).is_ok());
    }
}
