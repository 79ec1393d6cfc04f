//! Physical and numerical sense of a deserialised scene.
//!
//! Serde guarantees the shape; this checks the values. Every problem names the key by its
//! dotted path (the loader turns that into `file:line:col` or the `--set` that set it), the bad
//! value and the range expected. All problems are collected, not just the first.
//!
//! One file per group of sections, so a reader looking for a key's range finds it beside its
//! neighbours: `sections.rs` (the sections checked on their own), `boundary.rs` (`[boundary]`
//! and its face assignment), `immersed.rs` (the immersed-boundary and vessel sections), `open.rs`
//! (the open vessel's `[inlet]`, `[[outlets]]`, `[exterior]`).

mod boundary;
pub mod curves;
mod immersed;
mod open;
mod sections;

pub use boundary::segment_faces;
pub use sections::t_end;

use super::Scene;

/// One thing wrong with a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// Dotted key path (`fluid.viscosity`, `boundary.north.segments.0.to`).
    pub path: String,
    pub message: String,
    pub hint: Option<String>,
}

/// Largest grid accepted: far beyond the paper's 256×1024, small enough that allocating the
/// fields cannot exhaust memory and abort instead of reporting an error.
pub const MAX_CELLS: usize = 1 << 26;
/// Most time steps accepted, for the same reason (step counters, series buffers).
pub const MAX_STEPS: f64 = 1e10;

#[derive(Default)]
pub(super) struct Problems(pub(super) Vec<Problem>);

impl Problems {
    pub(super) fn push(&mut self, path: impl Into<String>, message: impl Into<String>) {
        self.0.push(Problem {
            path: path.into(),
            message: message.into(),
            hint: None,
        });
    }

    pub(super) fn hint(&mut self, hint: impl Into<String>) {
        if let Some(p) = self.0.last_mut() {
            p.hint = Some(hint.into());
        }
    }

    /// `path = value: expected ...`, the common shape of a range error.
    pub(super) fn range(&mut self, path: &str, value: f64, expected: &str) {
        let value = crate::units::compact(value);
        self.push(path, format!("{path} = {value}: expected {expected}"));
    }

    pub(super) fn positive(&mut self, path: &str, value: f64, unit: &str) {
        if !(value.is_finite() && value > 0.0) {
            self.range(path, value, &format!("a finite value > 0 {unit}"));
        }
    }

    pub(super) fn non_negative(&mut self, path: &str, value: f64, unit: &str) {
        if !(value.is_finite() && value >= 0.0) {
            self.range(path, value, &format!("a finite value ≥ 0 {unit}"));
        }
    }

    pub(super) fn finite(&mut self, path: &str, value: f64, unit: &str) {
        if !value.is_finite() {
            self.range(path, value, &format!("a finite value {unit}"));
        }
    }

    /// A finite value with `|value| ≤ limit`: for quantities whose absurd sizes pass as
    /// finite and overflow only at run time (a pressure of 1e300, a waveform factor of 1e300).
    pub(super) fn bounded(&mut self, path: &str, value: f64, limit: f64, unit: &str) {
        if !(value.is_finite() && value.abs() <= limit) {
            let limit = crate::units::compact(limit);
            let expected = format!("a finite value with |x| ≤ {limit} {unit}");
            self.range(path, value, expected.trim_end());
        }
    }
}

/// The largest pressure a scene may set (mmHg): ten times a systolic pressure.
pub(super) const MAX_PRESSURE_MMHG: f64 = 1000.0;
/// The same in dyn/cm², for the keys given in CGS.
pub(super) const MAX_PRESSURE_DYN: f64 = MAX_PRESSURE_MMHG * crate::units::DYN_PER_CM2_PER_MMHG;
/// The largest factor a scene may put on a waveform.
pub(super) const MAX_WAVEFORM_SCALE: f64 = 100.0;

/// Checks a scene; an empty list means it is valid. The order of the checks is the order the
/// problems are reported in.
pub fn validate(scene: &Scene) -> Vec<Problem> {
    let mut p = Problems::default();
    sections::name(scene, &mut p);
    let geometry_ok = sections::domain(&scene.domain, &mut p);
    sections::fluid(&scene.fluid, &mut p);
    sections::time(&scene.time, &mut p);
    if geometry_ok {
        boundary::boundary(scene, &mut p);
    }
    sections::body_force(scene, &mut p);
    sections::exact(scene, &mut p);
    sections::solver(scene, &mut p);
    sections::output(&scene.output, &mut p);
    immersed::immersed(scene, &mut p);
    open::validate_open(scene, &mut p);
    p.0
}
