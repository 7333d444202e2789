//! What every catalogue problem checks of its state.

use crate::problem::OutOfDomain;

/// `Err(OutOfDomain)` unless every component of `v` is finite.
pub(super) fn finite<const N: usize>(v: &[f64; N]) -> Result<(), OutOfDomain> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(OutOfDomain)
    }
}
