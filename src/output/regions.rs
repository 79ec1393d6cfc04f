//! `regions.vtp`, written once: where the periodic vessel is driven and measured — the
//! driving regions Ω_up, Ω_dw, the pressure probes Ω_in, Ω_ex and the mid cross-section —
//! as closed polylines (a line for the cross-section) with a `region` cell id into the
//! `region_names` field data.

use super::vtk::{export_poly_data, FieldStrings};
use crate::model::{Effect, Model};
use crate::vessel::regions::Rect;
use std::path::Path;
use vtkio::model::{Attribute, Attributes, PolyDataPiece, VertexNumbers};

/// The named outlines of `model`'s regions (empty without a vessel).
pub fn outlines(model: &Model) -> Vec<(String, Vec<[f64; 2]>)> {
    let Some(v) = &model.structures.vessel else {
        return Vec::new();
    };
    let r = &v.regions;
    let corners = |q: &Rect| {
        vec![
            [q.x[0], q.y[0]],
            [q.x[1], q.y[0]],
            [q.x[1], q.y[1]],
            [q.x[0], q.y[1]],
        ]
    };
    let has = |f: fn(&Effect) -> bool| model.effects.iter().any(f);
    let mut out = Vec::new();
    if has(|e| matches!(e, Effect::Driving { .. })) {
        out.push(("driving_up".to_string(), corners(&r.up.rect)));
        out.push(("driving_dw".to_string(), corners(&r.dw.rect)));
    }
    if has(|e| matches!(e, Effect::Feedback { .. })) {
        out.push(("probe_in".to_string(), corners(&r.probe_in)));
        for (k, p) in r.probe_ex.iter().enumerate() {
            out.push((format!("probe_ex_{k}"), corners(p)));
        }
    }
    out.push((
        "mid_section".to_string(),
        vec![[r.mid.x_left, r.mid.y], [r.mid.x_right, r.mid.y]],
    ));
    out
}

/// Writes `regions.vtp`; nothing (and `Ok(false)`) when the model has no regions.
pub fn write_regions(path: &Path, model: &Model) -> std::io::Result<bool> {
    let regions = outlines(model);
    if regions.is_empty() {
        return Ok(false);
    }
    let mut points = Vec::new();
    let mut vertices = Vec::new();
    for (_, outline) in &regions {
        let first = (points.len() / 3) as u32;
        let n = outline.len() as u32;
        let closed = n > 2;
        vertices.push(n + u32::from(closed));
        vertices.extend(first..first + n);
        if closed {
            vertices.push(first);
        }
        points.extend(outline.iter().flat_map(|p| [p[0], p[1], 0.0]));
    }
    let ids: Vec<f64> = (0..regions.len()).map(|k| k as f64).collect();
    let piece = PolyDataPiece {
        points: points.into(),
        verts: None,
        lines: Some(VertexNumbers::Legacy {
            num_cells: regions.len() as u32,
            vertices,
        }),
        polys: None,
        strips: None,
        data: Attributes {
            point: Vec::new(),
            cell: vec![Attribute::scalars("region", 1).with_data(ids)],
        },
    };
    let names: Vec<String> = regions.into_iter().map(|(n, _)| n).collect();
    let strings = FieldStrings {
        name: "region_names",
        values: &names,
    };
    export_poly_data(piece, "regions".into(), path, None, Some(strings))?;
    Ok(true)
}
