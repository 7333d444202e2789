//! Which points each level of a refined sweep evaluates, given the results so far
//! ([`Plan`]).
//!
//! Level 0 is the coarse grid. The cells of level 0 are the grid's cells, at every V; a cell
//! whose corners are not in one region ([`super::same_region`]) is split: its centre and
//! the midpoints of its edges are the next level's points (each once, a midpoint shared by
//! two split cells included), and its four halves are the next level's cells. Level `ℓ + 1`
//! is known once every point of levels `0..=ℓ` has a result, so a plan is a pure function of
//! the definition and the results: the same points whatever ran them, in what order, on
//! how many threads or machines.
//!
//! The plan stops at the first of: a level with points still unclassified
//! ([`Stop::Pending`]), the finest level ([`Stop::Finest`]), a level that splits no cell
//! ([`Stop::Resolved`]), and a level that would take the sweep past `max_points`
//! ([`Stop::MaxPoints`], which keeps whole levels only, so that the result does not depend
//! on an order of cells).

use std::collections::{BTreeSet, HashMap};

use peel_model::Params;
use schemars::JsonSchema;
use serde::Serialize;

use super::lattice::{Cell, Lattice, Node};
use super::rule::splits;
use crate::key::PointKey;
use crate::{PointResult, SweepDefinition};

/// Results by the bits of (velocity, inertia, mass), the first copy of each point.
#[derive(Debug, Default)]
pub struct Known(HashMap<PointKey, PointResult>);

impl Known {
    pub fn new() -> Known {
        Known::default()
    }

    /// Adds `r` unless its point is known already.
    pub fn add(&mut self, r: PointResult) {
        self.0.entry(PointKey::of_record(&r)).or_insert(r);
    }

    pub fn get(&self, key: &PointKey) -> Option<&PointResult> {
        self.0.get(key)
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl FromIterator<PointResult> for Known {
    fn from_iter<T: IntoIterator<Item = PointResult>>(iter: T) -> Self {
        let mut k = Known::new();
        for r in iter {
            k.add(r);
        }
        k
    }
}

/// Why a plan has no level after its last.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Stop {
    /// Some point of the last level has no result yet; the next level depends on it.
    Pending,
    /// The last level is the finest the definition allows.
    Finest,
    /// The last level splits no cell: every cell's corners agree.
    Resolved,
    /// The next level would take the sweep past `max_points`.
    MaxPoints,
}

/// What `summary.json` says of a refined sweep (its `refine` key).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct RefineSummary {
    /// The levels of the definition (after the coarse grid, level 0).
    pub levels: u32,
    /// Points of each level planned, level 0 first.
    pub points_per_level: Vec<usize>,
    /// Why no further level was planned.
    pub stop: Stop,
    /// For `max_points`: the points the refused level would have added.
    pub refused: usize,
    /// Points of a full grid at the finest spacing, every V.
    pub full_grid_points: u64,
    /// The points planned over `full_grid_points`.
    pub fraction_of_full_grid: f64,
}

/// The levels of a refined sweep as far as the results determine them.
#[derive(Debug, Clone)]
pub struct Plan {
    pub lattice: Lattice,
    /// The points of each level, sorted by (V, I, m).
    pub levels: Vec<Vec<Node>>,
    pub stop: Stop,
    /// For [`Stop::MaxPoints`]: the points the refused level would have added.
    pub refused: usize,
}

impl Plan {
    /// The plan of `def` given the results in `known`.
    pub fn new(def: &SweepDefinition, known: &Known) -> Plan {
        let lattice = Lattice::of(def);
        let max_points = def.refine.as_ref().and_then(|r| r.max_points);
        let nv = lattice.velocities().len();
        let level0: Vec<Node> = (0..nv).flat_map(|v| lattice.coarse_nodes(v)).collect();
        let mut cells: Vec<Cell> = (0..nv).flat_map(|v| lattice.coarse_cells(v)).collect();
        let mut plan = Plan {
            levels: vec![level0],
            stop: Stop::Finest,
            refused: 0,
            lattice,
        };
        let mut total = plan.levels[0].len();
        loop {
            let last = plan.levels.last().expect("level 0");
            if last
                .iter()
                .any(|n| known.get(&plan.lattice.key(n)).is_none())
            {
                plan.stop = Stop::Pending;
                return plan;
            }
            if plan.levels.len() as u32 > plan.lattice.levels {
                plan.stop = Stop::Finest;
                return plan;
            }
            let split: Vec<Cell> = cells
                .into_iter()
                .filter(|c| splits(&c.corners().map(|n| known.get(&plan.lattice.key(&n)))))
                .collect();
            let new: BTreeSet<Node> = split.iter().flat_map(|c| c.midpoints()).collect();
            if new.is_empty() {
                plan.stop = Stop::Resolved;
                return plan;
            }
            if max_points.is_some_and(|max| total + new.len() > max) {
                plan.stop = Stop::MaxPoints;
                plan.refused = new.len();
                return plan;
            }
            total += new.len();
            plan.levels.push(new.into_iter().collect());
            cells = split.iter().flat_map(|c| c.children()).collect();
        }
    }

    /// The level whose points are being classified, if some have no result yet.
    pub fn pending_level(&self) -> Option<usize> {
        (self.stop == Stop::Pending).then(|| self.levels.len() - 1)
    }

    /// The points of `level`, sorted by (V, I, m).
    pub fn points(&self, level: usize) -> Vec<Params> {
        self.levels
            .get(level)
            .map(|l| l.iter().map(|n| self.lattice.params(n)).collect())
            .unwrap_or_default()
    }

    /// The points of every level planned.
    pub fn all_points(&self) -> Vec<Params> {
        (0..self.levels.len())
            .flat_map(|l| self.points(l))
            .collect()
    }

    /// Points of all levels planned.
    pub fn len(&self) -> usize {
        self.levels.iter().map(Vec::len).sum()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The shard (`0..count`) of each of [`Plan::all_points`]: each level dealt on its own,
    /// as the shards run it.
    pub fn assign(&self, count: usize) -> Vec<usize> {
        (0..self.levels.len())
            .flat_map(|l| crate::shard::assign(&self.points(l), count))
            .collect()
    }

    /// The level of each of [`Plan::all_points`].
    pub fn level_of_each(&self) -> Vec<usize> {
        self.levels
            .iter()
            .enumerate()
            .flat_map(|(l, pts)| std::iter::repeat_n(l, pts.len()))
            .collect()
    }

    /// What `summary.json` says of the refinement.
    pub fn summary(&self) -> RefineSummary {
        let full = self.lattice.full_grid_points();
        RefineSummary {
            levels: self.lattice.levels,
            points_per_level: self.levels.iter().map(Vec::len).collect(),
            stop: self.stop,
            refused: self.refused,
            full_grid_points: full,
            fraction_of_full_grid: self.len() as f64 / full.max(1) as f64,
        }
    }
}
