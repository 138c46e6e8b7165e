//! The error type of `tactile-hw`.

/// What can go wrong with a device, simulated or real.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum HwError {
    /// A contract error of `tactile-core`.
    #[error(transparent)]
    Core(#[from] tactile_core::Error),
}

/// `Result` with [`HwError`].
pub type Result<T, E = HwError> = std::result::Result<T, E>;
