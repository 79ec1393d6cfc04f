//! The units a waveform file's header names (`t_s,velocity_cm_s`, `t_ms,pressure_mmhg`), read
//! so that a file in milliseconds or mm/s means what it says instead of being taken as seconds
//! and cm/s. A scene's waveforms are loaded as a [`Quantity`]: a known unit is converted to the
//! solver's (s; cm/s for a velocity, mmHg for a pressure: the callers convert mmHg to dyn/cm²);
//! an unknown one, or a pressure column where a velocity is expected, is refused.

/// What a waveform is loaded as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// A velocity, returned in cm/s.
    Velocity,
    /// A pressure, returned in mmHg.
    Pressure,
}

/// Time units: the header suffix and the factor to seconds. A bare `t` is seconds.
const TIME_UNITS: [(&str, f64); 3] = [("t", 1.0), ("t_s", 1.0), ("t_ms", 1e-3)];

/// Velocity units: the suffix and the factor to cm/s.
const VELOCITY_UNITS: [(&str, f64); 3] = [("cm_s", 1.0), ("mm_s", 0.1), ("m_s", 100.0)];

/// Pressure units: the suffix and the factor to mmHg (1 mmHg = 1333.22 dyn/cm², 1 Pa = 10
/// dyn/cm²).
const PRESSURE_UNITS: [(&str, f64); 4] = [
    ("mmhg", 1.0),
    ("dyn_cm2", 1.0 / crate::units::DYN_PER_CM2_PER_MMHG),
    ("kpa", 1e4 / crate::units::DYN_PER_CM2_PER_MMHG),
    ("pa", 10.0 / crate::units::DYN_PER_CM2_PER_MMHG),
];

impl Quantity {
    fn name(self) -> &'static str {
        match self {
            Quantity::Velocity => "velocity",
            Quantity::Pressure => "pressure",
        }
    }

    fn units(self) -> &'static [(&'static str, f64)] {
        match self {
            Quantity::Velocity => &VELOCITY_UNITS,
            Quantity::Pressure => &PRESSURE_UNITS,
        }
    }

    fn other(self) -> Quantity {
        match self {
            Quantity::Velocity => Quantity::Pressure,
            Quantity::Pressure => Quantity::Velocity,
        }
    }
}

/// The unit and factor of a `…_<unit>` header in `units`, matched after an `_` (so
/// `velocity_cm_s` is cm/s, never m/s, and `p_kpa` kPa, never Pa).
fn factor_of(header: &str, units: &'static [(&'static str, f64)]) -> Option<(&'static str, f64)> {
    let h = header.to_ascii_lowercase();
    units
        .iter()
        .find(|(u, _)| h.ends_with(&format!("_{u}")))
        .copied()
}

fn list(units: &[(&str, f64)]) -> String {
    units
        .iter()
        .map(|(u, _)| format!("_{u}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The factors that take the header's time and value columns to s and the quantity's unit;
/// `Err((column, message))` for a unit that is unknown or of another quantity.
pub fn factors(time: &str, value: &str, q: Quantity) -> Result<[f64; 2], (usize, String)> {
    let t = time.to_ascii_lowercase();
    let Some(&(_, tf)) = TIME_UNITS.iter().find(|(u, _)| *u == t) else {
        return Err((
            1,
            "unknown time unit: expected t_s (seconds) or t_ms (milliseconds)".to_string(),
        ));
    };
    if let Some((_, vf)) = factor_of(value, q.units()) {
        return Ok([tf, vf]);
    }
    let message = match factor_of(value, q.other().units()) {
        Some((u, _)) => format!(
            "a {} unit ({u}) where a {} waveform is expected (units {})",
            q.other().name(),
            q.name(),
            list(q.units())
        ),
        None => format!(
            "no known {} unit: expected the header to end in one of {}",
            q.name(),
            list(q.units())
        ),
    };
    Err((2, message))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_are_read_from_the_header() {
        let v = Quantity::Velocity;
        assert_eq!(factors("t_s", "velocity_cm_s", v), Ok([1.0, 1.0]));
        assert_eq!(factors("t_ms", "velocity_mm_s", v), Ok([1e-3, 0.1]));
        assert_eq!(factors("t", "v_m_s", v), Ok([1.0, 100.0]));
        assert_eq!(
            factors("t_s", "pressure_mmhg", Quantity::Pressure),
            Ok([1.0, 1.0])
        );
        let [_, pa] = factors("t_s", "p_Pa", Quantity::Pressure).unwrap();
        assert!((pa - 10.0 / 1333.22).abs() < 1e-15);
        let [_, kpa] = factors("t_s", "p_kpa", Quantity::Pressure).unwrap();
        assert!((kpa - 1e4 / 1333.22).abs() < 1e-12);
        let e = factors("t_s", "pressure_mmhg", v).unwrap_err();
        assert_eq!(e.0, 2);
        assert!(
            e.1.contains("a pressure unit (mmhg) where a velocity"),
            "{}",
            e.1
        );
        assert_eq!(factors("t_min", "velocity_cm_s", v).unwrap_err().0, 1);
        let e = factors("t_s", "velocity", v).unwrap_err();
        assert!(e.1.contains("_cm_s, _mm_s, _m_s"), "{}", e.1);
    }
}
