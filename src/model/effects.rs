//! The physical effects a model computes: each says what it is, one line on how it is
//! computed, and the largest time step its treatment tolerates.

use std::fmt::Write as _;
use std::ops::Range;

use super::Model;
use crate::boundary::InletFaces;
use crate::fluid::ViscousTreatment;
use crate::grid::Side;
use crate::scene::{ConvectionSpec, InletProfile, OutletCondition};

pub use super::structures::StructureEffect;
/// The largest time step one effect tolerates, and why (one type for the whole crate).
pub use crate::ib::stability::DtLimit;

/// A velocity inlet on one side or one segment of a side.
#[derive(Clone, Debug, PartialEq)]
pub struct InletEffect {
    pub side: Side,
    /// Index into the side's `segments`; `None` when the whole side is the inlet.
    pub segment: Option<usize>,
    /// Extent along the side (cm); the profile is zero at both ends.
    pub from: f64,
    pub to: f64,
    /// Boundary faces of the side that belong to the inlet.
    pub faces: Range<usize>,
    pub profile: InletProfile,
    /// Peak (parabolic) or uniform speed into the domain, cm/s.
    pub velocity: f64,
    pub ramp: Option<f64>,
    /// The face speeds the run writes (centre-sampled shape × ramp).
    pub values: InletFaces,
}

/// An outlet on one side or one segment.
#[derive(Clone, Debug, PartialEq)]
pub struct OutletEffect {
    pub side: Side,
    pub segment: Option<usize>,
    pub from: f64,
    pub to: f64,
    pub faces: Range<usize>,
    pub condition: OutletCondition,
    /// dyn/cm²
    pub pressure: f64,
}

/// A part of the open vessel's boundary (listed by `check`).
#[derive(Clone, Debug, PartialEq)]
pub struct OpenEffect {
    /// `open inlet`, `open outlet`, `open exterior`.
    pub part: &'static str,
    pub detail: String,
    pub limit: Option<DtLimit>,
}

/// One physical effect that the time loop computes.
#[derive(Clone, Debug)]
pub enum Effect {
    /// Momentum convection (never `Off`: then the effect is absent).
    Convection {
        scheme: ConvectionSpec,
    },
    /// Viscous diffusion with μ > 0, in the treatment the run uses (`auto`: chosen from dt).
    Viscosity {
        mu: f64,
        treatment: ViscousTreatment,
        auto: bool,
    },
    /// `f = value · cos(2π frequency t + phase)` over the domain, value ≠ 0 (dyn/cm³).
    BodyForce {
        value: [f64; 2],
        frequency: f64,
        phase: f64,
    },
    Inlet(InletEffect),
    Outlet(OutletEffect),
    /// One force on one immersed curve (absent when its coefficient is zero everywhere).
    Structure(StructureEffect),
    /// Driving regions Ω_up, Ω_dw: f₀ = α(u₀ − u), integrated exactly (Eq. 15).
    Driving {
        alpha: f64,
        desired: String,
        /// The regions the run drives (cloned into its driver).
        regions: Vec<crate::forcing::driving::DrivingRegion>,
    },
    /// Pressure feedback of Ω_dw (Eq. 18).
    Feedback {
        beta: f64,
        target: String,
        /// τ_q in s as resolved (the scene's, or the column's inertial time).
        response_time: f64,
        /// Whether τ_q is the column's inertial time (the scene gave none).
        inertial: bool,
    },
    /// The open vessel's inlet, an outlet, or the open exterior.
    Open(OpenEffect),
}

impl Effect {
    /// Short name, one word or two, as listed by `ibvessel check`.
    pub fn name(&self) -> &'static str {
        match self {
            Effect::Convection { .. } => "convection",
            Effect::Viscosity { .. } => "viscosity",
            Effect::BodyForce { .. } => "body force",
            Effect::Inlet(_) => "inlet",
            Effect::Outlet(_) => "outlet",
            Effect::Structure(_) => "wall force",
            Effect::Driving { .. } => "driving regions",
            Effect::Feedback { .. } => "pressure feedback",
            Effect::Open(o) => o.part,
        }
    }

    /// The name with what tells one effect of a kind from another (`wall force: left:
    /// bending`, one per force of each curve), as `ibvessel check` starts its line: the list
    /// `summary.json` records.
    pub fn label(&self) -> String {
        match self {
            Effect::Structure(e) => format!("{}: {}: {}", self.name(), e.structure, e.force.name()),
            _ => self.name().to_string(),
        }
    }

    /// One line on what is computed, with the values.
    pub fn describe(&self) -> String {
        match self {
            Effect::Convection { scheme } => match scheme {
                ConvectionSpec::Upwind => "upwind-biased, explicit in time".to_string(),
                _ => "centred skew-symmetric, explicit in time".to_string(),
            },
            Effect::Viscosity {
                mu,
                treatment,
                auto,
            } => format!(
                "μ = {mu} g/(cm·s), {}{}",
                match treatment {
                    ViscousTreatment::Explicit => "explicit (AB2)",
                    ViscousTreatment::CrankNicolson => "Crank–Nicolson (implicit)",
                },
                match (auto, treatment) {
                    (false, _) => "",
                    (true, ViscousTreatment::Explicit) =>
                        "; auto: dt is within half the explicit limit, so no Helmholtz solve",
                    (true, ViscousTreatment::CrankNicolson) =>
                        "; auto: dt is beyond half the explicit limit",
                }
            ),
            Effect::BodyForce {
                value,
                frequency,
                phase,
            } => {
                if *frequency == 0.0 {
                    format!("steady f = ({}, {}) dyn/cm³", value[0], value[1])
                } else {
                    format!(
                        "f = ({}, {}) dyn/cm³ · cos(2π·{frequency} Hz·t + {phase})",
                        value[0], value[1]
                    )
                }
            }
            Effect::Inlet(i) => describe_inlet(i),
            Effect::Outlet(o) => describe_outlet(o),
            Effect::Structure(e) => format!(
                "{}: {}, {}; {}",
                e.structure,
                e.force.name(),
                e.detail,
                e.force.describe()
            ),
            Effect::Driving {
                alpha,
                desired,
                regions,
            } => {
                let faces: Vec<String> = regions
                    .iter()
                    .map(|r| {
                        let (u, v) = r.face_counts();
                        format!("Ω_{} {} faces", r.name, u + v)
                    })
                    .collect();
                format!(
                    "α = {alpha:.3e} g/(cm³·s), exact exponential relaxation towards {desired} ({})",
                    faces.join(", ")
                )
            }
            Effect::Feedback {
                beta,
                target,
                response_time,
                inertial,
            } => {
                let tau = if *response_time == 0.0 {
                    "applied at once (τ_q = 0)".to_string()
                } else if *inertial {
                    format!("Q_dw relaxes over the column's inertial time τ_q = βρL/(2R_dw) = {response_time:.3e} s")
                } else {
                    format!("Q_dw relaxes over τ_q = {response_time:.3e} s")
                };
                format!("Q_dw = Q_up − β(p̃ − (p_in − p_ex)), β = {beta:.3e} cm²/(s·dyn/cm²), p̃ from {target}; {tau}")
            }
            Effect::Open(o) => o.detail.clone(),
        }
    }

    /// The largest stable time step this effect allows with its explicit treatment; `None`
    /// when it imposes none.
    pub fn dt_limit(&self, model: &Model) -> Option<DtLimit> {
        let h = model.grid.h();
        match self {
            Effect::Convection { .. } => {
                let u = model.velocity_scale();
                (u > 0.0).then(|| DtLimit {
                    dt: super::params::convective_limit(h, u),
                    reason: format!("convective CFL ½·h/U (AB2), h = {h} cm, U = {u} cm/s"),
                })
            }
            Effect::Viscosity {
                mu,
                treatment: ViscousTreatment::Explicit,
                ..
            } => Some(DtLimit {
                dt: super::params::explicit_viscous_limit(model.fluid.density, *mu, h),
                reason: format!("explicit viscosity (AB2) h²ρ/(10μ), h = {h} cm"),
            }),
            Effect::Structure(e) => e.limit(),
            Effect::Driving { regions, .. } => regions
                .iter()
                .filter_map(|r| r.dt_limit())
                .min_by(|a, b| a.dt.total_cmp(&b.dt)),
            Effect::Open(o) => o.limit.clone(),
            Effect::Outlet(o)
                if o.condition == OutletCondition::Traction && model.fluid.viscosity > 0.0 =>
            {
                // The viscous normal stress enters the outlet pressure explicitly (time-centred
                // extrapolation): measured stable for 4νΔt/h² < 1, unstable at 2νΔt/h² ≈ 1.3.
                Some(DtLimit {
                    dt: h * h * model.fluid.density / (4.0 * model.fluid.viscosity),
                    reason: format!(
                        "traction outlet, explicit viscous stress: h²ρ/(4μ), h = {h} cm"
                    ),
                })
            }
            Effect::Viscosity { .. }
            | Effect::BodyForce { .. }
            | Effect::Inlet(_)
            | Effect::Outlet(_)
            | Effect::Feedback { .. } => None,
        }
    }
}

fn describe_inlet(i: &InletEffect) -> String {
    let mut s = format!(
        "{}, faces {}..{} ({} ∈ [{}, {}] cm), {} profile, {} cm/s {}into the domain",
        side_label(i.side, i.segment),
        i.faces.start,
        i.faces.end,
        along(i.side),
        i.from,
        i.to,
        match i.profile {
            InletProfile::Parabolic => "parabolic",
            InletProfile::Uniform => "uniform",
        },
        i.velocity,
        match i.profile {
            InletProfile::Parabolic => "peak ",
            InletProfile::Uniform => "",
        },
    );
    if let Some(r) = i.ramp {
        let _ = write!(s, ", ramp {r} s");
    }
    s
}

fn describe_outlet(o: &OutletEffect) -> String {
    format!(
        "{}, faces {}..{} ({} ∈ [{}, {}] cm), {} p = {} dyn/cm²",
        side_label(o.side, o.segment),
        o.faces.start,
        o.faces.end,
        along(o.side),
        o.from,
        o.to,
        match o.condition {
            OutletCondition::Pressure => "pressure",
            OutletCondition::Traction => "traction",
        },
        o.pressure
    )
}

fn side_label(side: Side, segment: Option<usize>) -> String {
    match segment {
        Some(k) => format!("{} side segment {k}", side.name()),
        None => format!("{} side", side.name()),
    }
}

/// The coordinate that runs along a side.
fn along(side: Side) -> &'static str {
    if side.normal_is_x() {
        "y"
    } else {
        "x"
    }
}
