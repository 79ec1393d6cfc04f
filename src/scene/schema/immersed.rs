//! The immersed parts of a scene: `[ib]` (kernel, scheme, penalty), `[[structures]]`,
//! `[wall]` (the vessel wall's coefficients), `[driving]` and `[feedback]`.

use super::*;

/// `[ib]`: how the immersed boundary couples to the fluid.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct IbSpec {
    /// Delta kernel: `peskin4` (default), `cosine4`, `roma3`, `bao6`, `linear`,
    /// `composite_bspline`.
    #[serde(default = "default_kernel")]
    pub kernel: crate::ib::kernels::KernelKind,
    /// `midpoint` (one fluid solve per step, default), `paper_two_step` (the paper's
    /// preliminary and final substeps, two fluid solves) or `stiff` (midpoint with implicit
    /// massive points and semi-implicit bending).
    #[serde(default)]
    pub scheme: IbSchemeSpec,
    /// Penalty stiffness K of the massive wall (dyn/cm³); default `0.01 g/cm² / dt²`
    /// (docs/model.md A5), which keeps K·dt² far below the fluid-side limit.
    #[serde(default)]
    pub penalty_stiffness: Option<f64>,
    /// The penalty-stretch guard: the run stops when a massive point's |Y − X| exceeds this
    /// fraction of h (default [`DEFAULT_MAX_STRETCH`]).
    #[serde(default)]
    pub max_stretch: Option<f64>,
    /// Under `stiff`: the filter's mobility along the walls, `smoothed` (default, any wall) or
    /// `aligned` (walls along grid lines, points half a cell apart: the saw-tooth the kernel
    /// cannot see is left explicit; stable over one cycle, not over three on the paper's grid;
    /// docs/ib.md §12, "Which mobility").
    #[serde(default)]
    pub stiff_mobility: crate::ib::stiff::StiffMobility,
}

/// Default `[ib] max_stretch` (in h): 0.5 h. Measured: the default scene reaches between 0.1 h
/// and 0.15 h in its first cycle (the guard at 0.1 h stops it at step 12), the symmetric
/// stenosis at 32×128 stays under 0.2 h over its cycle, and the s-bend centerline vessel of
/// tests/centerline_run.rs (dt at its binding limit) reaches 0.28 h at step 8 and runs on;
/// 0.5 h leaves 1.8× over the largest of these and stops a mass half a cell behind its wall,
/// before its spread force lands in another cell (docs/ib.md §13).
pub const DEFAULT_MAX_STRETCH: f64 = 0.5;

fn default_kernel() -> crate::ib::kernels::KernelKind {
    crate::ib::kernels::KernelKind::Peskin4
}

impl Default for IbSpec {
    fn default() -> Self {
        IbSpec {
            kernel: default_kernel(),
            scheme: IbSchemeSpec::default(),
            penalty_stiffness: None,
            max_stretch: None,
            stiff_mobility: Default::default(),
        }
    }
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum IbSchemeSpec {
    #[default]
    Midpoint,
    PaperTwoStep,
    /// Midpoint with implicit massive points and semi-implicit bending (docs/ib.md §12).
    Stiff,
}

/// `[[structures]]`: one immersed curve.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StructureSpec {
    pub name: String,
    /// The initial shape.
    pub shape: CurveShapeSpec,
    /// The target shape Z of the target springs; default the initial shape.
    #[serde(default)]
    pub reference: Option<CurveShapeSpec>,
    /// Lagrangian spacing (cm); default h/2.
    #[serde(default)]
    pub ds: Option<f64>,
    /// Target-spring stiffness c_s (dyn/cm³).
    #[serde(default)]
    pub stiffness: f64,
    /// Wall damping c_r (dyn·s/cm³).
    #[serde(default)]
    pub damping: f64,
    /// Bending rigidity c_b (dyn·cm).
    #[serde(default)]
    pub bending: f64,
    /// Stretching modulus (dyn/cm), tension per unit strain between neighbours.
    #[serde(default)]
    pub tension: f64,
    /// Rest length of the stretching springs relative to the reference spacing (< 1: taut).
    #[serde(default = "one")]
    pub rest_ratio: f64,
    /// Mass M (g/cm²), carried by penalty-tethered massive points.
    #[serde(default)]
    pub mass: f64,
    /// Couple the curve to the fluid at its reference positions (a nearly rigid holder whose
    /// displacement stays ≪ h; docs/ib.md §11).
    #[serde(default)]
    pub tethered: bool,
}

/// A curve given by its shape.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum CurveShapeSpec {
    Circle {
        center: [f64; 2],
        radius: f64,
    },
    Ellipse {
        center: [f64; 2],
        a: f64,
        b: f64,
    },
    /// A polyline through `points` (cm), resampled to spacing ds.
    Polyline {
        points: Vec<[f64; 2]>,
        #[serde(default)]
        closed: bool,
    },
}

/// `[wall]`: coefficients of the vessel's segments (Table 1 for the artery).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// Arterial target stiffness c_s (dyn/cm³), Table 1: 7×10⁵.
    #[serde(default = "d_wall_stiffness")]
    pub stiffness: f64,
    /// Arterial damping c_r (dyn·s/cm³), Table 1: 0–8000.
    #[serde(default)]
    pub damping: f64,
    /// Bending rigidity c_b (dyn·cm) of every segment, Table 1: 40.
    #[serde(default = "d_wall_bending")]
    pub bending: f64,
    /// Arterial wall mass M (g/cm²), Table 1: 1.06 (read as g/cm², docs/model.md A2).
    #[serde(default = "d_wall_mass")]
    pub mass: f64,
    /// Stretching modulus of the artery (dyn/cm); not in the paper.
    #[serde(default)]
    pub tension: f64,
    /// Target stiffness of the rigid bridges (100 c_s, A3).
    #[serde(default = "d_bridge_stiffness")]
    pub bridge_stiffness: f64,
    /// Damping of the bridges (dyn·s/cm³). Their stiff target springs have an oscillation of
    /// their own near the step's Nyquist frequency that neither scheme damps (the trapezoidal
    /// rule under `stiff`, leapfrog under the explicit ones); undamped it grows over the
    /// cycles into a pressure ringing of ±15 mmHg at the bridge and doubles the pressure
    /// solve's cycles (docs/ib.md §12, "The bridges' own oscillation"). 0 turns it off.
    #[serde(default = "d_bridge_damping")]
    pub bridge_damping: f64,
    /// Open layout: the anchors couple to the fluid at their reference positions (docs/ib.md
    /// §11). `false` lets them move with their stencils like every other point.
    #[serde(default = "yes")]
    pub tethered_anchors: bool,
    /// Target stiffness of the reservoir walls (c_s/20, A3).
    #[serde(default = "d_reservoir_stiffness")]
    pub reservoir_stiffness: f64,
    /// Transmural pressure (mmHg) the arterial wall starts loaded with: the initial shape is
    /// the reference Z moved outward by p/c_s (tapered to zero over `preload_taper` at the
    /// bridges), so the lumen starts at the diastolic diameter and the feedback need not pump
    /// the start-up inflation in (docs/model.md A7). 0 = start at Z (the paper).
    #[serde(default)]
    pub initial_pressure: f64,
    /// Length (cm) over which the initial displacement ramps from 0 at a bridge to its full
    /// value.
    #[serde(default = "d_preload_taper")]
    pub preload_taper: f64,
}

fn yes() -> bool {
    true
}

fn d_preload_taper() -> f64 {
    0.5
}

fn d_wall_stiffness() -> f64 {
    7e5
}
fn d_wall_bending() -> f64 {
    40.0
}
fn d_wall_mass() -> f64 {
    1.06
}
fn d_bridge_stiffness() -> f64 {
    7e7
}
fn d_bridge_damping() -> f64 {
    30.0
}
fn d_reservoir_stiffness() -> f64 {
    3.5e4
}

impl Default for WallSpec {
    fn default() -> Self {
        WallSpec {
            stiffness: d_wall_stiffness(),
            damping: 0.0,
            bending: d_wall_bending(),
            mass: d_wall_mass(),
            tension: 0.0,
            bridge_stiffness: d_bridge_stiffness(),
            bridge_damping: d_bridge_damping(),
            tethered_anchors: true,
            reservoir_stiffness: d_reservoir_stiffness(),
            initial_pressure: 0.0,
            preload_taper: d_preload_taper(),
        }
    }
}

/// `[driving]`: f₀ = α(u₀ − u) in Ω_up and Ω_dw (Eq. 15).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DrivingSpec {
    /// α in g/(cm³·s) (A4: 5×10⁴), integrated exactly so it sets no time-step limit.
    #[serde(default = "d_alpha")]
    pub alpha: f64,
    /// What the regions drive towards.
    #[serde(default)]
    pub desired: DesiredVelocity,
    /// Centre-velocity waveform of Ω_up (CSV `t_s,velocity_cm_s`, positive downstream);
    /// relative paths are taken from the scene file's folder, then the working directory.
    #[serde(default = "d_inlet_waveform")]
    pub inlet_waveform: String,
    /// Factor on the waveform (1 = as in the file).
    #[serde(default = "one")]
    pub velocity_scale: f64,
}

fn d_alpha() -> f64 {
    5e4
}
fn d_inlet_waveform() -> String {
    "cases/data/aorta_velocity.csv".into()
}

impl Default for DrivingSpec {
    fn default() -> Self {
        DrivingSpec {
            alpha: d_alpha(),
            desired: DesiredVelocity::default(),
            inlet_waveform: d_inlet_waveform(),
            velocity_scale: 1.0,
        }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DesiredVelocity {
    /// Ω_up follows the inlet waveform with a parabolic profile; Ω_dw follows the feedback.
    /// (An empty struct variant, not a unit one: serde lets an internally tagged unit variant
    /// take any other key silently; an empty struct variant refuses them.)
    Waveform {},
    /// Both regions follow the exact 2D Womersley solution (the paper's second validation).
    Womersley {
        /// Driving amplitude A of the equivalent pressure gradient (dyn/cm³).
        amplitude: f64,
        #[serde(default = "one")]
        frequency: f64,
    },
}

impl Default for DesiredVelocity {
    fn default() -> Self {
        DesiredVelocity::Waveform {}
    }
}

/// `[feedback]`: Q_dw = Q_up − β(p̃(t) − (p_in − p_ex)) (Eq. 18).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FeedbackSpec {
    /// β in cm²/s per dyn/cm² (A6: 10⁻³).
    #[serde(default = "d_beta")]
    pub beta: f64,
    /// Target transmural pressure waveform (CSV `t_s,pressure_mmhg`).
    #[serde(default = "d_pressure_waveform")]
    pub pressure_waveform: String,
    /// Factor on the pressure waveform.
    #[serde(default = "one")]
    pub pressure_scale: f64,
    /// Response time τ_q of Ω_dw's flux to the feedback (s): Q_dw relaxes towards Eq. 18's
    /// value as dQ_dw/dt = (Q_fb − Q_dw)/τ_q (backward Euler). Absent: the inertial time
    /// β ρ L / (2 R_dw) of the periodic fluid loop of length L (docs/model.md A6); 0: Eq. 18
    /// applied instantaneously, as written in the paper.
    #[serde(default)]
    pub response_time: Option<f64>,
}

fn d_beta() -> f64 {
    1e-3
}
fn d_pressure_waveform() -> String {
    "cases/data/aorta_pressure.csv".into()
}

impl Default for FeedbackSpec {
    fn default() -> Self {
        FeedbackSpec {
            beta: d_beta(),
            pressure_waveform: d_pressure_waveform(),
            pressure_scale: 1.0,
            response_time: None,
        }
    }
}
