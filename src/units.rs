//! Unit conversions. Everything inside the program is CGS (cm, g, s, dyn); pressures are shown
//! to people in mmHg.

/// 1 mmHg in dyn/cm².
pub const DYN_PER_CM2_PER_MMHG: f64 = 1333.22;

pub fn mmhg_to_dyn(p: f64) -> f64 {
    p * DYN_PER_CM2_PER_MMHG
}

pub fn dyn_to_mmhg(p: f64) -> f64 {
    p / DYN_PER_CM2_PER_MMHG
}

/// A number for a message: as written for everyday magnitudes (`0.25`, `1024`), in exponent
/// form beyond them (`1e300`, `1e-300`, `6.283185307179586e10`), where `{}` would print
/// hundreds of digits (or a long run of them for a value with a fraction).
pub fn compact(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-5..1e7).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn compact_numbers_stay_short() {
        use super::compact;
        assert_eq!(compact(0.25), "0.25");
        assert_eq!(compact(-1024.0), "-1024");
        assert_eq!(compact(1e300), "1e300");
        assert_eq!(compact(1e-300), "1e-300");
        assert_eq!(compact(62831853071.79586), "6.283185307179586e10");
        assert_eq!(compact(f64::NAN), "NaN");
    }
}
