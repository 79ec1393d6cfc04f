//! Wall shapes and the vessel specification (the `[vessel]` table of a scene).
//!
//! The arterial wall's reference radius tapers linearly from `r_up` at its upstream (top) end
//! to `r_dw` at its downstream (bottom) end. A dilatation (aneurysm) or constriction (stenosis)
//! adds ± `height` × b(ξ) to the radius of one or both walls, with the bump
//!
//! ```text
//! b(ξ) = (1 − (2ξ/L)²)³  for |ξ| < L/2,  0 otherwise,   ξ = y − y_c,
//! ```
//!
//! b(0) = 1, so the wall moves by exactly `height` at the centre. Why this bump: it is C² (its
//! value, slope and curvature vanish at ξ = ±L/2), so the wall joins the straight taper without
//! a curvature jump — the bending force −c_b ∂⁴X/∂s⁴ of a C¹-only bump (a raised cosine) would
//! concentrate at the bump's ends and is spurious. Its full width at half height is 0.45 L.

use super::VesselError;
use crate::units::compact;
use serde::{Deserialize, Serialize};

/// Which reference shape the arterial wall has (paper Fig. 8–13).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum WallShape {
    /// Tapered straight (the paper's normal artery).
    #[default]
    Normal,
    /// Both walls bulge outward by `height`.
    AneurysmSymmetric,
    /// Only the wall on `bulge_side` bulges outward.
    AneurysmAsymmetric,
    /// Both walls move inward by `height`.
    StenosisSymmetric,
    /// Only the wall on `bulge_side` moves inward.
    StenosisAsymmetric,
}

impl WallShape {
    /// +1 outward (aneurysm), −1 inward (stenosis), 0 none.
    fn direction(self) -> f64 {
        match self {
            WallShape::Normal => 0.0,
            WallShape::AneurysmSymmetric | WallShape::AneurysmAsymmetric => 1.0,
            WallShape::StenosisSymmetric | WallShape::StenosisAsymmetric => -1.0,
        }
    }
    pub fn is_symmetric(self) -> bool {
        !matches!(
            self,
            WallShape::AneurysmAsymmetric | WallShape::StenosisAsymmetric
        )
    }
}

/// How the vessel meets the domain's upstream and downstream sides.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum VesselLayout {
    /// The paper's periodic box: bridges, soft reservoir walls through the wrap, driving
    /// regions and the Eq. 18 feedback (docs/model.md A3).
    #[default]
    PeriodicBox,
    /// A real inlet (north side) and outlets (south side): the wall runs from side to side,
    /// its ends held by stiff anchors over `[0, artery_bottom_y]` and `[artery_top_y,
    /// domain_length]`; no reservoir, no bridges (docs/boundaries.md).
    Open,
}

/// The left (x < 0) or right (x > 0) wall.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    #[default]
    Left,
    Right,
}

impl Side {
    /// −1 for the left wall, +1 for the right: x = sign × radius.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => -1.0,
            Side::Right => 1.0,
        }
    }
}

fn d_r_up() -> f64 {
    0.925
}
fn d_r_dw() -> f64 {
    0.78
}
fn d_bottom() -> f64 {
    3.0
}
fn d_top() -> f64 {
    13.0
}
fn d_bridge() -> f64 {
    1.0
}
fn d_height() -> f64 {
    0.35
}
fn d_bump() -> f64 {
    4.0
}
fn d_half_width() -> f64 {
    2.0
}
fn d_length() -> f64 {
    16.0
}

/// The vessel of the paper's Fig. 2 with the layout of docs/model.md A3 as defaults.
/// All lengths in cm; y increases upward and the blood flows downward.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct VesselSpec {
    /// `periodic_box` (the paper, default) or `open` (real inlet and outlets).
    #[serde(default)]
    pub layout: VesselLayout,
    #[serde(default)]
    pub shape: WallShape,
    /// Radius at the artery's upstream (top) end (0.925 cm).
    #[serde(default = "d_r_up")]
    pub r_up: f64,
    /// Radius at the artery's downstream (bottom) end (0.78 cm).
    #[serde(default = "d_r_dw")]
    pub r_dw: f64,
    /// y of the artery's downstream end (3 cm).
    #[serde(default = "d_bottom")]
    pub artery_bottom_y: f64,
    /// y of the artery's upstream end (13 cm).
    #[serde(default = "d_top")]
    pub artery_top_y: f64,
    /// Length of each rigid bridge along y (1 cm).
    #[serde(default = "d_bridge")]
    pub bridge_length: f64,
    /// Radial height of the aneurysm or stenosis (0.35 cm); ignored for `normal`.
    #[serde(default = "d_height")]
    pub height: f64,
    /// Support length L of the bump along y (4 cm).
    #[serde(default = "d_bump")]
    pub bump_length: f64,
    /// Centre y of the bump; default the artery's middle.
    #[serde(default)]
    pub bump_center_y: Option<f64>,
    /// The wall that carries an asymmetric bump.
    #[serde(default)]
    pub bulge_side: Side,
    /// Radius the reservoir walls reach half-way round the wrap; default none: the reservoir
    /// radius blends from r_dw to r_up only (A3). A larger value gives the reservoir more width.
    #[serde(default)]
    pub reservoir_radius: Option<f64>,
    /// Half-width of the domain [−w, w] (2 cm).
    #[serde(default = "d_half_width")]
    pub domain_half_width: f64,
    /// Length of the domain in y, the periodic length (16 cm).
    #[serde(default = "d_length")]
    pub domain_length: f64,
    /// Lagrangian point spacing along the walls; default h/2 (Peskin's rule against leaks).
    #[serde(default)]
    pub ds: Option<f64>,
    /// A custom vessel: its centerline file (formats: geometry/README.md), relative to the
    /// scene file. The walls then come from the file; the shape keys above are unused except
    /// the layout and the domain's size.
    #[serde(default)]
    pub centerline: Option<String>,
    /// Unit of the centerline file's numbers when it does not say (`cm` default, `mm`, `m`).
    #[serde(default)]
    pub units: Option<super::centerline::Units>,
    /// Scale, rotation and translation of the centerline, or `fit = true`.
    #[serde(default)]
    pub placement: super::centerline::Placement,
    /// Factor on every radius of the file.
    #[serde(default = "one")]
    pub radius_scale: f64,
    /// Straight compliant extensions added at both ends (cm).
    #[serde(default)]
    pub extend_ends: f64,
    /// Constant radius (cm) for a centerline file without radii (SimVascular paths).
    #[serde(default)]
    pub centerline_radius: Option<f64>,
    /// Radius along the centerline as [arclength fraction, radius in cm] pairs.
    #[serde(default, deserialize_with = "crate::scene::exact_array::arrays")]
    pub centerline_radius_table: Option<Vec<[f64; 2]>>,
}

fn one() -> f64 {
    1.0
}

impl Default for VesselSpec {
    fn default() -> Self {
        Self {
            layout: VesselLayout::PeriodicBox,
            shape: WallShape::Normal,
            r_up: d_r_up(),
            r_dw: d_r_dw(),
            artery_bottom_y: d_bottom(),
            artery_top_y: d_top(),
            bridge_length: d_bridge(),
            height: d_height(),
            bump_length: d_bump(),
            bump_center_y: None,
            bulge_side: Side::Left,
            reservoir_radius: None,
            domain_half_width: d_half_width(),
            domain_length: d_length(),
            ds: None,
            centerline: None,
            units: None,
            placement: Default::default(),
            radius_scale: 1.0,
            extend_ends: 0.0,
            centerline_radius: None,
            centerline_radius_table: None,
        }
    }
}

fn invalid(key: &str, value: f64, reason: impl Into<String>) -> VesselError {
    VesselError::InvalidSpec {
        key: format!("vessel.{key}"),
        value,
        reason: reason.into(),
    }
}

impl VesselSpec {
    /// A default spec with another shape.
    pub fn with_shape(shape: WallShape) -> Self {
        Self {
            shape,
            ..Self::default()
        }
    }

    /// Checks every key; errors name the offending key.
    pub fn validate(&self) -> Result<(), VesselError> {
        if self.centerline.is_some() {
            return self.validate_centerline_keys();
        }
        self.validate_numbers()?;
        self.validate_artery_span()?;
        self.validate_optional_keys()?;
        self.validate_bump()?;
        self.validate_width()
    }

    /// Every length finite, the radii and lengths positive, the bump height not negative.
    fn validate_numbers(&self) -> Result<(), VesselError> {
        let finite = [
            ("r_up", self.r_up),
            ("r_dw", self.r_dw),
            ("artery_bottom_y", self.artery_bottom_y),
            ("artery_top_y", self.artery_top_y),
            ("bridge_length", self.bridge_length),
            ("height", self.height),
            ("bump_length", self.bump_length),
            ("domain_half_width", self.domain_half_width),
            ("domain_length", self.domain_length),
        ];
        for (key, v) in finite {
            if !v.is_finite() {
                return Err(invalid(key, v, "must be finite"));
            }
        }
        for (key, v) in [
            ("r_up", self.r_up),
            ("r_dw", self.r_dw),
            ("bridge_length", self.bridge_length),
            ("bump_length", self.bump_length),
            ("domain_half_width", self.domain_half_width),
            ("domain_length", self.domain_length),
        ] {
            if v <= 0.0 {
                return Err(invalid(key, v, "must be > 0"));
            }
        }
        if self.height < 0.0 {
            return Err(invalid(
                "height",
                self.height,
                "must be ≥ 0 (the shape sets the direction)",
            ));
        }
        Ok(())
    }

    /// The artery's span: ordered, with room for the anchors (open) or the bridges and a
    /// reservoir (periodic box).
    fn validate_artery_span(&self) -> Result<(), VesselError> {
        if self.artery_top_y <= self.artery_bottom_y {
            return Err(invalid(
                "artery_top_y",
                self.artery_top_y,
                format!(
                    "must exceed artery_bottom_y = {}",
                    compact(self.artery_bottom_y)
                ),
            ));
        }
        if self.layout == VesselLayout::Open {
            // The anchors fill the spans between the artery's ends and the sides.
            if self.artery_bottom_y <= 0.0 {
                return Err(invalid(
                    "artery_bottom_y",
                    self.artery_bottom_y,
                    "must be > 0: the lower anchor spans [0, artery_bottom_y]",
                ));
            }
            if self.artery_top_y >= self.domain_length {
                return Err(invalid(
                    "artery_top_y",
                    self.artery_top_y,
                    format!(
                        "must be < domain_length = {}: the upper anchor spans [artery_top_y, domain_length]",
                        compact(self.domain_length)
                    ),
                ));
            }
        } else if self.artery_bottom_y - self.bridge_length < 0.0 {
            return Err(invalid(
                "artery_bottom_y",
                self.artery_bottom_y,
                "leaves no room for the lower bridge above y = 0",
            ));
        }
        if self.layout == VesselLayout::PeriodicBox
            && self.artery_top_y + self.bridge_length > self.domain_length
        {
            return Err(invalid(
                "artery_top_y",
                self.artery_top_y,
                "leaves no room for the upper bridge below the domain's top",
            ));
        }
        if self.layout == VesselLayout::PeriodicBox && self.reservoir_length() <= 0.0 {
            return Err(invalid(
                "bridge_length",
                self.bridge_length,
                "artery and bridges fill the whole period: no reservoir left",
            ));
        }
        Ok(())
    }

    /// `ds` and `reservoir_radius`, where given, finite and positive.
    fn validate_optional_keys(&self) -> Result<(), VesselError> {
        if let Some(ds) = self.ds {
            if !(ds.is_finite() && ds > 0.0) {
                return Err(invalid("ds", ds, "must be finite and > 0"));
            }
        }
        if let Some(r) = self.reservoir_radius {
            if !(r.is_finite() && r > 0.0) {
                return Err(invalid("reservoir_radius", r, "must be finite and > 0"));
            }
        }
        Ok(())
    }

    /// The bump inside the artery, and a stenosis that leaves the lumen open.
    fn validate_bump(&self) -> Result<(), VesselError> {
        if self.shape != WallShape::Normal {
            let yc = self.bump_center();
            if !yc.is_finite() {
                return Err(invalid("bump_center_y", yc, "must be finite"));
            }
            let half = self.bump_length / 2.0;
            if yc - half < self.artery_bottom_y || yc + half > self.artery_top_y {
                return Err(invalid(
                    "bump_length",
                    self.bump_length,
                    format!(
                        "the bump [{}, {}] must lie within the artery [{}, {}]",
                        compact(yc - half),
                        compact(yc + half),
                        compact(self.artery_bottom_y),
                        compact(self.artery_top_y)
                    ),
                ));
            }
            if self.shape.direction() < 0.0 {
                // The lumen must stay open at the narrowest point.
                let r = self.taper_radius(yc);
                let open = if self.shape.is_symmetric() {
                    r - self.height
                } else {
                    2.0 * r - self.height
                };
                if open <= 0.0 {
                    return Err(invalid("height", self.height, "closes the lumen"));
                }
            }
        }
        Ok(())
    }

    /// The walls (and the reservoir) inside the domain's half-width.
    fn validate_width(&self) -> Result<(), VesselError> {
        let widest = samples(self.artery_bottom_y, self.artery_top_y, 2001)
            .map(|y| {
                self.wall_x(Side::Left, y)
                    .abs()
                    .max(self.wall_x(Side::Right, y).abs())
            })
            .fold(self.reservoir_radius.unwrap_or(0.0), f64::max);
        if widest >= self.domain_half_width {
            return Err(invalid(
                "domain_half_width",
                self.domain_half_width,
                format!("the walls reach |x| = {}", compact(widest)),
            ));
        }
        Ok(())
    }

    /// A centerline vessel takes its shape from the file (checked when it is built): only the
    /// domain, spacing and centerline keys apply.
    fn validate_centerline_keys(&self) -> Result<(), VesselError> {
        for (key, v) in [
            ("domain_half_width", self.domain_half_width),
            ("domain_length", self.domain_length),
            ("radius_scale", self.radius_scale),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid(key, v, "must be finite and > 0"));
            }
        }
        if !(self.extend_ends.is_finite() && self.extend_ends >= 0.0) {
            return Err(invalid(
                "extend_ends",
                self.extend_ends,
                "must be finite and ≥ 0",
            ));
        }
        for (key, v) in [
            ("ds", self.ds),
            ("centerline_radius", self.centerline_radius),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return Err(invalid(key, v, "must be finite and > 0"));
                }
            }
        }
        Ok(())
    }

    /// Total reservoir length along y, both pieces through the periodic wrap.
    pub fn reservoir_length(&self) -> f64 {
        self.domain_length - (self.artery_top_y - self.artery_bottom_y) - 2.0 * self.bridge_length
    }

    /// y of the artery's middle cross-section.
    pub fn mid_y(&self) -> f64 {
        0.5 * (self.artery_bottom_y + self.artery_top_y)
    }

    pub fn bump_center(&self) -> f64 {
        self.bump_center_y.unwrap_or_else(|| self.mid_y())
    }

    /// Reference radius without a bump: linear in y along the artery, constant along each
    /// bridge (it continues the artery's end radius), for y in the bridges' span.
    pub fn taper_radius(&self, y: f64) -> f64 {
        let f = ((y - self.artery_bottom_y) / (self.artery_top_y - self.artery_bottom_y))
            .clamp(0.0, 1.0);
        self.r_dw + (self.r_up - self.r_dw) * f
    }

    /// The C² bump b(y − y_c) ∈ [0, 1].
    pub fn bump(&self, y: f64) -> f64 {
        let z = 2.0 * (y - self.bump_center()) / self.bump_length;
        if z.abs() >= 1.0 {
            0.0
        } else {
            (1.0 - z * z).powi(3)
        }
    }

    /// Radial offset of one wall from the taper at y (positive outward).
    pub fn radial_offset(&self, side: Side, y: f64) -> f64 {
        let applies = self.shape.is_symmetric() || side == self.bulge_side;
        if applies {
            self.shape.direction() * self.height * self.bump(y)
        } else {
            0.0
        }
    }

    /// x of the reference wall on `side` at height y, for y in the artery or bridges.
    pub fn wall_x(&self, side: Side, y: f64) -> f64 {
        side.sign() * (self.taper_radius(y) + self.radial_offset(side, y))
    }

    /// Radius of the reservoir wall at fraction τ ∈ [0, 1] of the way from the lower bridge's
    /// end (τ = 0, radius r_dw) down through the wrap to the upper bridge's start (τ = 1,
    /// radius r_up): a C² smootherstep blend, plus an optional C² widening to
    /// `reservoir_radius` at τ = ½.
    pub fn reservoir_radius_at(&self, tau: f64) -> f64 {
        let t = tau.clamp(0.0, 1.0);
        let step = t * t * t * (10.0 - 15.0 * t + 6.0 * t * t);
        let base = self.r_dw + (self.r_up - self.r_dw) * step;
        match self.reservoir_radius {
            None => base,
            Some(r) => {
                let mid_base = 0.5 * (self.r_dw + self.r_up);
                base + (r - mid_base) * (4.0 * t * (1.0 - t)).powi(3)
            }
        }
    }

    /// Length of the lower and upper anchors of the open layout.
    pub fn anchor_lengths(&self) -> [f64; 2] {
        [self.artery_bottom_y, self.domain_length - self.artery_top_y]
    }

    /// Lagrangian spacing: `ds`, else h/2.
    pub fn spacing(&self, h: f64) -> f64 {
        self.ds.unwrap_or(0.5 * h)
    }
}

/// n ≥ 2 uniform samples of [a, b], ends included (to scan the wall for its extent).
pub(crate) fn samples(a: f64, b: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| a + (b - a) * i as f64 / (n - 1) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_follow_model_a3() {
        let s = VesselSpec::default();
        s.validate().unwrap();
        assert_eq!(s.reservoir_length(), 4.0);
        assert_eq!(s.mid_y(), 8.0);
        assert!((s.taper_radius(13.0) - 0.925).abs() < 1e-15);
        assert!((s.taper_radius(3.0) - 0.78).abs() < 1e-15);
        assert!((s.taper_radius(8.0) - 0.8525).abs() < 1e-12);
        assert!((s.reservoir_radius_at(0.0) - 0.78).abs() < 1e-15);
        assert!((s.reservoir_radius_at(1.0) - 0.925).abs() < 1e-15);
    }

    #[test]
    fn bump_is_c2_and_peaks_at_height() {
        let s = VesselSpec::with_shape(WallShape::AneurysmSymmetric);
        assert!((s.radial_offset(Side::Left, 8.0) - 0.35).abs() < 1e-15);
        assert_eq!(s.bump(10.0), 0.0);
        let e = 1e-4;
        let d2 = |y: f64| (s.bump(y + e) - 2.0 * s.bump(y) + s.bump(y - e)) / (e * e);
        assert!(d2(10.0 - e).abs() < 1e-2, "curvature vanishes at the end");
    }

    #[test]
    fn bad_specs_name_their_key() {
        let mut s = VesselSpec::with_shape(WallShape::StenosisSymmetric);
        s.height = 0.9;
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains("vessel.height"), "{e}");
        let s = VesselSpec {
            r_up: f64::NAN,
            ..VesselSpec::default()
        };
        assert!(s
            .validate()
            .unwrap_err()
            .to_string()
            .contains("vessel.r_up"));
        let mut s = VesselSpec::with_shape(WallShape::AneurysmSymmetric);
        s.bump_length = 12.0;
        assert!(s
            .validate()
            .unwrap_err()
            .to_string()
            .contains("vessel.bump_length"));
        let s = VesselSpec {
            reservoir_radius: Some(2.5),
            ..VesselSpec::default()
        };
        assert!(s.validate().is_err());
        let err = toml::from_str::<VesselSpec>("shape = \"normal\"\nradius = 1.0\n").unwrap_err();
        assert!(err.to_string().contains("radius"), "{err}");
        let ok: VesselSpec =
            toml::from_str("shape = \"stenosis_asymmetric\"\nbump_length = 3.0\n").unwrap();
        assert_eq!(ok.shape, WallShape::StenosisAsymmetric);
    }
}
