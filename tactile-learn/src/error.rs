//! The error type of `tactile-learn`.

/// What can go wrong while fitting or applying a learner.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LearnError {
    /// A contract error of `tactile-core` (shapes, NaN, one class, parameters ...).
    #[error(transparent)]
    Core(#[from] tactile_core::Error),
    /// An iterative solver stopped before converging.
    #[error(
        "{algorithm} did not converge in {iterations} iterations; raise max_iter or loosen tol"
    )]
    NotConverged {
        /// The algorithm.
        algorithm: String,
        /// Iterations run.
        iterations: usize,
    },
    /// smartcore reported an error.
    #[error("smartcore: {0}")]
    Smartcore(String),
}

/// `Result` with [`LearnError`].
pub type Result<T, E = LearnError> = std::result::Result<T, E>;

impl From<LearnError> for tactile_core::Error {
    fn from(e: LearnError) -> Self {
        match e {
            LearnError::Core(c) => c,
            other => tactile_core::Error::Unsupported {
                what: other.to_string(),
                by: "tactile-learn".into(),
            },
        }
    }
}
