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
            },
        )
    }))
}

/// Lumen [centre x, half-width] at the north (inlet) and south (outlet) sides of an open
/// centerline vessel. The open boundary layer places its inlet on the north side and its
/// outlets on the south side; a vessel whose ends meet other sides is refused here with a
/// message saying so.
pub fn open_lumens(
    spec: &VesselSpec,
    h: f64,
    reach_cells: f64,
) -> Option<Result<[[f64; 2]; 2], VesselError>> {
    let walls = scene_walls(spec, h, reach_cells)?;
    Some(walls.and_then(|w| {
        let [a, b] = w.ends;
        if a.side != DomainSide::North || b.side != DomainSide::South {
            return Err(VesselError::Centerline {
                file: spec.centerline.clone().unwrap_or_default(),
                line: 0,
                column: Some("layout".into()),
                message: format!(
                    "the first end meets the {} side and the last the {} side; the open boundaries take the inlet on north and the outlets on south so far: rotate the vessel (placement.rotate) or reverse the file",
                    a.side.name(),
                    b.side.name()
                ),
            });
        }
        Ok([[a.center[0], a.half_width], [b.center[0], b.half_width]])
    }))
}
