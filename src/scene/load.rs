//! Reading a scene: TOML text + overrides → typed, validated [`Scene`], with every error located.

use std::path::Path;

use serde::Deserialize;
use toml::de::DeTable;
use toml::Spanned;

use super::document::{self, KeyPath, Source};
use super::overrides::{self, Override};
use super::validate::validate;
use super::Scene;
use crate::error::{Diagnostic, SceneError};

mod serde_error;
use serde_error::translate;

/// A scene read from a file (or the embedded default), ready for [`crate::model::Model`].
#[derive(Clone, Debug)]
pub struct LoadedScene {
    pub scene: Scene,
    /// `scene.name`, or the file stem when the scene has no name.
    pub name: String,
    /// The file name as given, `<default>` for the embedded scene.
    pub origin: String,
    /// The file text as read (before overrides).
    pub text: String,
    /// The `--set` overrides as given, so a problem the assembled model finds later is located
    /// like a validation problem ([`locate_key`]).
    pub overrides: Vec<String>,
}

/// Reads, overrides, deserialises and validates a scene file.
pub fn load_scene(path: &Path, overrides: &[String]) -> Result<LoadedScene, SceneError> {
    let origin = path.display().to_string();
    let text = crate::input_file::read_text(path)
        .map_err(|e| SceneError::plain(&origin, format!("cannot read the scene file: {e}")))?;
    parse_scene(&text, &origin, overrides)
}

/// Like [`load_scene`] for text already in memory; `origin` is the name shown in errors.
pub fn parse_scene(
    text: &str,
    origin: &str,
    overrides: &[String],
) -> Result<LoadedScene, SceneError> {
    parse(text, origin, overrides, true)
}

/// A problem with one key that only the assembled model reveals (a fixed dt the time-step
/// guard refuses), located like a validation problem: the file's line and column of the key, or
/// the `--set` that gave it.
pub fn locate_key(
    loaded: &LoadedScene,
    overrides: &[String],
    key: &str,
    message: String,
) -> SceneError {
    let overrides: Vec<Override> = overrides
        .iter()
        .filter_map(|o| Override::parse(o).ok())
        .collect();
    let (buffer, regions) = overrides::combined_buffer(&loaded.text, &overrides);
    let source = Source {
        origin: loaded.origin.clone(),
        file_len: loaded.text.len(),
        buffer,
        overrides: regions,
    };
    let diagnostic = match (DeTable::parse(&source.buffer), KeyPath::parse(key)) {
        (Ok(parsed), Some(path)) => {
            let mut root = parsed.into_inner();
            // The overrides as the scene took them, so an overridden key points at its --set.
            let _ = overrides::apply(&mut root, &overrides, &source.overrides);
            let entries = document::entries(&root);
            document::locate(&source, &entries, &path, message)
        }
        _ => source.diagnostic(None, message),
    };
    SceneError::single(diagnostic)
}

/// A scene a run wrote out (`OUT/scene.toml`): its input files are named by absolute paths
/// (or are built-in waveforms), so they are not taken relative to `origin` again.
pub fn parse_resolved_scene(text: &str, origin: &str) -> Result<LoadedScene, SceneError> {
    parse(text, origin, &[], false)
}

fn parse(
    text: &str,
    origin: &str,
    overrides: &[String],
    resolve_paths: bool,
) -> Result<LoadedScene, SceneError> {
    let overrides: Vec<Override> = overrides
        .iter()
        .map(|o| Override::parse(o))
        .collect::<Result<_, _>>()?;

    // The file alone first: a syntax error is then always reported against the file, even one
    // (an unclosed string) that would swallow the override sections appended below.
    let file_source = Source::file_only(origin, text);
    if let Err(e) = DeTable::parse(text) {
        return Err(SceneError::single(file_source.diagnostic(
            e.span(),
            format!("invalid TOML: {}", tidy(e.message())),
        )));
    }

    let (buffer, regions) = overrides::combined_buffer(text, &overrides);
    let source = Source {
        origin: origin.to_string(),
        file_len: text.len(),
        buffer,
        overrides: regions,
    };
    let parsed = DeTable::parse(&source.buffer).map_err(|e| {
        SceneError::single(
            source.diagnostic(e.span(), format!("invalid TOML: {}", tidy(e.message()))),
        )
    })?;
    let root_span = parsed.span();
    let mut root = parsed.into_inner();
    overrides::apply(&mut root, &overrides, &source.overrides)?;

    let entries = document::entries(&root);
    let root = Spanned::new(root_span, root);
    // A copy the error's translation can deserialise parts of again (a few kilobytes).
    let de = toml::de::Deserializer::from(root.clone());
    let mut scene = Scene::deserialize(de).map_err(|e| {
        let d = translate(&e, &source, &entries, &root);
        SceneError::single(mention_overrides(d, &source))
    })?;
    if resolve_paths {
        resolve_centerline(&mut scene, origin);
    }

    let problems = validate(&scene);
    if !problems.is_empty() {
        let diagnostics = problems
            .into_iter()
            .map(|p| {
                let path = KeyPath::parse(&p.path).unwrap_or_default();
                let mut d = document::locate(&source, &entries, &path, p.message);
                d.hint = p.hint;
                mention_overrides(d, &source)
            })
            .collect();
        return Err(SceneError { diagnostics });
    }

    let name = scene.name.clone().unwrap_or_else(|| stem(origin));
    Ok(LoadedScene {
        scene,
        name,
        origin: origin.to_string(),
        text: text.to_string(),
        overrides: overrides.iter().map(|o| o.text.clone()).collect(),
    })
}

/// A relative `vessel.centerline` names a file beside the scene file.
fn resolve_centerline(scene: &mut Scene, origin: &str) {
    let Some(path) = scene.vessel.as_mut().and_then(|v| v.centerline.as_mut()) else {
        return;
    };
    let given = Path::new(path.as_str());
    if given.is_relative() && !origin.starts_with('<') {
        if let Some(dir) = Path::new(origin).parent() {
            *path = dir.join(given).display().to_string();
        }
    }
}

/// A file line can be wrong only because an override changed its table (`--set
/// boundary.north.kind=wall` orphans the inlet's `velocity`); say which overrides were applied.
fn mention_overrides(mut d: Diagnostic, source: &Source) -> Diagnostic {
    if d.source == source.origin && !source.overrides.is_empty() {
        let sets: Vec<String> = source
            .overrides
            .iter()
            .map(|o| format!("--set {}", o.text))
            .collect();
        let note = format!("the file as changed by {}", sets.join(" "));
        d.hint = Some(match d.hint {
            Some(h) => format!("{h}\n  = {note}"),
            None => note,
        });
    }
    d
}

/// `cases/normal.toml` → `normal`; `<default>` → `default`.
fn stem(origin: &str) -> String {
    let s = Path::new(origin)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let s = s.trim_matches(['<', '>']).to_string();
    if s.is_empty() {
        "scene".to_string()
    } else {
        s
    }
}

fn tidy(message: &str) -> String {
    message.trim().replace('\n', "; ")
}

#[cfg(test)]
mod tests;
