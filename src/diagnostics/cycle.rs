//! Statistics over the last full cycle of a periodic run: diameter change, pressure ratio,
//! inlet-velocity error, and the pressure–diameter hysteresis loop area.

/// One sample of the vessel series.
#[derive(Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct VesselSample {
    pub t: f64,
    /// cm
    pub diameter: f64,
    /// mmHg
    pub p_transmural: f64,
    /// mmHg
    pub p_target: f64,
    /// cm/s
    pub v_up: f64,
    pub v_up_target: f64,
}

/// The summary figures of the last full cycle.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct CycleSummary {
    pub cycle_start: f64,
    pub diameter_change_percent: f64,
    pub systolic_pressure_ratio: f64,
    pub max_inlet_velocity_error_percent: f64,
    /// mmHg·cm, positive when the (pressure, diameter) loop turns counterclockwise.
    pub hysteresis_loop_area: f64,
    pub diameter_min: f64,
    pub diameter_max: f64,
    pub p_transmural_max: f64,
    pub p_transmural_min: f64,
}

/// Summarises the samples of the last complete cycle `[k T, (k+1) T]` before `t_end`;
/// `None` when the run is shorter than one cycle.
pub fn last_cycle(samples: &[VesselSample], period: f64) -> Option<CycleSummary> {
    let (start, end) = last_cycle_window(samples.last()?.t, period)?;
    let s: Vec<&VesselSample> = samples
        .iter()
        .filter(|x| in_window(x.t, (start, end), 1e-12))
        .collect();
    if s.len() < 3 {
        return None;
    }
    let fold = |f: &dyn Fn(&VesselSample) -> f64, max: bool| {
        s.iter().map(|x| f(x)).fold(
            if max {
                f64::NEG_INFINITY
            } else {
                f64::INFINITY
            },
            |a, b| {
                if max {
                    a.max(b)
                } else {
                    a.min(b)
                }
            },
        )
    };
    let d_min = fold(&|x| x.diameter, false);
    let d_max = fold(&|x| x.diameter, true);
    let p_max = fold(&|x| x.p_transmural, true);
    let p_min = fold(&|x| x.p_transmural, false);
    let target_max = fold(&|x| x.p_target, true);
    let v_peak = fold(&|x| x.v_up_target.abs(), true);
    // Systole: where the desired inlet velocity exceeds half its peak.
    let v_err = s
        .iter()
        .filter(|x| x.v_up_target.abs() >= 0.5 * v_peak)
        .map(|x| (x.v_up - x.v_up_target).abs() / v_peak.max(1e-300) * 100.0)
        .fold(0.0, f64::max);
    Some(CycleSummary {
        cycle_start: start,
        diameter_change_percent: (d_max - d_min) / d_min * 100.0,
        systolic_pressure_ratio: p_max / target_max,
        max_inlet_velocity_error_percent: v_err,
        hysteresis_loop_area: loop_area(s.iter().map(|x| (x.p_transmural, x.diameter))),
        diameter_min: d_min,
        diameter_max: d_max,
        p_transmural_max: p_max,
        p_transmural_min: p_min,
    })
}

/// Whether a sample at `t` belongs to the cycle `window` (within `eps`): never the initial
/// state t = 0, whose pressure is not computed yet (the series writes 0 there; a first
/// cycle's diastolic pressure read 0 mmHg and its loop closed through it) and whose flow is
/// the rest the run starts from. A first cycle is (0, T].
pub fn in_window(t: f64, window: (f64, f64), eps: f64) -> bool {
    t > 0.0 && t >= window.0 - eps && t <= window.1 + eps
}

/// The last complete cycle `[k T, (k+1) T]` that ends at or before `t_end` (a sample at
/// `t_end` a hair short of a cycle boundary counts as reaching it); `None` when `t_end < T`.
/// Shared with `ibvessel compare` so both measure the same window.
pub fn last_cycle_window(t_end: f64, period: f64) -> Option<(f64, f64)> {
    if period.is_nan() || period <= 0.0 {
        return None;
    }
    let cycles = ((t_end + 1e-9 * period) / period).floor();
    if cycles < 1.0 {
        return None;
    }
    let start = (cycles - 1.0) * period;
    Some((start, start + period))
}

/// Signed area of the closed polygon through `(x, y)` points (shoelace, closing edge
/// included): positive for counterclockwise.
pub fn loop_area(points: impl Iterator<Item = (f64, f64)>) -> f64 {
    let pts: Vec<(f64, f64)> = points.collect();
    let n = pts.len();
    if n < 3 {
        return 0.0;
    }
    0.5 * (0..n)
        .map(|k| {
            let (a, b) = (pts[k], pts[(k + 1) % n]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loop_area_sign_and_value() {
        // Counterclockwise unit square.
        let sq = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        assert!((loop_area(sq.iter().copied()) - 1.0).abs() < 1e-15);
        assert!((loop_area(sq.iter().rev().copied()) + 1.0).abs() < 1e-15);
    }

    #[test]
    fn a_lagging_diameter_turns_counterclockwise() {
        // p = sin ωt, D = 1 + 0.1 sin(ωt − φ): the diameter lags the pressure.
        let w = 2.0 * std::f64::consts::PI;
        let samples: Vec<VesselSample> = (0..=400)
            .map(|k| {
                let t = k as f64 / 200.0;
                VesselSample {
                    t,
                    diameter: 1.0 + 0.1 * (w * t - 0.3).sin(),
                    p_transmural: (w * t).sin(),
                    p_target: (w * t).sin(),
                    v_up: 0.0,
                    v_up_target: 1.0,
                }
            })
            .collect();
        let c = last_cycle(&samples, 1.0).unwrap();
        assert!(c.hysteresis_loop_area > 0.0, "{}", c.hysteresis_loop_area);
        // Ellipse area π a b sin φ.
        let exact = std::f64::consts::PI * 1.0 * 0.1 * 0.3f64.sin();
        assert!((c.hysteresis_loop_area - exact).abs() < 1e-3 * exact);
        assert!((c.diameter_change_percent - 0.2 / 0.9 * 100.0).abs() < 0.1);
    }

    #[test]
    fn a_first_cycle_leaves_out_the_initial_state() {
        // One cycle of p = 30 + 5 sin ωt, with the series' t = 0 row as the run writes it:
        // the pressure not computed yet (0) and the diameter at rest.
        let w = 2.0 * std::f64::consts::PI;
        let samples: Vec<VesselSample> = (0..=200)
            .map(|k| {
                let t = k as f64 / 200.0;
                let computed = k > 0;
                VesselSample {
                    t,
                    diameter: if computed {
                        1.0 + 0.01 * (w * t).sin()
                    } else {
                        0.9
                    },
                    p_transmural: if computed {
                        30.0 + 5.0 * (w * t).sin()
                    } else {
                        0.0
                    },
                    p_target: 30.0,
                    v_up: 0.0,
                    v_up_target: 1.0,
                }
            })
            .collect();
        let c = last_cycle(&samples, 1.0).unwrap();
        assert_eq!(c.cycle_start, 0.0);
        assert!(
            (c.p_transmural_min - 25.0).abs() < 1e-9,
            "{}",
            c.p_transmural_min
        );
        assert!((c.diameter_min - 0.99).abs() < 1e-9, "{}", c.diameter_min);
        // The loop is the cycle's own (a line here: no area), not closed through (0, 0.9).
        assert!(
            c.hysteresis_loop_area.abs() < 1e-9,
            "{}",
            c.hysteresis_loop_area
        );
        // A later cycle keeps its start sample.
        assert!(in_window(1.0, (1.0, 2.0), 1e-12) && !in_window(0.0, (0.0, 1.0), 1e-12));
    }
}
