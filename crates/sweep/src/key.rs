//! A point's identity in every file of a results directory: its (V, I, m) bit for bit.
//!
//! JSON numbers read back to the same bits (serde_json's shortest round-trip form), so a
//! record matches the sweep point it was computed for exactly, never by a tolerance: the
//! points file, a refined sweep's plan, the merge of shards and a continuation's lines all
//! match records to points by this key alone.

use peel_model::Params;

use crate::bifurcation::ParamAxis;
use crate::PointResult;

/// The bits of (velocity, inertia, mass); ordered as the values of a sweep are (V, then I,
/// then m) for positive values, so a sort by key is the file's order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PointKey([u64; 3]);

impl PointKey {
    /// The key of a point.
    pub fn of(p: &Params) -> PointKey {
        Self::from_values(p.inertia, p.mass, p.velocity)
    }

    /// The key of a record's point.
    pub fn of_record(r: &PointResult) -> PointKey {
        Self::from_values(r.inertia, r.mass, r.velocity)
    }

    fn from_values(inertia: f64, mass: f64, velocity: f64) -> PointKey {
        PointKey([velocity.to_bits(), inertia.to_bits(), mass.to_bits()])
    }

    /// The key less its coordinate along `axis`: the identity of the continuation line
    /// through the point.
    pub fn line(&self, axis: ParamAxis) -> [u64; 2] {
        let [v, i, m] = self.0;
        match axis {
            ParamAxis::Inertia => [m, v],
            ParamAxis::Mass => [v, i],
            ParamAxis::Velocity => [i, m],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_match_their_points_and_lines_drop_their_axis() {
        let p = Params::new(1e-2, 1e-4, 4.0).unwrap();
        let q = Params::new(1e-2, 1e-3, 4.0).unwrap();
        let r = PointResult::empty(&p, &crate::ClassifierSettings::default());
        assert_eq!(PointKey::of(&p), PointKey::of_record(&r));
        assert_ne!(PointKey::of(&p), PointKey::of(&q));
        assert_eq!(
            PointKey::of(&p).line(ParamAxis::Mass),
            PointKey::of(&q).line(ParamAxis::Mass)
        );
        assert_ne!(
            PointKey::of(&p).line(ParamAxis::Inertia),
            PointKey::of(&q).line(ParamAxis::Inertia)
        );
    }
}
