//! The immersed curves' forces, built once per curve: the run's IB system takes these very
//! objects, and `check` describes them and their limits.

use std::sync::Arc;

use super::effects::Effect;
use super::IbParams;
use crate::grid::{BoundaryConditions, Grid};
use crate::ib::coupling::normal_faces_active;
use crate::ib::forces::{build_forces, LagrangianForce, PenaltyMass};
use crate::ib::stability::{DtLimit, StabilityContext};
use crate::ib::stiff::mobility::{
    curve_visibility, saw_tooth_visibility_per_point, SAW_TOOTH_VISIBILITY_LIMIT,
};
use crate::ib::stiff::StiffMobility;
use crate::ib::transfer::TransferGrid;
use crate::ib::IbScheme;
use crate::structures::Structures;

/// One force of one curve.
#[derive(Clone)]
pub enum WallForce {
    Elastic(Arc<dyn LagrangianForce>),
    /// The massive points (pIB); carries the initial state Y⁰, V⁰.
    PenaltyMass(PenaltyMass),
}

impl std::fmt::Debug for WallForce {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}({})", self.name(), self.describe())
    }
}

impl WallForce {
    /// `target`, `damping`, `bending`, `stretching`, `penalty mass`.
    pub fn name(&self) -> &str {
        match self {
            WallForce::Elastic(f) => f.name(),
            WallForce::PenaltyMass(_) => "penalty mass",
        }
    }

    pub fn describe(&self) -> String {
        match self {
            WallForce::Elastic(f) => f.describe(),
            WallForce::PenaltyMass(p) => p.describe(),
        }
    }

    pub fn dt_limit(&self, ctx: &StabilityContext) -> Option<DtLimit> {
        match self {
            WallForce::Elastic(f) => f.dt_limit(ctx),
            WallForce::PenaltyMass(p) => p.dt_limit(ctx),
        }
    }

    /// Oscillatory forces add their stiffnesses on the same points; damping does not.
    pub fn is_oscillatory(&self) -> bool {
        self.name() != "damping"
    }
}

/// A force on an immersed curve, with the time-step limit it imposes on an explicit scheme.
#[derive(Clone, Debug)]
pub struct StructureEffect {
    /// Index of the curve in `Model::structures.curves`.
    pub curve: usize,
    /// The curve's name.
    pub structure: String,
    pub force: WallForce,
    /// What the force's explicit limit depends on.
    pub context: StabilityContext,
    /// The IB scheme, which decides which limits remain (the stiff scheme removes bending's,
    /// the massive end of the penalty spring's and the holders' target springs').
    pub scheme: IbScheme,
    /// The target springs' limit under the stiff scheme: that of the springs it leaves
    /// explicit (`None` when the curve's only springs are holders', docs/ib.md §12).
    pub stiff_target_limit: Option<DtLimit>,
    /// The damping's limit under the stiff scheme: that of the damped points without mass,
    /// whose damping no massive point carries (`None` when there are none).
    pub stiff_damping_limit: Option<DtLimit>,
    /// The curve: points, spacing, kernel.
    pub detail: String,
    /// The speed the curve's initial strain can drive (cm/s), an upper estimate: the largest
    /// initial force density over √(k m_f) for each force of stiffness k, m_f = ρ × kernel
    /// width. Only the run's blow-up test reads it.
    pub initial_speed: f64,
}

impl StructureEffect {
    pub fn limit(&self) -> Option<DtLimit> {
        match (&self.force, self.scheme) {
            (WallForce::Elastic(f), IbScheme::Stiff) if f.name() == "bending" => None,
            (WallForce::Elastic(f), IbScheme::Stiff) if f.name() == "target" => {
                self.stiff_target_limit.clone()
            }
            (WallForce::Elastic(f), IbScheme::Stiff) if f.name() == "damping" => {
                self.stiff_damping_limit.clone()
            }
            (WallForce::PenaltyMass(p), IbScheme::Stiff) => Some(
                crate::ib::stiff::penalty_fluid_side_limit(p.k, &self.context),
            ),
            _ => self.force.dt_limit(&self.context),
        }
    }
}

/// One effect per force present on each curve, with the limit the IB estimates give.
/// `visibility`: per curve, its saw-tooth visibility under the stiff scheme
/// ([`saw_tooth_visibilities`]).
pub fn structure_effects(
    density: f64,
    ib: &IbParams,
    grid: &Grid,
    visibility: &[Option<Vec<f64>>],
    s: &Structures,
) -> Vec<Effect> {
    let (penalty_k, scheme) = (ib.penalty_stiffness, ib.scheme);
    let kernel = ib.kernel.kernel();
    let mut out = Vec::new();
    for (index, curve) in s.curves.iter().enumerate() {
        let context = StabilityContext {
            density,
            h: grid.h(),
            kernel: ib.kernel,
            ds_min: curve.ds_min(),
        };
        let tethered = curve.tethered_points().len();
        let stiff_target_limit = crate::ib::stiff::explicit_target_limit(curve, &context);
        let penalty = PenaltyMass::from_curve(curve, penalty_k);
        let stiff_damping_limit =
            crate::ib::stiff::explicit_damping_limit(curve, penalty.as_ref(), &context);
        let mobility = visibility[index].as_deref().map_or(String::new(), |v| {
            format!("; {}", ib.stiff_mobility.describe(v))
        });
        let detail = format!(
            "{} points{}, ds ≥ {:.3e} cm, {} kernel",
            curve.len(),
            if tethered > 0 {
                format!(" ({tethered} tethered at their reference positions)")
            } else {
                String::new()
            },
            context.ds_min,
            kernel.name()
        );
        let mut forces: Vec<WallForce> = build_forces(curve)
            .into_iter()
            .map(WallForce::Elastic)
            .collect();
        let fluid_mass = density * kernel.support() as f64 * grid.h();
        let initial_speed = initial_speed(curve, &forces, &context, fluid_mass);
        if let Some(p) = penalty {
            forces.push(WallForce::PenaltyMass(p));
        }
        // The mobility shapes the bending filter: said once per curve, on its bending line (or
        // its first line, for a curve of holders only).
        let said_at = forces
            .iter()
            .position(|f| f.name() == "bending")
            .unwrap_or(0);
        for (i, force) in forces.into_iter().enumerate() {
            let detail = if i == said_at {
                format!("{detail}{mobility}")
            } else {
                detail.clone()
            };
            out.push(Effect::Structure(StructureEffect {
                curve: index,
                structure: curve.name.clone(),
                force,
                context,
                scheme,
                stiff_target_limit: stiff_target_limit.clone(),
                stiff_damping_limit: stiff_damping_limit.clone(),
                detail,
                initial_speed,
            }));
        }
    }
    out
}

/// Per curve under the stiff scheme (else `None`), point by point, how much of a saw-tooth
/// force the kernel passes to the fluid and back ([`saw_tooth_visibility_per_point`], at the
/// initial positions).
pub fn saw_tooth_visibilities(
    ib: &IbParams,
    grid: &Grid,
    bc: &BoundaryConditions,
    s: &Structures,
) -> Vec<Option<Vec<f64>>> {
    if ib.scheme != IbScheme::Stiff {
        return vec![None; s.curves.len()];
    }
    let transfer = TransferGrid::new(grid, normal_faces_active(bc));
    let kernel = ib.kernel.kernel();
    s.curves
        .iter()
        .map(|c| {
            Some(saw_tooth_visibility_per_point(
                &transfer, grid, kernel, &c.x, &c.ds,
            ))
        })
        .collect()
}

/// Per curve, the stiff filter's per-point smoothing weights ([`StiffMobility::point_smoothing`];
/// empty: the mobility's uniform weight).
pub fn stiff_point_smoothing(ib: &IbParams, visibility: &[Option<Vec<f64>>]) -> Vec<Vec<f64>> {
    visibility
        .iter()
        .map(|v| {
            v.as_deref()
                .map_or_else(Vec::new, |v| ib.stiff_mobility.point_smoothing(v))
        })
        .collect()
}

/// `aligned` leaves the saw-tooth explicit, which is unstable where the kernel sees it:
/// refused for such a curve, with the measured visibility.
pub fn check_stiff_mobility(
    ib: &IbParams,
    visibility: &[Option<Vec<f64>>],
    s: &Structures,
) -> Result<(), String> {
    if ib.stiff_mobility != StiffMobility::Aligned {
        return Ok(());
    }
    for (curve, v) in s.curves.iter().zip(visibility) {
        // A NaN visibility (an unmeasurable curve) is refused too.
        let v = v.as_deref().map(curve_visibility);
        if let Some(v) = v.filter(|v| v.is_nan() || *v >= SAW_TOOTH_VISIBILITY_LIMIT) {
            return Err(format!(
                "\"aligned\" leaves the walls' saw-tooth to the explicit force, but curve \"{}\" \
                 shows it to the kernel (saw-tooth visibility {v:.1e}, not below {:.0e}: a wall \
                 oblique to the grid, curved, open-ended or not spaced half a cell); use \
                 \"smoothed\" (docs/ib.md §12)",
                curve.name, SAW_TOOTH_VISIBILITY_LIMIT
            ));
        }
    }
    Ok(())
}

/// A force of stiffness k moves the fluid within the kernel's reach (mass m_f) at up to
/// |F|/(m_f ω) with ω = √(k/m_f) = 2/dt_limit: that bounds the speed the initial strain can
/// drive. Dissipative and limit-free forces add nothing.
fn initial_speed(
    curve: &crate::ib::curve::Curve,
    forces: &[WallForce],
    ctx: &StabilityContext,
    fluid_mass: f64,
) -> f64 {
    let rest = vec![[0.0; 2]; curve.len()];
    let mut force = vec![[0.0; 2]; curve.len()];
    forces
        .iter()
        .filter_map(|f| {
            let WallForce::Elastic(f) = f else {
                return None;
            };
            let limit = f.dt_limit(ctx)?;
            force.fill([0.0; 2]);
            f.accumulate(curve, &curve.x, &rest, &mut force);
            let peak = force.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max);
            Some(peak * limit.dt / (2.0 * fluid_mass))
        })
        .fold(0.0, f64::max)
}

/// Per curve with more than one oscillatory force, the combined explicit limit
/// `2/√(Σ ωᵢ²)` (forces acting on the same points add their stiffnesses; docs/model.md A10).
/// `check` shows it beside the per-force limits; it is an estimate, not part of the binding
/// limit (the measured per-force limits are what the 2×/½× tests hold).
pub fn combined_limits(effects: &[Effect]) -> Vec<DtLimit> {
    let mut out = Vec::new();
    let curves = effects.iter().filter_map(|e| match e {
        Effect::Structure(s) => Some((s.curve, &s.structure)),
        _ => None,
    });
    let mut seen = Vec::new();
    for (curve, name) in curves {
        if seen.contains(&curve) {
            continue;
        }
        seen.push(curve);
        let osc: Vec<f64> = effects
            .iter()
            .filter_map(|e| match e {
                Effect::Structure(s) if s.curve == curve && s.force.is_oscillatory() => {
                    s.limit().map(|l| l.dt)
                }
                _ => None,
            })
            .collect();
        if osc.len() > 1 {
            let w2: f64 = osc.iter().map(|dt| (2.0 / dt).powi(2)).sum();
            out.push(DtLimit {
                dt: 2.0 / w2.sqrt(),
                reason: format!("{name}: combined oscillatory forces, dt < 2/√(Σ ωᵢ²)"),
            });
        }
    }
    out
}
