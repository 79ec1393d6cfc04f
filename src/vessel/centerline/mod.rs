//! Custom vessels from the centerline files of the tools researchers use (formats:
//! geometry/README.md).
//!
//! Reading and building are separate layers. [`load`] detects the format (by extension:
//! no content sniffing), reads it into one [`Centerline`] — 3D points, radii, extra per-point columns,
//! the source line of every point — converts units and projects a 3D centerline onto its
//! best-fit plane. [`build::build_walls`] then smooths it, offsets the walls, places the vessel
//! in the domain and checks the result. Every error names the file, the line and the column or
//! key at fault ([`VesselError::Centerline`]).

pub mod build;
mod build_io;
mod checks;
mod csv_table;
mod dat;
pub mod ib2d;
mod markups;
mod mid;
mod placement;
mod plane;
mod pth;
pub mod regions;
pub mod scene;
mod spline;
mod vtk;

pub use build::{
    build_walls, BuildOptions, CenterlineMid, CenterlineWalls, DomainSide, EndPlacement,
    GeometryReport,
};
pub use placement::Placement;
pub use scene::{open_lumens, scene_walls};
pub use spline::CenterlineSpline;

use super::VesselError;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Length unit of a centerline file.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Units {
    #[default]
    Cm,
    /// VMTK and 3D Slicer work in millimetres.
    Mm,
    M,
}

impl Units {
    /// Centimetres per unit.
    pub fn to_cm(self) -> f64 {
        match self {
            Units::Cm => 1.0,
            Units::Mm => 0.1,
            Units::M => 100.0,
        }
    }
    fn name(self) -> &'static str {
        match self {
            Units::Cm => "cm",
            Units::Mm => "mm",
            Units::M => "m",
        }
    }
}

/// Which reader produced a centerline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Csv,
    /// VTK PolyData (`.vtp` XML or legacy `.vtk`): VMTK or 3D Slicer.
    Vtk,
    /// VMTK's whitespace point-data table.
    VmtkDat,
    /// SimVascular path (`.pth` XML).
    SimVascularPath,
    /// 3D Slicer markups (`.mrk.json`): a curve, with Extract Centerline's `Radius`.
    SlicerMarkups,
}

/// The formats read, for the message refusing any other.
const SUPPORTED: &str = ".csv, .vtp/.vtk (VMTK, 3D Slicer's Extract Centerline model), .mrk.json (3D Slicer curve), .dat (VMTK) or .pth (SimVascular)";

/// Per-point columns that set a wall coefficient of the arterial points in place of the
/// `[wall]` key of the same name (CGS units, as the key: stiffness dyn/cm³, damping
/// dyn·s/cm³, bending dyn·cm, tension dyn/cm, mass g/cm²). Other columns are carried along
/// unused.
pub const COEFFICIENT_COLUMNS: [&str; 5] = ["stiffness", "damping", "bending", "tension", "mass"];

/// A warning for each extra column whose name is a near miss of a coefficient column (the same
/// but for case, or one or two edits away: `Stiffness`, `stiffnes`): it is carried unused, so
/// the `[wall]` value applies where the file meant to set its own.
pub fn column_near_misses(columns: &[Column], source: &str) -> Vec<String> {
    columns
        .iter()
        .filter(|c| !COEFFICIENT_COLUMNS.contains(&c.name.as_str()))
        .filter_map(|c| {
            let lower = c.name.to_lowercase();
            COEFFICIENT_COLUMNS
                .iter()
                .find(|k| edit_distance(&lower, k) <= 2)
                .map(|k| {
                    format!(
                        "{source}: column `{}` is not a coefficient column and is ignored: did you mean `{k}`? (the [wall] value applies)",
                        c.name
                    )
                })
        })
        .collect()
}

/// Levenshtein distance (characters inserted, deleted or replaced).
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let next = (diagonal + usize::from(ca != *cb))
                .min(row[j] + 1)
                .min(row[j + 1] + 1);
            diagonal = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

/// One named per-point column besides position and radius (stiffness, damping, ...).
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    pub name: String,
    pub values: Vec<f64>,
}

/// A centerline as read, in centimetres after [`load`].
#[derive(Clone, Debug, PartialEq)]
pub struct Centerline {
    /// Points in file order (the first is the upstream end), [x, y, z].
    pub points: Vec<[f64; 3]>,
    /// Lumen radius at each point; `None` when the format has none (SimVascular paths).
    pub radius: Option<Vec<f64>>,
    /// Extra per-point columns, in file order.
    pub columns: Vec<Column>,
    /// 1-based source line of each point (0 where the format has no lines).
    pub lines: Vec<usize>,
    /// The file, for messages.
    pub source: String,
    pub format: Format,
    /// Units the file itself declares (`x_cm` headers); `None`: the caller says.
    pub declared_units: Option<Units>,
}

/// What [`load`] needs besides the file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadOptions {
    /// The unit of the file's numbers, when it does not say (scene `units`).
    pub units: Option<Units>,
    /// A constant radius in cm for formats without radii (scene `centerline_radius`).
    pub radius: Option<f64>,
    /// Radius along the centerline as (arclength fraction ∈ [0, 1], radius in cm) pairs,
    /// interpolated linearly (scene `centerline_radius_table`).
    pub radius_table: Option<Vec<[f64; 2]>>,
}

/// A 2D centerline: the plane projection of a [`Centerline`], in cm.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarCenterline {
    pub points: Vec<[f64; 2]>,
    pub radius: Vec<f64>,
    pub columns: Vec<Column>,
    pub lines: Vec<usize>,
    pub source: String,
    /// Messages for the user (the out-of-plane distance of a 3D file).
    pub warnings: Vec<String>,
}

pub(crate) fn err(
    file: &str,
    line: usize,
    column: Option<&str>,
    message: impl Into<String>,
) -> VesselError {
    VesselError::Centerline {
        file: file.to_string(),
        line,
        column: column.map(str::to_string),
        message: message.into(),
    }
}

/// Reads a centerline file of any supported format (IB2d structures: [`ib2d`]).
pub fn read(path: impl AsRef<Path>) -> Result<Centerline, VesselError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let bytes = crate::input_file::read_bytes(path)
        .map_err(|e| err(&file, 0, None, format!("cannot read: {e}")))?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let format = detect(ext.as_deref()).ok_or_else(|| {
        let what = match ext.as_deref() {
            Some("vertex") => " (an IB2d .vertex file holds a structure's points, both walls, not a centerline: `ibvessel geometry --export ib2d` writes them from one)".to_string(),
            Some("fcsv") => " (3D Slicer's legacy point list: save the markups as .mrk.json)".to_string(),
            Some(e) => format!(" `.{e}`"),
            None => " (no extension)".to_string(),
        };
        err(
            &file,
            0,
            None,
            format!("unsupported centerline format{what}: give {SUPPORTED}"),
        )
    })?;
    match format {
        Format::Vtk => vtk::read(path, &file, &bytes),
        format => {
            let text =
                String::from_utf8(bytes).map_err(|_| err(&file, 0, None, "not UTF-8 text"))?;
            parse(&text, &file, format)
        }
    }
}

/// Parses centerline text of a known text format (`source` names it in errors).
pub fn parse(text: &str, source: &str, format: Format) -> Result<Centerline, VesselError> {
    match format {
        Format::Csv => csv_table::parse(text, source),
        Format::VmtkDat => dat::parse(text, source),
        Format::SimVascularPath => pth::parse(text, source),
        Format::SlicerMarkups => markups::parse(text, source),
        Format::Vtk => vtk::parse_text(text, source),
    }
}

/// The format from the extension. Content is not sniffed: a file of another format read as
/// CSV or as a VMTK table would fail with a message about headers it never meant to have.
fn detect(ext: Option<&str>) -> Option<Format> {
    match ext? {
        "csv" => Some(Format::Csv),
        "vtp" | "vtk" => Some(Format::Vtk),
        "dat" => Some(Format::VmtkDat),
        "pth" => Some(Format::SimVascularPath),
        "json" => Some(Format::SlicerMarkups),
        _ => None,
    }
}

/// Reads, converts to cm, supplies the radius where the format has none, and projects onto
/// the best-fit plane.
pub fn load(
    path: impl AsRef<Path>,
    options: &LoadOptions,
) -> Result<PlanarCenterline, VesselError> {
    let c = read(path)?;
    prepare(c, options)
}

/// Largest coordinate, radius or length accepted, in cm (10 km): far beyond any vessel, small
/// enough that distances between points and the messages that print them stay sane (a
/// 1.3e300 coordinate made its neighbour "repeat the point before it").
pub const MAX_LENGTH_CM: f64 = 1e6;

/// The error for a `[vessel]` key whose value does not suit the centerline (`key` without
/// the `vessel.` prefix): the scene layer reports it at that key's line.
pub(crate) fn key_err(file: &str, key: &str, message: impl Into<String>) -> VesselError {
    VesselError::CenterlineKey {
        file: file.to_string(),
        key: key.to_string(),
        message: message.into(),
    }
}

/// Units, radius and plane of a read centerline.
pub fn prepare(mut c: Centerline, options: &LoadOptions) -> Result<PlanarCenterline, VesselError> {
    let units = match (c.declared_units, options.units) {
        (Some(d), Some(o)) if d != o => {
            return Err(key_err(
                &c.source,
                "units",
                format!(
                    "the file's columns are in {} but the scene says units = \"{}\": remove the scene key or fix the header",
                    d.name(),
                    o.name()
                ),
            ))
        }
        (Some(d), _) => d,
        (None, o) => o.unwrap_or_default(),
    };
    let k = units.to_cm();
    for (i, p) in c.points.iter_mut().enumerate() {
        for v in p.iter_mut() {
            *v *= k;
        }
        if p.iter().any(|v| v.abs() > MAX_LENGTH_CM) {
            return Err(err(
                &c.source,
                c.lines[i],
                None,
                format!(
                    "point {i} at ({}, {}, {}) cm: coordinates must lie within ±{} cm",
                    crate::units::compact(p[0]),
                    crate::units::compact(p[1]),
                    crate::units::compact(p[2]),
                    crate::units::compact(MAX_LENGTH_CM)
                ),
            ));
        }
    }
    if c.points.len() < 2 {
        return Err(err(
            &c.source,
            0,
            None,
            format!("{} centerline points; need at least 2", c.points.len()),
        ));
    }
    let (radius, mut warnings) = radii(&mut c, options, k)?;
    for (i, r) in radius.iter().enumerate() {
        if !(r.is_finite() && *r > 0.0 && *r <= MAX_LENGTH_CM) {
            return Err(err(
                &c.source,
                c.lines[i],
                Some("radius"),
                format!(
                    "radius {} cm at point {i}: must be finite, > 0 and ≤ {} cm",
                    crate::units::compact(*r),
                    crate::units::compact(MAX_LENGTH_CM)
                ),
            ));
        }
    }
    let (points, plane_warnings) = plane::project(&c.points, &radius, &c.source)?;
    warnings.extend(plane_warnings);
    warnings.extend(column_near_misses(&c.columns, &c.source));
    Ok(PlanarCenterline {
        points,
        radius,
        columns: c.columns,
        lines: c.lines,
        source: c.source,
        warnings,
    })
}

/// The radius at each point (cm): the file's, or the scene's `centerline_radius` or
/// `centerline_radius_table`. A scene key beside a file with radii replaces them, with a
/// warning saying so (the key is explicit, but it may have been meant for a file without).
fn radii(
    c: &mut Centerline,
    options: &LoadOptions,
    k: f64,
) -> Result<(Vec<f64>, Vec<String>), VesselError> {
    let own = c.radius.take();
    let radius = match (&own, options.radius, &options.radius_table) {
        (Some(r), None, None) => return Ok((r.iter().map(|v| v * k).collect(), Vec::new())),
        (_, Some(_), Some(_)) => {
            return Err(key_err(
                &c.source,
                "centerline_radius",
                "give either `centerline_radius` or `centerline_radius_table`, not both",
            ))
        }
        (None, None, None) => {
            return Err(err(
                &c.source,
                0,
                Some("radius"),
                "the file has no radii: give the scene key `centerline_radius = R` (cm) or `centerline_radius_table = [[fraction, R], ...]`",
            ))
        }
        (_, Some(r), None) => {
            if !(r.is_finite() && r > 0.0 && r <= MAX_LENGTH_CM) {
                return Err(key_err(
                    &c.source,
                    "centerline_radius",
                    format!(
                        "= {}: must be finite, > 0 and ≤ {} cm",
                        crate::units::compact(r),
                        crate::units::compact(MAX_LENGTH_CM)
                    ),
                ));
            }
            vec![r; c.points.len()]
        }
        (_, None, Some(t)) => radius_from_table(&c.points, t, &c.source)?,
    };
    let warnings = match own {
        Some(_) => vec![format!(
            "{}: the file has its own radii; vessel.{} replaces them (remove the key to use the file's, or scale them with vessel.radius_scale)",
            c.source,
            if options.radius.is_some() { "centerline_radius" } else { "centerline_radius_table" }
        )],
        None => Vec::new(),
    };
    Ok((radius, warnings))
}

/// Radii from (arclength fraction, radius) pairs, linear between them. The fractions must
/// run strictly increasing from 0 (the first point) to 1 (the last), so the table says the
/// radius everywhere rather than being stretched constant past its ends.
fn radius_from_table(
    points: &[[f64; 3]],
    table: &[[f64; 2]],
    source: &str,
) -> Result<Vec<f64>, VesselError> {
    let bad = |m: String| key_err(source, "centerline_radius_table", m);
    let n = crate::units::compact;
    if table.len() < 2 {
        return Err(bad(format!(
            "has {} entries: give [[0, R0], ..., [1, R1]] (arclength fraction, radius in cm) from the first point (0) to the last (1)",
            table.len()
        )));
    }
    if let Some(e) = table
        .iter()
        .find(|e| !(e[0].is_finite() && e[1].is_finite() && e[1] > 0.0 && e[1] <= MAX_LENGTH_CM))
    {
        return Err(bad(format!(
            "entry [{}, {}]: fractions and radii must be finite, radii > 0 and ≤ {} cm",
            n(e[0]),
            n(e[1]),
            n(MAX_LENGTH_CM)
        )));
    }
    for w in table.windows(2) {
        if w[1][0] <= w[0][0] {
            return Err(bad(format!(
                "fractions must increase ({} after {})",
                n(w[1][0]),
                n(w[0][0])
            )));
        }
    }
    let (first, last) = (table[0][0], table[table.len() - 1][0]);
    if first != 0.0 || last != 1.0 {
        return Err(bad(format!(
            "fractions run from {} to {}: they are arclength fractions and must run from 0 (the first point) to 1 (the last)",
            n(first),
            n(last)
        )));
    }
    let mut s = vec![0.0];
    for w in points.windows(2) {
        let d = ((w[1][0] - w[0][0]).powi(2)
            + (w[1][1] - w[0][1]).powi(2)
            + (w[1][2] - w[0][2]).powi(2))
        .sqrt();
        s.push(s.last().copied().unwrap_or(0.0) + d);
    }
    let total = s.last().copied().unwrap_or(0.0).max(f64::MIN_POSITIVE);
    Ok(s.iter()
        .map(|&si| {
            let f = si / total;
            let j = table.partition_point(|e| e[0] <= f);
            if j == 0 {
                table[0][1]
            } else if j == table.len() {
                table[j - 1][1]
            } else {
                let (a, b) = (table[j - 1], table[j]);
                a[1] + (b[1] - a[1]) * (f - a[0]) / (b[0] - a[0])
            }
        })
        .collect())
}

#[cfg(test)]
mod near_miss_tests {
    use super::*;

    #[test]
    fn near_misses_of_coefficient_columns_are_warned_about() {
        let col = |name: &str| Column {
            name: name.into(),
            values: vec![1.0],
        };
        let cols = [
            col("stiffness"),
            col("stiffnes"),
            col("Stiffness"),
            col("label"),
            col("Damping2"),
        ];
        let w = column_near_misses(&cols, "f.csv");
        assert_eq!(w.len(), 3, "{w:?}");
        assert!(
            w[0].starts_with("f.csv: column `stiffnes` is not a coefficient column"),
            "{}",
            w[0]
        );
        assert!(w[1].contains("`Stiffness`") && w[1].contains("did you mean `stiffness`?"));
        assert!(w[2].contains("`Damping2`") && w[2].contains("`damping`"));
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }
}
