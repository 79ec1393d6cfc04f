//! The immersed curves of an [`IbSystem`] as the wall writer takes them, and the per-force
//! densities `[output] fields` may ask for.

use super::curves::CurveData;
use crate::ib::IbSystem;

/// The immersed curves as the VTK writer takes them (a curve closed through the periodic
/// wrap is written open: its closing link would cross the domain).
pub fn curve_data(ib: &IbSystem) -> Vec<CurveData<'_>> {
    ib.structures
        .iter()
        .map(|s| CurveData {
            name: &s.curve.name,
            points: &s.curve.x,
            reference: &s.curve.z,
            force: s.last_force(),
            closed: s.curve.closed && s.curve.wrap_shift == [0.0, 0.0],
            segments: &s.curve.segments,
            massive: s
                .penalty
                .as_ref()
                .map(|p| (p.y.as_slice(), p.mass.as_slice())),
        })
        .collect()
}

/// The output name of each per-force array and the force it evaluates.
pub const FORCE_ARRAYS: [(&str, &str); 2] =
    [("tension", "stretching"), ("bending_force", "bending")];

/// The density (dyn/cm²) of the force named `force` at the curves' current positions, over
/// the points of all curves in order (0 on curves without that force). Elastic forces only:
/// they do not depend on the point velocities, which are passed as zero.
pub fn force_density(ib: &IbSystem, force: &str) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    for s in &ib.structures {
        let n = s.curve.len();
        let start = out.len();
        out.resize(start + n, [0.0; 2]);
        let still = vec![[0.0; 2]; n];
        for f in s.forces.iter().filter(|f| f.name() == force) {
            f.accumulate(&s.curve, &s.curve.x, &still, &mut out[start..]);
        }
    }
    out
}
