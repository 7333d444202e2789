//! Interior shooting nodes where a segment amplifies its own errors.
//!
//! A segment's landing carries the integration's local errors, each multiplied by the flow
//! Jacobian from where it was made to the landing. Where that gain is large (the slow passage
//! through a Hopf bifurcation of `docs/long-cycle.md`, about e^23 over one slip) the landing
//! is set by the errors, and Newton's residual cannot fall below them. Splitting the segment
//! at interior nodes, fixed-time segments whose end state is a full `N`-vector unknown,
//! bounds every error's gain by that of its own piece. The periodic boundary-value problem
//! is well conditioned where the initial-value problem is not: the growing direction is fixed
//! by the next node, not by the start (the dichotomy argument of Ascher, Mattheij & Russell,
//! *Numerical Solution of Boundary Value Problems for ODEs*, Sect. 4.3 and 6.2; their
//! marching algorithm places the shooting points so that the solution grows by at most a
//! given factor on each interval, Sect. 4.4).
//!
//! Which segments: those whose two runs (`segment.rs`) land further apart than Newton's
//! tolerance, the measured sign that the segment's own errors are amplified beyond what the
//! residual may keep. Where: the gain itself, `M(t_e) M(s)⁻¹`, cannot be formed from the
//! tangent run, whose strongly contracted directions leave `M(s)` singular as computed.
//! Instead the local growth rate `ρ = max(0, max Re λ(J(y)))` is integrated along the run
//! (trapezoidal, over its accepted steps), and a node is put wherever the integral since
//! the last node reaches [`super::ShootingSettings::max_growth`]. This bounds the modal
//! growth of each piece; transient, non-normal growth it does not see.

/// A tangent run's accepted steps, time and state, the start included.
#[derive(Debug, Clone, Default)]
pub(crate) struct Track<const N: usize> {
    pub t: Vec<f64>,
    pub y: Vec<[f64; N]>,
}

impl<const N: usize> Track<N> {
    pub fn push(&mut self, t: f64, y: [f64; N]) {
        self.t.push(t);
        self.y.push(y);
    }
}

/// The indices of `track`'s interior nodes, ascending (module docs): wherever
/// `∫ rate dt` since the last node reaches `max_growth`, at most `max_nodes` of them. A
/// rate that cannot be evaluated counts as 0.
pub(crate) fn cuts<const N: usize>(
    track: &Track<N>,
    rate: impl Fn(&[f64; N]) -> Option<f64>,
    max_growth: f64,
    max_nodes: usize,
) -> Vec<usize> {
    let n = track.t.len();
    let rho: Vec<f64> = track
        .y
        .iter()
        .map(|y| rate(y).map_or(0.0, |r| r.max(0.0)))
        .collect();
    let mut out = Vec::new();
    let mut grown = 0.0;
    // The last step ends at the landing, which is a node already.
    for i in 1..n.saturating_sub(1) {
        grown += 0.5 * (rho[i - 1] + rho[i]) * (track.t[i] - track.t[i - 1]);
        if grown >= max_growth {
            if out.len() == max_nodes {
                break;
            }
            out.push(i);
            grown = 0.0;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rate of 0 before t = 5 and 2 after, over [0, 10]: with a growth of 2 per piece the
    /// nodes lie at t = 6, 7, 8, 9 (the landing at 10 is not one), to a step.
    #[test]
    fn nodes_bound_the_growth_of_each_piece() {
        let mut tr = Track::<1>::default();
        let dt = 0.01;
        for i in 0..=1000 {
            let t = i as f64 * dt;
            tr.push(t, [t]);
        }
        let rate = |y: &[f64; 1]| Some(if y[0] < 5.0 - 1e-9 { -1.0 } else { 2.0 });
        let c = cuts(&tr, rate, 2.0, 100);
        let times: Vec<f64> = c.iter().map(|&i| tr.t[i]).collect();
        assert_eq!(times.len(), 4, "{times:?}");
        for (got, want) in times.iter().zip([6.0, 7.0, 8.0, 9.0]) {
            assert!((got - want).abs() < 1.5 * dt, "{times:?}");
        }
        // The cap keeps the first nodes; a contracting run needs none.
        assert_eq!(cuts(&tr, rate, 2.0, 2).len(), 2);
        assert!(cuts(&tr, |_| Some(-3.0), 1.0, 100).is_empty());
        assert!(cuts(&tr, |_| None, 1.0, 100).is_empty());
    }
}
