//! The one place a scene becomes what is simulated.
//!
//! [`Model::from_scene`] resolves the grid, the per-face boundary conditions and the list of
//! [`Effect`]s. An effect the scene does not ask for, or whose size is zero, is not in the list,
//! so the time loop (a fixed sum over `effects`) spends nothing on it and `ibvessel check` shows
//! exactly what will be computed. Later physics (immersed-boundary forces, driving regions,
//! Windkessel outlets) arrive as new `Effect` variants built here from their scene sections.

use std::fmt::Write as _;
use std::ops::Range;

use crate::error::SceneError;
use crate::grid::{BoundaryConditions, FaceBc, Grid, Side, SideBc};
use crate::scene::validate::{segment_faces, t_end, validate};
use crate::scene::{
    ConvectionSpec, ExactSpec, InletProfile, InletSpec, LoadedScene, OutletCondition, OutletSpec,
    Scene, SegmentCondition, SideSpec, ViscousSpec,
};

/// The largest time step one effect tolerates, and why (one type for the whole crate).
pub use crate::ib::stability::DtLimit;

/// A force on an immersed curve, with the time-step limit it imposes on an explicit scheme.
#[derive(Clone, Debug, PartialEq)]
pub struct StructureEffect {
    /// The curve's name.
    pub structure: String,
    /// The force: `target springs`, `damping`, `bending`, `stretching`, `penalty mass`.
    pub force: String,
    pub detail: String,
    pub limit: Option<DtLimit>,
    /// The speed the curve's initial strain can drive (cm/s), an upper estimate: the largest
    /// initial force density over √(k m_f) for each force of stiffness k, m_f = ρ × kernel
    /// width. Only the run's blow-up test reads it.
    pub initial_speed: f64,
}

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
}

impl InletEffect {
    /// Ramp factor `1 − e^{−t/ramp}` (1 without a ramp).
    pub fn ramp_factor(&self, t: f64) -> f64 {
        match self.ramp {
            Some(r) if r > 0.0 => 1.0 - (-t / r).exp(),
            _ => 1.0,
        }
    }

    /// Inflow speed (into the domain, cm/s) at position `c` along the side and time `t`.
    pub fn speed_at(&self, c: f64, t: f64) -> f64 {
        let shape = match self.profile {
            InletProfile::Uniform => 1.0,
            InletProfile::Parabolic => {
                let s = ((c - self.from) / (self.to - self.from)).clamp(0.0, 1.0);
                4.0 * s * (1.0 - s)
            }
        };
        self.velocity * shape * self.ramp_factor(t)
    }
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
#[derive(Clone, Debug, PartialEq)]
pub enum Effect {
    /// Momentum convection (never `Off`: then the effect is absent).
    Convection {
        scheme: ConvectionSpec,
    },
    /// Viscous diffusion with μ > 0.
    Viscosity {
        mu: f64,
        scheme: ViscousSpec,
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
    },
    /// Pressure feedback of Ω_dw (Eq. 18).
    Feedback {
        beta: f64,
        target: String,
        /// τ_q in s when the scene gives it; `None`: the column's inertial time (run time).
        response_time: Option<f64>,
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

    /// One line on what is computed, with the values.
    pub fn describe(&self) -> String {
        match self {
            Effect::Convection { scheme } => match scheme {
                ConvectionSpec::Upwind => "upwind-biased, explicit in time".to_string(),
                _ => "centred skew-symmetric, explicit in time".to_string(),
            },
            Effect::Viscosity { mu, scheme } => format!(
                "μ = {mu} g/(cm·s), {}",
                match scheme {
                    ViscousSpec::Explicit => "explicit",
                    ViscousSpec::CrankNicolson => "Crank–Nicolson (implicit)",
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
            Effect::Inlet(i) => {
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
            Effect::Outlet(o) => format!(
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
            ),
            Effect::Structure(e) => format!("{}: {}, {}", e.structure, e.force, e.detail),
            Effect::Driving { alpha, desired } => {
                format!("α = {alpha:.3e} g/(cm³·s), exact exponential relaxation towards {desired}")
            }
            Effect::Feedback {
                beta,
                target,
                response_time,
            } => {
                let tau = match response_time {
                    Some(t) if *t == 0.0 => "applied at once (τ_q = 0)".to_string(),
                    Some(t) => format!("Q_dw relaxes over τ_q = {t:.3e} s"),
                    None => "Q_dw relaxes over the column's inertial time τ_q = βρL/(2R_dw)".into(),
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
                    dt: h / u,
                    reason: format!("convective CFL h/U, h = {h} cm, U = {u} cm/s"),
                })
            }
            Effect::Viscosity {
                mu,
                scheme: ViscousSpec::Explicit,
            } => Some(DtLimit {
                // AB2 is stable for λΔt ∈ [−1, 0]; the largest eigenvalue of ν∇²_h is bounded by
                // (4 + 16/3)ν/h² (Gershgorin, with the quadratic wall ghost), so ρh²/(10μ).
                dt: h * h * model.scene.fluid.density / (10.0 * mu),
                reason: format!("explicit viscosity (AB2) h²ρ/(10μ), h = {h} cm"),
            }),
            Effect::Structure(e) => e.limit.clone(),
            Effect::Open(o) => o.limit.clone(),
            Effect::Outlet(o)
                if o.condition == OutletCondition::Traction
                    && model.scene.fluid.viscosity > 0.0 =>
            {
                // The viscous normal stress enters the outlet pressure explicitly (time-centred
                // extrapolation): measured stable for 4νΔt/h² < 1, unstable at 2νΔt/h² ≈ 1.3.
                Some(DtLimit {
                    dt: h * h * model.scene.fluid.density / (4.0 * model.scene.fluid.viscosity),
                    reason: format!(
                        "traction outlet, explicit viscous stress: h²ρ/(4μ), h = {h} cm"
                    ),
                })
            }
            Effect::Viscosity { .. }
            | Effect::BodyForce { .. }
            | Effect::Inlet(_)
            | Effect::Outlet(_)
            | Effect::Driving { .. }
            | Effect::Feedback { .. } => None,
        }
    }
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

/// Everything the simulation needs, resolved from a scene.
#[derive(Clone, Debug)]
pub struct Model {
    pub name: String,
    pub origin: String,
    /// The scene as resolved (file + overrides), kept for output and later effects.
    pub scene: Scene,
    pub grid: Grid,
    /// Per-face kinds; values as at t = 0 (use [`Model::update_boundary_values`] for time t).
    pub bc: BoundaryConditions,
    /// s
    pub dt: f64,
    /// s
    pub t_end: f64,
    /// `⌈t_end / dt⌉`.
    pub steps: usize,
    pub effects: Vec<Effect>,
    /// Immersed curves (free-standing structures and the vessel's walls).
    pub structures: crate::structures::Structures,
    /// Centre velocity of Ω_up (cm/s, positive downstream), scaled as the scene asks.
    pub inlet_waveform: Option<crate::boundary::waveform::Waveform>,
    /// Target transmural pressure (dyn/cm²), scaled as the scene asks.
    pub pressure_waveform: Option<crate::boundary::waveform::Waveform>,
    /// The open vessel's inlet, outlets and exterior (`[vessel] layout = "open"`).
    pub open: Option<crate::open_boundary::OpenBoundary>,
}

impl Model {
    /// Assembles the model. Re-validates the scene so a hand-built [`LoadedScene`] cannot
    /// smuggle in values that would make the solver panic.
    pub fn from_scene(loaded: &LoadedScene) -> Result<Model, SceneError> {
        let scene = &loaded.scene;
        let problems = validate(scene);
        if !problems.is_empty() {
            return Err(SceneError {
                diagnostics: problems
                    .into_iter()
                    .map(|p| crate::error::Diagnostic {
                        source: loaded.origin.clone(),
                        position: None,
                        message: p.message,
                        hint: p.hint,
                    })
                    .collect(),
            });
        }
        let b = &scene.boundary;
        let periodic_x = matches!(b.west, SideSpec::Periodic);
        let is_open = scene
            .vessel
            .as_ref()
            .is_some_and(|v| v.layout == crate::vessel::VesselLayout::Open);
        let periodic_y = matches!(b.south, SideSpec::Periodic) && !is_open;
        let d = &scene.domain;
        let grid = Grid::new(d.x, d.y, d.cells, [periodic_x, periodic_y]);

        let mut effects = Vec::new();
        if scene.fluid.convection != ConvectionSpec::Off {
            effects.push(Effect::Convection {
                scheme: scene.fluid.convection,
            });
        }
        if scene.fluid.viscosity > 0.0 {
            effects.push(Effect::Viscosity {
                mu: scene.fluid.viscosity,
                scheme: scene.fluid.viscous,
            });
        }
        if let Some(f) = &scene.body_force {
            if f.value != [0.0, 0.0] {
                effects.push(Effect::BodyForce {
                    value: f.value,
                    frequency: f.frequency,
                    phase: f.phase,
                });
            }
        }

        let mut bc = BoundaryConditions::periodic(grid.nx, grid.ny);
        for side in Side::ALL {
            let spec = match side {
                Side::West => &b.west,
                Side::East => &b.east,
                Side::South => &b.south,
                Side::North => &b.north,
            };
            let (sbc, mut side_effects) = resolve_side(&grid, side, spec);
            *bc.side_mut(side) = sbc;
            effects.append(&mut side_effects);
        }

        let open = crate::open_boundary::resolve(scene, &grid, &loaded.origin).map_err(
            |(key, message)| SceneError {
                diagnostics: vec![crate::error::Diagnostic {
                    source: loaded.origin.clone(),
                    position: None,
                    message: format!("{key}: {message}"),
                    hint: None,
                }],
            },
        )?;
        if let Some(o) = &open {
            let (north, south) = o.sides(grid.nx);
            bc.north = north;
            bc.south = south;
            effects.extend(open_effects(o, &grid, &scene.fluid));
        }

        let dt = scene.time.dt;
        let t_end = t_end(&scene.time).unwrap_or(dt);
        let steps = ((t_end / dt) - 1e-9).ceil().max(1.0) as usize;
        let structures =
            crate::structures::build(scene, &grid).map_err(|(key, message)| SceneError {
                diagnostics: vec![crate::error::Diagnostic {
                    source: loaded.origin.clone(),
                    position: None,
                    message: format!("{key}: {message}"),
                    hint: None,
                }],
            })?;
        effects.extend(structure_effects(scene, &grid, &structures));
        if let Some(d) = &scene.driving {
            effects.push(Effect::Driving {
                alpha: d.alpha,
                desired: match &d.desired {
                    crate::scene::DesiredVelocity::Waveform => {
                        format!("the inlet waveform {}", d.inlet_waveform)
                    }
                    crate::scene::DesiredVelocity::Womersley { .. } => {
                        "the exact Womersley profile".into()
                    }
                },
            });
        }
        if let Some(f) = &scene.feedback {
            effects.push(Effect::Feedback {
                beta: f.beta,
                target: f.pressure_waveform.clone(),
                response_time: f.response_time,
            });
        }
        let waveform_error = |key: &str, message: String| SceneError {
            diagnostics: vec![crate::error::Diagnostic {
                source: loaded.origin.clone(),
                position: None,
                message: format!("{key}: {message}"),
                hint: None,
            }],
        };
        let inlet_waveform = match &scene.driving {
            Some(d) if d.desired == crate::scene::DesiredVelocity::Waveform => Some(
                crate::waveforms::load(&d.inlet_waveform, &loaded.origin)
                    .map_err(|e| waveform_error("driving.inlet_waveform", e))?
                    .scaled(d.velocity_scale),
            ),
            _ => None,
        };
        let pressure_waveform = match &scene.feedback {
            Some(f) => Some(
                crate::waveforms::load(&f.pressure_waveform, &loaded.origin)
                    .map_err(|e| waveform_error("feedback.pressure_waveform", e))?
                    .scaled(f.pressure_scale * crate::units::DYN_PER_CM2_PER_MMHG),
            ),
            // The open vessel's target is its first outlet's (diagnostic `p_target`).
            None => open
                .as_ref()
                .and_then(|o| o.outlets.iter().find_map(|x| x.target.clone())),
        };
        let inlet_waveform =
            inlet_waveform.or_else(|| open.as_ref().map(|o| o.inlet_waveform.clone()));
        let mut model = Model {
            name: loaded.name.clone(),
            origin: loaded.origin.clone(),
            scene: scene.clone(),
            grid,
            bc,
            dt,
            t_end,
            steps,
            effects,
            structures,
            inlet_waveform,
            pressure_waveform,
            open,
        };
        let mut bc = model.bc.clone();
        model.update_boundary_values(0.0, &mut bc);
        model.bc = bc;
        Ok(model)
    }

    /// A velocity scale U for the convective limit (cm/s): the largest of the inlet and wall
    /// speeds, the exact solution's amplitude, and what the body force can drive —
    /// `|f|·T/ρ` over one forcing period T (for a steady force T is the run's length, capped by
    /// the Poiseuille balance `|f| L²/(8μ)` across a walled width L).
    pub fn velocity_scale(&self) -> f64 {
        let s = &self.scene;
        let rho = s.fluid.density;
        let mu = s.fluid.viscosity;
        let mut u: f64 = 0.0;
        for e in &self.effects {
            match e {
                Effect::Inlet(i) => u = u.max(i.velocity.abs()),
                Effect::Structure(st) => u = u.max(st.initial_speed),
                Effect::BodyForce {
                    value, frequency, ..
                } => {
                    for (k, f) in value.iter().enumerate() {
                        let f = f.abs();
                        let est = if *frequency > 0.0 {
                            // Inertia-limited response A/(ρω) to an oscillating force.
                            f / (rho * 2.0 * std::f64::consts::PI * frequency)
                        } else {
                            // A force along y is resisted by walls across x and vice versa.
                            let (walled, width) = if k == 1 {
                                (!self.grid.periodic_x, self.grid.width())
                            } else {
                                (!self.grid.periodic_y, self.grid.height())
                            };
                            let free = f * self.t_end / rho;
                            if walled && mu > 0.0 {
                                free.min(f * width * width / (8.0 * mu))
                            } else {
                                free
                            }
                        };
                        u = u.max(est);
                    }
                }
                _ => {}
            }
        }
        for side in Side::ALL {
            for v in &self.bc.side(side).tangential_velocity {
                u = u.max(v.abs());
            }
        }
        if let Some(w) = &self.inlet_waveform {
            // The lumen narrows downstream (R_up/R_dw) and the feedback adds flow: allow 1.5×.
            u = u.max(1.5 * w.max().1.abs().max(w.min().1.abs()));
        }
        if let Some(crate::scene::DesiredVelocity::Womersley {
            amplitude,
            frequency,
        }) = s.driving.as_ref().map(|d| &d.desired)
        {
            u = u.max(amplitude.abs() / (rho * 2.0 * std::f64::consts::PI * frequency));
        }
        match &s.exact {
            Some(ExactSpec::TaylorGreen { amplitude, .. }) => u = u.max(amplitude.abs()),
            Some(ExactSpec::Poiseuille {
                centerline_velocity,
                ..
            }) => u = u.max(centerline_velocity.abs()),
            Some(ExactSpec::Womersley {
                radius,
                amplitude,
                frequency,
            }) => {
                // Inertia-limited A/(ρω) at large α, viscosity-limited A R²/(2μ) at small α.
                let inertial = amplitude.abs() / (rho * 2.0 * std::f64::consts::PI * frequency);
                let viscous = if mu > 0.0 {
                    amplitude.abs() * radius * radius / (2.0 * mu)
                } else {
                    f64::INFINITY
                };
                u = u.max(inertial.min(viscous));
            }
            None => {}
        }
        u
    }

    /// The smallest of the effects' limits: the one that binds.
    pub fn binding_dt_limit(&self) -> Option<DtLimit> {
        self.effects
            .iter()
            .filter_map(|e| e.dt_limit(self))
            .min_by(|a, b| a.dt.total_cmp(&b.dt))
    }

    /// Fills the boundary values for time `t`: inlet normal velocities (grid sign convention:
    /// inflow on the north or east side is negative), outlet pressures, and the walls'
    /// tangential velocities. Every value is rewritten, so `bc` may come from anywhere with
    /// this model's face counts.
    pub fn update_boundary_values(&self, t: f64, bc: &mut BoundaryConditions) {
        for side in Side::ALL {
            let target = bc.side_mut(side);
            let own = self.bc.side(side);
            target.kinds.clone_from(&own.kinds);
            target
                .tangential_velocity
                .clone_from(&own.tangential_velocity);
            target.normal_velocity.clear();
            target.normal_velocity.resize(own.faces(), 0.0);
            target.pressure.clear();
            target.pressure.resize(own.faces(), 0.0);
        }
        for e in &self.effects {
            match e {
                Effect::Inlet(i) => {
                    let (lo, h) = side_axis(&self.grid, i.side);
                    let sign = -i.side.outward_sign();
                    let target = bc.side_mut(i.side);
                    for k in i.faces.clone() {
                        let c = lo + (k as f64 + 0.5) * h;
                        target.normal_velocity[k] = sign * i.speed_at(c, t);
                    }
                }
                Effect::Outlet(o) => {
                    let target = bc.side_mut(o.side);
                    for k in o.faces.clone() {
                        target.pressure[k] = o.pressure;
                    }
                }
                _ => {}
            }
        }
    }
}

/// The open boundary's parts as effects, with the limits of traction faces, resistive outlets
/// and backflow stabilisation.
fn open_effects(
    o: &crate::open_boundary::OpenBoundary,
    grid: &Grid,
    fluid: &crate::scene::FluidSpec,
) -> Vec<Effect> {
    let h = grid.hx;
    // Traction faces take the viscous normal stress explicitly (as Effect::Outlet).
    let traction_limit = (fluid.viscosity > 0.0).then(|| DtLimit {
        dt: h * h * fluid.density / (4.0 * fluid.viscosity),
        reason: format!("traction faces, explicit viscous stress: h²ρ/(4μ), h = {h} cm"),
    });
    // The backflow pressure −βρ(u·n)² uses the previous step's face velocity: an explicit
    // feedback of gain ≈ 4β|u|Δt/h on the face's inflow (estimate; the jet test of
    // tests/open_boundaries.rs blew up at β = 1, |u_in|Δt/h = 0.4, ran at β = 0.2).
    let u_in = o
        .inlet_waveform
        .values()
        .iter()
        .fold(0.0f64, |a, v| a.max(v.abs()));
    let backflow_limit = |beta: Option<f64>| {
        beta.filter(|b| *b > 0.0 && u_in > 0.0).map(|b| DtLimit {
            dt: h / (4.0 * b * u_in),
            reason: format!(
                "explicit backflow pressure β = {b}: h/(4βU), U = {u_in:.4} cm/s the inlet's peak centre velocity (estimate)"
            ),
        })
    };
    let tighter = |a: Option<DtLimit>, b: Option<DtLimit>| {
        let both: Vec<DtLimit> = a.into_iter().chain(b).collect();
        crate::ib::stability::binding(&both).cloned()
    };
    let at = |r: &Range<usize>| {
        format!(
            "faces {}..{} (x ∈ [{:.4}, {:.4}] cm)",
            r.start,
            r.end,
            grid.x0 + r.start as f64 * h,
            grid.x0 + r.end as f64 * h
        )
    };
    let mut out = vec![Effect::Open(OpenEffect {
        part: "open inlet",
        detail: format!(
            "north side {}, {:?} profile from {} × {}",
            at(&o.faces.inlet),
            o.inlet.profile,
            o.inlet.waveform,
            o.inlet.velocity_scale
        )
        .to_lowercase(),
        limit: None,
    })];
    for x in &o.outlets {
        out.push(Effect::Open(OpenEffect {
            part: "open outlet",
            detail: format!(
                "{} ({}): south side {}, {}",
                x.name,
                x.kind.name(),
                at(&x.faces),
                x.detail
            ),
            limit: tighter(x.limit.clone(), backflow_limit(x.backflow)),
        }));
    }
    let ext: Vec<String> = o
        .faces
        .exterior_north
        .iter()
        .map(|r| format!("north {}", at(r)))
        .chain(
            o.faces
                .exterior_south
                .iter()
                .map(|r| format!("south {}", at(r))),
        )
        .collect();
    out.push(Effect::Open(OpenEffect {
        part: "open exterior",
        detail: format!(
            "traction-free, p = 0: {}{}",
            ext.join(", "),
            o.exterior_backflow
                .map(|b| format!(", backflow β = {b}"))
                .unwrap_or_default()
        ),
        limit: tighter(traction_limit, backflow_limit(o.exterior_backflow)),
    }));
    out
}

/// The penalty stiffness K: the scene's, or `0.01 g/cm² / dt²` (docs/model.md A5).
pub fn penalty_stiffness(scene: &Scene) -> f64 {
    scene
        .ib
        .as_ref()
        .and_then(|ib| ib.penalty_stiffness)
        .unwrap_or(0.01 / (scene.time.dt * scene.time.dt))
}

/// One effect per force present on each curve, with the limit the IB estimates give.
fn structure_effects(scene: &Scene, grid: &Grid, s: &crate::structures::Structures) -> Vec<Effect> {
    use crate::ib::forces::{build_forces, PenaltyMass};
    use crate::ib::stability::StabilityContext;
    let kernel = scene.ib.clone().unwrap_or_default().kernel.kernel();
    let mut out = Vec::new();
    for curve in &s.curves {
        let ctx = StabilityContext {
            density: scene.fluid.density,
            h: grid.h(),
            kernel_support: kernel.support(),
            ds_min: curve.ds_min(),
        };
        let tethered = curve.tethered_points().len();
        let detail = format!(
            "{} points{}, ds ≥ {:.3e} cm, {} kernel",
            curve.len(),
            if tethered > 0 {
                format!(" ({tethered} tethered at their reference positions)")
            } else {
                String::new()
            },
            ctx.ds_min,
            kernel.name()
        );
        // A force of stiffness k moves the fluid within the kernel's reach (mass m_f) at up to
        // |F|/(m_f ω) with ω = √(k/m_f) = 2/dt_limit: that bounds the speed the initial strain
        // can drive. Dissipative and limit-free forces add nothing.
        let fluid_mass = scene.fluid.density * kernel.support() as f64 * grid.h();
        let forces = build_forces(curve);
        let rest = vec![[0.0; 2]; curve.len()];
        let mut force = vec![[0.0; 2]; curve.len()];
        let initial_speed = forces
            .iter()
            .filter_map(|f| {
                let limit = f.dt_limit(&ctx)?;
                force.fill([0.0; 2]);
                f.accumulate(curve, &curve.x, &rest, &mut force);
                let peak = force.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max);
                Some(peak * limit.dt / (2.0 * fluid_mass))
            })
            .fold(0.0, f64::max);
        for f in &forces {
            out.push(Effect::Structure(StructureEffect {
                structure: curve.name.clone(),
                force: f.name().to_string(),
                detail: detail.clone(),
                limit: f.dt_limit(&ctx),
                initial_speed,
            }));
        }
        if let Some(p) = PenaltyMass::from_curve(curve, penalty_stiffness(scene)) {
            use crate::ib::forces::LagrangianForce;
            out.push(Effect::Structure(StructureEffect {
                structure: curve.name.clone(),
                force: "penalty mass".into(),
                detail: format!("{detail}, K = {:.3e} dyn/cm³", p.k),
                limit: p.dt_limit(&ctx),
                initial_speed,
            }));
        }
    }
    out
}

/// Start and spacing of the boundary faces along a side.
fn side_axis(grid: &Grid, side: Side) -> (f64, f64) {
    if side.normal_is_x() {
        (grid.y0, grid.hy)
    } else {
        (grid.x0, grid.hx)
    }
}

/// The per-face kinds and the inlet/outlet effects of one side.
fn resolve_side(grid: &Grid, side: Side, spec: &SideSpec) -> (SideBc, Vec<Effect>) {
    let (lo, h) = side_axis(grid, side);
    let faces = if side.normal_is_x() { grid.ny } else { grid.nx };
    let hi = lo + faces as f64 * h;
    let mut effects = Vec::new();
    // Tangential wall speed per face; nodes take it from the faces beside them.
    let mut face_speed = vec![0.0; faces];

    let mut add = |cond: Condition<'_>,
                   segment: Option<usize>,
                   from: f64,
                   to: f64,
                   range: Range<usize>,
                   sbc: &mut SideBc| {
        for k in range.clone() {
            sbc.kinds[k] = match cond {
                Condition::Wall(_) | Condition::Inlet(_) => FaceBc::Velocity,
                Condition::Outlet(o) => FaceBc::Pressure {
                    traction: o.condition == OutletCondition::Traction,
                },
            };
            if let Condition::Wall(v) = cond {
                face_speed[k] = v;
            }
        }
        match cond {
            Condition::Wall(_) => {}
            Condition::Inlet(i) => effects.push(Effect::Inlet(InletEffect {
                side,
                segment,
                from,
                to,
                faces: range,
                profile: i.profile,
                velocity: i.velocity,
                ramp: i.ramp,
            })),
            Condition::Outlet(o) => effects.push(Effect::Outlet(OutletEffect {
                side,
                segment,
                from,
                to,
                faces: range,
                condition: o.condition,
                pressure: o.pressure,
            })),
        }
    };

    let mut sbc = SideBc::uniform(FaceBc::Velocity, faces);
    match spec {
        SideSpec::Periodic => sbc = SideBc::uniform(FaceBc::Periodic, faces),
        SideSpec::Wall { velocity } => {
            add(Condition::Wall(*velocity), None, lo, hi, 0..faces, &mut sbc)
        }
        SideSpec::Inlet(i) => add(Condition::Inlet(i), None, lo, hi, 0..faces, &mut sbc),
        SideSpec::Outlet(o) => add(Condition::Outlet(o), None, lo, hi, 0..faces, &mut sbc),
        SideSpec::Segmented { segments } => {
            // A face whose centre sits exactly on the shared end of two segments goes to the
            // first one listed.
            let mut taken = vec![false; faces];
            for (k, s) in segments.iter().enumerate() {
                let range = segment_faces(lo, h, faces, s.from, s.to);
                let range = shrink_to_free(range, &taken);
                for f in range.clone() {
                    taken[f] = true;
                }
                let cond = match &s.condition {
                    SegmentCondition::Wall { velocity } => Condition::Wall(*velocity),
                    SegmentCondition::Inlet(i) => Condition::Inlet(i),
                    SegmentCondition::Outlet(o) => Condition::Outlet(o),
                };
                add(cond, Some(k), s.from, s.to, range, &mut sbc);
            }
        }
    }
    if !matches!(spec, SideSpec::Periodic) {
        for node in 0..=faces {
            let mut sum = 0.0;
            let mut n = 0;
            for f in [node.checked_sub(1), (node < faces).then_some(node)]
                .into_iter()
                .flatten()
            {
                if sbc.kinds[f] == FaceBc::Velocity {
                    sum += face_speed[f];
                    n += 1;
                }
            }
            sbc.tangential_velocity[node] = if n > 0 { sum / n as f64 } else { 0.0 };
        }
    }
    (sbc, effects)
}

/// Drops faces already claimed by an earlier segment from the ends of a range.
fn shrink_to_free(mut range: Range<usize>, taken: &[bool]) -> Range<usize> {
    while range.start < range.end && taken[range.start] {
        range.start += 1;
    }
    while range.end > range.start && taken[range.end - 1] {
        range.end -= 1;
    }
    range
}

#[derive(Clone, Copy)]
enum Condition<'a> {
    Wall(f64),
    Inlet(&'a InletSpec),
    Outlet(&'a OutletSpec),
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::parse_scene;

    fn model(text: &str, sets: &[&str]) -> Model {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let loaded = parse_scene(text, "t.toml", &sets).unwrap_or_else(|e| panic!("{e}"));
        Model::from_scene(&loaded).unwrap()
    }

    fn names(m: &Model) -> Vec<&'static str> {
        m.effects.iter().map(Effect::name).collect()
    }

    const CHANNEL: &str = r#"
[domain]
x = [-0.5, 0.5]
y = [0.0, 4.0]
cells = [16, 64]
[fluid]
viscosity = 0.25
[time]
dt = 1e-3
end = 0.1
[boundary.west]
kind = "wall"
[boundary.east]
kind = "wall"
[boundary.north]
kind = "inlet"
velocity = 6.0
[boundary.south]
kind = "outlet"
pressure = 10.0
"#;

    const SEGMENTED: &str = r#"
[domain]
x = [-2.0, 2.0]
y = [0.0, 4.0]
cells = [16, 16]
[time]
dt = 1e-3
cycles = 2
period = 0.5
[boundary.west]
kind = "wall"
[boundary.east]
kind = "wall"
velocity = 3.0
[boundary.north]
kind = "segmented"
segments = [
  { from = -1.0, to = 1.0, condition = { kind = "inlet", velocity = 10.0, ramp = 0.1 } },
  { from = 1.0, to = 2.0, condition = { kind = "outlet", condition = "traction" } },
]
[boundary.south]
kind = "outlet"
"#;

    #[test]
    fn effects_follow_the_scene() {
        let m = model(CHANNEL, &[]);
        assert_eq!(names(&m), ["convection", "viscosity", "outlet", "inlet"]);
        let m = model(CHANNEL, &["fluid.convection=off"]);
        assert_eq!(names(&m), ["viscosity", "outlet", "inlet"]);
        let m = model(CHANNEL, &["fluid.viscosity=0"]);
        assert_eq!(names(&m), ["convection", "outlet", "inlet"]);
        let m = model(CHANNEL, &["body_force.value=[0, 0]"]);
        assert!(!names(&m).contains(&"body force"));
        let m = model(
            CHANNEL,
            &["body_force.value=[0, -2.5]", "body_force.frequency=1"],
        );
        assert_eq!(names(&m)[2], "body force");
    }

    #[test]
    fn time_and_grid_are_resolved() {
        let m = model(SEGMENTED, &[]);
        assert_eq!(m.t_end, 1.0);
        assert_eq!(m.steps, 1000);
        assert!(!m.grid.periodic_x && !m.grid.periodic_y);
        assert_eq!(m.grid.h(), 0.25);
        let m = model(CHANNEL, &["time.dt=3e-3"]);
        assert_eq!(m.steps, 34);
    }

    #[test]
    fn segment_faces_are_assigned_by_their_centres() {
        let m = model(SEGMENTED, &[]);
        let north = &m.bc.north;
        // h = 0.25, centres at -2 + (k + ½)h: inlet [-1, 1] holds k = 4..12, outlet [1, 2]
        // holds k = 12..16, the rest are walls.
        for k in 0..16 {
            let want = match k {
                4..=11 => FaceBc::Velocity,
                12..=15 => FaceBc::Pressure { traction: true },
                _ => FaceBc::Velocity,
            };
            assert_eq!(north.kinds[k], want, "face {k}");
        }
        let Effect::Inlet(inlet) = &m.effects.iter().find(|e| e.name() == "inlet").unwrap() else {
            unreachable!()
        };
        assert_eq!(inlet.faces, 4..12);
        assert_eq!(inlet.segment, Some(0));
        assert_eq!(
            m.bc.south.kinds,
            vec![FaceBc::Pressure { traction: false }; 16]
        );
        assert!(m.bc.west.kinds.iter().all(|k| *k == FaceBc::Velocity));
        // The moving east wall's speed sits on its nodes.
        assert!(m.bc.east.tangential_velocity.iter().all(|v| *v == 3.0));
        assert!(m.bc.west.tangential_velocity.iter().all(|v| *v == 0.0));
    }

    #[test]
    fn inlet_values_have_the_right_sign_and_ramp() {
        let m = model(SEGMENTED, &[]);
        let mut bc = m.bc.clone();
        m.update_boundary_values(1e6, &mut bc);
        // North inflow points to −y.
        assert!(bc.north.normal_velocity[4..12].iter().all(|v| *v < 0.0));
        assert!(bc.north.normal_velocity[..4].iter().all(|v| *v == 0.0));
        // Face 7 has its centre at −0.125: s = 0.4375 along [-1, 1], 4s(1−s) = 0.984375.
        assert!((bc.north.normal_velocity[7] + 10.0 * 0.984375).abs() < 1e-12);
        m.update_boundary_values(0.1, &mut bc);
        let f = 1.0 - (-1.0f64).exp();
        assert!((bc.north.normal_velocity[7] + 10.0 * 0.984375 * f).abs() < 1e-12);
        // At t = 0 the ramped inlet is closed.
        assert!(m.bc.north.normal_velocity.iter().all(|v| *v == 0.0));

        let m = model(CHANNEL, &["boundary.north.kind=inlet", "time.end=0.2"]);
        let mut bc = m.bc.clone();
        m.update_boundary_values(0.0, &mut bc);
        assert!(bc.north.normal_velocity.iter().all(|v| *v < 0.0));
        assert!(bc.south.pressure.iter().all(|p| *p == 10.0));
        // The same inlet on the south side flows in along +y.
        let flipped = CHANNEL
            .replace("kind = \"inlet\"\nvelocity = 6.0", "kind = \"outlet\"")
            .replace(
                "kind = \"outlet\"\npressure = 10.0",
                "kind = \"inlet\"\nvelocity = 6.0",
            );
        let m = model(&flipped, &[]);
        assert!(matches!(m.bc.north.kinds[0], FaceBc::Pressure { .. }));
        assert!(m.bc.south.normal_velocity.iter().all(|v| *v > 0.0));
    }

    #[test]
    fn parabolic_flux_is_two_thirds_peak_times_width() {
        for n in [16usize, 64, 256] {
            let text = CHANNEL.replace("cells = [16, 64]", &format!("cells = [{n}, {}]", 4 * n));
            let m = model(&text, &[]);
            let q: f64 =
                m.bc.north
                    .normal_velocity
                    .iter()
                    .map(|v| -v * m.grid.hx)
                    .sum();
            let exact = 2.0 / 3.0 * 6.0 * 1.0;
            // Midpoint rule on a parabola: relative error 1/(2 n²).
            let rel = (q - exact).abs() / exact;
            assert!(rel <= 0.5 / (n * n) as f64 + 1e-12, "n = {n}: rel {rel}");
        }
    }

    #[test]
    fn dt_limits_and_the_binding_one() {
        let m = model(CHANNEL, &["fluid.viscous=explicit"]);
        let h = 1.0 / 16.0;
        let conv = m.effects[0].dt_limit(&m).unwrap();
        assert!((conv.dt - h / 6.0).abs() < 1e-15);
        let visc = m.effects[1].dt_limit(&m).unwrap();
        assert!((visc.dt - h * h * 1.05 / (10.0 * 0.25)).abs() < 1e-15);
        assert_eq!(m.binding_dt_limit().unwrap().dt, visc.dt.min(conv.dt));
        let m = model(CHANNEL, &["fluid.convection=off"]);
        assert!(
            m.binding_dt_limit().is_none(),
            "Crank–Nicolson imposes no limit"
        );
    }

    #[test]
    fn body_force_sets_the_velocity_scale() {
        let periodic = r#"
[domain]
x = [-1.0, 1.0]
y = [0.0, 2.0]
cells = [8, 8]
[time]
dt = 1e-3
end = 2.0
[body_force]
value = [0.0, 10.0]
frequency = 2.0
"#;
        let m = model(periodic, &[]);
        assert!(
            (m.velocity_scale() - 10.0 / (1.05 * 2.0 * std::f64::consts::PI * 2.0)).abs() < 1e-12
        );
        let m = model(periodic, &["body_force.frequency=0"]);
        assert!((m.velocity_scale() - 10.0 * 2.0 / 1.05).abs() < 1e-12);
    }
}
