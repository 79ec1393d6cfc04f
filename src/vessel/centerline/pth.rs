//! SimVascular path files (`.pth`, XML): the interpolated `path_point`s of the first
//! `path_element`, each with a `pos` element whose `x`, `y`, `z` attributes give the point. A
//! path has no radius: the scene gives `centerline_radius` or `centerline_radius_table`.

use super::{err, Centerline, Format};
use crate::vessel::VesselError;
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

/// 1-based line of a byte offset.
fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

fn coordinate(e: &BytesStart, key: &str, source: &str, line: usize) -> Result<f64, VesselError> {
    let attr = e
        .try_get_attribute(key)
        .map_err(|x| err(source, line, Some(key), format!("bad attribute: {x}")))?
        .ok_or_else(|| {
            err(
                source,
                line,
                Some(key),
                format!("`pos` lacks the attribute `{key}`"),
            )
        })?;
    let value = attr
        .unescape_value()
        .map_err(|x| err(source, line, Some(key), format!("bad attribute: {x}")))?;
    let v: f64 = value.trim().parse().map_err(|_| {
        err(
            source,
            line,
            Some(key),
            format!("`{value}` is not a number"),
        )
    })?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(err(source, line, Some(key), format!("{v} is not finite")))
    }
}

pub(super) fn parse(text: &str, source: &str) -> Result<Centerline, VesselError> {
    let mut reader = Reader::from_str(text);
    let mut c = Centerline {
        points: Vec::new(),
        radius: None,
        columns: Vec::new(),
        lines: Vec::new(),
        source: source.to_string(),
        format: Format::SimVascularPath,
        declared_units: None,
    };
    // Depth inside <path_points> of the first <path_element>, and whether we are in a point.
    let (mut in_points, mut in_point, mut elements) = (false, false, 0usize);
    // Elements open at the cursor (name, line): quick-xml reaches the end of a cut-off file
    // without complaint, so a file truncated mid-path would pass as a shorter centerline.
    let mut open: Vec<(String, usize)> = Vec::new();
    loop {
        let offset = reader.buffer_position() as usize;
        let event = reader.read_event().map_err(|e| {
            err(
                source,
                line_of(text, reader.buffer_position() as usize),
                None,
                format!("malformed XML: {e}"),
            )
        })?;
        match &event {
            Event::Start(e) => open.push((
                String::from_utf8_lossy(e.name().as_ref()).into_owned(),
                line_of(text, offset),
            )),
            Event::End(_) => {
                open.pop();
            }
            _ => {}
        }
        match event {
            Event::Start(e) | Event::Empty(e) => match e.name().as_ref() {
                b"path_element" => elements += 1,
                b"path_points" if elements == 1 => in_points = true,
                b"path_point" if in_points => in_point = true,
                b"pos" if in_point => {
                    let line = line_of(text, offset);
                    let p = [
                        coordinate(&e, "x", source, line)?,
                        coordinate(&e, "y", source, line)?,
                        coordinate(&e, "z", source, line)?,
                    ];
                    c.points.push(p);
                    c.lines.push(line);
                }
                _ => {}
            },
            Event::End(e) => match e.name().as_ref() {
                b"path_points" => in_points = false,
                b"path_point" => in_point = false,
                _ => {}
            },
            Event::Eof => break,
            _ => {}
        }
    }
    if let Some((name, line)) = open.last() {
        return Err(err(
            source,
            line_of(text, text.len()),
            None,
            format!("malformed XML: the file ends inside <{name}> (opened at line {line}): it is truncated"),
        ));
    }
    if elements == 0 {
        return Err(err(
            source,
            0,
            Some("path_element"),
            "no <path_element>: not a SimVascular path file",
        ));
    }
    Ok(c)
}
