//! Paper 1 (being written).
use super::{ReproduceOptions, Summary};
use crate::Result;

/// Run the reproduction.
///
/// # Errors
/// Not yet.
pub fn run(_opts: &ReproduceOptions) -> Result<Summary> {
    Err(crate::EvalError::Core(tactile_core::Error::unsupported("paper 1", "this build")))
}
