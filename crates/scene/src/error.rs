//! The loading error: which file, which place in it, and why.

use std::fmt;
use std::path::{Path, PathBuf};

/// What went wrong while loading.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// The file (or a file it refers to) cannot be read.
    Io,
    /// The file is not valid TOML, JSON or GLB.
    Syntax,
    /// A scene-file field is unknown, has the wrong type, or an invalid value.
    Field,
    /// The glTF content is invalid or unsupported (bad accessor, cycle, URI, …).
    Gltf,
}

/// A loading error: the file, the element or field in it, and the reason.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoadError {
    /// The file at fault.
    pub file: PathBuf,
    /// What kind of problem.
    pub kind: ErrorKind,
    /// The field or element (`light[1].range`, `accessors[3]`, …); empty for the whole file.
    pub place: String,
    /// Why.
    pub reason: String,
}

impl LoadError {
    /// A new error.
    pub fn new(file: &Path, kind: ErrorKind, place: impl Into<String>, reason: impl Into<String>) -> LoadError {
        LoadError { file: file.to_path_buf(), kind, place: place.into(), reason: reason.into() }
    }
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.place.is_empty() {
            write!(f, "{}: {}", self.file.display(), self.reason)
        } else {
            write!(f, "{}: {}: {}", self.file.display(), self.place, self.reason)
        }
    }
}

impl std::error::Error for LoadError {}
