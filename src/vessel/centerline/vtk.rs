//! VTK PolyData centerlines through vtkio: VMTK's (`MaximumInscribedSphereRadius` point
//! array) and 3D Slicer's Extract Centerline models (`Radius`), as XML `.vtp` or legacy
//! `.vtk`, ASCII or uncompressed binary (vtkio is built without its compression codecs:
//! write with `vtkXMLPolyDataWriter.SetCompressorTypeToNone()` or VMTK's `-mode ascii`).
//!
//! Point order follows the polyline cell when there is one (or a chain of cells, each starting
//! where the previous ended), else the point order. Every other one-component point array is
//! kept as a per-point column.

use super::dat::{CENTERLINE_ID, RADIUS_NAMES};
use super::{err, Centerline, Column, Format};
use crate::vessel::VesselError;
use std::path::Path;
use vtkio::model::{Attribute, DataSet, Piece, PolyDataPiece, Vtk};

pub(super) fn read(_path: &Path, file: &str, bytes: &[u8]) -> Result<Centerline, VesselError> {
    from_bytes(bytes, file)
}

pub(super) fn parse_text(text: &str, source: &str) -> Result<Centerline, VesselError> {
    from_bytes(text.as_bytes(), source)
}

fn from_bytes(bytes: &[u8], source: &str) -> Result<Centerline, VesselError> {
    let head = String::from_utf8_lossy(&bytes[..bytes.len().min(1024)]).to_string();
    let piece = if head.contains("<VTKFile") {
        if head.contains("compressor=") {
            return Err(err(
                source,
                1,
                Some("compressor"),
                "compressed VTK XML is not supported: write it uncompressed (vtkXMLPolyDataWriter.SetCompressorTypeToNone(), or SetDataModeToAscii()) or as legacy .vtk",
            ));
        }
        if String::from_utf8_lossy(bytes).contains("encoding=\"raw\"") {
            return Err(err(
                source,
                1,
                Some("AppendedData"),
                "raw appended binary data is not supported: write the file in ASCII (vtkXMLPolyDataWriter.SetDataModeToAscii(), VMTK `-mode ascii`) or inline base64 (SetDataModeToBinary() with SetCompressorTypeToNone())",
            ));
        }
        let vtk = Vtk::parse_xml(bytes)
            .map_err(|e| err(source, 0, None, format!("not a readable VTK file: {e}")))?;
        let piece = poly_piece(vtk, source)?;
        check_declared_arrays(&piece, &declared_point_arrays(bytes), source)?;
        piece
    } else {
        // vtkio's legacy parser says only which token it stopped at ("Complete": the input
        // ended early), so say what usually causes that.
        let vtk = Vtk::parse_legacy_be(bytes).map_err(|e| {
            err(
                source,
                0,
                None,
                format!("not a readable legacy VTK file (vtkio: {e}): check that each count (POINTS, LINES, POINT_DATA) matches the values after it and that the file is not cut off"),
            )
        })?;
        poly_piece(vtk, source)?
    };
    from_piece(piece, source)
}

/// Names of the `DataArray`s in the first piece's `<PointData>`, with their lines, as the
/// XML declares them.
fn declared_point_arrays(bytes: &[u8]) -> Vec<(String, usize)> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_reader(bytes);
    let mut buf = Vec::new();
    let (mut in_point_data, mut out) = (false, Vec::new());
    loop {
        let offset = reader.buffer_position() as usize;
        match reader.read_event_into(&mut buf) {
            Ok(Event::Start(e)) | Ok(Event::Empty(e)) => match e.name().as_ref() {
                b"PointData" => in_point_data = true,
                b"DataArray" if in_point_data => {
                    if let Ok(Some(name)) = e.try_get_attribute("Name") {
                        let line = 1 + bytes[..offset.min(bytes.len())]
                            .iter()
                            .filter(|&&b| b == b'\n')
                            .count();
                        out.push((String::from_utf8_lossy(&name.value).into_owned(), line));
                    }
                }
                _ => {}
            },
            Ok(Event::End(e)) if e.name().as_ref() == b"PointData" => in_point_data = false,
            Ok(Event::End(e)) if e.name().as_ref() == b"Piece" => break,
            Ok(Event::Eof) | Err(_) => break,
            _ => {}
        }
        buf.clear();
    }
    out
}

/// vtkio drops a point array it cannot read (values that are not numbers, or not one tuple
/// per point) without a word: the radius would then be "missing", or a coefficient column
/// silently the `[wall]` value. Every declared array must have come through.
fn check_declared_arrays(
    piece: &PolyDataPiece,
    declared: &[(String, usize)],
    source: &str,
) -> Result<(), VesselError> {
    let kept: Vec<&str> = piece
        .data
        .point
        .iter()
        .map(|a| match a {
            Attribute::DataArray(d) => d.name.as_str(),
            Attribute::Field { name, .. } => name.as_str(),
        })
        .collect();
    let n = piece.points.len() / 3;
    match declared.iter().find(|(name, _)| !kept.contains(&name.as_str())) {
        Some((name, line)) => Err(err(
            source,
            *line,
            Some(name),
            format!("the point array `{name}` could not be read: it must hold numbers only, NumberOfComponents of them for each of the {n} points"),
        )),
        None => Ok(()),
    }
}

fn poly_piece(vtk: Vtk, source: &str) -> Result<PolyDataPiece, VesselError> {
    let DataSet::PolyData { pieces, .. } = vtk.data else {
        return Err(err(
            source,
            0,
            None,
            "expected PolyData (a centerline polyline)",
        ));
    };
    match pieces.into_iter().next() {
        Some(Piece::Inline(p)) => Ok(*p),
        Some(_) => Err(err(
            source,
            0,
            None,
            "pieces in other files are not supported",
        )),
        None => Err(err(source, 0, None, "the PolyData has no piece")),
    }
}

/// Point indices in centerline order: the polyline, a chain of polylines, or all points.
fn order(piece: &PolyDataPiece, n: usize, source: &str) -> Result<Vec<usize>, VesselError> {
    let Some(lines) = piece.lines.clone() else {
        return Ok((0..n).collect());
    };
    let (_, flat) = lines.into_legacy();
    let mut cells: Vec<Vec<usize>> = Vec::new();
    let mut k = 0;
    while k < flat.len() {
        let len = flat[k] as usize;
        let cell = flat
            .get(k + 1..k + 1 + len)
            .ok_or_else(|| err(source, 0, Some("Lines"), "connectivity runs past its end"))?;
        cells.push(cell.iter().map(|&i| i as usize).collect());
        k += 1 + len;
    }
    let mut out: Vec<usize> = Vec::new();
    for (c, cell) in cells.iter().enumerate() {
        match (out.last(), cell.first()) {
            (None, _) => out.extend(cell),
            (Some(a), Some(b)) if a == b => out.extend(&cell[1..]),
            _ => {
                return Err(err(
                    source,
                    0,
                    Some("Lines"),
                    format!("{} polylines that do not join end to start (cell {c}): a 2D vessel takes one centerline; extract a single branch first", cells.len()),
                ))
            }
        }
    }
    if let Some(&bad) = out.iter().find(|&&i| i >= n) {
        return Err(err(
            source,
            0,
            Some("Lines"),
            format!("point index {bad} ≥ {n} points"),
        ));
    }
    Ok(out)
}

/// One-component point arrays by name (XML data arrays and legacy FIELD arrays alike).
fn scalar_arrays(piece: &PolyDataPiece) -> Vec<(String, Vec<f64>)> {
    let mut out = Vec::new();
    for a in &piece.data.point {
        match a {
            Attribute::DataArray(d) if d.elem.num_comp() == 1 => {
                if let Some(v) = d.data.cast_into::<f64>() {
                    out.push((d.name.clone(), v));
                }
            }
            Attribute::Field { data_array, .. } => {
                for f in data_array.iter().filter(|f| f.elem == 1) {
                    if let Some(v) = f.data.cast_into::<f64>() {
                        out.push((f.name.clone(), v));
                    }
                }
            }
            _ => {}
        }
    }
    out
}

fn from_piece(piece: PolyDataPiece, source: &str) -> Result<Centerline, VesselError> {
    let coords: Vec<f64> = piece
        .points
        .cast_into::<f64>()
        .ok_or_else(|| err(source, 0, Some("Points"), "unreadable point coordinates"))?;
    let n = coords.len() / 3;
    let idx = order(&piece, n, source)?;
    let arrays = scalar_arrays(&piece);
    for (name, v) in &arrays {
        if v.len() != n {
            return Err(err(
                source,
                0,
                Some(name),
                format!("{} values for {n} points", v.len()),
            ));
        }
    }
    if let Some((_, ids)) = arrays.iter().find(|(name, _)| name == CENTERLINE_ID) {
        if let Some(i) = idx.iter().find(|&&i| ids[i] != ids[idx[0]]) {
            return Err(err(
                source,
                0,
                Some(CENTERLINE_ID),
                format!("point {i} belongs to another centerline: a 2D vessel takes one; extract a single branch first"),
            ));
        }
    }
    let radius = RADIUS_NAMES
        .iter()
        .find_map(|r| arrays.iter().find(|(name, _)| name == r))
        .map(|(_, v)| idx.iter().map(|&i| v[i]).collect::<Vec<f64>>());
    let columns = arrays
        .iter()
        .filter(|(name, _)| !RADIUS_NAMES.contains(&name.as_str()) && name != CENTERLINE_ID)
        .map(|(name, v)| Column {
            name: name.clone(),
            values: idx.iter().map(|&i| v[i]).collect(),
        })
        .collect();
    let points: Vec<[f64; 3]> = idx
        .iter()
        .map(|&i| [coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]])
        .collect();
    for (k, p) in points.iter().enumerate() {
        if p.iter().any(|v| !v.is_finite()) {
            return Err(err(
                source,
                0,
                Some("Points"),
                format!("point {k} is not finite"),
            ));
        }
    }
    Ok(Centerline {
        lines: vec![0; points.len()],
        points,
        radius,
        columns,
        source: source.to_string(),
        format: Format::Vtk,
        declared_units: None,
    })
}
