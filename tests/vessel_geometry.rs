//! Geometry of the paper's vessel (issue 5): segments, spacing, symmetry, bump height,
//! taper, regions and centerline import.

use ibvessel::vessel::*;

const H: f64 = 4.0 / 256.0;

fn walls(shape: WallShape) -> VesselWalls {
    let spec = VesselSpec::with_shape(shape);
    build_walls(&spec, spec.spacing(H)).unwrap()
}

const SHAPES: [WallShape; 5] = [
    WallShape::Normal,
    WallShape::AneurysmSymmetric,
    WallShape::AneurysmAsymmetric,
    WallShape::StenosisSymmetric,
    WallShape::StenosisAsymmetric,
];

fn y_extent(c: &WallCurve, r: std::ops::Range<usize>) -> (f64, f64) {
    let ys = c.points[r].iter().map(|p| p[1]);
    let lo = ys.clone().fold(f64::INFINITY, f64::min);
    let hi = ys.fold(f64::NEG_INFINITY, f64::max);
    (lo, hi)
}

#[test]
fn segment_lengths_follow_layout_a3() {
    let w = walls(WallShape::Normal);
    let ds = w.ds;
    for c in [&w.left, &w.right] {
        let s = &c.segments;
        assert_eq!(s.len(), 5);
        let kinds: Vec<_> = s.iter().map(|(k, _)| *k).collect();
        use SegmentKind::*;
        assert_eq!(kinds, [Reservoir, Bridge, Artery, Bridge, Reservoir]);
        // Each segment owns its first point, not its last: extents are [start, end + ds).
        let (lo, hi) = y_extent(c, s[2].1.clone());
        assert!(
            (hi - 13.0).abs() < 1e-12 && (lo - 3.0 - ds).abs() < 0.05 * ds,
            "artery {lo}..{hi}"
        );
        let (lo, hi) = y_extent(c, s[1].1.clone());
        assert!((hi - 14.0).abs() < 1e-12 && (lo - 13.0 - ds).abs() < 0.05 * ds);
        let (lo, hi) = y_extent(c, s[3].1.clone());
        assert!((hi - 3.0).abs() < 1e-12 && (lo - 2.0 - ds).abs() < 0.05 * ds);
        // Reservoir: y ∈ [0, 2] and (14, 16), 4 cm along y together.
        let (lo, hi) = y_extent(c, s[4].1.clone());
        assert!((hi - 2.0).abs() < 1e-12 && lo >= 0.0 && lo < ds);
        let (lo, hi) = y_extent(c, s[0].1.clone());
        assert!(lo > 14.0 && lo < 14.0 + 1.1 * ds && hi < 16.0 && hi > 16.0 - ds);
        // Arclength of the artery: 10 cm along y, √(1 + 0.0145²) × 10 along the tapered wall.
        let art: f64 = c.points[s[2].1.clone()]
            .windows(2)
            .map(|p| (p[1][0] - p[0][0]).hypot(p[1][1] - p[0][1]))
            .sum::<f64>()
            + ds;
        let exact = 10.0 * (1.0 + 0.0145f64.powi(2)).sqrt();
        assert!((art - exact).abs() < 0.5 * ds, "{art}");
        assert_eq!(c.closed_periodic_y, Some(16.0));
        assert!(c.points.iter().all(|p| (0.0..16.0).contains(&p[1])));
        assert_eq!(c.segment_of_point.len(), c.points.len());
        for (k, r) in &c.segments {
            assert!(c.segment_of_point[r.clone()].iter().all(|x| x == k));
        }
    }
}

#[test]
fn spacing_within_five_percent_everywhere_including_the_wrap() {
    for shape in SHAPES {
        for ds in [H / 2.0, H, 4.0 / 64.0] {
            let mut spec = VesselSpec::with_shape(shape);
            spec.ds = Some(ds);
            let w = build_walls(&spec, spec.spacing(H)).unwrap();
            for c in [&w.left, &w.right] {
                let sp = c.spacings();
                assert_eq!(
                    sp.len(),
                    c.points.len(),
                    "closed curve: one spacing per point"
                );
                for (i, s) in sp.iter().enumerate() {
                    assert!((s / ds - 1.0).abs() < 0.05, "{shape:?} ds={ds} i={i}: {s}");
                }
            }
        }
    }
    // A widened reservoir is resampled just as evenly.
    let spec = VesselSpec {
        reservoir_radius: Some(1.5),
        ..VesselSpec::default()
    };
    let w = build_walls(&spec, H / 2.0).unwrap();
    assert!(w
        .left
        .spacings()
        .iter()
        .all(|s| (s / (H / 2.0) - 1.0).abs() < 0.05));
    assert!(w.right.points.iter().any(|p| (p[0] - 1.5).abs() < 1e-3));
}

#[test]
fn symmetric_shapes_mirror_and_asymmetric_do_not() {
    for shape in SHAPES {
        let w = walls(shape);
        if shape.is_symmetric() {
            assert_eq!(w.left.len(), w.right.len());
        }
        let max_mirror_error = w
            .left
            .points
            .iter()
            .zip(&w.right.points)
            .map(|(l, r)| (l[0] + r[0]).abs().max((l[1] - r[1]).abs()))
            .fold(0.0, f64::max);
        if shape.is_symmetric() {
            assert!(max_mirror_error < 1e-12, "{shape:?}: {max_mirror_error}");
        } else {
            // Different arclengths, so compare the walls' x at the bump centre instead.
            let spec = VesselSpec::with_shape(shape);
            let l = spec.wall_x(Side::Left, 8.0);
            let r = spec.wall_x(Side::Right, 8.0);
            assert!((l + r).abs() > 0.3, "{shape:?}");
        }
    }
}

fn x_at(c: &WallCurve, y: f64) -> f64 {
    // The artery point nearest to height y.
    let r = c.ranges_of(SegmentKind::Artery).next().unwrap();
    c.points[r]
        .iter()
        .min_by(|a, b| (a[1] - y).abs().total_cmp(&(b[1] - y).abs()))
        .unwrap()[0]
}

#[test]
fn bump_height_is_0_35_cm_at_the_centre() {
    let normal = walls(WallShape::Normal);
    let r0 = x_at(&normal.right, 8.0);
    assert!((r0 - 0.8525).abs() < 1e-3);
    let cases = [
        (WallShape::AneurysmSymmetric, 0.35, 0.35),
        (WallShape::StenosisSymmetric, -0.35, -0.35),
        (WallShape::AneurysmAsymmetric, 0.35, 0.0),
        (WallShape::StenosisAsymmetric, -0.35, 0.0),
    ];
    for (shape, left_out, right_out) in cases {
        let w = walls(shape);
        let dl = -x_at(&w.left, 8.0) - r0;
        let dr = x_at(&w.right, 8.0) - r0;
        // The nearest point is within ds/2 of y = 8, where the bump is flat to O(ds²); the taper moves 1.5e-3 per cm of y.
        assert!((dl - left_out).abs() < 3e-4, "{shape:?} left {dl}");
        assert!((dr - right_out).abs() < 3e-4, "{shape:?} right {dr}");
        // Exactly, from the spec.
        let spec = VesselSpec::with_shape(shape);
        assert!((spec.radial_offset(Side::Left, 8.0) - left_out).abs() < 1e-15);
        // Away from the bump (|y − 8| ≥ 2) the wall is the normal taper.
        for c in [&w.left, &w.right] {
            let art = c.ranges_of(SegmentKind::Artery).next().unwrap();
            for p in c.points[art].iter().filter(|p| (p[1] - 8.0).abs() >= 2.0) {
                assert!((p[0].abs() - (0.78 + 0.0145 * (p[1] - 3.0))).abs() < 1e-12);
            }
        }
    }
    // The bump length is a parameter.
    let spec = VesselSpec {
        shape: WallShape::AneurysmSymmetric,
        bump_length: 2.0,
        ..VesselSpec::default()
    };
    assert_eq!(spec.radial_offset(Side::Right, 9.01), 0.0);
    assert!(spec.radial_offset(Side::Right, 8.99) > 0.0);
}

#[test]
fn artery_tapers_from_r_up_to_r_dw() {
    let w = walls(WallShape::Normal);
    let art = w.right.ranges_of(SegmentKind::Artery).next().unwrap();
    let pts = &w.right.points[art];
    assert!((pts[0][0] - 0.925).abs() < 1e-12 && (pts[0][1] - 13.0).abs() < 1e-12);
    let last = pts[pts.len() - 1];
    assert!((last[0] - 0.78).abs() < 1e-3);
    for p in pts {
        let expected = 0.78 + 0.145 * (p[1] - 3.0) / 10.0;
        assert!((p[0] - expected).abs() < 1e-12);
    }
    // Bridges continue the end radii; the reservoir joins them.
    let bridges: Vec<_> = w.right.ranges_of(SegmentKind::Bridge).collect();
    assert!(w.right.points[bridges[0].clone()]
        .iter()
        .all(|p| (p[0] - 0.925).abs() < 1e-12));
    assert!(w.right.points[bridges[1].clone()]
        .iter()
        .all(|p| (p[0] - 0.78).abs() < 1e-12));
}

#[test]
fn regions_sit_in_the_lumen_clear_of_the_walls() {
    for shape in SHAPES {
        let spec = VesselSpec::with_shape(shape);
        let v = Vessel::build(&spec, &RegionSpec::default(), H).unwrap();
        let r = &v.regions;
        let all_points: Vec<[f64; 2]> = v
            .walls
            .left
            .points
            .iter()
            .chain(&v.walls.right.points)
            .copied()
            .collect();
        let clearance = |rect: &Rect| {
            all_points
                .iter()
                .map(|p| rect.distance_to(*p))
                .fold(f64::INFINITY, f64::min)
        };
        // The pressure probes keep clear of the walls by more than the kernel's reach.
        for (name, rect) in
            std::iter::once(("in", r.probe_in)).chain(r.probe_ex.iter().map(|x| ("ex", *x)))
        {
            let c = clearance(&rect);
            assert!(c > 2.0 * H, "{shape:?} {name}: clearance {c}");
            assert!(rect.area() > 0.0);
        }
        // The driving regions span the lumen between the bridges, wall to wall (a gap beside the
        // walls let the pumped flow run back: docs/model.md A4), and no further.
        for (name, rect) in [("up", r.up.rect), ("dw", r.dw.rect)] {
            let y = rect.center()[1];
            assert!(rect.area() > 0.0);
            assert!(
                rect.x[0] >= spec.wall_x(Side::Left, y) - 1e-12
                    && rect.x[1] <= spec.wall_x(Side::Right, y) + 1e-12,
                "{shape:?} {name}: {rect:?} reaches past the walls"
            );
            assert!(
                rect.x[1] - rect.x[0]
                    > 0.9 * (spec.wall_x(Side::Right, y) - spec.wall_x(Side::Left, y))
            );
        }
        // Inside the lumen: centres between the walls at their height; Ω_ex outside them.
        for rect in [r.up.rect, r.dw.rect, r.probe_in] {
            let [x, y] = rect.center();
            assert!(spec.wall_x(Side::Left, y) < x && x < spec.wall_x(Side::Right, y));
        }
        for rect in &r.probe_ex {
            let [x, y] = rect.center();
            assert!(x < spec.wall_x(Side::Left, y) || x > spec.wall_x(Side::Right, y));
            assert!(rect.x[0] >= -2.0 && rect.x[1] <= 2.0);
        }
        // Driving regions span their bridges but the stencils' reach (2h) next to the artery,
        // and carry a parabolic profile that vanishes 2h from the bridges (RegionSpec::
        // kernel_reach_cells): no wall point takes its velocity from a face driven to a speed.
        let reach = 2.0 * H;
        assert!((r.up.rect.y[0] - (13.0 + reach)).abs() < 1e-12 && r.up.rect.y[1] == 14.0);
        assert!(r.dw.rect.y[0] == 2.0 && (r.dw.rect.y[1] - (3.0 - reach)).abs() < 1e-12);
        assert!((r.up.half_width - (0.925 - reach)).abs() < 1e-12);
        assert!((r.dw.half_width - (0.78 - reach)).abs() < 1e-12);
        let edge = 0.925 - reach;
        assert!((r.up.profile(0.0) - 1.0).abs() < 1e-15 && r.up.profile(edge).abs() < 1e-12);
        assert_eq!(r.up.profile(0.925 - 0.5 * reach), 0.0);
        assert!((r.dw.flux(r.dw.center_velocity(16.1)) - 16.1).abs() < 1e-12);
        assert_eq!(r.mid_cross_section_y(), 8.0);
    }
    // Normal artery: exactly the A9 rectangles.
    let v = Vessel::build(&VesselSpec::default(), &RegionSpec::default(), H).unwrap();
    assert_eq!(v.regions.probe_in.x, [-0.4, 0.4]);
    assert_eq!(v.regions.probe_in.y, [7.5, 8.5]);
    assert_eq!(v.regions.probe_ex[1].x, [1.2, 1.8]);
    assert!((v.regions.mid_half_width() - 0.8525).abs() < 1e-12);
    // Aneurysm: Ω_ex moved out of the bulge.
    let a = VesselSpec::with_shape(WallShape::AneurysmSymmetric);
    let v = Vessel::build(&a, &RegionSpec::default(), H).unwrap();
    assert!(v.regions.probe_ex[1].x[0] > 1.5);
    assert!((v.regions.mid_half_width() - 1.2025).abs() < 1e-12);
}

#[test]
fn specs_deserialise_strictly() {
    let s: VesselSpec =
        toml::from_str("shape = \"aneurysm_asymmetric\"\nbulge_side = \"right\"\n").unwrap();
    assert_eq!(s.bulge_side, Side::Right);
    assert!(toml::from_str::<VesselSpec>("shape = \"bulgy\"\n").is_err());
    assert!(toml::from_str::<RegionSpec>("probe_ex_x = [1.2, 1.8]\ntypo = 1\n").is_err());
    let bad = VesselSpec {
        ds: Some(-1.0),
        ..VesselSpec::default()
    };
    assert!(build_walls(&bad, 0.01)
        .unwrap_err()
        .to_string()
        .contains("vessel.ds"));
    assert!(Vessel::build(&VesselSpec::default(), &RegionSpec::default(), f64::NAN).is_err());
}

#[test]
fn example_centerline_builds_smooth_walls() {
    use ibvessel::vessel::centerline::{build_walls, load, BuildOptions, LoadOptions, Placement};
    let ds = H / 2.0;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/geometry/example_centerline.csv"
    );
    let c = load(path, &LoadOptions::default()).unwrap();
    assert_eq!(c.points.len(), 21);
    let options = BuildOptions {
        ds,
        h: H,
        domain: [[-2.0, 2.0], [0.0, 16.0]],
        layout: VesselLayout::Open,
        placement: Placement::default(),
        radius_scale: 1.0,
        extend_ends: 0.0,
        reach_cells: 2.0,
        bridge_length: 1.0,
    };
    let v = build_walls(&c, &options).unwrap();
    for w in [&v.left, &v.right] {
        assert_eq!(w.closed_periodic_y, None);
        let kinds: Vec<SegmentKind> = w.segments.iter().map(|(k, _)| *k).collect();
        assert_eq!(
            kinds,
            [
                SegmentKind::Anchor,
                SegmentKind::Artery,
                SegmentKind::Anchor
            ]
        );
        for s in w.spacings() {
            assert!((s / ds - 1.0).abs() < 0.05, "{s}");
        }
    }
    // The file runs bottom to top: its first end (the inlet) meets the south side.
    assert_eq!(v.ends[0].side.name(), "south");
    // Mid-length: centre at x = 0.3, both walls at the local radius from it (normal ⟂ y there).
    let mid = |c: &WallCurve| x_at(c, 8.0);
    assert!(((mid(&v.left) + mid(&v.right)) / 2.0 - 0.3).abs() < 2e-3);
    assert!(((mid(&v.right) - mid(&v.left)).abs() / 2.0 - 0.8525).abs() < 2e-3);
}
