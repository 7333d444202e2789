//! Continuation along one parameter: the values walked in order, up and then down, each
//! point started from the state the previous one ended at, so that an attractor is followed
//! for as long as it exists and hysteresis shows (the up and down legs disagree over an
//! interval of coexistence).
//!
//! The walk is a function of its steps and its first seed alone, so it is deterministic; it
//! can be resumed at any step from the state the step before it ended at (the caller keeps
//! the states, e.g. in each record's `final_state`). Each leg starts at the system's default
//! start (the down leg at the top value), so the two legs are independent and run in
//! parallel; both have a point at every value.
//!
//! A continuation sweep's lines ([`lines`]) walk the same way with the classifier, each
//! point's record merged from its two legs.

pub(crate) mod lines;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The direction a step of the walk goes in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Leg {
    Up,
    Down,
}

impl Leg {
    pub fn as_str(self) -> &'static str {
        match self {
            Leg::Up => "up",
            Leg::Down => "down",
        }
    }
}

/// One step: the `index`-th value (in ascending order) on `leg`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    pub index: usize,
    pub leg: Leg,
    pub value: f64,
}

/// The legs over `values` (sorted ascending here): up, and with `both_ways` down. Each leg
/// starts afresh (at its system's default start), so the legs can run in parallel.
pub fn legs(values: &[f64], both_ways: bool) -> Vec<Vec<Step>> {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let leg = |leg, order: &mut dyn Iterator<Item = (usize, &f64)>| -> Vec<Step> {
        order
            .map(|(index, &value)| Step { index, leg, value })
            .collect()
    };
    let mut out = vec![leg(Leg::Up, &mut v.iter().enumerate())];
    if both_ways {
        out.push(leg(Leg::Down, &mut v.iter().enumerate().rev()));
    }
    out
}

/// Walk `steps[from..]`, step `i` seeded by the state step `i − 1` ended at (`seed` for the
/// first walked). `at` does a step's work (and keeps its result) and returns its end state.
/// The last end state is returned.
pub fn walk<S, E>(
    steps: &[Step],
    from: usize,
    mut seed: Option<S>,
    mut at: impl FnMut(&Step, Option<&S>) -> Result<S, E>,
) -> Result<Option<S>, E> {
    for st in steps.iter().skip(from) {
        seed = Some(at(st, seed.as_ref())?);
    }
    Ok(seed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn up_then_down_over_every_value() {
        let l = legs(&[0.3, 0.1, 0.2], true);
        let v: Vec<Vec<(Leg, f64)>> = l
            .iter()
            .map(|l| l.iter().map(|s| (s.leg, s.value)).collect())
            .collect();
        assert_eq!(
            v,
            [
                vec![(Leg::Up, 0.1), (Leg::Up, 0.2), (Leg::Up, 0.3)],
                vec![(Leg::Down, 0.3), (Leg::Down, 0.2), (Leg::Down, 0.1)]
            ]
        );
        assert_eq!(legs(&[0.3, 0.1], false).len(), 1);
        // Each step sees the state the one before it ended at; a resumed walk the same.
        let mut seen = vec![];
        let end = walk(&l[1], 1, Some(10), |st, seed| {
            seen.push((st.index, seed.copied()));
            Ok::<_, ()>(st.index * 100)
        })
        .unwrap();
        assert_eq!(seen, [(1, Some(10)), (0, Some(100))]);
        assert_eq!(end, Some(0));
    }
}
