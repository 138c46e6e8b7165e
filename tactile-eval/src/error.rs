//! The error type of `tactile-eval`.

use std::path::PathBuf;

/// What can go wrong while reading data, splitting, evaluating or writing reports.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EvalError {
    /// A contract error of `tactile-core`.
    #[error(transparent)]
    Core(#[from] tactile_core::Error),
    /// A learner failed.
    #[error(transparent)]
    Learn(#[from] tactile_learn::LearnError),
    /// A file is malformed.
    #[error("{}:{line}: {}", path.display(), tactile_core::quote::shorten_quotes(.reason))]
    Format {
        /// The file.
        path: PathBuf,
        /// 1-based line (0 when not line-oriented).
        line: usize,
        /// What is wrong and what was expected.
        reason: String,
    },
    /// An output file exists and `force` was not given.
    #[error("{} already exists; pass --force to overwrite it", path.display())]
    WouldOverwrite {
        /// The existing file.
        path: PathBuf,
    },
    /// The dataset cannot be evaluated at all (one class, a NaN cell, ...); found by
    /// [`crate::check`] before anything is fitted.
    #[error("dataset cannot be evaluated: {0}")]
    Dataset(crate::check::DatasetProblem),
    /// A split cannot be made as asked.
    #[error("cannot split: {reason}")]
    Split {
        /// Why, e.g. "3 groups cannot fill 10 folds".
        reason: String,
    },
    /// I/O with the file it concerns.
    #[error("I/O error on {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A metric is undefined for the input, e.g. a ROC curve whose labels hold one class only.
    #[error("{metric} is undefined: {reason}")]
    Metric {
        /// The metric, e.g. "ROC AUC".
        metric: String,
        /// Why, and what input it needs.
        reason: String,
    },
    /// A classifier failed while fitting or predicting one fold of an evaluation.
    #[error("{classifier} failed on fold {fold}: {source}")]
    Fold {
        /// The classifier's name.
        classifier: String,
        /// 0-based fold number.
        fold: usize,
        /// The classifier's error.
        #[source]
        source: tactile_core::Error,
    },
    /// The threads of a parallel run could not be started.
    #[error("cannot start the worker threads: {reason}; try --jobs 1")]
    Threads {
        /// The operating system's reason.
        reason: String,
    },
    /// Drawing a plot failed.
    #[error("plot {}: {reason}", path.display())]
    Plot {
        /// The output file.
        path: PathBuf,
        /// The plotting backend's message.
        reason: String,
    },
}

/// `Result` with [`EvalError`].
pub type Result<T, E = EvalError> = std::result::Result<T, E>;

impl EvalError {
    /// Attach a path to an I/O error.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        EvalError::Io {
            path: path.into(),
            source,
        }
    }
}
