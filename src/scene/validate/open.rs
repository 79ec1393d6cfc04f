//! The checks of the open-vessel sections (`[inlet]`, `[[outlets]]`, `[exterior]`; their schema
//! is `scene/open.rs`): which sections go with which layout, required and foreign keys per
//! outlet kind, ranges. Each outlet kind names the keys it takes, so a key another kind uses is
//! an error rather than silently ignored.

use super::Problems;
use crate::scene::{OpenInletProfile, OutletKind, OutletModelSpec, Scene, SideSpec};
use crate::vessel::VesselLayout;

/// The open-vessel rules: on another layout its sections are refused; on the open layout the
/// periodic box's sections and the sides it sets are refused and its own sections checked.
pub(super) fn validate_open(scene: &Scene, p: &mut Problems) {
    let open = scene
        .vessel
        .as_ref()
        .is_some_and(|v| v.layout == VesselLayout::Open);
    if !open {
        open_sections_without_open_layout(scene, p);
        return;
    }
    box_sections_in_open_layout(scene, p);
    inlet(scene, p);
    if scene.outlets.is_empty() {
        p.push(
            "outlets",
            "an open vessel needs at least one [[outlets]] entry",
        );
    }
    for k in 0..scene.outlets.len() {
        outlet(&scene.outlets, k, p);
    }
    exterior(scene, p);
}

/// `[inlet]`, `[[outlets]]` or `[exterior]` in a scene whose vessel is not open.
fn open_sections_without_open_layout(scene: &Scene, p: &mut Problems) {
    for (key, given) in [
        ("inlet", scene.inlet.is_some()),
        ("outlets", !scene.outlets.is_empty()),
        ("exterior", scene.exterior.is_some()),
    ] {
        if given {
            p.push(
                key,
                format!("[{key}] belongs to an open vessel: expected [vessel] layout = \"open\""),
            );
        }
    }
}

/// The periodic box's driving and feedback, and the north and south sides the open vessel
/// sets itself, given in an open scene.
fn box_sections_in_open_layout(scene: &Scene, p: &mut Problems) {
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
        if !matches!(side, SideSpec::Periodic {}) {
            p.push(
                format!("boundary.{name}"),
                format!("boundary.{name} is set by the open vessel from [inlet], [[outlets]] and [exterior]: leave it out"),
            );
        }
    }
}

/// `[inlet]`: present, a finite scale, at least one harmonic, and a viscous fluid for the
/// Womersley profile.
fn inlet(scene: &Scene, p: &mut Problems) {
    let Some(i) = &scene.inlet else {
        p.push(
            "inlet",
            "an open vessel needs an [inlet] (the upstream velocity waveform)",
        );
        return;
    };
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

/// `outlets.<k>.<field>`.
fn key(k: usize, field: &str) -> String {
    format!("outlets.{k}.{field}")
}

/// Outlet `k` of `outlets`: its name, extent, the keys every kind takes, then its kind's own.
fn outlet(outlets: &[OutletModelSpec], k: usize, p: &mut Problems) {
    let o = &outlets[k];
    outlet_name(outlets, k, p);
    outlet_extent(o, k, outlets.len() > 1, p);
    let scale_limit = super::MAX_WAVEFORM_SCALE;
    p.bounded(&key(k, "pressure_scale"), o.pressure_scale, scale_limit, "");
    let p_limit = super::MAX_PRESSURE_MMHG;
    p.bounded(&key(k, "p_ref_mmhg"), o.p_ref_mmhg, p_limit, "in mmHg");
    if let Some(b) = o.backflow {
        if !(b.is_finite() && (0.0..=1.0).contains(&b)) {
            p.range(&key(k, "backflow"), b, "a value in [0, 1] (0.2 is usual)");
        }
    }
    match o.kind {
        OutletKind::Pressure | OutletKind::Traction => pressure_outlet(o, k, p),
        OutletKind::Resistance => resistance_outlet(o, k, p),
        OutletKind::Windkessel => windkessel_outlet(o, k, p),
    }
}

/// A name usable in a series.csv column, not used by an earlier outlet.
fn outlet_name(outlets: &[OutletModelSpec], k: usize, p: &mut Problems) {
    let o = &outlets[k];
    let good_name = !o.name.is_empty()
        && o.name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !good_name {
        p.push(
            key(k, "name"),
            format!(
                "{} = {:?}: expected letters, digits or _ (it names the series.csv columns)",
                key(k, "name"),
                o.name
            ),
        );
    }
    if outlets[..k].iter().any(|other| other.name == o.name) {
        p.push(
            key(k, "name"),
            format!(
                "{} = {:?}: another outlet has this name",
                key(k, "name"),
                o.name
            ),
        );
    }
}

/// `from` < `to`, both or neither, and both when there are `several` outlets.
fn outlet_extent(o: &OutletModelSpec, k: usize, several: bool, p: &mut Problems) {
    match (o.from, o.to) {
        (Some(a), Some(b)) => {
            if !(a.is_finite() && b.is_finite() && a < b) {
                p.push(
                    key(k, "to"),
                    format!(
                        "{} = [{a}, {b}]: expected from < to (cm along x)",
                        key(k, "from")
                    ),
                );
            }
        }
        (None, None) if several => p.push(
            key(k, "from"),
            format!(
                "{}: with several outlets each needs from and to (cm along x)",
                key(k, "from")
            ),
        ),
        (None, None) => {}
        _ => p.push(
            key(k, "to"),
            format!("{}: give both from and to, or neither", key(k, "from")),
        ),
    }
}

/// Reports `field` of outlet `k` when `given`: it belongs to another kind of outlet.
fn foreign(o: &OutletModelSpec, k: usize, field: &str, given: bool, p: &mut Problems) {
    if given {
        p.push(
            key(k, field),
            format!(
                "{}: not a parameter of a {} outlet",
                key(k, field),
                o.kind.name()
            ),
        );
    }
}

/// The Windkessel's three parameters by key.
fn windkessel_parameters(o: &OutletModelSpec) -> [(&'static str, Option<f64>); 3] {
    [
        ("r_proximal", o.r_proximal),
        ("compliance", o.compliance),
        ("r_distal", o.r_distal),
    ]
}

/// `pressure` and `traction`: only the target waveform, no lumped parameters.
fn pressure_outlet(o: &OutletModelSpec, k: usize, p: &mut Problems) {
    foreign(o, k, "resistance", o.resistance.is_some(), p);
    for (f, v) in windkessel_parameters(o) {
        foreign(o, k, f, v.is_some(), p);
    }
    foreign(o, k, "fit", o.fit, p);
    foreign(o, k, "p_ref_mmhg", o.p_ref_mmhg != 0.0, p);
}

/// `resistance`: a resistance ≥ 0, no Windkessel parameters.
fn resistance_outlet(o: &OutletModelSpec, k: usize, p: &mut Problems) {
    for (f, v) in windkessel_parameters(o) {
        foreign(o, k, f, v.is_some(), p);
    }
    foreign(o, k, "fit", o.fit, p);
    match o.resistance {
        None => p.push(
            key(k, "resistance"),
            format!(
                "{}: a resistance outlet needs resistance (dyn·s/cm⁴)",
                key(k, "resistance")
            ),
        ),
        Some(r) => p.non_negative(&key(k, "resistance"), r, "in dyn·s/cm⁴"),
    }
}

/// `windkessel`: either `fit = true` or all three parameters in range, no resistance.
fn windkessel_outlet(o: &OutletModelSpec, k: usize, p: &mut Problems) {
    foreign(o, k, "resistance", o.resistance.is_some(), p);
    let wk_params = windkessel_parameters(o);
    let given = wk_params.iter().filter(|(_, v)| v.is_some()).count();
    if o.fit && given > 0 {
        p.push(
            key(k, "fit"),
            format!("{}: fit = true computes r_proximal, compliance and r_distal: give either fit or the three parameters", key(k, "fit")),
        );
    } else if !o.fit {
        for (f, v) in wk_params {
            match v {
                None => p.push(
                    key(k, f),
                    format!("{}: a windkessel outlet needs r_proximal, compliance and r_distal (or fit = true)", key(k, f)),
                ),
                Some(v) if f == "r_proximal" => p.non_negative(&key(k, f), v, "in dyn·s/cm⁴"),
                Some(v) if f == "compliance" => p.positive(&key(k, f), v, "in cm²/(dyn/cm²)"),
                Some(v) => p.positive(&key(k, f), v, "in dyn·s/cm⁴"),
            }
        }
        distal_time_constant(o, k, p);
    }
}

/// The Windkessel's distal time constant `τ = R_d C`, at most 10⁶ s: each is finite alone at
/// 1e300, but the periodic start-up's `e^{−T/τ}` and `R_d C` products overflow to NaN at t = 0.
fn distal_time_constant(o: &OutletModelSpec, k: usize, p: &mut Problems) {
    const MAX_TAU_S: f64 = 1e6;
    if let (Some(c), Some(rd)) = (o.compliance, o.r_distal) {
        let tau = c * rd;
        if c > 0.0 && rd > 0.0 && (!tau.is_finite() || tau > MAX_TAU_S) {
            p.push(
                key(k, "compliance"),
                format!(
                    "{}: r_distal·compliance = {} s: expected a time constant ≤ 1e6 s (a cardiac cycle is about 1 s)",
                    key(k, "compliance"),
                    crate::units::compact(tau)
                ),
            );
        }
    }
}

/// `[exterior]`: a gap ≥ 0 cells and a backflow coefficient in [0, 1].
fn exterior(scene: &Scene, p: &mut Problems) {
    if let Some(e) = &scene.exterior {
        p.non_negative("exterior.gap_cells", e.gap_cells, "(cells)");
        if let Some(b) = e.backflow {
            if !(b.is_finite() && (0.0..=1.0).contains(&b)) {
                p.range("exterior.backflow", b, "a value in [0, 1]");
            }
        }
    }
}
