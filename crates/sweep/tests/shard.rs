//! The shard partition: every point in exactly one shard, sizes within one point, the
//! expected cost spread, and the same partition every time.

use std::collections::HashSet;
use std::path::Path;

use peel_sweep::shard::{assign, expected_cost, shard_points};
use peel_sweep::{Shard, SweepDefinition};

fn definition(name: &str) -> SweepDefinition {
    SweepDefinition::from_file(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../sweeps")
            .join(name),
    )
    .unwrap()
}

fn key(p: &peel_model::Params) -> (u64, u64, u64) {
    (p.velocity.to_bits(), p.inertia.to_bits(), p.mass.to_bits())
}

#[test]
fn every_point_in_exactly_one_shard_and_sizes_within_one() {
    for file in ["quick.json", "paper-fig5.json", "overnight.json"] {
        let def = definition(file);
        let all: HashSet<_> = def.points().iter().map(key).collect();
        for n in [1, 2, 3, 4, 7, 16] {
            let mut seen = HashSet::new();
            let mut sizes = Vec::new();
            for i in 0..n {
                let pts = shard_points(&def, Shard::new(i, n).unwrap());
                sizes.push(pts.len());
                for p in &pts {
                    assert!(seen.insert(key(p)), "{file} {n}: a point in two shards");
                }
            }
            assert_eq!(seen, all, "{file} {n}: every point in some shard");
            let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
            assert!(hi - lo <= 1, "{file} {n}: sizes {sizes:?}");
        }
    }
}

#[test]
fn expensive_points_are_spread_and_the_partition_is_fixed() {
    let def = definition("paper-fig5.json");
    let pts = def.points();
    // The m = 1e-4 points (cost 1e4) are the expensive ones: 16 of them, 4 per shard.
    let owner = assign(&pts, 4);
    for s in 0..4 {
        let heavy = pts
            .iter()
            .zip(&owner)
            .filter(|(p, &o)| o == s && p.mass == 1e-4)
            .count();
        assert_eq!(heavy, 4, "shard {s}");
        let cost: f64 = pts
            .iter()
            .zip(&owner)
            .filter(|(_, &o)| o == s)
            .map(|(p, _)| expected_cost(p))
            .sum();
        let total: f64 = pts.iter().map(expected_cost).sum();
        assert!(
            (cost / total - 0.25).abs() < 0.01,
            "shard {s}: {}",
            cost / total
        );
    }
    assert_eq!(owner, assign(&pts, 4), "deterministic");
    // Stable points (V outside the Hopf window) are cheap.
    let stable = peel_model::Params::new(1e-2, 1e-4, 6.0).unwrap();
    let unstable = peel_model::Params::new(1e-2, 1e-4, 1.0).unwrap();
    assert!(expected_cost(&stable) < expected_cost(&unstable));
}
