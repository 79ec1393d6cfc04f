//! Projection of a 3D centerline onto its best-fit plane (least squares: the plane through the
//! centroid normal to the covariance's smallest eigenvector, via faer).
//!
//! In-plane axes: e1 is the x axis projected onto the plane (the principal direction when the
//! plane is nearly perpendicular to x), e2 = n × e1 with n's z component ≥ 0, so a centerline
//! lying near z = const keeps its x and y. Coordinates are measured from the centroid and
//! shifted back by its x and y. A centerline that leaves its plane by more than the local
//! radius has no plane a 2D section could stand for: an error; any smaller departure is a
//! warning giving the largest distance and its fraction of the radius there.

use super::err;
use crate::vessel::VesselError;
use faer::{Mat, Side};

type V3 = [f64; 3];

fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn unit(a: V3) -> Option<V3> {
    let n = dot(a, a).sqrt();
    (n > 1e-12).then(|| [a[0] / n, a[1] / n, a[2] / n])
}
/// a less its component along the unit vector u.
fn reject(a: V3, u: V3) -> V3 {
    let d = dot(a, u);
    [a[0] - d * u[0], a[1] - d * u[1], a[2] - d * u[2]]
}

/// The unit normal of the best-fit plane; `None` if the points do not span a line.
fn best_normal(points: &[V3], c: V3) -> Option<V3> {
    let mut cov = Mat::<f64>::zeros(3, 3);
    for p in points {
        let d = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
        for i in 0..3 {
            for j in 0..3 {
                cov[(i, j)] += d[i] * d[j];
            }
        }
    }
    let eig = cov.self_adjoint_eigen(Side::Lower).ok()?;
    let s = eig.S().column_vector();
    let u = eig.U();
    let col = |k: usize| [u[(0, k)], u[(1, k)], u[(2, k)]];
    if s[2].is_nan() || s[2] <= 0.0 {
        return None;
    }
    if s[1] <= 1e-20 * s[2] {
        // Collinear: of the planes holding the line, the one closest to z = const.
        let d = unit(col(2))?;
        return unit(reject([0.0, 0.0, 1.0], d)).or_else(|| unit(reject([1.0, 0.0, 0.0], d)));
    }
    unit(col(0))
}

/// The 2D points and any warning; errors name `source`.
pub(super) fn project(
    points: &[V3],
    radius: &[f64],
    source: &str,
) -> Result<(Vec<[f64; 2]>, Vec<String>), VesselError> {
    let z0 = points[0][2];
    if points.iter().all(|p| p[2] == z0) {
        return Ok((points.iter().map(|p| [p[0], p[1]]).collect(), Vec::new()));
    }
    let n_inv = 1.0 / points.len() as f64;
    let c = points.iter().fold([0.0; 3], |a, p| {
        [
            a[0] + p[0] * n_inv,
            a[1] + p[1] * n_inv,
            a[2] + p[2] * n_inv,
        ]
    });
    let no_plane = |m: &str| {
        err(
            source,
            0,
            None,
            format!("a 3D centerline with no plane to project on: {m}"),
        )
    };
    let mut n = best_normal(points, c).ok_or_else(|| no_plane("all points coincide"))?;
    if n[2] < 0.0 {
        n = [-n[0], -n[1], -n[2]];
    }
    let e1 = unit(reject([1.0, 0.0, 0.0], n))
        .or_else(|| unit(reject([0.0, 1.0, 0.0], n)))
        .ok_or_else(|| no_plane("degenerate normal"))?;
    let e2 = cross(n, e1);
    let mut worst = (0.0f64, 0usize);
    let mut out = Vec::with_capacity(points.len());
    for (i, p) in points.iter().enumerate() {
        let d = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
        let off = dot(d, n).abs();
        if off > worst.0 {
            worst = (off, i);
        }
        out.push([dot(d, e1) + c[0], dot(d, e2) + c[1]]);
    }
    let (dist, i) = worst;
    let fraction = dist / radius[i];
    let what = format!(
        "the centerline leaves its best-fit plane (normal [{:.4}, {:.4}, {:.4}]) by up to {dist:.4e} cm at point {i}, {:.1}% of the radius there",
        n[0],
        n[1],
        n[2],
        100.0 * fraction
    );
    if fraction >= 1.0 {
        return Err(no_plane(&format!(
            "{what}; a 2D section cannot stand for it"
        )));
    }
    Ok((
        out,
        vec![format!("{source}: projected onto a plane: {what}")],
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tilted_plane_is_found_and_a_helix_refused() {
        // A circle of radius 2 in the plane z = 0.5 x, with a small wobble off it.
        let pts: Vec<V3> = (0..40)
            .map(|k| {
                let t = k as f64 * 0.1;
                let (x, y) = (2.0 * t.cos(), 2.0 * t.sin());
                [x, y, 0.5 * x + 1e-3 * (3.0 * t).sin()]
            })
            .collect();
        let r = vec![0.2; pts.len()];
        let (flat, warn) = project(&pts, &r, "c").unwrap();
        assert_eq!(warn.len(), 1);
        assert!(warn[0].contains("% of the radius"), "{}", warn[0]);
        // Distances between points are preserved up to the wobble.
        let d3 = |a: V3, b: V3| {
            dot(
                [a[0] - b[0], a[1] - b[1], a[2] - b[2]],
                [a[0] - b[0], a[1] - b[1], a[2] - b[2]],
            )
            .sqrt()
        };
        let d2 = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
        assert!((d3(pts[0], pts[39]) - d2(flat[0], flat[39])).abs() < 1e-3);
        let helix: Vec<V3> = (0..40)
            .map(|k| {
                let t = k as f64 * 0.3;
                [t.cos(), t.sin(), 0.3 * t]
            })
            .collect();
        let e = project(&helix, &r, "h.vtp").unwrap_err().to_string();
        assert!(e.contains("h.vtp") && e.contains("no plane"), "{e}");
        // A straight 3D line lies in a plane: no error.
        let line: Vec<V3> = (0..5).map(|k| [0.0, k as f64, k as f64]).collect();
        let (flat, _) = project(&line, &r, "l").unwrap();
        assert!((d2(flat[0], flat[4]) - 32f64.sqrt()).abs() < 1e-12);
    }
}
