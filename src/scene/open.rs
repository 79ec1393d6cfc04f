//! Scene sections of the open vessel (`[vessel] layout = "open"`): the `[inlet]` across the
//! lumen on the upstream (north) side, the `[[outlets]]` on the downstream (south) side and the
//! `[exterior]` treatment of the rest of both sides. docs/scenes.md lists every key;
//! docs/boundaries.md explains the treatments.

use serde::{Deserialize, Serialize};

fn one() -> f64 {
    1.0
}
fn d_inlet_waveform() -> String {
    "cases/data/aorta_velocity.csv".into()
}
fn d_pressure_waveform() -> String {
    "cases/data/aorta_pressure.csv".into()
}
fn d_harmonics() -> usize {
    20
}
fn d_gap_cells() -> f64 {
    3.0
}

/// `[inlet]`: a velocity inlet across the lumen on the upstream side.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OpenInletSpec {
    /// Centre-velocity waveform (CSV `t_s,velocity_cm_s`, positive downstream), as for the
    /// driving regions; the inflow is Q = (4/3) R_up v_c for both profiles.
    #[serde(default = "d_inlet_waveform")]
    pub waveform: String,
    /// Factor on the waveform (−1 reverses the flow).
    #[serde(default = "one")]
    pub velocity_scale: f64,
    #[serde(default)]
    pub profile: OpenInletProfile,
    /// Harmonics of the flux used by the Womersley profile.
    #[serde(default = "d_harmonics")]
    pub harmonics: usize,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum OpenInletProfile {
    /// v_c(t)(1 − (x − x_c)²/R²).
    #[default]
    Parabolic,
    /// Mode by mode from the flux waveform (docs/model.md §11).
    Womersley,
}

/// One `[[outlets]]` entry. `kind` selects the model; the keys it needs are checked in
/// validation (a key another kind uses is an error, so nothing is silently ignored).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutletModelSpec {
    /// Names the outlet's columns in series.csv (`q_out_<name>`, …): letters, digits, `_`.
    pub name: String,
    pub kind: OutletKind,
    /// Extent along the downstream side (cm, x); default the lumen. Required with several
    /// outlets.
    #[serde(default)]
    pub from: Option<f64>,
    #[serde(default)]
    pub to: Option<f64>,
    /// Target pressure p̃(t) (CSV `t_s,pressure_mmhg`): followed by `pressure` and
    /// `traction`, fitted by `windkessel` with `fit = true`, written as `p_target`. Default
    /// cases/data/aorta_pressure.csv.
    #[serde(default)]
    pub pressure_waveform: Option<String>,
    #[serde(default = "one")]
    pub pressure_scale: f64,
    /// `resistance`: R in dyn·s/cm⁴ (2D: pressure per flux in cm²/s).
    #[serde(default)]
    pub resistance: Option<f64>,
    /// `windkessel`: R_p, R_d in dyn·s/cm⁴, C in cm²/(dyn/cm²).
    #[serde(default)]
    pub r_proximal: Option<f64>,
    #[serde(default)]
    pub compliance: Option<f64>,
    #[serde(default)]
    pub r_distal: Option<f64>,
    /// `windkessel`: fit R_p, C, R_d to the mean and pulse of the target for the inlet flux.
    #[serde(default)]
    pub fit: bool,
    /// `resistance`, `windkessel`: reference (venous) pressure, mmHg.
    #[serde(default)]
    pub p_ref_mmhg: f64,
    /// Backflow stabilisation β_bf ∈ [0, 1] (0.2 is usual): off unless given.
    #[serde(default)]
    pub backflow: Option<f64>,
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum OutletKind {
    /// p = p̃(t) on the outlet faces.
    Pressure,
    /// p − μ ∂u_n/∂n = p̃(t), time-centred (docs/model.md §10).
    Traction,
    /// p = p_ref + R Q, Q the outlet flux of the previous step.
    Resistance,
    /// C dP_d/dt = Q − (P_d − P_ref)/R_d, P = P_d + R_p Q.
    Windkessel,
}

impl OutletKind {
    pub fn name(self) -> &'static str {
        match self {
            OutletKind::Pressure => "pressure",
            OutletKind::Traction => "traction",
            OutletKind::Resistance => "resistance",
            OutletKind::Windkessel => "windkessel",
        }
    }
}

impl OutletModelSpec {
    /// The target pressure waveform and its scale, when the outlet has one.
    pub fn target(&self) -> Option<(String, f64)> {
        match (self.kind, &self.pressure_waveform) {
            (_, Some(w)) => Some((w.clone(), self.pressure_scale)),
            (OutletKind::Resistance, None) => None,
            (_, None) => Some((d_pressure_waveform(), self.pressure_scale)),
        }
    }
}

/// `[exterior]`: the parts of the upstream and downstream sides outside the lumen.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ExteriorSpec {
    #[serde(default)]
    pub kind: ExteriorKind,
    /// No-slip stub between the lumen's faces and the open exterior faces, in cells (room for
    /// the wall's kernel support, 2h for the 4-point kernels).
    #[serde(default = "d_gap_cells")]
    pub gap_cells: f64,
    /// Backflow stabilisation on the exterior faces (off unless given).
    #[serde(default)]
    pub backflow: Option<f64>,
}

impl Default for ExteriorSpec {
    fn default() -> Self {
        ExteriorSpec {
            kind: ExteriorKind::Open,
            gap_cells: d_gap_cells(),
            backflow: None,
        }
    }
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ExteriorKind {
    /// Traction-free, zero reference pressure: the tissue can be displaced as the artery swells.
    #[default]
    Open,
}

/// The checks of the open-vessel sections (called from `validate`): which sections go with
/// which layout, required and foreign keys per outlet kind, ranges.
pub(super) fn validate_open(scene: &super::Scene, p: &mut super::validate::Problems) {
    use crate::vessel::VesselLayout;
    let open = scene
        .vessel
        .as_ref()
        .is_some_and(|v| v.layout == VesselLayout::Open);
    if !open {
        for (key, given) in [
            ("inlet", scene.inlet.is_some()),
            ("outlets", !scene.outlets.is_empty()),
            ("exterior", scene.exterior.is_some()),
        ] {
            if given {
                p.push(
                    key,
                    format!(
                        "[{key}] belongs to an open vessel: expected [vessel] layout = \"open\""
                    ),
                );
            }
        }
        return;
    }
    for (key, given) in [
        ("driving", scene.driving.is_some()),
        ("feedback", scene.feedback.is_some()),
    ] {
        if given {
            p.push(
                key,
                format!("[{key}] belongs to the periodic box: the open vessel has a real inlet and outlets (use [inlet] and [[outlets]])"),
            );
        }
    }
    for (name, side) in [
        ("north", &scene.boundary.north),
        ("south", &scene.boundary.south),
    ] {
        if !matches!(side, super::SideSpec::Periodic) {
            p.push(
                format!("boundary.{name}"),
                format!("boundary.{name} is set by the open vessel from [inlet], [[outlets]] and [exterior]: leave it out"),
            );
        }
    }
    match &scene.inlet {
        None => p.push(
            "inlet",
            "an open vessel needs an [inlet] (the upstream velocity waveform)",
        ),
        Some(i) => {
            p.finite("inlet.velocity_scale", i.velocity_scale, "");
            if i.harmonics == 0 {
                p.push(
                    "inlet.harmonics",
                    "inlet.harmonics = 0: expected at least 1",
                );
            }
            if i.profile == OpenInletProfile::Womersley && scene.fluid.viscosity <= 0.0 {
                p.push(
                    "inlet.profile",
                    "inlet.profile = \"womersley\" needs fluid.viscosity > 0",
                );
            }
        }
    }
    if scene.outlets.is_empty() {
        p.push(
            "outlets",
            "an open vessel needs at least one [[outlets]] entry",
        );
    }
    let several = scene.outlets.len() > 1;
    for (k, o) in scene.outlets.iter().enumerate() {
        let key = |f: &str| format!("outlets.{k}.{f}");
        let good_name = !o.name.is_empty()
            && o.name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !good_name {
            p.push(
                key("name"),
                format!(
                    "{} = {:?}: expected letters, digits or _ (it names the series.csv columns)",
                    key("name"),
                    o.name
                ),
            );
        }
        if scene.outlets[..k].iter().any(|other| other.name == o.name) {
            p.push(
                key("name"),
                format!(
                    "{} = {:?}: another outlet has this name",
                    key("name"),
                    o.name
                ),
            );
        }
        match (o.from, o.to) {
            (Some(a), Some(b)) => {
                if !(a.is_finite() && b.is_finite() && a < b) {
                    p.push(
                        key("to"),
                        format!(
                            "{} = [{a}, {b}]: expected from < to (cm along x)",
                            key("from")
                        ),
                    );
                }
            }
            (None, None) if several => p.push(
                key("from"),
                format!(
                    "{}: with several outlets each needs from and to (cm along x)",
                    key("from")
                ),
            ),
            (None, None) => {}
            _ => p.push(
                key("to"),
                format!("{}: give both from and to, or neither", key("from")),
            ),
        }
        p.finite(&key("pressure_scale"), o.pressure_scale, "");
        p.finite(&key("p_ref_mmhg"), o.p_ref_mmhg, "in mmHg");
        if let Some(b) = o.backflow {
            if !(b.is_finite() && (0.0..=1.0).contains(&b)) {
                p.range(&key("backflow"), b, "a value in [0, 1] (0.2 is usual)");
            }
        }
        let kind = o.kind.name();
        let foreign = |p: &mut super::validate::Problems, f: &str, given: bool| {
            if given {
                p.push(
                    key(f),
                    format!("{}: not a parameter of a {kind} outlet", key(f)),
                );
            }
        };
        let wk_params = [
            ("r_proximal", o.r_proximal),
            ("compliance", o.compliance),
            ("r_distal", o.r_distal),
        ];
        match o.kind {
            OutletKind::Pressure | OutletKind::Traction => {
                foreign(p, "resistance", o.resistance.is_some());
                for (f, v) in wk_params {
                    foreign(p, f, v.is_some());
                }
                foreign(p, "fit", o.fit);
                foreign(p, "p_ref_mmhg", o.p_ref_mmhg != 0.0);
            }
            OutletKind::Resistance => {
                for (f, v) in wk_params {
                    foreign(p, f, v.is_some());
                }
                foreign(p, "fit", o.fit);
                match o.resistance {
                    None => p.push(
                        key("resistance"),
                        format!(
                            "{}: a resistance outlet needs resistance (dyn·s/cm⁴)",
                            key("resistance")
                        ),
                    ),
                    Some(r) => p.non_negative(&key("resistance"), r, "in dyn·s/cm⁴"),
                }
            }
            OutletKind::Windkessel => {
                foreign(p, "resistance", o.resistance.is_some());
                let given = wk_params.iter().filter(|(_, v)| v.is_some()).count();
                if o.fit && given > 0 {
                    p.push(
                        key("fit"),
                        format!("{}: fit = true computes r_proximal, compliance and r_distal: give either fit or the three parameters", key("fit")),
                    );
                } else if !o.fit {
                    for (f, v) in wk_params {
                        match v {
                            None => p.push(
                                key(f),
                                format!("{}: a windkessel outlet needs r_proximal, compliance and r_distal (or fit = true)", key(f)),
                            ),
                            Some(v) if f == "r_proximal" => {
                                p.non_negative(&key(f), v, "in dyn·s/cm⁴")
                            }
                            Some(v) if f == "compliance" => {
                                p.positive(&key(f), v, "in cm²/(dyn/cm²)")
                            }
                            Some(v) => p.positive(&key(f), v, "in dyn·s/cm⁴"),
                        }
                    }
                }
            }
        }
    }
    if let Some(e) = &scene.exterior {
        p.non_negative("exterior.gap_cells", e.gap_cells, "(cells)");
        if let Some(b) = e.backflow {
            if !(b.is_finite() && (0.0..=1.0).contains(&b)) {
                p.range("exterior.backflow", b, "a value in [0, 1]");
            }
        }
    }
}
