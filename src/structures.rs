//! Scene → immersed curves: the free-standing `[[structures]]` and the vessel's two walls with
//! per-segment coefficients. Shared by `Model::from_scene` (which reports their forces and
//! time-step limits) and the time loop (which moves them).

use crate::grid::Grid;
use crate::ib::curve::{Curve, CurveSegment, SegmentCoefficients};
use crate::scene::{CurveShapeSpec, Scene, StructureSpec, WallSpec};
use crate::vessel::{SegmentKind, Vessel, WallCurve};

/// Everything immersed in the fluid.
#[derive(Clone, Debug)]
pub struct Structures {
    pub curves: Vec<Curve>,
    /// The paper's vessel, when the scene has `[vessel]` (its walls are in `curves` too).
    pub vessel: Option<Vessel>,
}

impl Structures {
    pub fn is_empty(&self) -> bool {
        self.curves.is_empty()
    }
}

/// Builds the scene's curves; errors name the scene key at fault.
pub fn build(scene: &Scene, grid: &Grid) -> Result<Structures, (String, String)> {
    let h = grid.h();
    let mut curves = Vec::new();
    for (k, s) in scene.structures.iter().enumerate() {
        curves
            .push(structure_curve(s, h).map_err(|(key, e)| (format!("structures.{k}.{key}"), e))?);
    }
    let vessel = match &scene.vessel {
        Some(spec) => {
            let regions = scene.regions.clone().unwrap_or_default();
            let v =
                Vessel::build(spec, &regions, h).map_err(|e| (vessel_key(&e), e.to_string()))?;
            let wall = scene.wall.clone().unwrap_or_default();
            for (k, w) in [&v.walls.left, &v.walls.right].into_iter().enumerate() {
                let curve = match &v.centerline {
                    Some(c) => centerline_wall_curve(w, &wall, &c.columns, k),
                    None => wall_curve(w, &wall),
                };
                let curve = curve.map_err(|e| ("vessel".to_string(), e))?;
                preloaded_wall_in_domain(&curve, &wall, grid)?;
                curves.push(curve);
            }
            preloaded_walls_apart(&curves[curves.len() - 2..], &wall)?;
            Some(v)
        }
        None => None,
    };
    Ok(Structures { curves, vessel })
}

fn shape_curve(name: &str, shape: &CurveShapeSpec, ds: f64) -> Result<Curve, String> {
    let positive = |v: f64, what: &str| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(format!("{what} = {v}: expected a positive length in cm"))
        }
    };
    Ok(match shape {
        CurveShapeSpec::Circle { center, radius } => {
            positive(*radius, "radius")?;
            Curve::circle(name, *center, *radius, ds)
        }
        CurveShapeSpec::Ellipse { center, a, b } => {
            positive(*a, "a")?;
            positive(*b, "b")?;
            Curve::ellipse(name, *center, *a, *b, ds)
        }
        CurveShapeSpec::Polyline { points, closed } => {
            if points.len() < 2 {
                return Err("a polyline needs at least two points".into());
            }
            if points.iter().flatten().any(|v| !v.is_finite()) {
                return Err("polyline points must be finite".into());
            }
            Curve::from_polyline(name, points, ds, *closed)
        }
    })
}

/// The scene key a vessel build error is about: its spec key, or the centerline file.
fn vessel_key(e: &crate::vessel::VesselError) -> String {
    match e {
        crate::vessel::VesselError::InvalidSpec { key, .. } => key.clone(),
        crate::vessel::VesselError::Centerline { .. } => "vessel.centerline".to_string(),
        crate::vessel::VesselError::CenterlineKey { key, .. } => format!("vessel.{key}"),
    }
}

/// A `[[structures]]` entry's curve; an error is `(its key, message)`.
fn structure_curve(s: &StructureSpec, h: f64) -> Result<Curve, (&'static str, String)> {
    let ds = s.ds.unwrap_or(0.5 * h);
    if !(ds.is_finite() && ds > 0.0) {
        return Err((
            "ds",
            format!("ds = {ds}: expected a positive spacing in cm"),
        ));
    }
    for (key, v) in [
        ("stiffness", s.stiffness),
        ("damping", s.damping),
        ("bending", s.bending),
        ("tension", s.tension),
        ("mass", s.mass),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err((key, format!("{key} = {v}: expected a finite value ≥ 0")));
        }
    }
    if !(s.rest_ratio.is_finite() && s.rest_ratio > 0.0) {
        let message = format!("rest_ratio = {}: expected > 0", s.rest_ratio);
        return Err(("rest_ratio", message));
    }
    let mut curve = shape_curve(&s.name, &s.shape, ds).map_err(|e| ("shape", e))?;
    if let Some(reference) = &s.reference {
        let z =
            reference_curve(&s.name, reference, ds, curve.len()).map_err(|e| ("reference", e))?;
        curve.z = z.x;
    }
    Ok(curve.with_uniform(SegmentCoefficients {
        target: s.stiffness,
        damping: s.damping,
        bending: s.bending,
        stretching: s.tension,
        rest_ratio: s.rest_ratio,
        mass: s.mass,
        tethered: s.tethered,
        holder: false,
    }))
}

/// The reference shape Z resampled to exactly `n` points (the initial shape's count), so a
/// reference of another length — a pre-stressed or pre-loaded wall — pairs point by point
/// with the initial shape in arclength order.
fn reference_curve(name: &str, shape: &CurveShapeSpec, ds: f64, n: usize) -> Result<Curve, String> {
    let first = shape_curve(name, shape, ds)?;
    if first.len() == n {
        return Ok(first);
    }
    // The samplers' point count falls monotonically with the spacing: bisect on it, starting
    // from the spacing that gives the reference's own length over n points.
    let perimeter: f64 = first.ds.iter().sum();
    let guess = perimeter / n as f64;
    let (mut lo, mut hi) = (0.5 * guess, 2.0 * guess);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let z = shape_curve(name, shape, mid)?;
        match z.len().cmp(&n) {
            std::cmp::Ordering::Equal => return Ok(z),
            std::cmp::Ordering::Greater => lo = mid,
            std::cmp::Ordering::Less => hi = mid,
        }
    }
    Err(format!(
        "the reference shape cannot be resampled to the initial shape's {n} points (it has {} at this spacing)",
        first.len()
    ))
}

/// Coefficients of one vessel segment kind: the artery carries Table 1's values; bridges are
/// stiff, massless holders (implicit under the `stiff` scheme, docs/ib.md §12), lightly damped
/// against their own high-frequency oscillation; the reservoir walls are soft and massless
/// (docs/model.md A3).
pub fn segment_coefficients(kind: SegmentKind, wall: &WallSpec) -> SegmentCoefficients {
    match kind {
        SegmentKind::Artery => SegmentCoefficients {
            target: wall.stiffness,
            damping: wall.damping,
            bending: wall.bending,
            stretching: wall.tension,
            rest_ratio: 1.0,
            mass: wall.mass,
            tethered: false,
            holder: false,
        },
        SegmentKind::Bridge => SegmentCoefficients {
            target: wall.bridge_stiffness,
            damping: wall.bridge_damping,
            bending: wall.bending,
            holder: true,
            ..Default::default()
        },
        SegmentKind::Anchor => SegmentCoefficients {
            target: wall.bridge_stiffness,
            bending: wall.bending,
            tethered: wall.tethered_anchors,
            holder: true,
            ..Default::default()
        },
        SegmentKind::Reservoir => SegmentCoefficients {
            target: wall.reservoir_stiffness,
            bending: wall.bending,
            ..Default::default()
        },
    }
}

fn wall_curve(w: &WallCurve, wall: &WallSpec) -> Result<Curve, String> {
    let mut curve = Curve::from_points(&w.name, w.points.clone(), w.closed_periodic_y.is_some());
    preload(&mut curve.x, w, wall);
    if let Some(l) = w.closed_periodic_y {
        curve = curve.with_wrap_shift([0.0, -l]);
    }
    let segments = w
        .segments
        .iter()
        .map(|(kind, range)| CurveSegment {
            name: format!("{kind:?}").to_lowercase(),
            range: range.clone(),
            coeffs: segment_coefficients(*kind, wall),
        })
        .collect();
    curve.with_segments(segments).map_err(|e| e.to_string())
}

/// A centerline vessel's wall (`side` 0 left, 1 right): the segments of [`wall_curve`], the
/// arterial ones split into runs of equal coefficients where the file gives them per point
/// (columns named as the `[wall]` keys, [`crate::vessel::centerline::COEFFICIENT_COLUMNS`]),
/// and the preload along each point's outward normal with that point's stiffness.
fn centerline_wall_curve(
    w: &WallCurve,
    wall: &WallSpec,
    columns: &[(String, [Vec<f64>; 2])],
    side: usize,
) -> Result<Curve, String> {
    let mut curve = Curve::from_points(&w.name, w.points.clone(), w.closed_periodic_y.is_some());
    if let Some(l) = w.closed_periodic_y {
        curve = curve.with_wrap_shift([0.0, -l]);
    }
    let mut segments = Vec::new();
    for (kind, range) in &w.segments {
        let base = segment_coefficients(*kind, wall);
        let name = format!("{kind:?}").to_lowercase();
        if *kind != SegmentKind::Artery {
            segments.push(CurveSegment {
                name,
                range: range.clone(),
                coeffs: base,
            });
            continue;
        }
        let at = |k: usize| point_coefficients(base.clone(), columns, side, k);
        let mut start = range.start;
        for k in range.clone() {
            if k + 1 == range.end || at(k + 1) != at(start) {
                segments.push(CurveSegment {
                    name: name.clone(),
                    range: start..k + 1,
                    coeffs: at(start),
                });
                start = k + 1;
            }
        }
    }
    let mut curve = curve.with_segments(segments).map_err(|e| e.to_string())?;
    let stiffness = curve.per_point(|c| c.target);
    preload_along_normals(&mut curve.x, w, wall, &stiffness, side);
    Ok(curve)
}

/// The artery's coefficients at wall point k with the file's per-point columns applied.
fn point_coefficients(
    base: SegmentCoefficients,
    columns: &[(String, [Vec<f64>; 2])],
    side: usize,
    k: usize,
) -> SegmentCoefficients {
    let mut c = base;
    for (name, values) in columns {
        let v = values[side][k];
        match name.as_str() {
            "stiffness" => c.target = v,
            "damping" => c.damping = v,
            "bending" => c.bending = v,
            "tension" => c.stretching = v,
            "mass" => c.mass = v,
            _ => {}
        }
    }
    c
}

/// A preloaded wall must start inside the domain: p₀/c_s of 35 mmHg on c_s = 70 dyn/cm³ put
/// the walls at x = ±667 cm of a ±2 cm box, and the run went on as if nothing were wrong.
fn preloaded_wall_in_domain(
    curve: &Curve,
    wall: &WallSpec,
    grid: &Grid,
) -> Result<(), (String, String)> {
    if wall.initial_pressure == 0.0 {
        return Ok(());
    }
    let (x1, y1) = (grid.x1(), grid.y1());
    // A wall may end on the domain's edge (a periodic or an open vessel's ends).
    let slack = 1e-9 * (grid.width() + grid.height());
    let outside = curve.x.iter().find(|p| {
        p[0] < grid.x0 - slack || p[0] > x1 + slack || p[1] < grid.y0 - slack || p[1] > y1 + slack
    });
    match outside {
        None => Ok(()),
        Some(p) => Err((
            "wall.initial_pressure".to_string(),
            format!(
                "{} mmHg moves the wall by up to {} cm (p₀/c_s) to ({}, {}), outside the domain [{}, {}] × [{}, {}] cm: lower wall.initial_pressure or raise wall.stiffness",
                crate::units::compact(wall.initial_pressure),
                crate::units::compact(crate::units::mmhg_to_dyn(wall.initial_pressure) / wall.stiffness),
                crate::units::compact(p[0]),
                crate::units::compact(p[1]),
                grid.x0,
                x1,
                grid.y0,
                y1
            ),
        )),
    }
}

/// An inward preload (p₀ < 0) must leave a lumen: −600 mmHg on c_s = 7×10⁵ moves each wall
/// 1.1 cm in, past the 0.78 cm radius, and the crossed walls stopped the run at step 4 as a
/// "penalty stretch". An outward one cannot bring the walls together.
fn preloaded_walls_apart(walls: &[Curve], wall: &WallSpec) -> Result<(), (String, String)> {
    if wall.initial_pressure >= 0.0 {
        return Ok(());
    }
    let Some((a, b, p)) = crate::vessel::geometry::first_crossing([&walls[0].x, &walls[1].x])
    else {
        return Ok(());
    };
    let what = if a == b {
        format!("the {} wall would cross itself", walls[a].name)
    } else {
        "the left and right walls would cross".to_string()
    };
    Err((
        "wall.initial_pressure".to_string(),
        format!(
            "{} mmHg moves the walls inward by up to {:.4} cm (p₀/c_s): {what} near ({:.4}, {:.4}) cm, closing the lumen: raise wall.initial_pressure towards 0 or raise wall.stiffness",
            crate::units::compact(wall.initial_pressure),
            crate::units::mmhg_to_dyn(-wall.initial_pressure) / wall.stiffness,
            p[0],
            p[1],
        ),
    ))
}

/// The centerline vessel's preload: each arterial point moves by p₀/c_s along its wall's
/// outward normal (the tangent, first end to last, turned by −90° on the left wall, +90° on
/// the right: [`crate::vessel::centerline::build`]), ramped as [`preload`] does but over the
/// arclength, so a vessel running in any direction starts out holding p₀.
fn preload_along_normals(
    x: &mut [[f64; 2]],
    w: &WallCurve,
    wall: &WallSpec,
    stiffness: &[f64],
    side: usize,
) {
    if wall.initial_pressure == 0.0 {
        return;
    }
    let p0 = crate::units::mmhg_to_dyn(wall.initial_pressure);
    let sign = if side == 0 { -1.0 } else { 1.0 };
    let taper = wall.preload_taper.max(1e-12);
    let n = w.points.len();
    for range in w.ranges_of(SegmentKind::Artery) {
        let mut s = vec![0.0; range.len()];
        for (i, k) in range.clone().enumerate().skip(1) {
            s[i] = s[i - 1] + crate::vessel::geometry::dist(w.points[k], w.points[k - 1]);
        }
        let total = s.last().copied().unwrap_or(0.0);
        for (i, k) in range.enumerate() {
            if stiffness[k] <= 0.0 {
                continue;
            }
            let (a, b) = (w.points[k.saturating_sub(1)], w.points[(k + 1).min(n - 1)]);
            let len = crate::vessel::geometry::dist(a, b);
            let t = [(b[0] - a[0]) / len, (b[1] - a[1]) / len];
            let f = (s[i].min(total - s[i]) / taper).clamp(0.0, 1.0);
            let d = p0 / stiffness[k] * f * f * (3.0 - 2.0 * f);
            x[k][0] += sign * -t[1] * d;
            x[k][1] += sign * t[0] * d;
        }
    }
}

/// Moves the arterial points of `x` outward (away from the vessel axis x = 0) by
/// p₀/c_s, p₀ = `wall.initial_pressure`, ramped smoothly (C¹) to zero over `preload_taper` at
/// both ends of the artery so the wall stays continuous at the rigid bridges. The target
/// springs then start out holding p₀ (docs/model.md A7).
fn preload(x: &mut [[f64; 2]], w: &WallCurve, wall: &WallSpec) {
    if wall.initial_pressure == 0.0 || wall.stiffness <= 0.0 {
        return;
    }
    let d0 = crate::units::mmhg_to_dyn(wall.initial_pressure) / wall.stiffness;
    for range in w.ranges_of(SegmentKind::Artery) {
        let (Some(first), Some(last)) = (range.clone().next(), range.clone().last()) else {
            continue;
        };
        let (y_top, y_bottom) = (w.points[first][1], w.points[last][1]);
        let taper = wall.preload_taper.max(1e-12);
        for k in range {
            let y = w.points[k][1];
            let s = ((y_top - y).min(y - y_bottom) / taper).clamp(0.0, 1.0);
            let ramp = s * s * (3.0 - 2.0 * s);
            let outward = if w.points[k][0] < 0.0 { -1.0 } else { 1.0 };
            x[k][0] += outward * d0 * ramp;
        }
    }
}
