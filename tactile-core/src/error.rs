//! The error type of `tactile-core`, shared as the base of every other crate's error.

use std::path::PathBuf;

use crate::Recording;

/// Everything that can go wrong in the core types and in the plug-in contracts.
///
/// Every variant carries the structured facts a caller needs to fix the input, and its
/// message says what to do. Other crates wrap it with `#[from]`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Two things that must agree in size do not.
    #[error("shape mismatch in {what}: expected {expected}, got {got}")]
    ShapeMismatch {
        /// What was being checked, e.g. "features of the test matrix".
        what: String,
        /// The size that was required.
        expected: String,
        /// The size that was given.
        got: String,
    },
    /// An input that needs at least one sample had none.
    #[error("empty input: {what} has no samples; give at least one")]
    Empty {
        /// Which input was empty.
        what: String,
    },
    /// Supervised fitting needs at least two classes.
    #[error("only one class ({class}) in the training data; a classifier needs at least two")]
    OneClass {
        /// The single class present.
        class: String,
    },
    /// A value is NaN or infinite where a finite number is required.
    #[error(
        "non-finite value {value} in {what} at row {row}, column {col}; clean or impute the data first"
    )]
    NonFinite {
        /// Which input held the value.
        what: String,
        /// Sample index.
        row: usize,
        /// Feature / channel index.
        col: usize,
        /// The offending value.
        value: f64,
    },
    /// A label is outside the class list.
    #[error("label {label} at sample {index} is out of range: there are {n_classes} classes")]
    LabelOutOfRange {
        /// Sample index.
        index: usize,
        /// The label.
        label: usize,
        /// Number of class names.
        n_classes: usize,
    },
    /// A hyper-parameter is invalid.
    #[error("invalid parameter `{name}` = {}: {reason}", crate::quote::quote(.value))]
    InvalidParam {
        /// Parameter name, as in the config file.
        name: String,
        /// The value given, printed.
        value: String,
        /// What is allowed.
        reason: String,
    },
    /// A registry has no plug-in under that name.
    #[error("unknown {kind} `{}`; known: {known}", crate::quote::quote(.name))]
    UnknownPlugin {
        /// Plug-in kind ("classifier", "descriptor", ...).
        kind: String,
        /// The name asked for.
        name: String,
        /// Comma-separated list of the names that exist.
        known: String,
    },
    /// A plug-in was registered twice under one name.
    #[error("a {kind} named `{name}` is already registered")]
    DuplicatePlugin {
        /// Plug-in kind.
        kind: String,
        /// The name.
        name: String,
    },
    /// A plug-in's configuration could not be parsed.
    #[error(
        "bad configuration for {kind} `{name}`: {}",
        crate::quote::shorten_quotes(&.source.to_string())
    )]
    Config {
        /// Plug-in kind.
        kind: String,
        /// Plug-in name.
        name: String,
        /// The serde error.
        #[source]
        source: serde_json::Error,
    },
    /// The implementation does not support this operation or input.
    #[error("{what} is not supported by {by}")]
    Unsupported {
        /// The operation.
        what: String,
        /// The implementation.
        by: String,
    },
    /// A hardware device failed or stopped answering.
    #[error("device `{device}`: {}", crate::quote::shorten_quotes(.reason))]
    Device {
        /// Device name.
        device: String,
        /// What happened.
        reason: String,
    },
    /// A device action stopped part-way (the line dropped, the device stopped answering or
    /// sent garbage mid-palpation); every frame recorded before the failure is kept in
    /// `partial`, so a caller can save or use it ([`Error::partial_recording`]).
    #[error(
        "device `{}` stopped part-way through `{}`: {reason}",
        partial.device,
        partial.action.primitive
    )]
    Interrupted {
        /// What happened, with the port and the count of samples read.
        reason: String,
        /// The action's recording up to the failure: device, object, action and trial as
        /// a complete recording would have them, and the frames recorded so far (possibly
        /// none).
        partial: Box<Recording>,
    },
    /// An I/O error, with the file it concerns.
    #[error("I/O error on {}: {source}", path.display())]
    Io {
        /// The file or port.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}

/// `Result` with [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// Shorthand for [`Error::ShapeMismatch`].
    pub fn shape(what: impl Into<String>, expected: impl ToString, got: impl ToString) -> Self {
        Error::ShapeMismatch {
            what: what.into(),
            expected: expected.to_string(),
            got: got.to_string(),
        }
    }

    /// Shorthand for [`Error::InvalidParam`].
    pub fn param(name: impl Into<String>, value: impl ToString, reason: impl Into<String>) -> Self {
        Error::InvalidParam {
            name: name.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }

    /// Shorthand for [`Error::Unsupported`].
    pub fn unsupported(what: impl Into<String>, by: impl Into<String>) -> Self {
        Error::Unsupported {
            what: what.into(),
            by: by.into(),
        }
    }

    /// The frames a failed device action recorded before it stopped
    /// ([`Error::Interrupted`]); `None` for every other error.
    ///
    /// ```
    /// use tactile_core::{Action, Error, Recording};
    /// let partial = Recording {
    ///     device: "gripper".into(),
    ///     object: None,
    ///     action: Action { primitive: "palpate".into(), configuration: vec![], speed: 1.0 },
    ///     trial: 0,
    ///     frames: vec![Default::default(); 3],
    /// };
    /// let e = Error::Interrupted { reason: "line dropped".into(), partial: Box::new(partial) };
    /// assert_eq!(e.partial_recording().map(|r| r.frames.len()), Some(3));
    /// assert!(e.to_string().contains("stopped part-way through `palpate`"));
    /// assert!(Error::param("k", 0, "must be positive").partial_recording().is_none());
    /// ```
    pub fn partial_recording(&self) -> Option<&Recording> {
        match self {
            Error::Interrupted { partial, .. } => Some(partial),
            _ => None,
        }
    }

    /// [`Error::partial_recording`] by value.
    pub fn into_partial_recording(self) -> Option<Recording> {
        match self {
            Error::Interrupted { partial, .. } => Some(*partial),
            _ => None,
        }
    }

    /// Attach a path to an I/O error.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}
