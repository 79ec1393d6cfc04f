//! Which boundary faces of the two sides the vessel's ends meet an open vessel gives to its
//! inlet, outlets and open exterior. Pure geometry. The built-in vessel's inlet is on the north
//! side and its outlet on the south; a centerline vessel's ends may meet any two different
//! sides (the first end is the inlet, the last the outlets).
//!
//! ```text
//!  inlet side:   exterior (open) | stub | inlet across the lumen | stub | exterior (open)
//!  outlet side:  exterior (open) | stub | outlet(s) ............ | stub | exterior (open)
//! ```
//!
//! Faces are indexed along their side (x on south and north, y on west and east). The inlet's
//! faces are those overlapping (c − R, c + R) at the side, so the profile, which vanishes at
//! ±R, is carried entirely by them. A no-slip stub of `gap` faces on each side
//! of the lumen continues the wall to the boundary. No *pressure* face may lie within the wall
//! end's kernel reach (half the support, 2h for the 4-point kernels): the end points' stencils
//! are clamped at the side, so a flow in the first rows of cells that they cannot see exists,
//! and a pressure face within reach drives the lumen–tissue pressure difference through it
//! (measured: 172 cm²/s through the exterior with the outlet's first face 0.03 cm from the wall
//! end, docs/boundaries.md). The outlets therefore keep the reach from the wall on the lumen
//! side, and the stub must be at least as wide on the tissue side.

/// Where the open vessel's code finds the faces along a side (one home: `grid`).
pub use crate::grid::side_axis;
use crate::grid::{Grid, Side};
use crate::vessel::centerline::DomainSide;
use crate::vessel::shape::{Side as WallSide, VesselSpec};
use std::ops::Range;

/// Face ranges (indices along their side) on the inlet's and the outlets' sides.
#[derive(Clone, Debug, PartialEq)]
pub struct OpenFaces {
    /// The side the inlet (the first end) meets: north for the built-in vessel.
    pub inlet_side: Side,
    /// The side the outlets (the last end) meet: south for the built-in vessel.
    pub outlet_side: Side,
    /// Lumen centre (along the side) and half-width at the inlet side.
    pub inlet_lumen: [f64; 2],
    /// Lumen centre (along the side) and half-width at the outlet side.
    pub outlet_lumen: [f64; 2],
    pub inlet: Range<usize>,
    /// One range per outlet, in the scene's order.
    pub outlets: Vec<Range<usize>>,
    /// Open exterior faces of the inlet side, then of the outlet side (at most two ranges each).
    pub exterior_inlet: Vec<Range<usize>>,
    pub exterior_outlet: Vec<Range<usize>>,
}

impl OpenFaces {
    /// Every open exterior range with its side: the inlet side's first.
    pub fn exterior(&self) -> impl Iterator<Item = (Side, &Range<usize>)> {
        let at = |side: Side| move |r| (side, r);
        self.exterior_inlet
            .iter()
            .map(at(self.inlet_side))
            .chain(self.exterior_outlet.iter().map(at(self.outlet_side)))
    }
}

/// The two end points of the faces `range` on `side`.
pub fn face_segment(grid: &Grid, side: Side, range: &Range<usize>) -> [[f64; 2]; 2] {
    let (lo, h, _) = side_axis(grid, side);
    let (a, b) = (lo + range.start as f64 * h, lo + range.end as f64 * h);
    match side {
        Side::South => [[a, grid.y0], [b, grid.y0]],
        Side::North => [[a, grid.y1()], [b, grid.y1()]],
        Side::West => [[grid.x0, a], [grid.x0, b]],
        Side::East => [[grid.x1(), a], [grid.x1(), b]],
    }
}

/// The grid's name for a centerline end's side.
pub fn grid_side(side: DomainSide) -> Side {
    match side {
        DomainSide::West => Side::West,
        DomainSide::East => Side::East,
        DomainSide::South => Side::South,
        DomainSide::North => Side::North,
    }
}

fn lumen_at(spec: &VesselSpec, y: f64) -> [f64; 2] {
    let (l, r) = (
        spec.wall_x(WallSide::Left, y),
        spec.wall_x(WallSide::Right, y),
    );
    [0.5 * (l + r), 0.5 * (r - l)]
}

/// A side and the lumen [centre along it, half-width] where the vessel meets it.
type SideLumen = (Side, [f64; 2]);

/// The inlet's and the outlets' sides with the lumen [centre along the side, half-width] there:
/// north and south for the built-in vessel, where a centerline's ends meet for a custom one.
fn open_ends(
    spec: &VesselSpec,
    h: f64,
    reach_cells: f64,
) -> Result<[SideLumen; 2], (String, String)> {
    Ok(
        match crate::vessel::centerline::open_lumens(spec, h, reach_cells) {
            Some(lumens) => lumens
                .map_err(|e| ("vessel.centerline".to_string(), e.to_string()))?
                .map(|(side, lumen)| (grid_side(side), lumen)),
            None => [
                (Side::North, lumen_at(spec, spec.domain_length)),
                (Side::South, lumen_at(spec, 0.0)),
            ],
        },
    )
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
    grid: &Grid,
    outlets: &[Option<(f64, f64)>],
    gap_cells: f64,
    reach_cells: f64,
) -> Result<OpenFaces, (String, String)> {
    if gap_cells < reach_cells {
        return Err((
            "exterior.gap_cells".into(),
            format!(
                "a no-slip stub of {} cells does not cover the wall's kernel reach, {reach_cells} cells (an open face within it lets the lumen pressure leak around the wall end)",
                crate::units::compact(gap_cells)
            ),
        ));
    }
    let [(inlet_side, inlet_lumen), (outlet_side, outlet_lumen)] =
        open_ends(spec, grid.hx, reach_cells)?;
    let (x0_in, h_in, n_in) = side_axis(grid, inlet_side);
    let (x0, h, nx) = side_axis(grid, outlet_side);
    let inlet = overlapping(
        x0_in,
        h_in,
        n_in,
        inlet_lumen[0] - inlet_lumen[1],
        inlet_lumen[0] + inlet_lumen[1],
    );
    let south = overlapping(
        x0,
        h,
        nx,
        outlet_lumen[0] - outlet_lumen[1],
        outlet_lumen[0] + outlet_lumen[1],
    );
    // Outlet faces lie inside the lumen by the wall's reach (module docs). Merely overlapping
    // faces let half the mean flow bypass the outlet at h = 1/8; faces wholly inside the lumen
    // but within the reach let the full lumen pressure through the end points' blind rows.
    let [c, r] = outlet_lumen;
    let reach = reach_cells * h;
    let south_inside = inside(x0, h, nx, c - r + reach, c + r - reach);
    let gap = gap_cells.ceil().max(0.0) as usize;
    let exterior = |lumen: &Range<usize>, n: usize| -> Vec<Range<usize>> {
        let mut out = Vec::new();
        if lumen.start > gap {
            out.push(0..lumen.start - gap);
        }
        // Saturating: a gap of 1e300 cells casts to usize::MAX, which must not wrap.
        if lumen.end.saturating_add(gap) < n {
            out.push(lumen.end + gap..n);
        }
        out
    };
    let (exterior_inlet, exterior_outlet) = (exterior(&inlet, n_in), exterior(&south, nx));
    if exterior_inlet.is_empty() || exterior_outlet.is_empty() {
        return Err((
            "exterior.gap_cells".into(),
            format!(
                "a no-slip stub of {} cells leaves no open exterior face beside the lumen: the tissue could not give way",
                crate::units::compact(gap_cells)
            ),
        ));
    }
    let axis = (x0, h, nx);
    let ranges = outlet_ranges(outlets, axis, &south_inside, outlet_side)?;
    Ok(OpenFaces {
        inlet_side,
        outlet_side,
        inlet_lumen,
        outlet_lumen,
        inlet,
        outlets: ranges,
        exterior_inlet,
        exterior_outlet,
    })
}

/// The outlets' face ranges on the outlet side (axis origin, spacing, count): each within
/// `south_inside` (the lumen less the wall's reach), at least one face, none overlapping.
fn outlet_ranges(
    outlets: &[Option<(f64, f64)>],
    (x0, h, nx): (f64, f64, usize),
    south_inside: &Range<usize>,
    outlet_side: Side,
) -> Result<Vec<Range<usize>>, (String, String)> {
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
                    "the outlet must hold at least one face, all within {} ∈ [{}, {}] cm on the {} side (the lumen less the wall's kernel reach)",
                    if outlet_side.normal_is_x() { "y" } else { "x" },
                    x0 + south_inside.start as f64 * h,
                    x0 + south_inside.end as f64 * h,
                    outlet_side.name()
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
    Ok(ranges)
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
        let grid = Grid::new([-2.0, 2.0], [0.0, 12.0], [32, 96], [false, false]);
        let f = open_faces(&spec, &grid, &[None], 3.0, 2.0).unwrap();
        assert_eq!((f.inlet_side, f.outlet_side), (Side::North, Side::South));
        // R_up = 0.925: faces overlapping (−0.925, 0.925) are 8..24 (x from −1 to 1).
        assert_eq!(f.inlet, 8..24);
        assert_eq!(f.exterior_inlet, vec![0..5, 27..32]);
        // R_dw = 0.78 less the reach 2h = 0.25: faces wholly inside [−0.53, 0.53] are 12..20
        // (x from −0.5 to 0.5); the stub counts from the faces overlapping the lumen, 9..23.
        assert_eq!(f.outlets, vec![12..20]);
        assert_eq!(f.exterior_outlet, vec![0..6, 26..32]);
        assert!(open_faces(&spec, &grid, &[None], 9.0, 2.0).is_err());
        // A stub narrower than the kernel's reach is refused.
        let err = open_faces(&spec, &grid, &[None], 1.0, 2.0).unwrap_err();
        assert_eq!(err.0, "exterior.gap_cells");
        let two = [Some((-0.5, 0.0)), Some((0.0, 0.5))];
        let f = open_faces(&spec, &grid, &two, 3.0, 2.0).unwrap();
        assert_eq!(f.outlets, vec![12..16, 16..20]);
        // An outlet reaching into the wall's reach is refused.
        let wide = [Some((-0.75, 0.75))];
        assert!(open_faces(&spec, &grid, &wide, 3.0, 2.0).is_err());
        // The 2-point kernel reaches one cell: the outlet may come closer.
        let f = open_faces(&spec, &grid, &[None], 3.0, 1.0).unwrap();
        assert_eq!(f.outlets, vec![11..21]);
    }
}
