//! JSON Schemas (draft 2020-12) of the files peel reads and writes, printed by
//! `peel schema KIND`: a sweep definition, classifier settings, a `points.jsonl` line and
//! `summary.json`. They are derived from the types (schemars), so they change with them.
//!
//! Every settings field is optional (missing fields take their defaults) and no other field
//! is allowed (the reader refuses unknown ones).

use schemars::generate::SchemaSettings;
use serde_json::Value;

use crate::{ClassifierSettings, PointResult, SweepDefinition, SweepSummary};

/// What `peel schema` can print.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SchemaKind {
    /// A sweep definition file (`peel sweep FILE`).
    Sweep,
    /// A classifier settings file (`--settings FILE`, a definition's `classifier`).
    Settings,
    /// One line of `points.jsonl` (`peel classify --json`).
    Point,
    /// `summary.json`.
    Summary,
}

impl SchemaKind {
    pub const ALL: [SchemaKind; 4] = [
        SchemaKind::Sweep,
        SchemaKind::Settings,
        SchemaKind::Point,
        SchemaKind::Summary,
    ];

    pub fn name(self) -> &'static str {
        match self {
            SchemaKind::Sweep => "sweep",
            SchemaKind::Settings => "settings",
            SchemaKind::Point => "point",
            SchemaKind::Summary => "summary",
        }
    }

    pub fn parse(s: &str) -> Option<SchemaKind> {
        Self::ALL.into_iter().find(|k| k.name() == s)
    }
}

/// The schema of `kind`, with a `$id`-free title naming the file it describes.
pub fn schema(kind: SchemaKind) -> Value {
    let generator = || SchemaSettings::draft2020_12().into_generator();
    let (mut s, title) = match kind {
        SchemaKind::Sweep => (
            generator().into_root_schema_for::<SweepDefinition>(),
            "peel sweep definition",
        ),
        SchemaKind::Settings => (
            generator().into_root_schema_for::<ClassifierSettings>(),
            "peel classifier settings",
        ),
        SchemaKind::Point => (
            generator().into_root_schema_for::<PointResult>(),
            "peel points.jsonl line",
        ),
        SchemaKind::Summary => (
            generator().into_root_schema_for::<SweepSummary>(),
            "peel summary.json",
        ),
    };
    s.insert("title".into(), title.into());
    s.to_value()
}
