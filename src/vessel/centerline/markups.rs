//! 3D Slicer markups files (`.mrk.json`, read with serde_json): the control points of the
//! file's one open curve, line or point list, and the per-point `Radius` measurement that
//! Extract Centerline attaches to its "Centerline curve". Coordinates are taken as stored (LPS
//! or RAS: the placement keys orient the vessel), in the file's `coordinateUnits` (Slicer's
//! default, mm, when absent).

use super::{err, Centerline, Format, Units};
use crate::vessel::VesselError;
use serde::Deserialize;

#[derive(Deserialize)]
struct File {
    markups: Vec<Markup>,
}

#[derive(Deserialize)]
#[serde(rename_all = "camelCase")]
struct Markup {
    #[serde(rename = "type")]
    kind: String,
    coordinate_units: Option<String>,
    #[serde(default)]
    control_points: Vec<ControlPoint>,
    #[serde(default)]
    measurements: Vec<Measurement>,
}

#[derive(Deserialize)]
struct ControlPoint {
    position: Option<[f64; 3]>,
}

#[derive(Deserialize)]
#[serde(rename_all = "camelCase")]
struct Measurement {
    name: String,
    control_point_values: Option<Vec<f64>>,
}

/// Markup types whose control points run along one open path.
const OPEN_TYPES: [&str; 3] = ["Curve", "Line", "Fiducial"];

pub(super) fn parse(text: &str, source: &str) -> Result<Centerline, VesselError> {
    let file: File = serde_json::from_str(text).map_err(|e| {
        err(
            source,
            e.line(),
            None,
            format!("not a 3D Slicer markups file: {e}"),
        )
    })?;
    let markup = match file.markups.as_slice() {
        [one] => one,
        many => {
            return Err(err(
                source,
                0,
                Some("markups"),
                format!(
                    "{} markups: a 2D vessel takes one centerline curve; save a single curve",
                    many.len()
                ),
            ))
        }
    };
    if !OPEN_TYPES.contains(&markup.kind.as_str()) {
        return Err(err(
            source,
            0,
            Some("type"),
            format!(
                "a markup of type `{}`: expected an open `Curve` (or a `Line` or `Fiducial` list) running from the inlet to the outlet",
                markup.kind
            ),
        ));
    }
    let declared_units = match markup.coordinate_units.as_deref() {
        None | Some("mm") => Units::Mm,
        Some("cm") => Units::Cm,
        Some("m") => Units::M,
        Some(other) => {
            return Err(err(
                source,
                0,
                Some("coordinateUnits"),
                format!("`{other}`: expected mm, cm or m"),
            ))
        }
    };
    let mut points = Vec::with_capacity(markup.control_points.len());
    for (i, p) in markup.control_points.iter().enumerate() {
        points.push(p.position.ok_or_else(|| {
            err(
                source,
                0,
                Some("position"),
                format!(
                    "control point {i} has no position (an unplaced point): place or delete it"
                ),
            )
        })?);
    }
    Ok(Centerline {
        radius: radius(markup, points.len(), source)?,
        lines: vec![0; points.len()],
        points,
        columns: Vec::new(),
        source: source.to_string(),
        format: Format::SlicerMarkups,
        declared_units: Some(declared_units),
    })
}

/// The `Radius` measurement's per-point values, if the file has them.
fn radius(markup: &Markup, n: usize, source: &str) -> Result<Option<Vec<f64>>, VesselError> {
    let Some(m) = markup.measurements.iter().find(|m| m.name == "Radius") else {
        return Ok(None);
    };
    match &m.control_point_values {
        Some(v) if v.len() == n => Ok(Some(v.clone())),
        Some(v) => Err(err(
            source,
            0,
            Some("Radius"),
            format!(
                "the Radius measurement has {} values for {n} control points",
                v.len()
            ),
        )),
        None => Ok(None),
    }
}
