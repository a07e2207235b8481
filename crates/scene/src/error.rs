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
    /// The input is valid but exceeds one of the [`crate::Limits`].
    Limit,
}

/// A line and column in a text file, both counted from 1 (columns in characters).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Location {
    /// The line, from 1.
    pub line: usize,
    /// The column, from 1, in characters.
    pub column: usize,
}

impl Location {
    /// The line and column of byte `offset` of `text` (clamped to the text).
    pub fn of_offset(text: &str, offset: usize) -> Location {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &text[..offset];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        Location { line, column }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// A loading error: the file, the line and column, the element or field in it, and the reason.
///
/// Shown as `FILE:LINE:COLUMN: PLACE: REASON` (the form editors and terminals link to), with the
/// parts that are unknown left out.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoadError {
    /// The file at fault.
    pub file: PathBuf,
    /// What kind of problem.
    pub kind: ErrorKind,
    /// Where in a text file (scene files and glTF JSON), when known.
    pub location: Option<Location>,
    /// The field or element (`light[1].range`, `accessors[3]`, …); empty for the whole file.
    pub place: String,
    /// Why.
    pub reason: String,
}

impl LoadError {
    /// A new error, without a location.
    pub fn new(file: &Path, kind: ErrorKind, place: impl Into<String>, reason: impl Into<String>) -> LoadError {
        LoadError { file: file.to_path_buf(), kind, location: None, place: place.into(), reason: reason.into() }
    }

    /// The same error at `location`.
    pub fn at(self, location: Option<Location>) -> LoadError {
        LoadError { location, ..self }
    }
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(at) = self.location {
            write!(f, ":{at}")?;
        }
        if !self.place.is_empty() {
            write!(f, ": {}", self.place)?;
        }
        write!(f, ": {}", self.reason)
    }
}

impl std::error::Error for LoadError {}
