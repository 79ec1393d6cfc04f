//! Driving regions Ω_up, Ω_dw (Eq. 15–16), probe rectangles Ω_in, Ω_ex (Eq. 17, A9), and the
//! artery's middle cross-section where diameter and v_mid are measured.
//!
//! * Ω_up / Ω_dw fill the lumen between the rigid bridges (y ∈ [13, 14] and [2, 3] by default),
//!   wall to wall by default (`wall_clearance_cells` = 0). An undriven band next to the bridge
//!   is a leak: the pressure jump the region holds (≈ the transmural pressure) drives a return
//!   flow through it, which short-circuits the pump. Measured on the 64×256 normal artery
//!   (docs/model.md A4): with a 3h band the flux through Ω_up was 77% of the desired one and
//!   the transmural pressure stayed below 2 mmHg; wall to wall, 98.6% and the pressure builds.
//!   Forcing the fluid next to the bridge towards g = 0 does not fight the wall: both ask for
//!   rest there. The profile g(x) = 1 − ((x − x_c)/R_Ω)² is still referred to the full lumen half-width
//!   R_Ω (it vanishes at the wall), so the flux of the desired profile is (4/3) R_Ω v_center.
//! * Ω_in is centred on the lumen at the mid cross-section (y = 8 ± 0.5), at most 0.4 cm half
//!   wide and at least `probe_clearance` inside the reference wall over its whole height; Ω_ex
//!   is a pair of rectangles in the tissue at |x| ∈ [1.2, 1.8], pushed outward if a bulging wall
//!   comes closer than `probe_ex_clearance` (which includes room for the wall's excursion).

use super::shape::{samples, Side, VesselSpec};
use super::VesselError;
use serde::{Deserialize, Serialize};

/// An axis-aligned rectangle [x0, x1] × [y0, y1] in cm.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Rect {
    pub x: [f64; 2],
    pub y: [f64; 2],
}

impl Rect {
    pub fn contains(&self, p: [f64; 2]) -> bool {
        (self.x[0]..=self.x[1]).contains(&p[0]) && (self.y[0]..=self.y[1]).contains(&p[1])
    }
    pub fn area(&self) -> f64 {
        (self.x[1] - self.x[0]) * (self.y[1] - self.y[0])
    }
    pub fn center(&self) -> [f64; 2] {
        [0.5 * (self.x[0] + self.x[1]), 0.5 * (self.y[0] + self.y[1])]
    }
    /// Euclidean distance from the rectangle (0 inside) to a point.
    pub fn distance_to(&self, p: [f64; 2]) -> f64 {
        let dx = (self.x[0] - p[0]).max(p[0] - self.x[1]).max(0.0);
        let dy = (self.y[0] - p[1]).max(p[1] - self.y[1]).max(0.0);
        dx.hypot(dy)
    }
}

/// A driving region with its parabolic profile.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DrivingRegion {
    /// Where f₀ = α(u₀ − u) acts.
    pub rect: Rect,
    /// Lumen centre x_c and half-width R_Ω that the profile refers to.
    pub x_center: f64,
    pub half_width: f64,
}

impl DrivingRegion {
    /// g(x) = 1 − ((x − x_c)/R_Ω)², clipped at 0 outside the lumen.
    pub fn profile(&self, x: f64) -> f64 {
        let z = (x - self.x_center) / self.half_width;
        (1.0 - z * z).max(0.0)
    }
    /// Flux (4/3) R_Ω v_c of the desired profile across the lumen [cm²/s].
    pub fn flux(&self, v_center: f64) -> f64 {
        4.0 / 3.0 * self.half_width * v_center
    }
    /// Centre velocity 3Q/(4R_Ω) that carries the flux q.
    pub fn center_velocity(&self, q: f64) -> f64 {
        0.75 * q / self.half_width
    }
}

/// The lumen at one height: wall positions, centre and half-width.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CrossSection {
    pub y: f64,
    pub x_left: f64,
    pub x_right: f64,
}

impl CrossSection {
    pub fn at(spec: &VesselSpec, y: f64) -> Self {
        Self {
            y,
            x_left: spec.wall_x(Side::Left, y),
            x_right: spec.wall_x(Side::Right, y),
        }
    }
    pub fn half_width(&self) -> f64 {
        0.5 * (self.x_right - self.x_left)
    }
    pub fn center(&self) -> f64 {
        0.5 * (self.x_right + self.x_left)
    }
    pub fn diameter(&self) -> f64 {
        self.x_right - self.x_left
    }
}

fn d_kernel_reach_cells() -> f64 {
    2.0
}
fn d_clearance_cells() -> f64 {
    0.0
}
fn d_probe_half_length() -> f64 {
    0.5
}
fn d_probe_in_half_width() -> f64 {
    0.4
}
fn d_probe_clearance() -> f64 {
    0.1
}
fn d_probe_ex_x() -> [f64; 2] {
    [1.2, 1.8]
}
fn d_probe_ex_clearance() -> f64 {
    0.3
}

/// Placement parameters of the regions (defaults: docs/model.md A9).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RegionSpec {
    /// Gap between a driving region and the bridge walls, in mesh widths h.
    #[serde(default = "d_clearance_cells")]
    pub wall_clearance_cells: f64,
    /// How far the walls' stencils reach, in mesh widths h (2: the 4-point kernels). In the
    /// periodic box a driving region starts this far from the artery's end, and its profile
    /// vanishes this far from the bridges, so that no wall point takes its velocity from faces
    /// driven to a nonzero speed: a driven face ignores the wall's force, so such a point is
    /// carried along the wall at the pump's speed (measured: docs/ib.md §8).
    #[serde(default = "d_kernel_reach_cells")]
    pub kernel_reach_cells: f64,
    /// Half-length in y of the probe rectangles, centred on the mid cross-section.
    #[serde(default = "d_probe_half_length")]
    pub probe_half_length: f64,
    /// Largest half-width of Ω_in.
    #[serde(default = "d_probe_in_half_width")]
    pub probe_in_half_width: f64,
    /// Smallest gap between Ω_in and the reference wall (cm).
    #[serde(default = "d_probe_clearance")]
    pub probe_clearance: f64,
    /// |x| range of the two Ω_ex rectangles.
    #[serde(
        default = "d_probe_ex_x",
        deserialize_with = "crate::scene::exact_array::array"
    )]
    pub probe_ex_x: [f64; 2],
    /// Smallest gap between Ω_ex and the reference wall (cm), room for the outward excursion.
    #[serde(default = "d_probe_ex_clearance")]
    pub probe_ex_clearance: f64,
}

impl RegionSpec {
    /// Every key in range (and the mesh width h); errors name the key.
    pub fn validate(&self, h: f64) -> Result<(), VesselError> {
        for (key, v) in [
            ("wall_clearance_cells", self.wall_clearance_cells),
            ("kernel_reach_cells", self.kernel_reach_cells),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(region_error(key, v, "must be finite and ≥ 0"));
            }
        }
        for (key, v) in [
            ("h", h),
            ("probe_half_length", self.probe_half_length),
            ("probe_in_half_width", self.probe_in_half_width),
            ("probe_clearance", self.probe_clearance),
            ("probe_ex_clearance", self.probe_ex_clearance),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(region_error(key, v, "must be finite and > 0"));
            }
        }
        for v in self.probe_ex_x {
            if !v.is_finite() {
                return Err(region_error("probe_ex_x", v, "must be finite"));
            }
        }
        Ok(())
    }
}

impl Default for RegionSpec {
    fn default() -> Self {
        Self {
            wall_clearance_cells: d_clearance_cells(),
            kernel_reach_cells: d_kernel_reach_cells(),
            probe_half_length: d_probe_half_length(),
            probe_in_half_width: d_probe_in_half_width(),
            probe_clearance: d_probe_clearance(),
            probe_ex_x: d_probe_ex_x(),
            probe_ex_clearance: d_probe_ex_clearance(),
        }
    }
}

/// All regions of one vessel.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VesselRegions {
    pub up: DrivingRegion,
    pub dw: DrivingRegion,
    pub probe_in: Rect,
    /// Left and right tissue rectangles (their union is Ω_ex).
    pub probe_ex: Vec<Rect>,
    pub mid: CrossSection,
}

impl VesselRegions {
    /// y of the artery's middle cross-section.
    pub fn mid_cross_section_y(&self) -> f64 {
        self.mid.y
    }
    /// Lumen half-width of the reference shape there.
    pub fn mid_half_width(&self) -> f64 {
        self.mid.half_width()
    }
}

fn region_error(key: &str, value: f64, reason: impl Into<String>) -> VesselError {
    VesselError::InvalidSpec {
        key: format!("regions.{key}"),
        value,
        reason: reason.into(),
    }
}

/// Places the regions for `spec` on a grid of mesh width `h`: the regions and probes of
/// Fig. 2, one after the other from the same geometry.
pub fn build_regions(
    spec: &VesselSpec,
    rs: &RegionSpec,
    h: f64,
) -> Result<VesselRegions, VesselError> {
    spec.validate()?;
    rs.validate(h)?;
    let (up, dw) = end_regions(spec, rs, h)?;
    let mid = CrossSection::at(spec, spec.mid_y());
    let y = [mid.y - rs.probe_half_length, mid.y + rs.probe_half_length];
    if y[0] < spec.artery_bottom_y || y[1] > spec.artery_top_y {
        return Err(region_error(
            "probe_half_length",
            rs.probe_half_length,
            "probes must lie within the artery",
        ));
    }
    let extent = WallExtent::over(spec, y);
    let probe_in = inner_probe(&extent, &mid, rs, h, y)?;
    let probe_ex = exterior_probes(&extent, spec, rs, h, y)?;
    Ok(VesselRegions {
        up,
        dw,
        probe_in,
        probe_ex,
        mid,
    })
}

/// The lumens beyond the artery's two ends: the driving regions Ω_up, Ω_dw in the periodic
/// box; in the open layout, where there is no driving, the anchors' lumens, which the inlet
/// and outlet profiles and the v_up/v_dw probes refer to.
fn end_regions(
    spec: &VesselSpec,
    rs: &RegionSpec,
    h: f64,
) -> Result<(DrivingRegion, DrivingRegion), VesselError> {
    let gap = rs.wall_clearance_cells * h;
    // The profile's half-width: the lumen less the stencils' reach (driven regions only).
    let driving =
        |y0: f64, y1: f64, name: &str, reach: f64| -> Result<DrivingRegion, VesselError> {
            let cs = CrossSection::at(spec, 0.5 * (y0 + y1));
            let half = cs.half_width() - gap;
            if half < h {
                return Err(region_error(
                    "wall_clearance_cells",
                    rs.wall_clearance_cells,
                    format!(
                        "leaves no room for {name} in a lumen of half-width {}",
                        cs.half_width()
                    ),
                ));
            }
            if cs.half_width() - reach < h {
                return Err(region_error(
                    "kernel_reach_cells",
                    rs.kernel_reach_cells,
                    format!(
                        "leaves no room for {name}'s profile in a lumen of half-width {}",
                        cs.half_width()
                    ),
                ));
            }
            Ok(DrivingRegion {
                rect: Rect {
                    x: [cs.center() - half, cs.center() + half],
                    y: [y0, y1],
                },
                x_center: cs.center(),
                half_width: cs.half_width() - reach,
            })
        };
    let top = spec.artery_top_y;
    let bottom = spec.artery_bottom_y;
    let reach = rs.kernel_reach_cells * h;
    let clear = reach.min(spec.bridge_length - h);
    Ok(match spec.layout {
        super::VesselLayout::PeriodicBox => (
            driving(top + clear, top + spec.bridge_length, "Ω_up", reach)?,
            driving(bottom - spec.bridge_length, bottom - clear, "Ω_dw", reach)?,
        ),
        super::VesselLayout::Open => (
            driving(top, spec.domain_length, "the upper anchor", 0.0)?,
            driving(0.0, bottom, "the lower anchor", 0.0)?,
        ),
    })
}

/// Innermost and outermost wall positions over the probes' height.
struct WallExtent {
    left_in: f64,
    right_in: f64,
    left_out: f64,
    right_out: f64,
}

impl WallExtent {
    fn over(spec: &VesselSpec, y: [f64; 2]) -> Self {
        let (mut left_in, mut right_in) = (f64::NEG_INFINITY, f64::INFINITY);
        let (mut left_out, mut right_out) = (f64::INFINITY, f64::NEG_INFINITY);
        for yy in samples(y[0], y[1], 401) {
            let (l, r) = (spec.wall_x(Side::Left, yy), spec.wall_x(Side::Right, yy));
            left_in = left_in.max(l);
            right_in = right_in.min(r);
            left_out = left_out.min(l);
            right_out = right_out.max(r);
        }
        WallExtent {
            left_in,
            right_in,
            left_out,
            right_out,
        }
    }
}

/// Ω_in: centred in the lumen, at most `probe_in_half_width` across, clear of the walls.
fn inner_probe(
    e: &WallExtent,
    mid: &CrossSection,
    rs: &RegionSpec,
    h: f64,
    y: [f64; 2],
) -> Result<Rect, VesselError> {
    let clearance_in = rs.probe_clearance.max(rs.wall_clearance_cells * h);
    let half_in = rs
        .probe_in_half_width
        .min(mid.center() - e.left_in - clearance_in)
        .min(e.right_in - mid.center() - clearance_in);
    if half_in < h {
        return Err(region_error(
            "probe_clearance",
            rs.probe_clearance,
            "the lumen is too narrow for Ω_in",
        ));
    }
    Ok(Rect {
        x: [mid.center() - half_in, mid.center() + half_in],
        y,
    })
}

/// The two Ω_ex in the tissue, from `probe_ex_x` pushed out to clear the walls.
fn exterior_probes(
    e: &WallExtent,
    spec: &VesselSpec,
    rs: &RegionSpec,
    h: f64,
    y: [f64; 2],
) -> Result<Vec<Rect>, VesselError> {
    let gap = rs.wall_clearance_cells * h;
    let [ex0, ex1] = rs.probe_ex_x;
    let clearance_ex = rs.probe_ex_clearance.max(gap);
    let right_inner = ex0.max(e.right_out + clearance_ex);
    let left_inner = ex0.max(-e.left_out + clearance_ex);
    let outer = ex1.min(spec.domain_half_width - gap);
    if right_inner.max(left_inner) > outer - h {
        return Err(region_error(
            "probe_ex_x",
            ex1,
            format!(
                "no room for Ω_ex between the wall (|x| up to {}) and x = {outer}",
                e.right_out.max(-e.left_out)
            ),
        ));
    }
    Ok(vec![
        Rect {
            x: [-outer, -left_inner],
            y,
        },
        Rect {
            x: [right_inner, outer],
            y,
        },
    ])
}
