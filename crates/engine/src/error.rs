//! Error types of the engine: one `thiserror` enum per boundary.
//!
//! * [`ScenarioError`]: reading, parsing or validating a scenario file.
//! * [`Invalid`]: one value that breaks a rule, with the key that holds it, the
//!   value and the allowed range; the app's inspector shows the same text.
//! * [`ParamError`]: colony parameters out of range.

use std::fmt;
use std::path::PathBuf;

use thiserror::Error;

use crate::scenario::MAX_SCENARIO_BYTES;

/// One segment of a key path such as `peak[2].height_km`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum KeySeg {
    /// A table key.
    Key(&'static str),
    /// An index into an array (0-based).
    Index(usize),
}

/// The path of a key inside a scenario file, e.g. `colony.rho` or `peak[2].height_km`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct KeyPath(pub Vec<KeySeg>);

impl KeyPath {
    /// A path from plain keys.
    pub fn keys(keys: &[&'static str]) -> Self {
        Self(keys.iter().map(|k| KeySeg::Key(k)).collect())
    }

    /// A path into an array of tables: `table[index].key`.
    pub fn indexed(table: &'static str, index: usize, key: &'static str) -> Self {
        Self(vec![
            KeySeg::Key(table),
            KeySeg::Index(index),
            KeySeg::Key(key),
        ])
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut first = true;
        for seg in &self.0 {
            match seg {
                KeySeg::Key(k) => {
                    if !first {
                        f.write_str(".")?;
                    }
                    f.write_str(k)?;
                }
                KeySeg::Index(i) => write!(f, "[{i}]")?,
            }
            first = false;
        }
        Ok(())
    }
}

/// A value that breaks a rule of the scenario schema or of the world.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("`{key}` = {value}: {reason}")]
pub struct Invalid {
    /// Where the value lives.
    pub key: KeyPath,
    /// The value as the user wrote it (or as the engine holds it).
    pub value: String,
    /// Why it is rejected, including the allowed range.
    pub reason: String,
}

/// A position inside a text file (1-based line and column).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file name as given by the user (or `<memory>`).
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters).
    pub column: usize,
}

impl Location {
    /// The 1-based line and column (in characters) of byte `offset` in `text`.
    pub fn at(text: &str, file: &str, offset: usize) -> Self {
        let offset = offset.min(text.len());
        let before = text.get(..offset).unwrap_or(text);
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = text
            .get(line_start..offset)
            .map_or(1, |s| s.chars().count() + 1);
        Self {
            file: file.to_owned(),
            line,
            column,
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.column)
    }
}

/// Everything that can go wrong when a scenario is loaded.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file could not be read.
    ///
    /// The OS error is part of the message and deliberately not a
    /// [`std::error::Error::source`], so a printed error chain shows it once.
    #[error("{path}: cannot read the scenario: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        error: std::io::Error,
    },
    /// The path is not a regular file (a directory, a FIFO, a device, ...).
    /// It is refused before it is opened: opening a FIFO would block.
    #[error("{path}: cannot read the scenario: it is {kind}, not a regular file")]
    NotAFile {
        /// The path.
        path: PathBuf,
        /// What it is instead, e.g. "a directory".
        kind: &'static str,
    },
    /// The file is larger than [`MAX_SCENARIO_BYTES`].
    #[error(
        "{path}: cannot read the scenario: it is larger than the {} MiB limit ({size} bytes > {MAX_SCENARIO_BYTES} bytes)",
        MAX_SCENARIO_BYTES >> 20
    )]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size, or the bytes read before the limit stopped reading it.
        size: u64,
    },
    /// TOML syntax error, unknown key, missing key or a value of the wrong type.
    #[error("{location}: {message}")]
    Syntax {
        /// Where the parser stopped.
        location: Location,
        /// The parser's message.
        message: String,
    },
    /// A value outside its allowed range, or a start/goal on a blocked node.
    #[error("{location}: {invalid}")]
    Invalid {
        /// Where the offending key is written (the enclosing table if the key was defaulted).
        location: Location,
        /// What is wrong.
        invalid: Invalid,
    },
}

/// Colony parameters outside their allowed ranges.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("invalid colony parameter: {0}")]
pub struct ParamError(pub Invalid);

/// Saving a scenario failed; the previous file, if any, is intact.
///
/// The OS error is part of the message and deliberately not a
/// [`std::error::Error::source`], so a printed error chain shows it once.
#[derive(Debug, Error)]
#[error("{path}: cannot save the scenario: {error}")]
pub struct SaveError {
    /// The target file.
    pub path: PathBuf,
    /// The OS error.
    pub error: std::io::Error,
}

/// A planner could not produce a trustworthy answer.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum PlanError {
    /// Colony parameters out of range.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The world cannot be built (a blocked start or goal).
    #[error(transparent)]
    World(#[from] Invalid),
}
