//! Immersed curves as VTK poly data (`.vtp`): the points, the polyline joining them, and per
//! point the reference position's displacement and the Lagrangian force density.

use super::vtk::export_atomic;
use std::path::Path;
use vtkio::model::{
    Attribute, Attributes, ByteOrder, DataSet, PolyDataPiece, Version, VertexNumbers, Vtk,
};

/// One curve to write.
pub struct CurveData<'a> {
    pub name: &'a str,
    pub points: &'a [[f64; 2]],
    pub reference: &'a [[f64; 2]],
    /// dyn/cm² per point.
    pub force: &'a [[f64; 2]],
    /// Draw the closing segment (false for curves that close through a periodic boundary).
    pub closed: bool,
}

/// Writes all curves into one `.vtp`: each curve one polyline cell, with a `curve` cell array
/// naming it by index and point arrays `displacement` (X − Z, cm) and `force` (dyn/cm²).
pub fn write_curves(path: &Path, curves: &[CurveData]) -> std::io::Result<()> {
    write_curves_with(path, curves, &[])
}

/// [`write_curves`] with extra point scalars: each `(name, values)` holds one value per point
/// of all curves in order (e.g. the wall shear stress, 0 where it is not computed).
pub fn write_curves_with(
    path: &Path,
    curves: &[CurveData],
    point_scalars: &[(&str, &[f64])],
) -> std::io::Result<()> {
    let mut points = Vec::new();
    let mut displacement = Vec::new();
    let mut force = Vec::new();
    let mut lines = Vec::new();
    let mut curve_id = Vec::new();
    let mut offset = 0u64;
    for (k, c) in curves.iter().enumerate() {
        let n = c.points.len() as u64;
        for ((p, z), f) in c.points.iter().zip(c.reference).zip(c.force) {
            points.extend_from_slice(&[p[0], p[1], 0.0]);
            displacement.extend_from_slice(&[p[0] - z[0], p[1] - z[1], 0.0]);
            force.extend_from_slice(&[f[0], f[1], 0.0]);
        }
        let mut cell: Vec<u64> = (offset..offset + n).collect();
        if c.closed {
            cell.push(offset);
        }
        lines.push(cell);
        curve_id.push(k as f64);
        offset += n;
    }
    let total = offset as usize;
    for (name, values) in point_scalars {
        if values.len() != total {
            return Err(std::io::Error::other(format!(
                "point array {name} has {} values for {total} points",
                values.len()
            )));
        }
    }
    let num_cells = lines.len() as u32;
    let piece = PolyDataPiece {
        points: points.into(),
        verts: None,
        lines: Some(VertexNumbers::Legacy {
            num_cells,
            vertices: lines
                .iter()
                .flat_map(|l| std::iter::once(l.len() as u32).chain(l.iter().map(|&v| v as u32)))
                .collect(),
        }),
        polys: None,
        strips: None,
        data: Attributes {
            point: [
                Attribute::vectors("displacement").with_data(displacement),
                Attribute::vectors("force").with_data(force),
            ]
            .into_iter()
            .chain(
                point_scalars
                    .iter()
                    .map(|(name, v)| Attribute::scalars(*name, 1).with_data(v.to_vec())),
            )
            .collect(),
            cell: vec![Attribute::scalars("curve", 1).with_data(curve_id)],
        },
    };
    let vtk = Vtk {
        version: Version::default(),
        title: curves.iter().map(|c| c.name).collect::<Vec<_>>().join(","),
        byte_order: ByteOrder::LittleEndian,
        data: DataSet::inline(piece),
        file_path: None,
    };
    export_atomic(vtk, path)
}
