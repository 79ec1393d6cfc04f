//! serde's deserialisation errors in our words, located: a toml/serde error names a key
//! (unknown, missing) or a value (wrong type, unknown variant, wrong length) and carries a span;
//! this finds the scene entry the span means and words the message the way every scene error
//! is worded (`path: expected …, found …`, choices in double quotes).
//!
//! Kept apart from the loader because it is a translation table from serde's message shapes,
//! one function per shape, and grows with them.

use std::ops::Range;

use serde::Deserialize;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

use super::document::{Entry, KeyPath, Scalar, Seg, Source};
use crate::error::Diagnostic;
use crate::scene::SegmentSpec;

/// Where a serde error points: its span, and the scene entries that span can mean.
struct ErrorSite<'a> {
    source: &'a Source,
    entries: &'a [Entry],
    span: Option<Range<usize>>,
    /// The entry whose value the span covers, the deepest first: override-created tables
    /// share one span and the innermost is meant.
    value_entry: Option<&'a Entry>,
    /// The span is the whole document's (a key missing at the top level).
    is_root: bool,
}

impl<'a> ErrorSite<'a> {
    fn new(
        err: &toml::de::Error,
        source: &'a Source,
        entries: &'a [Entry],
        root_span: &Range<usize>,
    ) -> Self {
        let span = err.span();
        let mut by_value: Vec<&Entry> = entries
            .iter()
            .filter(|e| span.as_ref() == Some(&e.value_span))
            .collect();
        by_value.sort_by_key(|e| std::cmp::Reverse(e.path.0.len()));
        ErrorSite {
            source,
            entries,
            value_entry: by_value.first().copied(),
            is_root: span.as_ref() == Some(root_span),
            span,
        }
    }

    /// `message` at `entry`, else at the error's own span (nowhere for the document root).
    fn located(&self, entry: Option<&Entry>, message: String) -> Diagnostic {
        match entry {
            Some(e) => self.source.diagnostic(e.location(self.source).0, message),
            None if self.is_root => self.source.diagnostic(None, message),
            None => self.source.diagnostic(self.span.clone(), message),
        }
    }

    /// Inside internally tagged enums serde buffers the table and loses the spans, so the
    /// error points at the whole table; the key it means among the table's descendants, the
    /// shallowest first.
    fn child(&self, table: &Entry, pred: &dyn Fn(&Entry) -> bool) -> Option<&'a Entry> {
        self.entries
            .iter()
            .filter(|e| e.path.0.len() > table.path.0.len() && e.path.0.starts_with(&table.path.0))
            .filter(|e| pred(e))
            .min_by_key(|e| e.path.0.len())
    }

    /// The value entry, or the child of it (when it is a table) that `pred` picks.
    fn value_or_child(&self, pred: &dyn Fn(&Entry) -> bool) -> Option<&'a Entry> {
        match self.value_entry {
            Some(t) if t.is_table => self.child(t, pred).or(Some(t)),
            other => other,
        }
    }
}

/// Turns a toml/serde deserialisation error into a located message in our words. `root` is
/// the document the error came from, for [`segment_error`].
pub(super) fn translate(
    err: &toml::de::Error,
    source: &Source,
    entries: &[Entry],
    root: &Spanned<DeTable<'_>>,
) -> Diagnostic {
    let root_span = root.span();
    let site = ErrorSite::new(err, source, entries, &root_span);
    // The inner error points inside a segment; the span check only guards the recursion.
    let inner = site.value_entry.and_then(|side| segment_error(side, root));
    if let Some(inner) = inner.filter(|inner| inner.span() != err.span()) {
        return translate(&inner, source, entries, root);
    }
    let msg = err.message().trim();
    if let Some(rest) = msg
        .strip_prefix("unknown field ")
        .or_else(|| msg.strip_prefix("unexpected keys in table: "))
    {
        return unknown_key(&site, rest);
    }
    if let Some(rest) = msg.strip_prefix("missing field ") {
        return missing_key(&site, rest);
    }
    if let Some(rest) = msg.strip_prefix("unknown variant ") {
        return unknown_value(&site, rest);
    }
    for (head, found_is_literal) in [("invalid type: ", false), ("invalid value: ", true)] {
        if let Some(d) = msg
            .strip_prefix(head)
            .and_then(|rest| wrong_value(&site, rest, found_is_literal))
        {
            return d;
        }
    }
    if let Some(d) = msg
        .strip_prefix("invalid length ")
        .and_then(|rest| wrong_length(&site, rest))
    {
        return d;
    }
    other_error(&site, msg)
}

/// A side is an internally tagged enum, so serde buffers it whole and an error anywhere in its
/// segments points at the side, where the key it means is a guess among equal values (a
/// segment's `kind = "segmented"` read as the side's own `kind`; a missing `velocity` put in
/// `[boundary.south]`). Each segment of `side` is therefore deserialised again on its own,
/// with its spans, and the first one that fails gives the error: `None` when `side` is not a
/// segmented side or its segments are sound (the error is then in the side's own keys).
fn segment_error(side: &Entry, root: &Spanned<DeTable<'_>>) -> Option<toml::de::Error> {
    let is_side = side.is_table
        && matches!(side.path.0.as_slice(), [Seg::Key(b), Seg::Key(_)] if b == "boundary");
    if !is_side {
        return None;
    }
    let segments = value_at(
        root.get_ref(),
        &side.path.child(Seg::Key("segments".into())),
    )?;
    let DeValue::Array(segments) = segments.get_ref() else {
        return None;
    };
    segments.iter().find_map(|segment| {
        let DeValue::Table(t) = segment.get_ref() else {
            return None;
        };
        let de = toml::de::Deserializer::from(Spanned::new(segment.span(), t.clone()));
        SegmentSpec::deserialize(de).err()
    })
}

/// The value at `path` in the document.
fn value_at<'a, 'i>(table: &'a DeTable<'i>, path: &KeyPath) -> Option<&'a Spanned<DeValue<'i>>> {
    let (first, rest) = path.0.split_first()?;
    let Seg::Key(k) = first else { return None };
    let mut value = table.get(k.as_str())?;
    for seg in rest {
        value = match (value.get_ref(), seg) {
            (DeValue::Table(t), Seg::Key(k)) => t.get(k.as_str())?,
            (DeValue::Array(a), Seg::Index(i)) => a.get(*i)?,
            _ => return None,
        };
    }
    Some(value)
}

/// `unknown field` / `unexpected keys`: the key and the table it is not allowed in.
fn unknown_key(site: &ErrorSite, rest: &str) -> Diagnostic {
    let name = quoted(rest)
        .map(str::to_string)
        .unwrap_or_else(|| rest.split([',', ' ']).next().unwrap_or("").to_string());
    // The key itself when the error points at it; inside internally tagged enums serde has
    // no spans and the error points at the table, so look the key up in it.
    let entry = site
        .entries
        .iter()
        .find(|e| e.key_span.as_ref() == site.span.as_ref() && e.path.last_key() == Some(&name))
        .or_else(|| {
            site.value_entry
                .filter(|t| t.is_table)
                .and_then(|t| site.child(t, &|e: &Entry| e.path.last_key() == Some(name.as_str())))
        });
    let table = match (entry, site.value_entry) {
        (Some(e), _) => e.path.parent(),
        (None, Some(t)) => t.path.clone(),
        (None, None) => KeyPath::default(),
    };
    let mut d = site.located(
        entry.or(site.value_entry),
        format!("unknown key \"{name}\" {}", table.within()),
    );
    d.hint = allowed(rest).map(|a| format!("allowed keys there: {a}"));
    d
}

/// `missing field`: the key and the table that lacks it.
fn missing_key(site: &ErrorSite, rest: &str) -> Diagnostic {
    let name = quoted(rest).unwrap_or(rest);
    let table = site.value_entry.map(|e| e.path.clone()).unwrap_or_default();
    site.located(
        site.value_entry,
        format!("missing key \"{name}\" {}", table.within()),
    )
}

/// `unknown variant`: the value, at the key that holds it, with the choices.
fn unknown_value(site: &ErrorSite, rest: &str) -> Diagnostic {
    let name = quoted(rest).unwrap_or(rest);
    let entry = site.value_or_child(&|e: &Entry| e.scalar == Scalar::Str(name.to_string()));
    let path = entry.map(|e| e.path.to_string()).unwrap_or_default();
    let expected = allowed(rest)
        .map(|a| format!(", expected one of {a}"))
        .unwrap_or_default();
    site.located(
        entry,
        format!("{}unknown value \"{name}\"{expected}", prefix(&path)),
    )
}

/// `invalid type` / `invalid value`: what was expected and what was found, at the key whose
/// value it is; `None` when the message is not of the `…, expected …` shape.
fn wrong_value(site: &ErrorSite, rest: &str, found_is_literal: bool) -> Option<Diagnostic> {
    let (unexpected, expected) = rest.rsplit_once(", expected ")?;
    let (what, scalar) = describe_unexpected(unexpected);
    let entry = match &scalar {
        Some(s) => site.value_or_child(&|e: &Entry| scalar_matches(&e.scalar, s)),
        None => site.value_entry,
    };
    let path = entry.map(|e| e.path.to_string()).unwrap_or_default();
    let expected_text = describe_expected(expected);
    // An integer of the wrong *type* where an integer is wanted is one past the type's range
    // (the parser hands a literal beyond i64 over as a u128/i128).
    let out_of_range =
        !found_is_literal && what == "an integer" && expected_text.ends_with("integer");
    let found = match quoted(unexpected) {
        Some(lit) if out_of_range => {
            let size = if lit.starts_with('-') {
                "small"
            } else {
                "large"
            };
            format!("{lit}, which is too {size}")
        }
        Some(lit) if found_is_literal => lit.to_string(),
        _ => what,
    };
    Some(site.located(
        entry,
        format!("{}expected {expected_text}, found {found}", prefix(&path)),
    ))
}

/// `invalid length`: the array's expected and found element counts; `None` when the message
/// is not of the `N, expected …` shape.
fn wrong_length(site: &ErrorSite, rest: &str) -> Option<Diagnostic> {
    let (n, expected) = rest.split_once(", expected ")?;
    let path = site
        .value_entry
        .map(|e| e.path.to_string())
        .unwrap_or_default();
    let s = if n == "1" { "" } else { "s" };
    Some(site.located(
        site.value_entry,
        format!("{}expected {expected}, found {n} element{s}", prefix(&path)),
    ))
}

/// Any other message, at the value it points at.
fn other_error(site: &ErrorSite, msg: &str) -> Diagnostic {
    let path = site
        .value_entry
        .map(|e| e.path.to_string())
        .unwrap_or_default();
    let text = match msg {
        "wanted string or table" => "expected a name (a string)".to_string(),
        m => m.to_string(),
    };
    site.located(site.value_entry, format!("{}{text}", prefix(&path)))
}

/// The text between the first pair of backticks: serde's way of quoting a name.
fn quoted(message: &str) -> Option<&str> {
    let start = message.find('`')? + 1;
    let len = message[start..].find('`')?;
    Some(&message[start..start + len])
}

/// serde's "expected one of `a`, `b`" in our quoting.
fn requote(s: &str) -> String {
    s.replace('`', "\"")
}

fn prefix(path: &str) -> String {
    if path.is_empty() {
        String::new()
    } else {
        format!("{path}: ")
    }
}

/// The list after "expected one of" / "available keys:", in our quoting.
fn allowed(rest: &str) -> Option<String> {
    if let Some((_, list)) = rest.split_once("expected one of ") {
        return Some(requote(list));
    }
    if let Some((_, list)) = rest.split_once("available keys: ") {
        return Some(list.to_string());
    }
    if let Some((_, one)) = rest.split_once("expected ") {
        return Some(requote(one));
    }
    None
}

/// serde's `Unexpected` rendering → ours, plus the literal to find the key by.
fn describe_unexpected(u: &str) -> (String, Option<Scalar>) {
    let lit = quoted(u);
    if let Some(s) = u.strip_prefix("string ") {
        let inner = s.trim_matches('"').to_string();
        return ("a string".into(), Some(Scalar::Str(inner)));
    }
    if u.starts_with("integer") {
        return (
            "an integer".into(),
            lit.and_then(|l| l.parse().ok()).map(Scalar::Int),
        );
    }
    if u.starts_with("floating point") {
        return (
            "a number".into(),
            lit.and_then(|l| l.parse().ok()).map(Scalar::Float),
        );
    }
    if u.starts_with("boolean") {
        return (
            "a boolean".into(),
            lit.and_then(|l| l.parse().ok()).map(Scalar::Bool),
        );
    }
    let what = match u {
        "map" => "a table",
        "sequence" => "an array",
        other => other,
    };
    (what.to_string(), None)
}

fn scalar_matches(have: &Scalar, want: &Scalar) -> bool {
    match (have, want) {
        (Scalar::Float(a), Scalar::Float(b)) => {
            a == b || (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
        }
        (Scalar::Str(a), Scalar::Str(b)) => a == b || format!("{a:?}").trim_matches('"') == b,
        (a, b) => a == b,
    }
}

fn describe_expected(e: &str) -> String {
    match e {
        "f64" | "f32" => "a number".into(),
        "usize" | "u64" | "u32" | "u16" | "u8" => "a non-negative integer".into(),
        "isize" | "i64" | "i32" | "i16" | "i8" => "an integer".into(),
        "a sequence" => "an array".into(),
        "a map" => "a table".into(),
        e if e.starts_with("struct ") => "a table".into(),
        e if e.starts_with("internally tagged enum") => "a table with a \"kind\" key".into(),
        e => requote(e),
    }
}
