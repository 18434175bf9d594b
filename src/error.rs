//! Typed errors of the library. The command line reports them; exit codes
//! are chosen there.

use thiserror::Error;

/// Where a problem is in the input.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// File name as given, or `--set` for an override.
    pub file: String,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// 1-based column, when known.
    pub column: Option<usize>,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (self.line, self.column) {
            (Some(l), Some(c)) => write!(f, "{}:{}:{}", self.file, l, c),
            (Some(l), None) => write!(f, "{}:{}", self.file, l),
            _ => write!(f, "{}", self.file),
        }
    }
}

/// A design file or override that cannot be read.
#[derive(Debug, Error)]
pub enum InputError {
    /// The template file could not be read.
    #[error("{file}: cannot read the template: {source}")]
    Read {
        /// Path as given.
        file: String,
        /// Underlying error.
        source: std::io::Error,
    },
    /// TOML syntax error.
    #[error("{at}: TOML syntax error: {message}")]
    Syntax {
        /// Where.
        at: Location,
        /// What the parser expected.
        message: String,
    },
    /// A value has the wrong type, or a key is unknown, or out of range.
    #[error("{at}: key `{key}`: {message}")]
    Value {
        /// Where.
        at: Location,
        /// Dotted key path, e.g. `actuator.length_mm`.
        key: String,
        /// What was expected.
        message: String,
    },
    /// A `--set` argument that is not `key=value`.
    #[error("--set {arg}: expected KEY=VALUE, e.g. supply.current_a=0.58")]
    SetSyntax {
        /// The argument.
        arg: String,
    },
    /// A data file (CSV) that cannot be used.
    #[error("{at}: {message}")]
    Data {
        /// Where (file and line).
        at: Location,
        /// What is wrong.
        message: String,
    },
}

/// Two faces of the flat layout whose interiors overlap.
#[derive(Clone, Debug, PartialEq, Error)]
#[error(
    "parts overlap in the flat layout: {a} and {b} share {area_mm2:.2} mm² around ({:.2}, {:.2}) mm",
    at_mm.0, at_mm.1
)]
pub struct Overlap {
    /// First face (`part.face`).
    pub a: String,
    /// Second face.
    pub b: String,
    /// Overlapping area, mm².
    pub area_mm2: f64,
    /// Centre of the overlap's bounding box, mm.
    pub at_mm: (f64, f64),
}

impl Overlap {
    /// The part of the first face.
    #[must_use]
    pub fn part(&self) -> &str {
        self.a.split('.').next().unwrap_or("")
    }
}

/// A design that cannot be turned into a valid sheet.
#[derive(Debug, Error)]
pub enum BuildError {
    /// A join names a part that is not placed (yet).
    #[error("no part named `{0}` is placed before it is used")]
    UnknownPart(String),
    /// Two parts share a name.
    #[error("two parts are named `{0}`")]
    DuplicatePart(String),
    /// A join names a port a part does not have.
    #[error("part `{part}` has no port `{port}` (it has: {})", known.join(", "))]
    UnknownPort {
        /// Part instance.
        part: String,
        /// Port asked for.
        port: String,
        /// Ports it has.
        known: Vec<String>,
    },
    /// The two port edges do not overlap after placement.
    #[error("ports {parent} and {child} do not meet (offset too large?)")]
    PortsDoNotMeet {
        /// Parent port.
        parent: String,
        /// Child port.
        child: String,
    },
    /// A fold is not an edge of one of its faces.
    #[error("fold {index} of part `{part}` is not an edge of face {face}")]
    FoldNotOnEdge {
        /// Part.
        part: String,
        /// Face.
        face: String,
        /// Fold index.
        index: usize,
    },
    /// A site name that no part declares.
    #[error("no site named `{0}`")]
    UnknownSite(String),
    /// Two faces overlap in the flat layout.
    #[error("{0}")]
    Overlap(Overlap),
    /// A part parameter outside its range.
    #[error("key `{key}`: {message}")]
    Parameter {
        /// Dotted key path.
        key: String,
        /// Allowed range and value.
        message: String,
    },
}

/// A fabrication problem that stops the plan.
#[derive(Clone, Debug, PartialEq, Error)]
#[error("{part}: {message}")]
pub struct FabError {
    /// Part (component instance).
    pub part: String,
    /// What is wrong, with numbers.
    pub message: String,
}

/// A value outside what is allowed: the key (relative to the table being
/// checked, e.g. `span_mm` in a part or `supply.current_a` in a design)
/// and what was expected. Validation returns it; the loader adds the
/// location.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("key `{key}`: {message}")]
pub struct Invalid {
    /// Dotted key path.
    pub key: String,
    /// What was expected and what was found.
    pub message: String,
}

impl Invalid {
    /// An invalid value at `key`.
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Invalid {
        Invalid {
            key: key.into(),
            message: message.into(),
        }
    }

    /// The same problem with `prefix.` in front of the key.
    #[must_use]
    pub fn within(self, prefix: &str) -> Invalid {
        Invalid {
            key: format!("{prefix}.{}", self.key),
            message: self.message,
        }
    }
}

/// Any library error.
#[derive(Debug, Error)]
pub enum Error {
    /// Bad input.
    #[error(transparent)]
    Input(#[from] InputError),
    /// Invalid design.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// The sheet cannot be made with the chosen profile.
    #[error(transparent)]
    Fab(#[from] FabError),
    /// The output folder named (`-o`) is an existing file.
    #[error("{path}: is a file, not a folder: name an output folder with -o")]
    OutputNotFolder {
        /// The path given.
        path: String,
    },
    /// Writing an output file failed.
    #[error("{path}: cannot write: {source}")]
    Write {
        /// Output path.
        path: String,
        /// Underlying error.
        source: std::io::Error,
    },
}
