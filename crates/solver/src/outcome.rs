//! What one step did ([`StepOutcome`]): the bottom of the integrators' files.

/// What a call to [`crate::Stepper::step`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepOutcome {
    /// One step was accepted; the stop time is still ahead.
    Stepped,
    /// The accepted step ended exactly on the stop time.
    ReachedStop,
}
