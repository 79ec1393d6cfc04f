//! `[boundary]`: periodic sides in pairs, each side's or segment's values, segments that lie on
//! their side, own a face and do not overlap, and an inflow that has somewhere to go. The face
//! assignment (`segment_faces`) lives here too, so the check and the model that builds the
//! faces agree on which faces a segment owns.

use super::Problems;
use crate::scene::*;

/// The boundary faces of a side whose centres `lo + (k + ½) h` lie in `[from, to]` (a relative
/// slack of 1e-9 cells keeps a centre that sits exactly on an end inside despite rounding).
pub fn segment_faces(lo: f64, h: f64, faces: usize, from: f64, to: f64) -> std::ops::Range<usize> {
    let eps = 1e-9;
    let first = ((from - lo) / h - 0.5 - eps).ceil().max(0.0);
    let last = ((to - lo) / h - 0.5 + eps).floor();
    if !(first.is_finite() && last.is_finite()) || last < first {
        return 0..0;
    }
    let first = first as usize;
    let end = ((last + 1.0) as usize).min(faces);
    first..end.max(first)
}

/// The interval a side runs along: x for south/north, y for west/east.
fn side_extent(d: &DomainSpec, side: &str) -> [f64; 2] {
    match side {
        "south" | "north" => d.x,
        _ => d.y,
    }
}

pub(super) fn boundary(scene: &Scene, p: &mut Problems) {
    let b = &scene.boundary;
    let sides = [
        ("west", &b.west),
        ("east", &b.east),
        ("south", &b.south),
        ("north", &b.north),
    ];
    for (a, b_) in [(0, 1), (2, 3)] {
        let (na, sa) = sides[a];
        let (nb, sb) = sides[b_];
        let pa = matches!(sa, SideSpec::Periodic {});
        let pb = matches!(sb, SideSpec::Periodic {});
        if pa != pb {
            let (bad, other) = if pa { (na, nb) } else { (nb, na) };
            p.push(
                format!("boundary.{other}"),
                format!(
                    "boundary.{bad} is periodic but boundary.{other} is not: periodic sides come in pairs (a side not given is periodic)"
                ),
            );
        }
    }
    for (name, side) in sides {
        let base = format!("boundary.{name}");
        match side {
            SideSpec::Periodic {} => {}
            SideSpec::Wall { velocity } => {
                p.finite(&format!("{base}.velocity"), *velocity, "in cm/s")
            }
            SideSpec::Inlet(i) => inlet(&base, i, p),
            SideSpec::Outlet(o) => p.bounded(
                &format!("{base}.pressure"),
                o.pressure,
                super::MAX_PRESSURE_DYN,
                "dyn/cm² (1000 mmHg)",
            ),
            SideSpec::Segmented { segments } => {
                segmented(&scene.domain, name, &base, segments, p);
            }
        }
    }
    net_inflow(scene, p);
}

fn inlet(base: &str, i: &InletSpec, p: &mut Problems) {
    p.finite(&format!("{base}.velocity"), i.velocity, "in cm/s");
    if let Some(r) = i.ramp {
        p.positive(&format!("{base}.ramp"), r, "in s");
    }
}

fn segmented(d: &DomainSpec, side: &str, base: &str, segments: &[SegmentSpec], p: &mut Problems) {
    let seg_path = format!("{base}.segments");
    if segments.is_empty() {
        p.push(
            &seg_path,
            format!("{seg_path} is empty: expected at least one segment"),
        );
        return;
    }
    let [lo, hi] = side_extent(d, side);
    let cells = if matches!(side, "south" | "north") {
        d.cells[0]
    } else {
        d.cells[1]
    };
    let h = (hi - lo) / cells as f64;
    let slack = 1e-9 * (hi - lo);
    let mut spans: Vec<(f64, f64, usize)> = Vec::new();
    for (k, s) in segments.iter().enumerate() {
        let sp = format!("{seg_path}.{k}");
        if !(s.from.is_finite() && s.to.is_finite() && s.to > s.from) {
            p.push(
                format!("{sp}.to"),
                format!(
                    "{sp} = [{}, {}]: expected from < to (cm along the side)",
                    s.from, s.to
                ),
            );
            continue;
        }
        if s.from < lo - slack || s.to > hi + slack {
            p.push(
                format!("{sp}.from"),
                format!(
                    "{sp} = [{}, {}] leaves the {side} side: expected from and to within [{lo}, {hi}] cm",
                    s.from, s.to
                ),
            );
            continue;
        }
        // Faces belong to a segment by their centre, so a segment narrower than a cell may
        // own no face at all and would silently vanish.
        if segment_faces(lo, h, cells, s.from, s.to).is_empty() {
            p.push(
                format!("{sp}.to"),
                format!(
                    "{sp} = [{}, {}] contains no boundary face centre: expected a segment at least one cell ({h} cm) wide",
                    s.from, s.to
                ),
            );
        }
        match &s.condition {
            SegmentCondition::Wall { velocity } => {
                p.finite(&format!("{sp}.condition.velocity"), *velocity, "in cm/s")
            }
            SegmentCondition::Inlet(i) => inlet(&format!("{sp}.condition"), i, p),
            SegmentCondition::Outlet(o) => p.bounded(
                &format!("{sp}.condition.pressure"),
                o.pressure,
                super::MAX_PRESSURE_DYN,
                "dyn/cm² (1000 mmHg)",
            ),
        }
        spans.push((s.from, s.to, k));
    }
    spans.sort_by(|a, b| a.0.total_cmp(&b.0));
    for w in spans.windows(2) {
        let (a, b) = (w[0], w[1]);
        if b.0 < a.1 - slack {
            p.push(
                format!("{seg_path}.{}.from", b.2),
                format!(
                    "{seg_path}.{} = [{}, {}] overlaps {seg_path}.{} = [{}, {}]: expected non-overlapping segments",
                    b.2, b.0, b.1, a.2, a.0, a.1
                ),
            );
        }
    }
}

/// With velocity prescribed on every face, incompressibility forces the net inflow to zero; a
/// scene violating that has no solution, which the pressure solver would only show as
/// non-convergence much later.
fn net_inflow(scene: &Scene, p: &mut Problems) {
    let b = &scene.boundary;
    let mut has_outlet = false;
    let mut net = 0.0;
    let mut gross = 0.0;
    let mut add = |i: &InletSpec, width: f64| {
        let q = match i.profile {
            InletProfile::Parabolic => 2.0 / 3.0 * i.velocity * width,
            InletProfile::Uniform => i.velocity * width,
        };
        net += q;
        gross += q.abs();
    };
    for (name, side) in [
        ("west", &b.west),
        ("east", &b.east),
        ("south", &b.south),
        ("north", &b.north),
    ] {
        let [lo, hi] = side_extent(&scene.domain, name);
        match side {
            SideSpec::Inlet(i) => add(i, hi - lo),
            SideSpec::Outlet(_) => has_outlet = true,
            SideSpec::Segmented { segments } => {
                for s in segments {
                    match &s.condition {
                        SegmentCondition::Inlet(i) => add(i, s.to - s.from),
                        SegmentCondition::Outlet(_) => has_outlet = true,
                        SegmentCondition::Wall { .. } => {}
                    }
                }
            }
            _ => {}
        }
    }
    if !has_outlet && net.is_finite() && net.abs() > 1e-6 * gross {
        p.push(
            "boundary",
            format!(
                "the inlets bring in a net {net} cm²/s but no side has an outlet: an incompressible fluid needs somewhere to go"
            ),
        );
        p.hint("add an outlet (kind = \"outlet\") on a side or segment");
    }
}

/// Every side periodic: the box the FFT solver and the Taylor–Green solution need.
pub(super) fn fully_periodic(b: &BoundarySpec) -> bool {
    [&b.west, &b.east, &b.south, &b.north]
        .iter()
        .all(|s| matches!(s, SideSpec::Periodic {}))
}
