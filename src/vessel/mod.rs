//! The paper's two-dimensional vessel (Fig. 2): reference wall curves, their segments, the
//! driving and probe regions, and custom centerline vessels. Pure geometry: the solver turns
//! these points into immersed-boundary markers with per-segment coefficients.
//!
//! Layout (docs/model.md A3): domain [−2, 2] × [0, 16] cm, periodic; blood flows from the top
//! (y = 16) down. Artery y ∈ [3, 13], rigid bridges [13, 14] and [2, 3], soft reservoir walls
//! over the remaining 4 cm through the periodic wrap. See [`geometry`] for the sketch.

pub mod centerline;
pub mod geometry;

pub mod regions;
pub mod shape;

pub use centerline::{
    build_walls as build_centerline_walls, load as load_centerline, CenterlineWalls,
};
pub use geometry::{build_walls, SegmentKind, VesselWalls, WallCurve};
pub use regions::{build_regions, CrossSection, DrivingRegion, Rect, RegionSpec, VesselRegions};
pub use shape::{Side, VesselLayout, VesselSpec, WallShape};

/// Bad vessel input: every variant names where it came from.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum VesselError {
    /// A scene key out of range.
    #[error("{key} = {}: {reason}", crate::units::compact(*value))]
    InvalidSpec {
        key: String,
        value: f64,
        reason: String,
    },
    /// A centerline file problem; `line` is 1-based (0: the file as a whole).
    #[error("{file}{}{}: {message}", line_suffix(*line), column.as_ref().map(|c| format!(" (column {c})")).unwrap_or_default())]
    Centerline {
        file: String,
        line: usize,
        column: Option<String>,
        message: String,
    },
    /// A `[vessel]` key whose value does not suit the centerline file (placement, layout,
    /// units, the radius keys); `key` is its path under `vessel.`, so the scene layer can
    /// report the key's own line (or the `--set` that gave it), not the file's as a column.
    #[error("{file}: vessel.{key}{}{message}", if message.starts_with('=') { " " } else { ": " })]
    CenterlineKey {
        file: String,
        key: String,
        message: String,
    },
}

/// `:LINE`, or nothing for a problem with the file as a whole (line 0).
fn line_suffix(line: usize) -> String {
    if line == 0 {
        String::new()
    } else {
        format!(":{line}")
    }
}

/// Walls and regions of one vessel on a grid of mesh width h.
#[derive(Clone, Debug, PartialEq)]
pub struct Vessel {
    pub spec: VesselSpec,
    pub walls: VesselWalls,
    pub regions: VesselRegions,
    /// The built centerline vessel (ends, per-point columns, ...) when the spec has a file.
    pub centerline: Option<CenterlineWalls>,
}

impl Vessel {
    /// Builds everything; ds = `spec.ds` or h/2.
    pub fn build(spec: &VesselSpec, regions: &RegionSpec, h: f64) -> Result<Self, VesselError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(VesselError::InvalidSpec {
                key: "domain.h".into(),
                value: h,
                reason: "mesh width must be finite and > 0".into(),
            });
        }
        let reach = centerline::scene::DEFAULT_REACH_CELLS;
        let Some(built) = centerline::scene_walls(spec, h, reach) else {
            return Ok(Self {
                spec: spec.clone(),
                walls: build_walls(spec, spec.spacing(h))?,
                regions: build_regions(spec, regions, h)?,
                centerline: None,
            });
        };
        let w = built?;
        let domain = [
            [-spec.domain_half_width, spec.domain_half_width],
            [0.0, spec.domain_length],
        ];
        Ok(Self {
            spec: spec.clone(),
            walls: VesselWalls {
                left: w.left.clone(),
                right: w.right.clone(),
                ds: w.ds,
            },
            regions: centerline::regions::centerline_regions(&w, regions, h, domain)?,
            centerline: Some(w),
        })
    }

    /// Whether p lies inside the reference lumen (between the walls).
    pub fn in_lumen(&self, p: [f64; 2]) -> bool {
        match &self.centerline {
            Some(w) => centerline::regions::in_lumen(w, p),
            None => {
                let (l, r) = (
                    self.spec.wall_x(Side::Left, p[1]),
                    self.spec.wall_x(Side::Right, p[1]),
                );
                p[0] > l && p[0] < r
            }
        }
    }
}
