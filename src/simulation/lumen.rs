//! The `lumen closed` guard: two different walls come closer than a third of their smallest
//! distance in their reference shapes (and at least the kernels' reach 2h). A pump too strong for its
//! loop sucked soft reservoir walls from 1.85 cm apart to 0.32 cm (|x| = 0.07 for one of
//! them) while the run reported "ok" (docs/validation.md, "The five shapes"); every shipped
//! scene that runs sensibly keeps its walls at ≥ 0.49 of that distance.

/// Steps between two checks: a lumen closes over hundreds of steps (≈ 0.1 s), and the check
/// sorts every wall point (≈ 0.4 % of the default scene's step at this cadence).
pub const CHECK_EVERY: usize = 50;

/// The distance under which two walls that start `initial` apart count as closed: a third
/// of it, but never below 2h (their kernels overlap there) unless they start closer than 4h,
/// then half of it.
pub fn closing_bound(initial: f64, h: f64) -> f64 {
    (initial / 3.0).max((2.0 * h).min(0.5 * initial))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bound_is_a_third_of_the_initial_distance_and_at_least_the_kernel_reach() {
        let h = 0.125;
        assert_eq!(closing_bound(1.85, h), 1.85 / 3.0);
        assert_eq!(closing_bound(0.6, h), 0.25);
        assert_eq!(closing_bound(0.3, h), 0.15);
    }
}
