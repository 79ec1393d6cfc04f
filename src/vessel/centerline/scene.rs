//! The scene's `[vessel] centerline = "PATH"`: the one place the model and structures layers
//! call to turn a scene's centerline keys into walls and end placements.

use super::build::{build_walls, BuildOptions, CenterlineWalls, DomainSide};
use super::{load, LoadOptions};
use crate::vessel::shape::VesselSpec;
use crate::vessel::VesselError;

/// Kernel reach (half support, cells) assumed where the caller does not know the kernel: the
/// 4-point kernels' (the scene default, `peskin4`).
pub const DEFAULT_REACH_CELLS: f64 = 2.0;

/// Walls of the scene's centerline vessel on a grid of mesh width h (domain [−w, w] × [0, L]
/// from the spec), or `None` if the spec has no centerline. `reach_cells` is the kernel's half
/// support.
pub fn scene_walls(
    spec: &VesselSpec,
    h: f64,
    reach_cells: f64,
) -> Option<Result<CenterlineWalls, VesselError>> {
    let path = spec.centerline.as_ref()?;
    let options = LoadOptions {
        units: spec.units,
        radius: spec.centerline_radius,
        radius_table: spec.centerline_radius_table.clone(),
    };
    Some(load(path, &options).and_then(|c| {
        build_walls(
            &c,
            &BuildOptions {
                ds: spec.spacing(h),
                h,
                domain: [
                    [-spec.domain_half_width, spec.domain_half_width],
                    [0.0, spec.domain_length],
                ],
                layout: spec.layout,
                placement: spec.placement.clone(),
                radius_scale: spec.radius_scale,
                extend_ends: spec.extend_ends,
                reach_cells,
                bridge_length: spec.bridge_length,
            },
        )
    }))
}

/// The side an open vessel's end meets, and the lumen's [centre along the side, half-width].
pub type OpenEnd = (DomainSide, [f64; 2]);

/// The side each end of an open centerline vessel meets, with the lumen's [centre along the
/// side (x on south and north, y on west and east), half-width] there: the first end is the
/// inlet, the last the outlets. The two ends must meet different sides (the open boundaries
/// give each side one role); two ends on one side are refused here with a message saying so.
pub fn open_lumens(
    spec: &VesselSpec,
    h: f64,
    reach_cells: f64,
) -> Option<Result<[OpenEnd; 2], VesselError>> {
    let walls = scene_walls(spec, h, reach_cells)?;
    Some(walls.and_then(|w| {
        let [a, b] = w.ends;
        if a.side == b.side {
            // The file's course (or its placement) is at fault, not a key: a file error.
            return Err(super::err(
                spec.centerline.as_deref().unwrap_or_default(),
                0,
                None,
                format!(
                    "both ends meet the {} side; the open layout takes the inlet (the first end) and the outlets (the last end) on two different sides: turn one end towards another side (placement.rotate, extend_ends, or a straight run at the end of the file)",
                    a.side.name()
                ),
            ));
        }
        let along = |e: &super::build::EndPlacement| match e.side {
            DomainSide::West | DomainSide::East => e.center[1],
            DomainSide::South | DomainSide::North => e.center[0],
        };
        Ok([
            (a.side, [along(&a), a.half_width]),
            (b.side, [along(&b), b.half_width]),
        ])
    }))
}
