//! `ibvessel geometry FILE [--scene SCENE] [--out DIR] [--export ib2d]`: builds a centerline
//! vessel without running it, prints its numbers and writes its walls and centerline as
//! `.vtp` (and in IB2d's format with `--export ib2d`). The scene (default: the embedded
//! default scene with `layout = "open"`) gives the domain, grid, kernel, layout and the
//! centerline keys; FILE replaces its `vessel.centerline`.

use super::{CliError, GeometryArgs};
use crate::output::curves::{write_curves, CurveData};
use crate::scene::{default_scene, load_scene, LoadedScene};
use crate::vessel::centerline::{ib2d, scene_walls, CenterlineWalls};
use crate::vessel::{VesselLayout, VesselSpec};
use std::io::Write;

fn scene_of(args: &GeometryArgs) -> Result<LoadedScene, CliError> {
    match &args.scene {
        Some(path) => load_scene(path, &[]),
        None => default_scene(&[]),
    }
    .map_err(CliError::input)
}

/// The report `geometry` prints.
pub fn describe(w: &CenterlineWalls, h: f64, out: &mut impl Write) -> std::io::Result<()> {
    let r = &w.report;
    writeln!(
        out,
        "centerline: {} points in the file, length {:.4} cm (anchors and extensions included)",
        r.file_points, r.length
    )?;
    writeln!(out, "walls: {} (left) and {} (right) points, spacing {:.5} cm mean, {:.5}–{:.5} cm (ds = {:.5} cm, h = {h:.5} cm)", r.wall_points[0], r.wall_points[1], r.spacing[0], r.spacing[1], r.spacing[2], w.ds)?;
    writeln!(
        out,
        "radius: narrowest {:.4} cm = {:.2} cells",
        r.min_radius,
        r.min_radius / h
    )?;
    writeln!(out, "curvature: smallest radius of curvature / local radius = {:.3} (at {:.4} cm along the file's span)", r.min_curvature_ratio, r.min_curvature_at)?;
    writeln!(
        out,
        "gaps: narrowest wall to wall {:.2} cells, wall to a side no end meets {:.2} cells",
        r.wall_gap_cells, r.side_gap_cells
    )?;
    for (name, e) in ["inlet (first point)", "outlet (last point)"]
        .iter()
        .zip(&w.ends)
    {
        writeln!(
            out,
            "{name}: meets the {} side at ({:.4}, {:.4}) cm, half-width {:.4} cm, anchor {:.4} cm",
            e.side.name(),
            e.center[0],
            e.center[1],
            e.half_width,
            e.anchor_length
        )?;
    }
    for warning in &w.warnings {
        writeln!(out, "warning: {warning}")?;
    }
    Ok(())
}

fn write_vtp(w: &CenterlineWalls, dir: &std::path::Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let zero = |n: usize| vec![[0.0; 2]; n];
    let (fl, fr, fc) = (
        zero(w.left.len()),
        zero(w.right.len()),
        zero(w.centerline.len()),
    );
    write_curves(
        &dir.join("walls.vtp"),
        &[
            CurveData {
                name: "left",
                points: &w.left.points,
                reference: &w.left.points,
                force: &fl,
                closed: false,
                segments: &[],
                massive: None,
            },
            CurveData {
                name: "right",
                points: &w.right.points,
                reference: &w.right.points,
                force: &fr,
                closed: false,
                segments: &[],
                massive: None,
            },
        ],
    )?;
    write_curves(
        &dir.join("centerline.vtp"),
        &[CurveData {
            name: "centerline",
            points: &w.centerline,
            reference: &w.centerline,
            force: &fc,
            closed: false,
            segments: &[],
            massive: None,
        }],
    )
}

/// `preview.png`: domain, kernel margin, walls, centerline and the ends across the lumen (axes
/// in cm, not to scale: the plot's frame is fixed).
fn preview(w: &CenterlineWalls, domain: [[f64; 2]; 2], margin: f64) -> Result<Vec<u8>, String> {
    use crate::compare::plots::{render_png, Line, Plot};
    let rect = |inset: f64| {
        let [[x0, x1], [y0, y1]] = domain;
        let (x0, x1, y0, y1) = (x0 + inset, x1 - inset, y0 + inset, y1 - inset);
        vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]
    };
    let pts = |p: &[[f64; 2]]| p.iter().map(|q| (q[0], q[1])).collect::<Vec<_>>();
    let line = |label: &str, points, color, dashed| Line {
        label: label.into(),
        points,
        color,
        dashed,
        markers: false,
    };
    let mut lines = vec![
        line("domain", rect(0.0), 3, false),
        line("kernel reach", rect(margin), 3, true),
        line("left wall", pts(&w.left.points), 0, false),
        line("right wall", pts(&w.right.points), 1, false),
        line("centerline", pts(&w.centerline), 2, true),
    ];
    for (name, e) in ["inlet", "outlet"].iter().zip(&w.ends) {
        let n = e.side.outward();
        let across = [-n[1] * e.half_width, n[0] * e.half_width];
        let ends = vec![
            (e.center[0] - across[0], e.center[1] - across[1]),
            (e.center[0] + across[0], e.center[1] + across[1]),
        ];
        lines.push(line(
            &format!("{name} ({} side)", e.side.name()),
            ends,
            4,
            false,
        ));
    }
    render_png(&Plot {
        title: "vessel geometry".into(),
        x_label: "x (cm)".into(),
        y_label: "y (cm)".into(),
        lines,
    })
}

/// Runs the command; errors are bad input (exit 2) or unwritable output.
pub fn geometry(args: &GeometryArgs, out: &mut impl Write) -> Result<(), CliError> {
    let loaded = scene_of(args)?;
    let scene = &loaded.scene;
    let mut spec = scene.vessel.clone().unwrap_or_else(|| VesselSpec {
        layout: VesselLayout::Open,
        ..VesselSpec::default()
    });
    if args.scene.is_none() {
        spec.layout = VesselLayout::Open;
    }
    spec.centerline = Some(args.file.display().to_string());
    let d = &scene.domain;
    spec.domain_half_width = 0.5 * (d.x[1] - d.x[0]);
    spec.domain_length = d.y[1] - d.y[0];
    if d.x[0] != -spec.domain_half_width || d.y[0] != 0.0 {
        return Err(CliError::input(format!(
            "the scene's domain [{}, {}] × [{}, {}] must be [−w, w] × [0, L] for a vessel",
            d.x[0], d.x[1], d.y[0], d.y[1]
        )));
    }
    let h = (d.x[1] - d.x[0]) / d.cells[0].max(1) as f64;
    let reach = 0.5
        * scene
            .ib
            .clone()
            .unwrap_or_default()
            .kernel
            .kernel()
            .support() as f64;
    let walls = scene_walls(&spec, h, reach)
        .unwrap_or_else(|| unreachable!("the centerline was just set"))
        .map_err(CliError::input)?;
    if let Some(dir) = &args.out {
        super::output_folder(dir, "--out")?;
    }
    describe(&walls, h, out).map_err(CliError::failed)?;
    if let Some(dir) = &args.out {
        let domain = [[d.x[0], d.x[1]], [d.y[0], d.y[1]]];
        let png = preview(&walls, domain, reach * h).map_err(CliError::failed)?;
        write_vtp(&walls, dir).map_err(|e| CliError::failed(format!("{}: {e}", dir.display())))?;
        crate::output::write_atomic(&dir.join("preview.png"), &png)
            .map_err(|e| CliError::failed(format!("{}: {e}", dir.display())))?;
        writeln!(
            out,
            "wrote {}/walls.vtp, centerline.vtp and preview.png",
            dir.display()
        )
        .map_err(CliError::failed)?;
        if args.export.as_deref() == Some("ib2d") {
            let wall = scene.wall.clone().unwrap_or_default();
            let s = ib2d::structure_of(
                [&walls.left, &walls.right],
                ib2d::ExportCoefficients {
                    target: wall.stiffness,
                    spring: wall.tension,
                    beam: wall.bending,
                    mass: wall.mass,
                },
            );
            ib2d::write_structure(&s, dir, "vessel")
                .map_err(|e| CliError::failed(format!("{}: {e}", dir.display())))?;
            writeln!(out, "wrote {}/vessel.vertex (IB2d)", dir.display())
                .map_err(CliError::failed)?;
        }
    } else if args.export.is_some() {
        return Err(CliError::input("--export needs --out DIR"));
    }
    Ok(())
}
