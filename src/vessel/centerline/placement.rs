//! Where a centerline goes in the domain: `scale` (about the origin, radii too), then `rotate`
//! (degrees, anticlockwise about the origin), then `translate` (cm); or `fit = true`, which
//! after scaling and rotating centres the vessel's bounding box (centerline ± radius) in the
//! domain and requires `margin` cm free around it.

use super::{key_err, MAX_LENGTH_CM};
use crate::units::compact;
use crate::vessel::VesselError;
use serde::{Deserialize, Serialize};

fn one() -> f64 {
    1.0
}

/// The scene's `[vessel.placement]` table.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Placement {
    #[serde(default, deserialize_with = "crate::scene::exact_array::array")]
    pub translate: [f64; 2],
    /// Degrees, anticlockwise.
    #[serde(default)]
    pub rotate: f64,
    #[serde(default = "one")]
    pub scale: f64,
    /// Centre the vessel in the domain (instead of `translate`).
    #[serde(default)]
    pub fit: bool,
    /// Free space around the vessel required by `fit` (cm).
    #[serde(default)]
    pub margin: f64,
}

impl Default for Placement {
    fn default() -> Self {
        Self {
            translate: [0.0; 2],
            rotate: 0.0,
            scale: 1.0,
            fit: false,
            margin: 0.0,
        }
    }
}

impl Placement {
    /// Moves `points` and scales `radius` in place; `domain` is [[x0, x1], [y0, y1]].
    pub fn apply(
        &self,
        points: &mut [[f64; 2]],
        radius: &mut [f64],
        domain: [[f64; 2]; 2],
        source: &str,
    ) -> Result<(), VesselError> {
        let bad = |k: &str, m: String| key_err(source, &format!("placement.{k}"), m);
        // Bounded like the file's coordinates, so the placed vessel's stay sane too.
        if !(self.scale.is_finite() && self.scale > 0.0 && self.scale <= MAX_LENGTH_CM) {
            return Err(bad(
                "scale",
                format!(
                    "= {}: must be finite, > 0 and ≤ {}",
                    compact(self.scale),
                    compact(MAX_LENGTH_CM)
                ),
            ));
        }
        if !self.rotate.is_finite() {
            return Err(bad("rotate", format!("= {}: must be finite", self.rotate)));
        }
        if let Some(v) = self
            .translate
            .iter()
            .find(|v| !(v.is_finite() && v.abs() <= MAX_LENGTH_CM))
        {
            return Err(bad(
                "translate",
                format!(
                    "has {}: must be finite and within ±{} cm",
                    compact(*v),
                    compact(MAX_LENGTH_CM)
                ),
            ));
        }
        if !(self.margin.is_finite() && self.margin >= 0.0 && self.margin <= MAX_LENGTH_CM) {
            return Err(bad(
                "margin",
                format!(
                    "= {}: must be finite, ≥ 0 and ≤ {} cm",
                    compact(self.margin),
                    compact(MAX_LENGTH_CM)
                ),
            ));
        }
        if self.fit && self.translate != [0.0; 2] {
            return Err(bad(
                "fit",
                "give either fit = true or translate, not both".into(),
            ));
        }
        let (s, c) = self.rotate.to_radians().sin_cos();
        let identity = self.rotate == 0.0 && self.scale == 1.0;
        for p in points.iter_mut() {
            if !identity {
                let (x, y) = (p[0] * self.scale, p[1] * self.scale);
                *p = [c * x - s * y, s * x + c * y];
            }
        }
        for r in radius.iter_mut() {
            *r *= self.scale;
        }
        let shift = if self.fit {
            let mut lo = [f64::INFINITY; 2];
            let mut hi = [f64::NEG_INFINITY; 2];
            for (p, r) in points.iter().zip(radius.iter()) {
                for a in 0..2 {
                    lo[a] = lo[a].min(p[a] - r);
                    hi[a] = hi[a].max(p[a] + r);
                }
            }
            let mut shift = [0.0; 2];
            for a in 0..2 {
                let (d0, d1) = (domain[a][0], domain[a][1]);
                if hi[a] - lo[a] + 2.0 * self.margin > d1 - d0 {
                    return Err(bad(
                        "fit",
                        format!(
                            "the vessel spans {:.4} cm along {} with the margin {} cm; the domain only {} cm: scale it down or enlarge the domain",
                            hi[a] - lo[a],
                            ["x", "y"][a],
                            self.margin,
                            d1 - d0
                        ),
                    ));
                }
                shift[a] = 0.5 * (d0 + d1) - 0.5 * (lo[a] + hi[a]);
            }
            shift
        } else {
            self.translate
        };
        if shift != [0.0; 2] {
            for p in points.iter_mut() {
                p[0] += shift[0];
                p[1] += shift[1];
            }
        }
        Ok(())
    }
}
