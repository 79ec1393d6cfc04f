//! Scene files: schema, loading with located errors, `--set` overrides, validation.

pub mod document;
pub mod inputs;
pub mod load;
pub mod open;
pub mod overrides;
pub mod schema;
pub mod time_step;
pub mod validate;

pub use load::{load_scene, locate_key, parse_resolved_scene, parse_scene, LoadedScene};
pub use open::{
    ExteriorKind, ExteriorSpec, OpenInletProfile, OpenInletSpec, OutletKind, OutletModelSpec,
};
pub use schema::*;
pub use time_step::{TimeStep, DEFAULT_DT_SAFETY};

/// The scene `ibvessel run` uses when given none (`cases/default.toml`, built in so the binary
/// works from any folder).
pub const DEFAULT_SCENE: &str = include_str!("../../cases/default.toml");

/// Origin shown in errors about the embedded default scene.
pub const DEFAULT_ORIGIN: &str = "<default>";

/// The embedded default scene, with overrides.
pub fn default_scene(overrides: &[String]) -> Result<LoadedScene, crate::error::SceneError> {
    parse_scene(DEFAULT_SCENE, DEFAULT_ORIGIN, overrides)
}
