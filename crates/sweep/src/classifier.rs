//! What a sweep runs at each point: a [`Classifier`], a deterministic function of the
//! point, the settings and an optional seed (a continuation's neighbour's final state).
//!
//! The tape model's is [`TapeClassifier`] ([`crate::classify::classify_seeded`]), the
//! default of every run; the synthetic ones that test the machinery are in
//! [`crate::testing`]. Any closure of the same shape is a classifier too.

use peel_model::Params;

use crate::{ClassifierSettings, PointResult};

/// A point's classifier. It must be a function of its arguments alone (so that a sweep is
/// the same whatever the thread count or the order of completion); it may panic (the
/// runner records a panic as a failed point).
pub trait Classifier: Sync {
    /// The record of point `p` classified with `settings`, from `seed` first if given.
    fn classify(
        &self,
        p: &Params,
        settings: &ClassifierSettings,
        seed: Option<[f64; 4]>,
    ) -> PointResult;
}

impl<F> Classifier for F
where
    F: Fn(&Params, &ClassifierSettings, Option<[f64; 4]>) -> PointResult + Sync,
{
    fn classify(
        &self,
        p: &Params,
        settings: &ClassifierSettings,
        seed: Option<[f64; 4]>,
    ) -> PointResult {
        self(p, settings, seed)
    }
}

/// The tape model's classifier: [`crate::classify::classify_seeded`].
#[derive(Debug, Clone, Copy, Default)]
pub struct TapeClassifier;

impl Classifier for TapeClassifier {
    fn classify(
        &self,
        p: &Params,
        settings: &ClassifierSettings,
        seed: Option<[f64; 4]>,
    ) -> PointResult {
        crate::classify::classify_seeded(p, settings, seed)
    }
}
