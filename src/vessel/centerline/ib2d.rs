//! IB2d / IBAMR structure files, for cross-checking a structure against those codes. A
//! structure `NAME` is a set of whitespace tables beside each other, each starting with its
//! row count:
//!
//! ```text
//! NAME.vertex   N, then N rows `x y`
//! NAME.spring   M, then rows `i j stiffness rest_length`           (1-based vertex indices)
//! NAME.beam     M, then rows `i j k stiffness curvature`           (j is the middle vertex)
//! NAME.target   M, then rows `i stiffness`
//! NAME.mass     M, then rows `i stiffness mass`
//! ```
//!
//! Only `.vertex` is required. Our walls are written as the left wall's points followed by the
//! right wall's: springs and beams along each wall, a target spring on every point.

use super::err;
use crate::vessel::geometry::{dist, WallCurve};
use crate::vessel::VesselError;
use std::path::{Path, PathBuf};

/// A structure as IB2d reads it (indices 0-based here).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Ib2dStructure {
    pub vertices: Vec<[f64; 2]>,
    /// (i, j, stiffness, rest length).
    pub springs: Vec<(usize, usize, f64, f64)>,
    /// (i, j, k, stiffness, curvature).
    pub beams: Vec<(usize, usize, usize, f64, f64)>,
    /// (i, stiffness).
    pub targets: Vec<(usize, f64)>,
    /// (i, stiffness, mass).
    pub masses: Vec<(usize, f64, f64)>,
}

/// Rows of one table: (line, values), checked for count and width.
fn table(path: &Path, width: usize, what: &str) -> Result<Vec<(usize, Vec<f64>)>, VesselError> {
    let file = path.display().to_string();
    let text = crate::input_file::read_text(path)
        .map_err(|e| err(&file, 0, None, format!("cannot read: {e}")))?;
    let mut rows = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty());
    let (line, first) = rows
        .next()
        .ok_or_else(|| err(&file, 0, None, "empty file: expected the row count"))?;
    let count: usize = first
        .parse()
        .map_err(|_| err(&file, line, None, format!("`{first}` is not a row count")))?;
    let mut out = Vec::with_capacity(count);
    for (line, text) in rows {
        let mut values = Vec::with_capacity(width);
        for field in text.split_whitespace() {
            let v: f64 = field.parse().map_err(|_| {
                err(
                    &file,
                    line,
                    Some(what),
                    format!("`{field}` is not a number"),
                )
            })?;
            if !v.is_finite() {
                return Err(err(&file, line, Some(what), format!("{v} is not finite")));
            }
            values.push(v);
        }
        if values.len() < width {
            return Err(err(
                &file,
                line,
                Some(what),
                format!("expected {width} columns, found {}", values.len()),
            ));
        }
        out.push((line, values));
    }
    if out.len() != count {
        return Err(err(
            &file,
            0,
            None,
            format!(
                "the first line says {count} rows, the file has {}",
                out.len()
            ),
        ));
    }
    Ok(out)
}

fn index(v: f64, n: usize, file: &Path, line: usize) -> Result<usize, VesselError> {
    if v.fract() != 0.0 || !(1.0..=n as f64).contains(&v) {
        return Err(err(
            &file.display().to_string(),
            line,
            Some("index"),
            format!("vertex index {v} is not one of 1..={n}"),
        ));
    }
    Ok(v as usize - 1)
}

/// Reads `NAME.vertex` and whichever of its companions exist.
pub fn read_structure(vertex: impl AsRef<Path>) -> Result<Ib2dStructure, VesselError> {
    let vertex = vertex.as_ref();
    let companion = |ext: &str| -> Option<PathBuf> {
        let p = vertex.with_extension(ext);
        p.exists().then_some(p)
    };
    let mut s = Ib2dStructure {
        vertices: table(vertex, 2, "x y")?
            .into_iter()
            .map(|(_, v)| [v[0], v[1]])
            .collect(),
        ..Default::default()
    };
    let n = s.vertices.len();
    if let Some(p) = companion("spring") {
        for (line, v) in table(&p, 4, "spring")? {
            s.springs.push((
                index(v[0], n, &p, line)?,
                index(v[1], n, &p, line)?,
                v[2],
                v[3],
            ));
        }
    }
    if let Some(p) = companion("beam") {
        for (line, v) in table(&p, 5, "beam")? {
            let (i, j, k) = (
                index(v[0], n, &p, line)?,
                index(v[1], n, &p, line)?,
                index(v[2], n, &p, line)?,
            );
            s.beams.push((i, j, k, v[3], v[4]));
        }
    }
    if let Some(p) = companion("target") {
        for (line, v) in table(&p, 2, "target")? {
            s.targets.push((index(v[0], n, &p, line)?, v[1]));
        }
    }
    if let Some(p) = companion("mass") {
        for (line, v) in table(&p, 3, "mass")? {
            s.masses.push((index(v[0], n, &p, line)?, v[1], v[2]));
        }
    }
    Ok(s)
}

/// Per-point wall coefficients for the export.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExportCoefficients {
    pub target: f64,
    pub spring: f64,
    pub beam: f64,
    pub mass: f64,
}

/// Our two walls as one IB2d structure: left wall's points, then the right wall's.
pub fn structure_of(walls: [&WallCurve; 2], c: ExportCoefficients) -> Ib2dStructure {
    let mut s = Ib2dStructure::default();
    for w in walls {
        let base = s.vertices.len();
        s.vertices.extend(&w.points);
        for k in 0..w.len().saturating_sub(1) {
            s.springs.push((
                base + k,
                base + k + 1,
                c.spring,
                dist(w.points[k], w.points[k + 1]),
            ));
        }
        for k in 1..w.len().saturating_sub(1) {
            let [a, b, d] = [w.points[k - 1], w.points[k], w.points[k + 1]];
            // IB2d's beam curvature: the cross product of the rest-state neighbour differences.
            let curv = (b[0] - a[0]) * (d[1] - b[1]) - (b[1] - a[1]) * (d[0] - b[0]);
            s.beams
                .push((base + k - 1, base + k, base + k + 1, c.beam, curv));
        }
        for k in 0..w.len() {
            s.targets.push((base + k, c.target));
            if c.mass > 0.0 {
                s.masses.push((base + k, c.target, c.mass));
            }
        }
    }
    s
}

/// Writes `dir/NAME.vertex` and the companions that have rows (1-based indices).
pub fn write_structure(s: &Ib2dStructure, dir: &Path, name: &str) -> std::io::Result<()> {
    use std::fmt::Write;
    std::fs::create_dir_all(dir)?;
    let save = |ext: &str, rows: Vec<String>| -> std::io::Result<()> {
        if rows.is_empty() && ext != "vertex" {
            return Ok(());
        }
        let mut text = format!("{}\n", rows.len());
        for r in rows {
            let _ = writeln!(text, "{r}");
        }
        let path = dir.join(format!("{name}.{ext}"));
        let tmp = dir.join(format!(".{name}.{ext}.tmp"));
        std::fs::write(&tmp, text)?;
        std::fs::rename(tmp, path)
    };
    save(
        "vertex",
        s.vertices
            .iter()
            .map(|p| format!("{:.17e} {:.17e}", p[0], p[1]))
            .collect(),
    )?;
    save(
        "spring",
        s.springs
            .iter()
            .map(|(i, j, k, l)| format!("{} {} {k:.17e} {l:.17e}", i + 1, j + 1))
            .collect(),
    )?;
    save(
        "beam",
        s.beams
            .iter()
            .map(|(i, j, k, b, c)| format!("{} {} {} {b:.17e} {c:.17e}", i + 1, j + 1, k + 1))
            .collect(),
    )?;
    save(
        "target",
        s.targets
            .iter()
            .map(|(i, k)| format!("{} {k:.17e}", i + 1))
            .collect(),
    )?;
    save(
        "mass",
        s.masses
            .iter()
            .map(|(i, k, m)| format!("{} {k:.17e} {m:.17e}", i + 1))
            .collect(),
    )
}
