//! Telling attractors apart: a [`Survey`] that sorts the runs from several starts into the
//! attractors they reached, by their [`Fingerprint`]s (of the trajectory once its transient
//! is over): a run whose fingerprint agrees with an attractor's first one
//! ([`Fingerprint::same_attractor`]) reached it.
//!
//! Nothing here is specific to the tape: the classifier builds fingerprints from its
//! transient windows (`windows::fingerprint`), the tests from planar flows whose basins are
//! known in closed form.

use crate::record::Fingerprint;

/// Where a run's fingerprint was placed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Placed {
    /// The attractor of this index, already seen.
    Known(usize),
    /// A new attractor, given this index.
    New(usize),
}

/// The attractors found so far, each with its first fingerprint and the starts that reached
/// it, in the order they were found.
#[derive(Debug, Clone)]
pub struct Survey {
    rel: f64,
    z: f64,
    found: Vec<(Fingerprint, Vec<usize>)>,
}

impl Survey {
    pub fn new(rel: f64, z: f64) -> Self {
        Survey {
            rel,
            z,
            found: vec![],
        }
    }

    /// Place the run of start `start` by its fingerprint: the first known attractor it
    /// matches, or a new one.
    pub fn place(&mut self, fp: Fingerprint, start: usize) -> Placed {
        let (rel, z) = (self.rel, self.z);
        match self
            .found
            .iter()
            .position(|(f, _)| f.same_attractor(&fp, rel, z))
        {
            Some(i) => {
                self.found[i].1.push(start);
                Placed::Known(i)
            }
            None => {
                self.found.push((fp, vec![start]));
                Placed::New(self.found.len() - 1)
            }
        }
    }

    /// Count start `start` for attractor `i` after all (a later test merged them).
    pub fn merge_into(&mut self, i: usize, start: usize) {
        self.found[i].1.push(start);
    }

    /// Forget the most recently found attractor (it was merged into another).
    pub fn drop_last(&mut self) {
        self.found.pop();
    }

    pub fn len(&self) -> usize {
        self.found.len()
    }

    pub fn is_empty(&self) -> bool {
        self.found.is_empty()
    }

    /// The starts that reached attractor `i`.
    pub fn starts(&self, i: usize) -> &[usize] {
        &self.found[i].1
    }

    pub fn fingerprint(&self, i: usize) -> &Fingerprint {
        &self.found[i].0
    }

    /// The fraction of all placed starts that reached each attractor.
    pub fn fractions(&self) -> Vec<f64> {
        let total: usize = self.found.iter().map(|f| f.1.len()).sum();
        self.found
            .iter()
            .map(|f| f.1.len() as f64 / total.max(1) as f64)
            .collect()
    }
}
