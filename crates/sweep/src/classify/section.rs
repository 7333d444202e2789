//! The Poincaré section `v = V` crossed upward (slip onset): the recent section points for
//! period detection and the seeds of Newton's method, and the series of one coordinate for the 0–1 test.

use std::collections::VecDeque;

/// Section points `(α, ω, u)` with the bookkeeping for period detection.
#[derive(Debug, Clone)]
pub struct Section {
    pts: VecDeque<[f64; 3]>,
    times: VecDeque<f64>,
    cap: usize,
    /// Crossings seen in all.
    pub count: usize,
    /// `u` at the crossings, the latest `series_cap` of them (for the 0–1 test).
    series: VecDeque<f64>,
    series_cap: usize,
}

impl Section {
    pub fn new(cap: usize, series_cap: usize) -> Self {
        Section {
            pts: VecDeque::with_capacity(cap),
            times: VecDeque::with_capacity(cap),
            cap,
            count: 0,
            series: VecDeque::new(),
            series_cap,
        }
    }

    pub fn push(&mut self, t: f64, y: &[f64; 4]) {
        if self.pts.len() == self.cap {
            self.pts.pop_front();
            self.times.pop_front();
        }
        self.pts.push_back([y[0], y[1], y[2]]);
        self.times.push_back(t);
        self.count += 1;
        if self.series.len() == self.series_cap {
            self.series.pop_front();
        }
        self.series.push_back(y[2]);
    }

    /// Forget the 0–1 series (a new measurement starts).
    pub fn restart_series(&mut self) {
        self.series.clear();
    }

    pub fn series(&self) -> Vec<f64> {
        self.series.iter().copied().collect()
    }

    /// Mean interval between the buffered crossings (s).
    pub fn mean_interval(&self) -> Option<f64> {
        let n = self.times.len();
        (n >= 2).then(|| (self.times[n - 1] - self.times[0]) / (n - 1) as f64)
    }

    /// Scale per component: the magnitude of the section points plus floors, so that a
    /// relative tolerance means the same on every point of the plane.
    pub fn scales(&self) -> [f64; 3] {
        let mut s: [f64; 3] = [1e-3, 1e-3, 1e-6];
        for p in &self.pts {
            for i in 0..3 {
                s[i] = s[i].max(p[i].abs());
            }
        }
        s
    }

    /// Smallest period `p ≤ max_p` confirmed over the last `max(p, 8)` points.
    pub fn period(&self, max_p: usize, tol: f64) -> Option<usize> {
        let n = self.pts.len();
        let sc = self.scales();
        (1..=max_p).find(|&p| {
            let confirm = p.max(8);
            if n < p + confirm {
                return false;
            }
            (n - confirm..n).all(|i| {
                let (a, b) = (&self.pts[i], &self.pts[i - p]);
                (0..3).all(|c| (a[c] - b[c]).abs() <= tol * sc[c])
            })
        })
    }

    /// The lags `p ≤ max_p` at which the last `max(p, 8)` points lie within `tol` (scaled) of
    /// the points `p` crossings before them, with that distance, by increasing lag: the seeds
    /// of a cycle, not yet a cycle.
    pub fn near_repeats(&self, max_p: usize, tol: f64) -> Vec<(usize, f64)> {
        let n = self.pts.len();
        let sc = self.scales();
        (1..=max_p)
            .filter(|&p| n >= p + p.max(8))
            .map(|p| (p, self.lag_distance(p, &sc)))
            .filter(|&(_, d)| d <= tol)
            .collect()
    }

    /// [`Section::near_repeats`]' distance at lag `p`; `None` when too few points are
    /// buffered.
    pub fn repeat_distance(&self, p: usize) -> Option<f64> {
        (p >= 1 && self.pts.len() >= p + p.max(8)).then(|| self.lag_distance(p, &self.scales()))
    }

    fn lag_distance(&self, p: usize, sc: &[f64; 3]) -> f64 {
        let n = self.pts.len();
        (n - p.max(8)..n)
            .flat_map(|i| (0..3).map(move |c| (i, c)))
            .map(|(i, c)| (self.pts[i][c] - self.pts[i - p][c]).abs() / sc[c])
            .fold(0.0, f64::max)
    }

    /// Lags `p ≤ max_p` at which the section repeats in the median: the median over the last
    /// `max_p` points of the scaled distance between points `p` apart is at most `tol` and
    /// within ten times the best lag's; shortest first. The factor drops coarser repeats of
    /// another kind: at (1e-2, 1e-4, 4) on the NDF consecutive slips of a burst repeat in
    /// the median to 5e-2, the 34-crossing cycle to 2e-3 and four of its periods to 5e-4. For a cycle whose section scatters about it (one crossing in many set by
    /// amplified integration error), where the largest distance says nothing.
    pub fn scattered_repeats(&self, max_p: usize, tol: f64) -> Vec<(usize, f64)> {
        let n = self.pts.len();
        let sc = self.scales();
        let mut out: Vec<(usize, f64)> = (1..=max_p)
            .filter(|&p| n >= p + max_p)
            .map(|p| (p, self.median_distance(p, max_p, &sc)))
            .filter(|&(_, d)| d <= tol)
            .collect();
        let best = out.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
        out.retain(|r| r.1 <= 10.0 * best);
        out
    }

    /// [`Section::scattered_repeats`]' distance at lag `p` over the last `max_p` points;
    /// `None` when too few points are buffered.
    pub fn scattered_distance(&self, p: usize, max_p: usize) -> Option<f64> {
        (p >= 1 && max_p >= 1 && self.pts.len() >= p + max_p)
            .then(|| self.median_distance(p, max_p, &self.scales()))
    }

    fn median_distance(&self, p: usize, max_p: usize, sc: &[f64; 3]) -> f64 {
        let n = self.pts.len();
        let mut d: Vec<f64> = (n - max_p..n)
            .map(|i| {
                (0..3)
                    .map(|c| (self.pts[i][c] - self.pts[i - p][c]).abs() / sc[c])
                    .fold(0.0, f64::max)
            })
            .collect();
        d.sort_by(f64::total_cmp);
        d[d.len() / 2]
    }

    /// Like [`Section::last_period`], but the `p` consecutive crossings among the buffered
    /// ones whose successor `p` on lies nearest the first (scaled, largest component): the
    /// best-closing stretch of a trajectory that scatters about its cycle. Consecutive
    /// crossings of one trajectory are consistent with each other to its tolerance; only the
    /// closure carries the scatter, and Newton's method starts best where it is smallest.
    pub fn closest_period(&self, p: usize, velocity: f64) -> (Vec<[f64; 4]>, Vec<f64>) {
        let n = self.pts.len();
        let sc = self.scales();
        let closure = |i: usize| {
            (0..3)
                .map(|c| (self.pts[i + p][c] - self.pts[i][c]).abs() / sc[c])
                .fold(0.0, f64::max)
        };
        let start = (0..n.saturating_sub(p))
            .min_by(|&a, &b| closure(a).total_cmp(&closure(b)).then(b.cmp(&a)))
            .unwrap_or(0);
        self.stretch(start, p, velocity)
    }

    /// The `p` crossings from index `start` as states on the section `v = velocity`, with the
    /// time from each to the next.
    fn stretch(&self, start: usize, p: usize, velocity: f64) -> (Vec<[f64; 4]>, Vec<f64>) {
        let states = (start..start + p)
            .map(|i| {
                let [a, w, u] = self.pts[i];
                [a, w, u, velocity]
            })
            .collect();
        let durations = (start..start + p)
            .map(|i| self.times[i + 1] - self.times[i])
            .collect();
        (states, durations)
    }

    /// The `p` crossings before the last, as states on the section `v = velocity`, with the
    /// time from each to the next.
    pub fn last_period(&self, p: usize, velocity: f64) -> (Vec<[f64; 4]>, Vec<f64>) {
        self.stretch(self.pts.len() - 1 - p, p, velocity)
    }

    /// The scaled distance of each of the last `n` points to the nearest of `cycle`'s
    /// section points `(α, ω, u, ·)`, oldest first.
    pub fn distances_to(&self, cycle: &[[f64; 4]], n: usize) -> Vec<f64> {
        self.distances_in(cycle, n, &self.scales())
    }

    /// The largest of [`Section::distances_to`] over the last `n` points, in the units
    /// `scale` (fixed by the caller, so that distances at two times compare).
    pub fn largest_distance(&self, cycle: &[[f64; 4]], n: usize, scale: &[f64; 3]) -> f64 {
        self.distances_in(cycle, n, scale)
            .into_iter()
            .fold(0.0, f64::max)
    }

    /// Points buffered.
    pub fn len(&self) -> usize {
        self.pts.len()
    }

    fn distances_in(&self, cycle: &[[f64; 4]], n: usize, sc: &[f64; 3]) -> Vec<f64> {
        let len = self.pts.len();
        (len.saturating_sub(n)..len)
            .map(|i| {
                cycle
                    .iter()
                    .map(|c| {
                        (0..3)
                            .map(|k| (self.pts[i][k] - c[k]).abs() / sc[k])
                            .fold(0.0, f64::max)
                    })
                    .fold(f64::INFINITY, f64::min)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 5-cycle whose first point scatters by up to 5 % (scaled) each period: no repeat in
    /// the largest distance, lag 5 first in the median.
    #[test]
    fn a_cycle_that_scatters_in_one_point_repeats_in_the_median() {
        let mut s = Section::new(100, 10);
        for i in 0..100 {
            let jitter = if i % 5 == 0 {
                0.05 * ((i * 7 % 11) as f64 / 10.0)
            } else {
                0.0
            };
            let x = [1.0 + (i % 5) as f64 + jitter, 1.0, 0.2, 0.0];
            s.push(i as f64, &x);
        }
        assert!(s.near_repeats(20, 1e-3).is_empty());
        let r = s.scattered_repeats(20, 1e-3);
        assert_eq!(
            r.iter().map(|x| x.0).collect::<Vec<_>>(),
            vec![5, 10, 15, 20]
        );
    }

    #[test]
    fn finds_the_smallest_period_and_the_seeds_of_a_cycle() {
        let mut s = Section::new(100, 10);
        for i in 0..40 {
            let x = [0.1 * (i % 3) as f64, 1.0, 0.2 + 0.01 * (i % 3) as f64, 0.0];
            s.push(i as f64 * 0.5, &x);
        }
        assert_eq!(s.period(10, 1e-9), Some(3));
        assert_eq!(s.near_repeats(10, 1e-9), vec![(3, 0.0), (6, 0.0), (9, 0.0)]);
        assert_eq!(
            s.scattered_repeats(10, 1e-9),
            vec![(3, 0.0), (6, 0.0), (9, 0.0)]
        );
        assert_eq!(s.count, 40);
        assert_eq!(s.series().len(), 10);
        assert!((s.mean_interval().unwrap() - 0.5).abs() < 1e-12);
        assert_eq!(s.closest_period(3, 4.0), s.last_period(3, 4.0));
        let (states, durations) = s.last_period(3, 4.0);
        assert_eq!(states.len(), 3);
        assert_eq!(
            states[2],
            [0.1 * 2.0, 1.0, 0.2 + 0.01 * 2.0, 4.0],
            "the crossing before the last"
        );
        assert!(durations.iter().all(|d| (d - 0.5).abs() < 1e-12));
        assert_eq!(s.distances_to(&states, 3), vec![0.0; 3]);
        // A drift, however slow, is no period at a tolerance below it.
        let mut s = Section::new(100, 10);
        for i in 0..40 {
            s.push(i as f64, &[1.0 + 1e-4 * i as f64, 1.0, 0.2, 0.0]);
        }
        assert_eq!(s.period(10, 1e-5), None);
    }
}
