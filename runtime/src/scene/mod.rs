//! Scene files: the TOML description of one simulation, its defaults and its
//! validation, turned into a [`ModelSpec`] by [`Scene::to_model`].
//!
//! Reading a scene takes three steps:
//!
//! 1. the text is parsed with the position of every key and value, and the
//!    command line's `--set key=value` overrides are applied to that document
//!    (see [`apply_overrides`] for their syntax);
//! 2. serde reads the document into plain section structs: unknown keys and
//!    values of the wrong type are errors here ([`Scene::from_str`],
//!    [`Scene::from_file`]);
//! 3. [`Scene::to_model`] checks ranges and combinations, applies the
//!    defaults (those of [`crate::model`]), builds the motion profiles
//!    (tables relative to the scene's directory) and the section constants.
//!
//! Every error is a [`SceneError`] whose message starts with where the key is
//! (`file:line:column`, or the `--set` argument it came from), names the key
//! by its full dotted path (`segment[1].elements`), shows the value as written
//! and says what is allowed. The keys, units and defaults are documented in
//! `docs/scenes.md`; a test keeps that page and [`SCHEMA`] in step.
//!
//! The parts: `document` (the span-tracking TOML document and the
//! overrides), `schema` (every key and what it allows, the sections as serde
//! reads them), `validate` (ranges, combinations, defaults: the one way to a
//! [`ModelSpec`]), `warnings` (what runs but hurts accuracy), `error` (the
//! errors and their phrases).
//!
//! This module knows the file format and the units, not the mechanics: what a
//! profile drives, or how a section constant enters an element, is decided by
//! the simulation that reads the [`ModelSpec`].

mod document;
mod error;
mod plausibility;
mod schema;
#[cfg(test)]
mod tests;
mod validate;
mod warnings;

pub use document::{apply_overrides, split_override};
pub(crate) use error::closest;
pub use error::{Location, SceneError};
pub use schema::SCHEMA;
pub use validate::{ELEMENT_RATIO_LIMIT, MAX_ELEMENTS};
pub use warnings::warnings;

use crate::model::ModelSpec;
use document::Locator;
use schema::RawScene;
use std::path::{Path, PathBuf};

/// A scene read from TOML: every key known and of the right type, values not
/// yet checked. [`Scene::to_model`] checks them and builds the [`ModelSpec`].
#[derive(Debug)]
pub struct Scene {
    raw: RawScene,
    locator: Locator,
    base_dir: PathBuf,
    default_title: String,
}

impl Scene {
    /// Reads a scene from its text; table files of profiles are relative to
    /// `base_dir`. Errors are located as `<scene>:line:column`.
    ///
    /// # Errors
    /// [`SceneError`] for invalid TOML, an unknown key or a value of the
    /// wrong type.
    pub fn from_str(text: &str, base_dir: &Path) -> Result<Self, SceneError> {
        Self::from_str_with_overrides(text, base_dir, &[])
    }

    /// [`Scene::from_str`] with `--set key=value` overrides applied first; see
    /// [`apply_overrides`] for their syntax.
    ///
    /// # Errors
    /// As [`Scene::from_str`], and [`SceneError::Override`] for an override
    /// whose path does not lead into the scene.
    pub fn from_str_with_overrides(
        text: &str,
        base_dir: &Path,
        overrides: &[(&str, &str)],
    ) -> Result<Self, SceneError> {
        Self::read(
            "<scene>".to_owned(),
            "untitled".to_owned(),
            text,
            base_dir,
            overrides,
        )
    }

    /// Reads the scene file at `path`; table files of profiles are relative
    /// to its directory.
    ///
    /// # Errors
    /// [`SceneError::Read`] if the file cannot be read, else as
    /// [`Scene::from_str`].
    pub fn from_file(path: &Path) -> Result<Self, SceneError> {
        Self::from_file_with_overrides(path, &[])
    }

    /// [`Scene::from_file`] with `--set key=value` overrides applied first;
    /// see [`apply_overrides`].
    ///
    /// # Errors
    /// As [`Scene::from_file`] and [`Scene::from_str_with_overrides`].
    pub fn from_file_with_overrides(
        path: &Path,
        overrides: &[(&str, &str)],
    ) -> Result<Self, SceneError> {
        let bytes = std::fs::read(path).map_err(|error| SceneError::Read {
            path: path.to_owned(),
            error,
        })?;
        let text =
            String::from_utf8(bytes).map_err(|e| not_utf8(path, e.as_bytes(), e.utf8_error()))?;
        let base_dir = match path.parent() {
            Some(dir) if !dir.as_os_str().is_empty() => dir,
            _ => Path::new("."),
        };
        let title = path.file_stem().map_or_else(
            || "untitled".to_owned(),
            |s| s.to_string_lossy().into_owned(),
        );
        Self::read(
            path.display().to_string(),
            title,
            &text,
            base_dir,
            overrides,
        )
    }

    fn read(
        name: String,
        default_title: String,
        text: &str,
        base_dir: &Path,
        overrides: &[(&str, &str)],
    ) -> Result<Self, SceneError> {
        let (raw, locator) = document::read(name, text, overrides)?;
        Ok(Scene {
            raw,
            locator,
            base_dir: base_dir.to_owned(),
            default_title,
        })
    }

    /// The directory that profile table files are relative to.
    pub fn base_dir(&self) -> &Path {
        &self.base_dir
    }
}

/// A scene file that is not UTF-8 text: located at its first bad byte.
fn not_utf8(path: &Path, bytes: &[u8], error: std::str::Utf8Error) -> SceneError {
    let valid = String::from_utf8_lossy(&bytes[..error.valid_up_to()]);
    let line_start = valid.rfind('\n').map_or(0, |i| i + 1);
    let to_u32 = |n: usize| u32::try_from(n).unwrap_or(u32::MAX);
    SceneError::Syntax {
        location: Location {
            source: path.display().to_string(),
            line: Some(to_u32(valid.matches('\n').count() + 1)),
            column: Some(to_u32(valid[line_start..].chars().count() + 1)),
        },
        message: format!(
            "the byte 0x{:02x} is not UTF-8 text; a scene file is UTF-8 (save it as UTF-8)",
            bytes[error.valid_up_to()]
        ),
    }
}

/// Reads the scene file at `path`, applies the overrides and checks it: the
/// whole way from a file to a [`ModelSpec`].
///
/// # Errors
/// As [`Scene::from_file_with_overrides`] and [`Scene::to_model`].
pub fn load(path: &Path, overrides: &[(&str, &str)]) -> Result<ModelSpec, SceneError> {
    Scene::from_file_with_overrides(path, overrides)?.to_model()
}
