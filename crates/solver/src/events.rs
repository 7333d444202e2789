//! Zero crossings of a scalar function of the state, located on the dense output.
//!
//! After each accepted step, [`EventDetector::check`] compares the sign of `g` at the step's
//! ends; a sign change in the wanted direction is refined by the Illinois variant of regula
//! falsi (Dowell & Jarratt 1971) on the continuous solution, to a time tolerance far below
//! the dense output's own error. Two crossings inside one step cancel and are missed: the
//! step sizes of a stick-slip cycle are far shorter than the cycle.

use crate::{Problem, Rodas};

/// Which sign changes count.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// `g` goes from negative to non-negative.
    Rising,
    /// `g` goes from positive to non-positive.
    Falling,
    Either,
}

/// A located crossing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing<const N: usize> {
    pub t: f64,
    pub y: [f64; N],
    /// `g' ` sign: true when rising.
    pub rising: bool,
}

/// Watches `g(y)` along an integration.
#[derive(Debug)]
pub struct EventDetector<G, const N: usize> {
    g: G,
    direction: Direction,
    g_prev: f64,
    t_prev: f64,
    primed: bool,
    /// Refinement stops when the bracket is shorter than this (relative to `max(1, |t|)`).
    pub t_tol_rel: f64,
}

impl<G: Fn(&[f64; N]) -> f64, const N: usize> EventDetector<G, N> {
    pub fn new(g: G, direction: Direction) -> Self {
        EventDetector { g, direction, g_prev: f64::NAN, t_prev: f64::NAN, primed: false, t_tol_rel: 1e-13 }
    }

    /// Start watching from the solver's current state (call after a restart or a jump).
    pub fn prime<P: Problem<N>>(&mut self, s: &Rodas<'_, P, N>) {
        self.g_prev = (self.g)(s.y());
        self.t_prev = s.t();
        self.primed = true;
    }

    /// Check the last accepted step of `s` for a crossing.
    pub fn check<P: Problem<N>>(&mut self, s: &Rodas<'_, P, N>) -> Option<Crossing<N>> {
        if !self.primed || self.t_prev != s.t_prev() {
            // First call, or steps were taken unseen: start from the step's beginning.
            self.g_prev = (self.g)(s.y_prev());
            self.primed = true;
        }
        let g0 = self.g_prev;
        let g1 = (self.g)(s.y());
        self.g_prev = g1;
        self.t_prev = s.t();
        let rising = g0 < 0.0 && g1 >= 0.0;
        let falling = g0 > 0.0 && g1 <= 0.0;
        let wanted = match self.direction {
            Direction::Rising => rising,
            Direction::Falling => falling,
            Direction::Either => rising || falling,
        };
        if !wanted {
            return None;
        }
        let (t, y) = self.refine(s, g0, g1);
        Some(Crossing { t, y, rising })
    }

    fn refine<P: Problem<N>>(&self, s: &Rodas<'_, P, N>, g0: f64, g1: f64) -> (f64, [f64; N]) {
        let (mut a, mut b) = (s.t_prev(), s.t());
        let (mut ga, mut gb) = (g0, g1);
        let tol = self.t_tol_rel * b.abs().max(1.0);
        let mut side = 0i8;
        let mut y = *s.y();
        for _ in 0..100 {
            if (b - a).abs() <= tol {
                break;
            }
            let mut t = (a * gb - b * ga) / (gb - ga);
            if !(t > a && t < b) {
                t = 0.5 * (a + b);
            }
            s.dense_output_into(t, &mut y);
            let gt = (self.g)(&y);
            if gt == 0.0 {
                return (t, y);
            }
            if (gt < 0.0) == (ga < 0.0) {
                a = t;
                ga = gt;
                if side == -1 {
                    gb *= 0.5;
                }
                side = -1;
            } else {
                b = t;
                gb = gt;
                if side == 1 {
                    ga *= 0.5;
                }
                side = 1;
            }
        }
        // The crossing is at the end where g has reached the new sign.
        s.dense_output_into(b, &mut y);
        (b, y)
    }
}
