//! [`Ctx`]: what the classifier's stages share while one point is classified, below every
//! stage: the model and settings, the work done, the evidence so far, the wall budget.

use std::time::Instant;

use peel_model::TapeModel;
use peel_solver::{RodasConfig, Stats};

use crate::record::{ClassifierSettings, Evidence};
use crate::ClassifyError;

/// What the stages share: the model and settings, the work done, the evidence, the budget.
pub(crate) struct Ctx<'m> {
    pub(super) model: &'m TapeModel,
    pub(super) s: &'m ClassifierSettings,
    pub(super) cfg: RodasConfig,
    pub(super) started: Instant,
    pub(super) stats: Stats,
    pub(super) ev: Evidence,
    pub(super) steps: u64,
}

impl Ctx<'_> {
    /// Count a step; past the wall budget, stop (checked every 4096 steps).
    pub(super) fn tick_budget(&mut self) -> Result<(), ClassifyError> {
        self.steps += 1;
        if self.steps.is_multiple_of(4096)
            && self.started.elapsed().as_secs_f64() > self.s.wall_budget_s
        {
            return Err(ClassifyError::WallBudget {
                budget_s: self.s.wall_budget_s,
            });
        }
        Ok(())
    }
}
