//! `--set key=value`: change any scene value by its dotted path before the scene is read.
//!
//! Overrides act on the parsed TOML document, not on the typed scene, so they go through the
//! same deserialisation and validation as the file: an unknown key or a wrong type is caught by
//! the same code and reported against the override instead of a file line.

use std::borrow::Cow;
use std::ops::Range;

use toml::de::{DeTable, DeValue};
use toml::Spanned;

use super::document::{KeyPath, OverrideRegion, Seg};
use crate::error::SceneError;

/// The deepest `--set` path accepted; the deepest scene key has under ten segments. Walking and
/// reporting a path costs time and stack in its depth, so an absurd one is refused up front.
const MAX_PATH_SEGMENTS: usize = 32;
/// The longest `--set` key accepted, in characters, for the same reason.
const MAX_PATH_CHARS: usize = 1000;

/// One `--set` argument, split and checked.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// As typed, for error messages.
    pub text: String,
    pub path: KeyPath,
    /// The value as TOML source text (a bare word has been quoted into a string).
    pub value: String,
}

impl Override {
    pub fn parse(text: &str) -> Result<Override, SceneError> {
        // Shortened: a huge argument is named, not echoed in full.
        let source = format!("--set {}", shorten(text));
        let Some((key, value)) = text.split_once('=') else {
            return Err(SceneError::plain(
                source,
                "expected KEY=VALUE, e.g. --set fluid.viscosity=0.25",
            ));
        };
        check_key_size(key).map_err(|m| SceneError::plain(&source, m))?;
        let path = KeyPath::parse(key.trim()).ok_or_else(|| {
            SceneError::plain(
                &source,
                format!(
                    "\"{}\" is not a dotted key path such as fluid.viscosity",
                    key.trim()
                ),
            )
        })?;
        let value = value.trim();
        let value = match DeValue::parse(value) {
            Ok(_) => value.to_string(),
            // Arrays, tables and quoted strings that fail to parse are typos, not words; a
            // word such as `upwind` or a path such as `out/run1` is meant as a string.
            Err(e) if value.starts_with(['[', '{', '"', '\'']) => {
                return Err(SceneError::plain(
                    source,
                    format!("invalid value: {}", e.message().trim()),
                ));
            }
            Err(_) => toml::Value::String(value.to_string()).to_string(),
        };
        Ok(Override {
            text: text.to_string(),
            path,
            value,
        })
    }
}

/// Refuses a key path (of `--set` or `--vary`) longer or deeper than any scene key could be.
pub fn check_key_size(key: &str) -> Result<(), String> {
    let key_chars = key.trim().chars().count();
    let segments = key.split('.').count();
    if key_chars > MAX_PATH_CHARS || segments > MAX_PATH_SEGMENTS {
        return Err(format!(
            "the key path is too long ({key_chars} characters, {segments} parts; \
             at most {MAX_PATH_CHARS} characters and {MAX_PATH_SEGMENTS} parts)"
        ));
    }
    Ok(())
}

/// The text cut to its first characters, so a refused huge argument does not flood the terminal.
pub fn shorten(text: &str) -> String {
    const SHOWN: usize = 200;
    match text.char_indices().nth(SHOWN) {
        Some((cut, _)) => format!("{}…", &text[..cut]),
        None => text.to_string(),
    }
}

/// The name of the table an override's value is parsed in; it cannot clash with a scene key
/// because scene keys are plain identifiers.
fn section_name(i: usize) -> String {
    format!("ibvessel --set {i}")
}

/// The file text followed by one section per override, `["ibvessel --set i"]\nv = VALUE`, so
/// the parser gives every override value a span of its own past the end of the file.
pub fn combined_buffer(text: &str, overrides: &[Override]) -> (String, Vec<OverrideRegion>) {
    let mut buffer = text.to_string();
    if !buffer.ends_with('\n') {
        buffer.push('\n');
    }
    let mut regions = Vec::new();
    for (i, o) in overrides.iter().enumerate() {
        let start = buffer.len();
        buffer.push_str(&format!("[\"{}\"]\nv = {}\n", section_name(i), o.value));
        regions.push(OverrideRegion {
            text: o.text.clone(),
            range: start..buffer.len(),
        });
    }
    (buffer, regions)
}

/// Moves each override's value from its section to its path. Missing tables on the way are
/// created (a key that took its default in the file must be settable); whether the key exists
/// in the schema is left to the deserialiser, which then names the override.
pub fn apply<'a>(
    root: &mut DeTable<'a>,
    overrides: &[Override],
    regions: &[OverrideRegion],
) -> Result<(), SceneError> {
    for (i, (o, region)) in overrides.iter().zip(regions).enumerate() {
        let source = format!("--set {}", o.text);
        let value = root
            .remove(section_name(i).as_str())
            .and_then(|section| match section.into_inner() {
                DeValue::Table(mut t) => t.remove("v"),
                _ => None,
            })
            .ok_or_else(|| SceneError::plain(&source, "the value could not be read"))?;
        set_in_table(root, &o.path.0, value, &region.range, &KeyPath::default())
            .map_err(|message| SceneError::plain(source, message))?;
    }
    Ok(())
}

fn set_in_table<'a>(
    table: &mut DeTable<'a>,
    segs: &[Seg],
    value: Spanned<DeValue<'a>>,
    span: &Range<usize>,
    walked: &KeyPath,
) -> Result<(), String> {
    let Some((first, rest)) = segs.split_first() else {
        return Err("empty key path".to_string());
    };
    // An index into a table is just an odd key; the deserialiser rejects it by name.
    let key = match first {
        Seg::Key(k) => k.clone(),
        Seg::Index(i) => i.to_string(),
    };
    let here = walked.child(first.clone());
    let new_key = Spanned::new(span.clone(), Cow::Owned(key));
    if rest.is_empty() {
        // BTreeMap keeps the existing key (and its file span) and replaces only the value.
        table.insert(new_key, value);
        return Ok(());
    }
    let slot = table
        .entry(new_key)
        .or_insert_with(|| Spanned::new(span.clone(), DeValue::Table(DeTable::new())));
    set_in_value(slot.get_mut(), rest, value, span, &here)
}

fn set_in_value<'a>(
    target: &mut DeValue<'a>,
    segs: &[Seg],
    value: Spanned<DeValue<'a>>,
    span: &Range<usize>,
    walked: &KeyPath,
) -> Result<(), String> {
    match target {
        DeValue::Table(t) => set_in_table(t, segs, value, span, walked),
        DeValue::Array(a) => match segs.split_first() {
            Some((Seg::Index(i), rest)) => {
                let len = a.len();
                let Some(slot) = a.get_mut(*i) else {
                    return Err(format!(
                        "{walked} has {len} entries, so there is no entry {i} (indices start at 0)"
                    ));
                };
                if rest.is_empty() {
                    *slot = value;
                    Ok(())
                } else {
                    set_in_value(
                        slot.get_mut(),
                        rest,
                        value,
                        span,
                        &walked.child(Seg::Index(*i)),
                    )
                }
            }
            _ => Err(format!(
                "{walked} is an array; address an entry by its index, e.g. {walked}.0"
            )),
        },
        other => Err(format!(
            "{walked} is {}, not a table, so it has no key \"{}\"",
            type_name(other),
            KeyPath(segs.to_vec())
        )),
    }
}

fn type_name(v: &DeValue<'_>) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a number",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a date",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn apply_to(text: &str, sets: &[&str]) -> Result<toml::Table, SceneError> {
        let overrides: Vec<Override> = sets
            .iter()
            .map(|s| Override::parse(s))
            .collect::<Result<_, _>>()?;
        let (buffer, regions) = combined_buffer(text, &overrides);
        let mut root = DeTable::parse(&buffer).expect("parses").into_inner();
        apply(&mut root, &overrides, &regions)?;
        // Round-trip through a plain table to compare values.
        let de = toml::de::Deserializer::from(Spanned::new(0..buffer.len(), root));
        Ok(serde::Deserialize::deserialize(de).expect("plain table"))
    }

    #[test]
    fn parses_values_as_toml_and_bare_words_as_strings() {
        assert_eq!(Override::parse("a.b=0.25").unwrap().value, "0.25");
        assert_eq!(Override::parse("a = [1, 2]").unwrap().value, "[1, 2]");
        assert_eq!(Override::parse("a=true").unwrap().value, "true");
        assert_eq!(Override::parse("a=upwind").unwrap().value, "\"upwind\"");
        assert_eq!(
            Override::parse("a=out/run 1").unwrap().value,
            "\"out/run 1\""
        );
        assert!(Override::parse("a=[1,").is_err());
        assert!(Override::parse("novalue").is_err());
        assert!(Override::parse("a..b=1").is_err());
        assert!(Override::parse("=1").is_err());
        let deep = format!("a{}=1", ".a".repeat(MAX_PATH_SEGMENTS));
        assert!(Override::parse(&deep).is_err());
        let ok = format!("a{}=1", ".a".repeat(MAX_PATH_SEGMENTS - 1));
        assert!(Override::parse(&ok).is_ok());
    }

    #[test]
    fn replaces_existing_values_and_creates_missing_tables() {
        let t = apply_to(
            "[fluid]\nviscosity = 0.04\n",
            &["fluid.viscosity=0.25", "time.dt=1e-3", "name=x"],
        )
        .unwrap();
        assert_eq!(t["fluid"]["viscosity"].as_float(), Some(0.25));
        assert_eq!(t["time"]["dt"].as_float(), Some(1e-3));
        assert_eq!(t["name"].as_str(), Some("x"));
        assert!(!t.keys().any(|k| k.starts_with("ibvessel")));
    }

    #[test]
    fn indexes_arrays() {
        let text = "[b]\nsegments = [{ from = 0, to = 1 }, { from = 2, to = 3 }]\n";
        let t = apply_to(text, &["b.segments.1.to=4.5"]).unwrap();
        assert_eq!(t["b"]["segments"][1]["to"].as_float(), Some(4.5));
        assert_eq!(t["b"]["segments"][0]["to"].as_integer(), Some(1));
        let e = apply_to(text, &["b.segments.2.to=1"]).unwrap_err();
        assert!(e.to_string().contains("has 2 entries"), "{e}");
        let e = apply_to(text, &["b.segments.to=1"]).unwrap_err();
        assert!(e.to_string().contains("is an array"), "{e}");
    }

    #[test]
    fn refuses_to_descend_into_a_scalar() {
        let e = apply_to("[fluid]\nviscosity = 1\n", &["fluid.viscosity.x=1"]).unwrap_err();
        let s = e.to_string();
        assert!(s.starts_with("--set fluid.viscosity.x=1: "), "{s}");
        assert!(s.contains("not a table"), "{s}");
    }
}
