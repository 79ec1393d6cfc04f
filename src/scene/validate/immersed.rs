//! The immersed-boundary sections (`[ib]`, `[[structures]]`, `[wall]`, `[vessel]`, `[driving]`,
//! `[feedback]`): coefficients and lengths in range, and the cross-section rules (a vessel that
//! fits its domain, driving only with a vessel, feedback only with driving). Kept apart from the
//! plain sections because these checks read several sections at once and build a centerline
//! vessel's walls to surface its file's errors as scene errors.

use super::{curves, Problems};
use crate::scene::*;

/// `[ib]`: a positive penalty stiffness and stretch bound.
fn ib_section(scene: &Scene, p: &mut Problems) {
    let Some(ib) = &scene.ib else { return };
    if let Some(k) = ib.penalty_stiffness {
        p.positive("ib.penalty_stiffness", k, "in dyn/cm³");
    }
    if let Some(f) = ib.max_stretch {
        p.positive("ib.max_stretch", f, "as a fraction of h");
    }
}

/// The immersed-boundary sections: coefficients ≥ 0, lengths > 0, a vessel that fits its
/// domain (periodic along y, the domain the geometry assumes).
pub(super) fn immersed(scene: &Scene, p: &mut Problems) {
    ib_section(scene, p);
    structures(scene, p);
    wall(scene, p);
    if let Some(v) = &scene.vessel {
        vessel(scene, v, p);
    }
    driving(scene, p);
    feedback(scene, p);
}

/// `[[structures]]`: a name, and coefficients and lengths in range.
fn structures(scene: &Scene, p: &mut Problems) {
    for (k, s) in scene.structures.iter().enumerate() {
        let key = |f: &str| format!("structures.{k}.{f}");
        if s.name.trim().is_empty() {
            p.push(
                key("name"),
                format!("{}: expected a non-empty name", key("name")),
            );
        }
        if let Some(ds) = s.ds {
            p.positive(&key("ds"), ds, "in cm");
        }
        p.non_negative(&key("stiffness"), s.stiffness, "in dyn/cm³");
        p.non_negative(&key("damping"), s.damping, "in dyn·s/cm³");
        p.non_negative(&key("bending"), s.bending, "in dyn·cm");
        p.non_negative(&key("tension"), s.tension, "in dyn/cm");
        p.non_negative(&key("mass"), s.mass, "in g/cm²");
        p.positive(
            &key("rest_ratio"),
            s.rest_ratio,
            "(rest length / reference spacing)",
        );
        if let Some(h) = curves::mesh_width(&scene.domain) {
            curves::structure(k, s, h, p);
        }
    }
}

/// `[wall]`: the vessel's wall coefficients, which need a `[vessel]`.
fn wall(scene: &Scene, p: &mut Problems) {
    if let Some(w) = &scene.wall {
        p.non_negative("wall.stiffness", w.stiffness, "in dyn/cm³");
        p.non_negative("wall.damping", w.damping, "in dyn·s/cm³");
        p.non_negative("wall.bending", w.bending, "in dyn·cm");
        p.non_negative("wall.mass", w.mass, "in g/cm²");
        p.non_negative("wall.tension", w.tension, "in dyn/cm");
        p.non_negative("wall.bridge_stiffness", w.bridge_stiffness, "in dyn/cm³");
        p.non_negative("wall.bridge_damping", w.bridge_damping, "in dyn·s/cm³");
        p.non_negative(
            "wall.reservoir_stiffness",
            w.reservoir_stiffness,
            "in dyn/cm³",
        );
        preload(scene, w, p);
    }
    if scene.wall.is_some() && scene.vessel.is_none() {
        p.push(
            "wall",
            "[wall] sets the vessel's wall coefficients but the scene has no [vessel]",
        );
    }
}

/// `wall.initial_pressure` and `wall.preload_taper` (docs/model.md A7): a finite pressure,
/// and a taper no longer than the domain (a longer one never reaches the full preload).
fn preload(scene: &Scene, w: &WallSpec, p: &mut Problems) {
    let pressure = w.initial_pressure;
    let limit = super::MAX_PRESSURE_MMHG;
    if !(pressure.is_finite() && pressure.abs() <= limit) {
        p.range(
            "wall.initial_pressure",
            pressure,
            &format!("a finite value in mmHg, at most {limit} in size"),
        );
    }
    let longest = scene
        .vessel
        .as_ref()
        .map_or(f64::INFINITY, |v| v.domain_length);
    let taper = w.preload_taper;
    if !(taper.is_finite() && taper >= 0.0 && taper <= longest) {
        p.range(
            "wall.preload_taper",
            taper,
            &format!("a length in cm in [0, {longest}] (the vessel's domain length)"),
        );
    }
}

/// `[vessel]`: a sound spec laid out for the scene's domain (then its centerline walls), and
/// a periodic y boundary unless the layout is open.
fn vessel(scene: &Scene, v: &crate::vessel::VesselSpec, p: &mut Problems) {
    // The spec's keys come back as `vessel.KEY` already.
    if let Err(crate::vessel::VesselError::InvalidSpec { key, value, reason }) = v.validate() {
        p.push(
            &key,
            format!("{key} = {}: {reason}", crate::units::compact(value)),
        );
    }
    inapplicable_keys(scene, v, p);
    // Each wall runs about the domain's length (through the wrap, or inlet to outlet). A
    // centerline vessel is built below: not with a spacing that would never finish.
    let spacing_ok = curves::mesh_width(&scene.domain)
        .is_some_and(|h| curves::spacing("vessel.ds", v.ds, h, 2.0 * v.domain_length, p));
    let d = &scene.domain;
    let (w, l) = (v.domain_half_width, v.domain_length);
    let fits = (d.x[0] + w).abs() < 1e-9
        && (d.x[1] - w).abs() < 1e-9
        && d.y[0].abs() < 1e-9
        && (d.y[1] - l).abs() < 1e-9;
    if !fits {
        p.push(
            "domain.x",
            format!(
                "the vessel is laid out for the domain [{}, {}] × [0, {}] cm (vessel.domain_half_width, vessel.domain_length), the scene's is [{}, {}] × [{}, {}]",
                -w, w, l, d.x[0], d.x[1], d.y[0], d.y[1]
            ),
        );
    } else if spacing_ok {
        centerline(scene, v, p);
    }
    let open = v.layout == crate::vessel::VesselLayout::Open;
    if !open && !matches!(scene.boundary.south, SideSpec::Periodic {}) {
        p.push("boundary.south", "the vessel's walls close through the periodic boundary in y: boundary.south and boundary.north must be periodic");
    }
}

/// `[vessel]` keys set (to other than their defaults) where they do not apply: the shape keys
/// beside a centerline file (the walls come from the file), the centerline keys without one.
fn inapplicable_keys(scene: &Scene, v: &crate::vessel::VesselSpec, p: &mut Problems) {
    let d = crate::vessel::VesselSpec::default();
    // The periodic box's Womersley driving takes its radius from r_up, centerline or not.
    let womersley = scene
        .driving
        .as_ref()
        .is_some_and(|dr| matches!(dr.desired, DesiredVelocity::Womersley { .. }));
    let (set, why): (Vec<(&str, bool)>, &str) = if v.centerline.is_some() {
        (
            vec![
                ("shape", v.shape != d.shape),
                ("r_up", v.r_up != d.r_up && !womersley),
                ("r_dw", v.r_dw != d.r_dw),
                ("artery_bottom_y", v.artery_bottom_y != d.artery_bottom_y),
                ("artery_top_y", v.artery_top_y != d.artery_top_y),
                ("height", v.height != d.height),
                ("bump_length", v.bump_length != d.bump_length),
                ("bump_center_y", v.bump_center_y.is_some()),
                ("bulge_side", v.bulge_side != d.bulge_side),
                ("reservoir_radius", v.reservoir_radius.is_some()),
            ],
            "does not apply to a centerline vessel (its walls come from vessel.centerline)",
        )
    } else {
        (
            vec![
                ("units", v.units.is_some()),
                ("placement", v.placement != d.placement),
                ("radius_scale", v.radius_scale != d.radius_scale),
                ("extend_ends", v.extend_ends != d.extend_ends),
                ("centerline_radius", v.centerline_radius.is_some()),
                (
                    "centerline_radius_table",
                    v.centerline_radius_table.is_some(),
                ),
            ],
            "applies only to a centerline vessel (vessel.centerline = \"FILE\")",
        )
    };
    for (key, _) in set.into_iter().filter(|(_, s)| *s) {
        p.push(format!("vessel.{key}"), format!("vessel.{key} {why}"));
    }
}

/// `[driving]`: a positive coefficient, between a `[vessel]`'s bridges.
fn driving(scene: &Scene, p: &mut Problems) {
    if let Some(dr) = &scene.driving {
        p.positive("driving.alpha", dr.alpha, "in g/(cm³·s)");
        p.finite("driving.velocity_scale", dr.velocity_scale, "");
        if let DesiredVelocity::Womersley {
            amplitude,
            frequency,
        } = dr.desired
        {
            p.finite("driving.desired.amplitude", amplitude, "in dyn/cm³");
            p.positive("driving.desired.frequency", frequency, "in Hz");
        }
        if scene.vessel.is_none() {
            p.push(
                "driving",
                "[driving] needs a [vessel]: the regions sit between its rigid bridges",
            );
        }
    }
}

/// `[feedback]`: gains in range, and a `[driving]` region to act on.
fn feedback(scene: &Scene, p: &mut Problems) {
    if let Some(f) = &scene.feedback {
        p.non_negative("feedback.beta", f.beta, "in cm²/(s·dyn/cm²)");
        let limit = super::MAX_WAVEFORM_SCALE;
        p.bounded("feedback.pressure_scale", f.pressure_scale, limit, "");
        if let Some(tau) = f.response_time {
            p.non_negative("feedback.response_time", tau, "in s");
        }
        if scene.driving.is_none() {
            p.push(
                "feedback",
                "[feedback] drives the downstream region: it needs [driving]",
            );
        }
    }
}

/// A centerline vessel is built here, so its file's errors are scene errors.
fn centerline(scene: &Scene, v: &crate::vessel::VesselSpec, p: &mut Problems) {
    let d = &scene.domain;
    if v.centerline.is_none() || d.cells[0] == 0 {
        return;
    }
    let h = (d.x[1] - d.x[0]) / d.cells[0] as f64;
    let kernel = scene.ib.clone().unwrap_or_default().kernel.kernel();
    let reach = 0.5 * kernel.support() as f64;
    if let Some(Err(e)) = crate::vessel::centerline::scene_walls(v, h, reach) {
        // A key's own error is reported at that key (its line, or the `--set` that gave it).
        match &e {
            crate::vessel::VesselError::CenterlineKey { key, .. } => {
                p.push(format!("vessel.{key}"), e.to_string())
            }
            _ => p.push("vessel.centerline", format!("vessel.centerline: {e}")),
        }
    }
}
