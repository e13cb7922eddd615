//! Errors of reading, writing and segmenting maps.

use std::path::PathBuf;

/// What is wrong with a map file, a map, or a request on a map.
///
/// Every variant names the file (when there is one) and the field or value at fault.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read or written.
    #[error("cannot access {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        #[source]
        source: std::io::Error,
    },
    /// A file is larger than the loader accepts.
    #[error("{path} is {bytes} bytes, more than the limit of {limit}")]
    FileTooLarge {
        /// The file.
        path: PathBuf,
        /// Its size.
        bytes: u64,
        /// The limit.
        limit: u64,
    },
    /// The YAML text does not parse.
    #[error("{path}: invalid YAML: {message}")]
    Yaml {
        /// The file (`<memory>` for text given in code).
        path: PathBuf,
        /// What the parser said.
        message: String,
    },
    /// A field the map description must have is missing.
    #[error("{path}: missing field `{field}`")]
    MissingField {
        /// The YAML file.
        path: PathBuf,
        /// The field.
        field: &'static str,
    },
    /// A field has a value of the wrong kind or out of range.
    #[error("{path}: field `{field}` {problem}")]
    InvalidField {
        /// The YAML file.
        path: PathBuf,
        /// The field.
        field: &'static str,
        /// What is wrong with it ("must be > 0, got -1").
        problem: String,
    },
    /// An image could not be decoded or encoded.
    #[error("{path}: bad image: {source}")]
    Image {
        /// The image file (`<memory>` for bytes given in code).
        path: PathBuf,
        /// What the image codec said.
        #[source]
        source: image::ImageError,
    },
    /// An image has more pixels than allowed.
    #[error("{path}: image of {width} x {height} pixels exceeds the limit of {limit} pixels")]
    ImageTooLarge {
        /// The image file.
        path: PathBuf,
        /// Its width in pixels.
        width: u64,
        /// Its height in pixels.
        height: u64,
        /// The configured limit ([`crate::LoadOptions::max_pixels`]).
        limit: u64,
    },
    /// Two grids (a map and a label image, say) that must have one size do not.
    #[error("{what}: size {got:?} differs from the map's {expected:?}")]
    SizeMismatch {
        /// What was compared.
        what: String,
        /// Its (width, height).
        got: (usize, usize),
        /// The map's (width, height).
        expected: (usize, usize),
    },
    /// A parameter given in code is out of range.
    #[error("parameter `{name}` {problem}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// What is wrong.
        problem: String,
    },
    /// The map has no free cell at all, or too few for what was asked.
    #[error("{0}")]
    NotEnoughSpace(String),
    /// A world file is not valid JSON or lacks a field.
    #[error("{path}: invalid world file: {source}")]
    WorldFile {
        /// The world file.
        path: PathBuf,
        /// What the JSON parser said.
        #[source]
        source: serde_json::Error,
    },
    /// The sectors and doors found do not make a topological layer (sweep-core's error).
    #[error("the sector–door graph: {source}")]
    Topology {
        /// What the layer reported.
        #[source]
        source: sweep_core::Error,
    },
}

impl Error {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }

    pub(crate) fn parameter(name: &'static str, problem: impl Into<String>) -> Self {
        Self::InvalidParameter {
            name,
            problem: problem.into(),
        }
    }
}
