//! When a cell is split: the rule on the results at its corners.

use crate::{Class, PointResult};

/// Whether the points of `a` and `b` lie in one region of the phase diagram: the same class,
/// and a class that is a verdict. `undecided` and `failed` say nothing about the region, so
/// they disagree with everything, themselves included, and the cells around them are split.
///
/// The rule sees the whole results, not only the classes, so that a result with several
/// attractors can be compared attractor by attractor when points can have several.
pub fn same_region(a: &PointResult, b: &PointResult) -> bool {
    decided(a.class) && a.class == b.class
}

/// Whether a class is a verdict on the attractor. No wildcard arm: a new class must be
/// placed here when it is added.
fn decided(c: Class) -> bool {
    match c {
        Class::FixedPoint
        | Class::Periodic
        | Class::LongPeriodic
        | Class::QuasiPeriodic
        | Class::MarginallyChaotic
        | Class::Chaotic => true,
        Class::Undecided | Class::Failed => false,
    }
}

/// Whether a cell with these corner results is split: some pair of corners is not in one
/// region (a missing corner counts as disagreeing).
pub fn splits(corners: &[Option<&PointResult>; 4]) -> bool {
    let Some(first) = corners[0] else {
        return true;
    };
    !corners
        .iter()
        .all(|c| c.is_some_and(|c| same_region(first, c)))
}
