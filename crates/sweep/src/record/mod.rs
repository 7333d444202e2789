//! The records the sweep writes and reads back: a line of `points.jsonl` ([`PointResult`])
//! with everything in it, and the classifier settings it was made with. These types are the
//! file format: their field names are the JSON keys and their field order the order written,
//! so a change here changes every results file.
//!
//! - [`PointResult`] (`point`): one classified point, with its [`Attractor`]s, what each of
//!   its exponents is ([`ExponentKind`]), and what went wrong, if anything ([`PointError`]).
//! - [`Evidence`] (`evidence`): what each stage of the classifier found and how it decided
//!   ([`StabilityEvidence`], [`TransientEvidence`] with its [`Trend`], [`PeriodEvidence`],
//!   [`ExponentEvidence`] and its [`Look`]s, [`IndicatorEvidence`] with its [`Indication`],
//!   [`RecheckEvidence`]), and the chain of it in words; [`ArrestEvidence`], where an orbit
//!   ran into `v = 0`.
//! - [`StartKind`], [`Fingerprint`] (`runs`): where a run started, and the numbers that tell
//!   its attractor apart from the others.
//! - [`ClassifierSettings`] (`settings`): every threshold, recorded with each point, and the
//!   reader of a settings file.
//!
//! The bottom of the crate's classification side: nothing here uses `classify`, only `class`,
//! `error` and `fields` and the types of the other peel crates that a record holds.

mod evidence;
mod point;
mod runs;
mod settings;

pub use evidence::{
    ArrestEvidence, CycleCertificate, Evidence, ExponentEvidence, Indication, IndicatorEvidence,
    Look, PeriodEvidence, RecheckEvidence, SpiralEvidence, StabilityEvidence, TransientEvidence,
    Trend,
};
pub use point::{Attractor, ExponentKind, PointError, PointResult, Seeds};
pub use runs::{Fingerprint, StartKind};
pub use settings::ClassifierSettings;

pub(crate) use settings::parse_settings;
