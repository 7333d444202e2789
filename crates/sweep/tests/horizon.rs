//! A non-periodic verdict must not be an artefact of where the measurement was cut off: every
//! point of the committed paper grid (`results/paper-fig5`) whose class rests on Lyapunov
//! exponents (quasi-periodic, marginally chaotic, chaotic, undecided) is classified again with
//! `lyap_max_s` doubled, which adds a horizon and a look (so also a larger z at every look), and
//! must keep its class. Long: an hour or more on 2 cores, `#[ignore]`d; run by
//! `just test-horizon` (`cargo test --profile ci -p peel-sweep --test horizon -- --ignored
//! --nocapture`), which prints each point's two verdicts.

use std::path::Path;

use peel_model::Params;
use peel_sweep::store::{read_points, POINTS_FILE};
use peel_sweep::{classify, Class, ClassifierSettings};
use rayon::prelude::*;

fn rests_on_exponents(c: Class) -> bool {
    matches!(
        c,
        Class::QuasiPeriodic | Class::MarginallyChaotic | Class::Chaotic | Class::Undecided
    )
}

#[test]
#[ignore = "long: an hour or more; run by `just test-horizon`"]
fn doubling_the_longest_measurement_changes_no_verdict_of_the_grid() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../results/paper-fig5");
    let points = read_points(&dir.join(POINTS_FILE)).unwrap();
    let chosen: Vec<_> = points
        .into_iter()
        .filter(|p| rests_on_exponents(p.class))
        .collect();
    assert!(!chosen.is_empty(), "the grid has non-periodic verdicts");
    let again: Vec<_> = chosen
        .par_iter()
        .map(|p| {
            let s = ClassifierSettings {
                lyap_max_s: 2.0 * p.settings.lyap_max_s,
                wall_budget_s: 2.0 * p.settings.wall_budget_s,
                ..p.settings.clone()
            };
            classify(&Params::new(p.inertia, p.mass, p.velocity).unwrap(), &s)
        })
        .collect();
    let mut changed = Vec::new();
    for (p, q) in chosen.iter().zip(&again) {
        eprintln!(
            "({:e}, {:e}, {}): {:?} over {:.0} s -> {:?} over {:.0} s; exponents {:?} -> {:?}",
            p.inertia,
            p.mass,
            p.velocity,
            p.class,
            p.t_measured,
            q.class,
            q.t_measured,
            p.exponents,
            q.exponents
        );
        if p.class != q.class {
            changed.push((p.inertia, p.mass, p.velocity, p.class, q.class));
        }
    }
    assert!(changed.is_empty(), "verdicts changed: {changed:?}");
}
