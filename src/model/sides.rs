//! Each side of the domain (or each segment of it) resolved to per-face boundary kinds, the
//! walls' tangential speeds, and the inlet and outlet effects.

use std::ops::Range;

use super::effects::{Effect, InletEffect, OutletEffect};
use crate::boundary::InletFaces;
use crate::grid::{side_axis, FaceBc, Grid, Side, SideBc};
use crate::scene::validate::segment_faces;
use crate::scene::{
    BoundarySpec, InletSpec, OutletCondition, OutletSpec, SegmentCondition, SideSpec,
};

/// The scene's condition on one side.
pub fn side_spec(b: &BoundarySpec, side: Side) -> &SideSpec {
    match side {
        Side::West => &b.west,
        Side::East => &b.east,
        Side::South => &b.south,
        Side::North => &b.north,
    }
}

/// The per-face kinds and the inlet/outlet effects of one side.
pub(super) fn resolve_side(grid: &Grid, side: Side, spec: &SideSpec) -> (SideBc, Vec<Effect>) {
    let (lo, h, faces) = side_axis(grid, side);
    let hi = lo + faces as f64 * h;
    let mut effects = Vec::new();
    // Tangential wall speed per face; nodes take it from the faces beside them.
    let mut face_speed = vec![0.0; faces];

    let mut add = |cond: Condition<'_>,
                   segment: Option<usize>,
                   from: f64,
                   to: f64,
                   range: Range<usize>,
                   sbc: &mut SideBc| {
        for k in range.clone() {
            sbc.kinds[k] = match cond {
                Condition::Wall(_) | Condition::Inlet(_) => FaceBc::Velocity,
                Condition::Outlet(o) => FaceBc::Pressure {
                    traction: o.condition == OutletCondition::Traction,
                },
            };
            if let Condition::Wall(v) = cond {
                face_speed[k] = v;
            }
        }
        let place = Place {
            side,
            segment,
            extent: [from, to],
            faces: range,
            axis: [lo, h],
        };
        effects.extend(condition_effect(cond, place));
    };

    let mut sbc = SideBc::uniform(FaceBc::Velocity, faces);
    match spec {
        SideSpec::Periodic {} => sbc = SideBc::uniform(FaceBc::Periodic, faces),
        SideSpec::Wall { velocity } => {
            add(Condition::Wall(*velocity), None, lo, hi, 0..faces, &mut sbc)
        }
        SideSpec::Inlet(i) => add(Condition::Inlet(i), None, lo, hi, 0..faces, &mut sbc),
        SideSpec::Outlet(o) => add(Condition::Outlet(o), None, lo, hi, 0..faces, &mut sbc),
        SideSpec::Segmented { segments } => {
            // A face whose centre sits exactly on the shared end of two segments goes to the
            // first one listed.
            let mut taken = vec![false; faces];
            for (k, s) in segments.iter().enumerate() {
                let range = segment_faces(lo, h, faces, s.from, s.to);
                let range = shrink_to_free(range, &taken);
                for f in range.clone() {
                    taken[f] = true;
                }
                let cond = match &s.condition {
                    SegmentCondition::Wall { velocity } => Condition::Wall(*velocity),
                    SegmentCondition::Inlet(i) => Condition::Inlet(i),
                    SegmentCondition::Outlet(o) => Condition::Outlet(o),
                };
                add(cond, Some(k), s.from, s.to, range, &mut sbc);
            }
        }
    }
    if !matches!(spec, SideSpec::Periodic {}) {
        set_tangential_speeds(&mut sbc, &face_speed);
    }
    (sbc, effects)
}

/// Where a side's condition applies: the side, its segment, the extent along the side (cm),
/// the faces, and the side's face axis (first edge, width).
struct Place {
    side: Side,
    segment: Option<usize>,
    extent: [f64; 2],
    faces: Range<usize>,
    axis: [f64; 2],
}

/// The inlet or outlet effect of a condition at `place` (walls have none).
fn condition_effect(cond: Condition<'_>, place: Place) -> Option<Effect> {
    let Place {
        side,
        segment,
        extent: [from, to],
        faces,
        axis: [lo, h],
    } = place;
    match cond {
        Condition::Wall(_) => None,
        Condition::Inlet(i) => Some(Effect::Inlet(InletEffect {
            side,
            segment,
            from,
            to,
            faces: faces.clone(),
            profile: i.profile,
            velocity: i.velocity,
            ramp: i.ramp,
            values: InletFaces::sampled(
                i.profile.into(),
                i.velocity,
                i.ramp,
                faces,
                lo,
                h,
                [from, to],
            ),
        })),
        Condition::Outlet(o) => Some(Effect::Outlet(OutletEffect {
            side,
            segment,
            from,
            to,
            faces,
            condition: o.condition,
            pressure: o.pressure,
        })),
    }
}

/// Each node's tangential wall speed: the mean of the velocity faces beside it (0 if none).
fn set_tangential_speeds(sbc: &mut SideBc, face_speed: &[f64]) {
    let faces = face_speed.len();
    for node in 0..=faces {
        let mut sum = 0.0;
        let mut n = 0;
        for f in [node.checked_sub(1), (node < faces).then_some(node)]
            .into_iter()
            .flatten()
        {
            if sbc.kinds[f] == FaceBc::Velocity {
                sum += face_speed[f];
                n += 1;
            }
        }
        sbc.tangential_velocity[node] = if n > 0 { sum / n as f64 } else { 0.0 };
    }
}

/// Drops faces already claimed by an earlier segment from the ends of a range.
fn shrink_to_free(mut range: Range<usize>, taken: &[bool]) -> Range<usize> {
    while range.start < range.end && taken[range.start] {
        range.start += 1;
    }
    while range.end > range.start && taken[range.end - 1] {
        range.end -= 1;
    }
    range
}

#[derive(Clone, Copy)]
enum Condition<'a> {
    Wall(f64),
    Inlet(&'a InletSpec),
    Outlet(&'a OutletSpec),
}
