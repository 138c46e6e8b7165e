//! (being written)

/// Register this module's learners.
///
/// # Errors
/// On a duplicate name.
#[allow(unused_variables)]
pub(crate) fn register(reg: &mut tactile_core::Registry) -> tactile_core::Result<()> {
    Ok(())
}
