//! `[boundary]`: each side of a plain flow's domain (periodic, wall, inlet, outlet, or
//! segments of these).

use super::*;

/// Conditions on the four sides. A side not given is periodic.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BoundarySpec {
    #[serde(default)]
    pub west: SideSpec,
    #[serde(default)]
    pub east: SideSpec,
    #[serde(default)]
    pub south: SideSpec,
    #[serde(default)]
    pub north: SideSpec,
}

/// One side: a single condition, or a list of segments.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SideSpec {
    /// Glued to the opposite side (both must be periodic).
    /// (An empty struct variant, not a unit one: serde lets an internally tagged unit variant
    /// take any other key silently; an empty struct variant refuses them.)
    Periodic {},
    /// No-slip wall; `velocity` moves it tangentially (cm/s, along +x or +y).
    Wall {
        #[serde(default)]
        velocity: f64,
    },
    /// Velocity inlet: inflow normal to the side (positive = into the domain).
    Inlet(InletSpec),
    /// Pressure or traction outlet.
    Outlet(OutletSpec),
    /// The side split into segments `[from, to]` (cm along the side); uncovered faces are walls.
    Segmented { segments: Vec<SegmentSpec> },
}

impl Default for SideSpec {
    fn default() -> Self {
        SideSpec::Periodic {}
    }
}

/// A segment of a side: `{ from = -0.9, to = 0.9, condition = { kind = "inlet", velocity = 50 } }`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SegmentSpec {
    /// Start of the segment along the side (cm, the x or y coordinate).
    pub from: f64,
    /// End of the segment along the side (cm).
    pub to: f64,
    /// The condition on this segment (`wall`, `inlet` or `outlet`).
    pub condition: SegmentCondition,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SegmentCondition {
    Wall {
        #[serde(default)]
        velocity: f64,
    },
    Inlet(InletSpec),
    Outlet(OutletSpec),
}

/// A velocity inlet.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InletSpec {
    /// Spatial profile across the inlet.
    #[serde(default)]
    pub profile: InletProfile,
    /// Peak (centreline) inflow speed in cm/s; for `uniform` the speed.
    pub velocity: f64,
    /// Optional time modulation `velocity × (1 − e^{−t/ramp})` (s); none means steady.
    #[serde(default)]
    pub ramp: Option<f64>,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum InletProfile {
    /// Parabolic across the inlet segment, zero at its ends.
    #[default]
    Parabolic,
    /// Uniform across the segment.
    Uniform,
}

/// An outlet.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutletSpec {
    /// `pressure`: p = p_out on the outlet; `traction`: p − μ ∂u_n/∂n = p_out.
    #[serde(default)]
    pub condition: OutletCondition,
    /// Outlet pressure in dyn/cm².
    #[serde(default)]
    pub pressure: f64,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum OutletCondition {
    #[default]
    Pressure,
    Traction,
}
