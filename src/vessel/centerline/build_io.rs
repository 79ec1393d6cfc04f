//! What the centerline builder takes and gives: the build options, the domain sides an end
//! can meet and where it meets them, the walls built and the report that `ibvessel geometry`
//! prints. Kept apart from `build.rs` so the checks can name them without importing the
//! builder that calls them.

use super::Placement;
use crate::vessel::geometry::WallCurve;
use crate::vessel::shape::VesselLayout;

/// A domain side.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DomainSide {
    West,
    East,
    South,
    North,
}

impl DomainSide {
    pub const ALL: [DomainSide; 4] = [Self::West, Self::East, Self::South, Self::North];
    /// Outward unit normal.
    pub fn outward(self) -> [f64; 2] {
        match self {
            Self::West => [-1.0, 0.0],
            Self::East => [1.0, 0.0],
            Self::South => [0.0, -1.0],
            Self::North => [0.0, 1.0],
        }
    }
    /// Distance of p inside the side (negative outside); `domain` = [[x0, x1], [y0, y1]].
    pub fn inside_distance(self, p: [f64; 2], domain: [[f64; 2]; 2]) -> f64 {
        match self {
            Self::West => p[0] - domain[0][0],
            Self::East => domain[0][1] - p[0],
            Self::South => p[1] - domain[1][0],
            Self::North => domain[1][1] - p[1],
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Self::West => "west",
            Self::East => "east",
            Self::South => "south",
            Self::North => "north",
        }
    }
}

/// Everything the builder needs besides the centerline.
#[derive(Clone, Debug, PartialEq)]
pub struct BuildOptions {
    /// Lagrangian spacing along the walls (cm).
    pub ds: f64,
    /// Mesh width (cm).
    pub h: f64,
    /// [[x0, x1], [y0, y1]] (cm).
    pub domain: [[f64; 2]; 2],
    pub layout: VesselLayout,
    pub placement: Placement,
    pub radius_scale: f64,
    /// Length of the straight compliant extension at each end (cm).
    pub extend_ends: f64,
    /// Half the kernel support in cells (2 for the 4-point kernels): how far a wall point's
    /// spreading reaches.
    pub reach_cells: f64,
    /// Periodic box: length of the stiff bridge at each end, next to the artery (cm); the
    /// rest of the end's anchor, towards the wrap, is a soft reservoir wall, as in the
    /// built-in vessel (src/vessel/geometry.rs). Ignored by the open layout.
    pub bridge_length: f64,
}

/// Where one end of the vessel meets the domain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EndPlacement {
    pub side: DomainSide,
    /// Lumen centre on the side, and its half-width (the end radius, cm).
    pub center: [f64; 2],
    pub half_width: f64,
    /// Length of the anchor from the end to the side (cm).
    pub anchor_length: f64,
    /// The stiff part of the anchor next to the artery (the driving region's lumen, cm): the
    /// whole anchor in the open layout, at most `BuildOptions::bridge_length` in the box.
    pub bridge_length: f64,
}

/// Numbers `ibvessel geometry` prints.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GeometryReport {
    /// Centerline length, anchors and extensions included (cm).
    pub length: f64,
    pub file_points: usize,
    pub wall_points: [usize; 2],
    /// Mean and extreme spacings along both walls (cm).
    pub spacing: [f64; 3],
    /// Smallest radius of curvature over the local radius, and where (cm along the spline).
    pub min_curvature_ratio: f64,
    pub min_curvature_at: f64,
    pub min_radius: f64,
    /// Narrowest wall-to-wall gap, and wall-to-side gap (to the sides no end meets), in cells.
    pub wall_gap_cells: f64,
    pub side_gap_cells: f64,
}

/// The built vessel: the walls the structures layer turns into immersed curves.
#[derive(Clone, Debug, PartialEq)]
pub struct CenterlineWalls {
    pub left: WallCurve,
    pub right: WallCurve,
    pub ds: f64,
    /// The placed centerline, resampled at ds (anchors and extensions included).
    pub centerline: Vec<[f64; 2]>,
    /// Upstream (first point) and downstream (last point) ends.
    pub ends: [EndPlacement; 2],
    /// Extra per-point columns at every wall point: (name, [left values, right values]),
    /// linear in the chord parameter, constant along extensions and anchors.
    pub columns: Vec<(String, [Vec<f64>; 2])>,
    /// The placed centerline half-way along the file's span (where the probes and the mid
    /// cross-section go).
    pub mid: CenterlineMid,
    pub warnings: Vec<String>,
    pub report: GeometryReport,
}

/// The placed centerline at one point: position, unit tangent (first end to last), radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CenterlineMid {
    pub p: [f64; 2],
    pub tangent: [f64; 2],
    pub r: f64,
}
