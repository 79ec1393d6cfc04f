//! What is allowed but probably not meant, found once in the resolved model: `check` prints it
//! and `run` logs it (shown also under `--quiet`).

use super::Model;

impl Model {
    /// One line per suspicious input, each starting with `warning:`.
    pub fn warnings(&self) -> Vec<String> {
        let g = &self.grid;
        let (lx, ly) = (g.x1() - g.x0, g.y1() - g.y0);
        let mut out = Vec::new();
        for c in self.structures.curves.iter().filter(|c| !c.closed) {
            let (Some(a), Some(b)) = (c.x.first(), c.x.last()) else {
                continue;
            };
            // The ends are one point of the domain when they differ by a whole period along
            // a periodic axis (and agree along the other).
            let tol = 1e-9 * lx.max(ly);
            let wraps = |d: f64, l: f64, periodic: bool| periodic && (d.abs() - l).abs() <= tol;
            let same = |d: f64| d.abs() <= tol;
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let through_x =
                wraps(dx, lx, g.periodic_x) && (same(dy) || wraps(dy, ly, g.periodic_y));
            let through_y = wraps(dy, ly, g.periodic_y) && same(dx);
            if through_x || through_y {
                out.push(format!(
                    "warning: structure \"{}\": its first point ({}, {}) and last point ({}, {}) are the same point through the periodic wrap (a doubled point, whose force is spread twice): drop the last point, or make the curve closed",
                    c.name, a[0], a[1], b[0], b[1]
                ));
            }
        }
        out.extend(self.waveform_periods());
        out.extend(self.vanishing_exact_solution());
        // The centerline file's own (a barely resolved lumen, a 3D file's projection, a
        // column name that misses a coefficient's).
        if let Some(c) = self
            .structures
            .vessel
            .as_ref()
            .and_then(|v| v.centerline.as_ref())
        {
            out.extend(c.warnings.iter().map(|w| format!("warning: {w}")));
        }
        out
    }

    /// A Taylor–Green vortex that has decayed to almost nothing by the end: the relative error
    /// then divides by round-off (1e292 was reported as a result).
    fn vanishing_exact_solution(&self) -> Option<String> {
        let Some(crate::scene::ExactSpec::TaylorGreen { waves, .. }) = &self.scene.exact else {
            return None;
        };
        let g = &self.grid;
        let k = |l: f64| 2.0 * std::f64::consts::PI * waves / l;
        let (kx, ky) = (k(g.x1() - g.x0), k(g.y1() - g.y0));
        let nu = self.scene.fluid.viscosity / self.scene.fluid.density;
        let left = (-nu * (kx * kx + ky * ky) * self.t_end).exp();
        (left < 1e-6).then(|| {
            format!(
                "warning: exact: the Taylor–Green vortex decays to {left:.1e} of its amplitude by t = {} s: its relative error compares with almost nothing; shorten the run or lower the viscosity",
                self.t_end
            )
        })
    }

    /// A waveform whose period is not `time.period`: allowed (the waveform repeats on its own
    /// period), but `cycles` and the per-cycle diagnostics count `time.period`.
    fn waveform_periods(&self) -> Vec<String> {
        let waveforms = [&self.inlet_waveform, &self.pressure_waveform];
        waveforms
            .into_iter()
            .flatten()
            .filter(|w| (w.period() - self.period).abs() > 1e-9 * self.period)
            .map(|w| {
                format!(
                    "warning: {}: the waveform's period is {} s, time.period is {} s: it repeats every {} s, out of step with the cycles counted",
                    w.source(),
                    w.period(),
                    self.period,
                    w.period()
                )
            })
            .collect()
    }
}
