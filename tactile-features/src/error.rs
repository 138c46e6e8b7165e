//! The error type of `tactile-features`.

/// What can go wrong while extracting features.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FeatureError {
    /// A contract error of `tactile-core` (shapes, NaN, empty input, parameters ...).
    #[error(transparent)]
    Core(#[from] tactile_core::Error),
    /// A pixel mask has no object pixel, so there is no outline to extract.
    #[error(
        "the {rows} x {cols} pixel mask has no object pixel; label the scan first (or lower the thresholds)"
    )]
    EmptyMask {
        /// Mask rows.
        rows: usize,
        /// Mask columns.
        cols: usize,
    },
    /// The object is too small to have an outline that can be simplified.
    #[error(
        "the object's outer frame has {points} point(s); shape estimation needs at least {min}: scan with a finer step or check the labelling"
    )]
    ObjectTooSmall {
        /// Points of the outer frame.
        points: usize,
        /// The minimum needed.
        min: usize,
    },
}

/// `Result` with [`FeatureError`].
pub type Result<T, E = FeatureError> = std::result::Result<T, E>;

impl From<FeatureError> for tactile_core::Error {
    fn from(e: FeatureError) -> Self {
        match e {
            FeatureError::Core(c) => c,
            FeatureError::EmptyMask { rows, cols } => tactile_core::Error::Empty {
                what: format!("{rows} x {cols} pixel mask (no object pixel)"),
            },
            other => tactile_core::Error::Unsupported {
                what: other.to_string(),
                by: "tactile-features".into(),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn converts_to_core_errors_keeping_the_kind() {
        let e: tactile_core::Error = FeatureError::EmptyMask { rows: 2, cols: 3 }.into();
        assert!(matches!(e, tactile_core::Error::Empty { .. }));
        let e: tactile_core::Error =
            FeatureError::Core(tactile_core::Error::shape("x", 1, 2)).into();
        assert!(matches!(e, tactile_core::Error::ShapeMismatch { .. }));
        let e: tactile_core::Error = FeatureError::ObjectTooSmall { points: 1, min: 3 }.into();
        assert!(e.to_string().contains("at least 3"));
    }
}
