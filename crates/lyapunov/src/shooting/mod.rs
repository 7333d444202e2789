//! Periodic orbits solved for, not waited for: Newton's method on the Poincaré map, by
//! multiple shooting across the section crossings.
//!
//! A cycle that crosses the section `Σ = {y_k = c}` (in the given direction) `p` times per
//! period is a fixed point of the `p`-th return map. With the crossings `x_0 … x_{m−1}` of
//! one period as unknowns (one segment each, or a few crossings per segment) and `P_j` the
//! map from `x_j` to the end of segment `j`, the cycle solves the block-cyclic system
//!
//! ```text
//! R_j(x) = P_j(x_j) − x_{(j+1) mod m} = 0,        j = 0 … m−1,
//! ```
//!
//! in the `N − 1` coordinates other than `k` (on `Σ`, `y_k = c` is fixed, so no phase
//! condition is needed: the section is one). Newton's step solves
//!
//! ```text
//! DP_j δ_j − δ_{j+1} = −R_j
//! ```
//!
//! with `DP_j` the projected flow Jacobian of the segment (`segment.rs`), the whole system at
//! once by LU with partial pivoting (faer), in coordinates scaled by the caller's `scale`.
//! Multiple shooting keeps each `DP_j` the Jacobian of a short stretch of orbit, where single
//! shooting's product of `p` of them can have entries far beyond the precision of its own
//! computation (Ascher, Mattheij & Russell, *Numerical Solution of Boundary Value Problems*,
//! Sect. 4.3; Doedel, *Lecture notes on numerical analysis of nonlinear equations*, on
//! shooting for periodic solutions; Sánchez & Net, Int. J. Bifurcation Chaos 20 (2010) 43, for
//! the same system solved matrix-free). A step that does not reduce the residual is halved
//! (at most [`ShootingSettings::max_halvings`] times).
//!
//! A segment may also be split at interior nodes (`nodes.rs`, opt-in through
//! [`ShootingSettings::max_growth`]): fixed-time segments whose end states are full
//! `N`-vector unknowns, with `R_j = φ_{τ_j}(x_j) − x_{j+1}` and the flow Jacobian `M_j` as
//! their block (`system.rs`). [`seed_condition`] gives the condition number of the system a
//! layout makes.
//!
//! The converged cycle's certificate ([`Cycle`]):
//! - the residual `max_j |R_j|/scale` and its history (quadratic fall, then the floor that the
//!   integration's own error sets);
//! - the period `T = Σ_j T_j`;
//! - the non-trivial multipliers, eigenvalues of the Poincaré map's Jacobian
//!   `DP_{m−1} ⋯ DP_0` (on `Σ`, `N − 1` of them);
//! - the Floquet analysis of the full monodromy `M_{m−1} ⋯ M_0` ([`Floquet`]): its trivial
//!   multiplier's distance from 1 measures the tangent runs' error along the flow, large
//!   where a segment's tangent run ends off its located crossing; the exponents come from
//!   the Poincaré multipliers ([`Cycle::exponents`]), which project that error out;
//! - `mismatch`: how far the tangent run's end lies from the located crossing, per segment
//!   (the two runs take different steps), the residual's own noise floor.

mod nodes;
mod segment;
mod system;

use peel_solver::events::Direction;
use peel_solver::{JacobianDerivative, RodasConfig, Stats};
use serde::{Deserialize, Serialize};

use crate::floquet::analyse;
use crate::monodromy::Monodromy;
use crate::{Floquet, LyapunovError};
use nodes::{cuts, Track};
use segment::{crosses, SegmentMap};
use system::{condition, maps, newton_step, residual, End, Layout};

/// The section `y_index = value`, crossed in `direction`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoordinateSection {
    pub index: usize,
    pub value: f64,
    pub direction: Direction,
}

/// How hard Newton's method works.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShootingSettings {
    /// Converged when the scaled residual is at most this.
    pub tol: f64,
    pub max_iterations: usize,
    /// Halvings of a step that does not reduce the residual.
    pub max_halvings: usize,
    /// Each segment may take up to this many times its seed's duration (and at least
    /// `t_min`) to reach its crossings.
    pub time_factor: f64,
    pub t_min: f64,
    /// In a segment whose two runs land further apart than `split_mismatch`, an interior
    /// node wherever `∫ max(0, max Re λ(J)) dt` since the last reaches this (`nodes.rs`),
    /// e.g. 3 for a modal gain of at most e³ ≈ 20 per piece. Infinite (the default): no
    /// interior nodes, one node per crossing. Off by default because on the one cycle
    /// that needs it, the delayed Hopf exit, the nodes make Newton's matrix singular as
    /// computed (docs/long-cycle.md).
    #[serde(default = "default_max_growth")]
    pub max_growth: f64,
    /// A segment's runs must land further apart than this for nodes to be put in it; `None`
    /// for `tol`.
    #[serde(default)]
    pub split_mismatch: Option<f64>,
    /// At most this many interior nodes per seed segment.
    #[serde(default = "default_max_nodes")]
    pub max_nodes: usize,
}

fn default_max_growth() -> f64 {
    f64::INFINITY
}

fn default_max_nodes() -> usize {
    200
}

impl Default for ShootingSettings {
    fn default() -> Self {
        ShootingSettings {
            tol: 1e-9,
            max_iterations: 12,
            max_halvings: 6,
            time_factor: 4.0,
            t_min: 1.0,
            max_growth: default_max_growth(),
            split_mismatch: None,
            max_nodes: default_max_nodes(),
        }
    }
}

/// A periodic orbit and its certificate (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Cycle<const N: usize> {
    /// Whether the residual reached [`ShootingSettings::tol`].
    pub converged: bool,
    /// The scaled residual after each iteration, the seed's first.
    pub residuals: Vec<f64>,
    /// Section crossings per period: the least lag at which the converged points repeat.
    pub crossings: usize,
    pub period: f64,
    /// The crossings of one period, from `points[0]`, and the time from each to the next.
    pub points: Vec<[f64; N]>,
    pub durations: Vec<f64>,
    /// The non-trivial multipliers `(re, im)` by descending modulus.
    pub multipliers: Vec<(f64, f64)>,
    pub floquet: Floquet,
    /// The largest scaled distance between a segment's tangent run and its located crossing,
    /// off the section's coordinate (along it the distance is the located crossing's time
    /// error times the speed across the section, not an error of the orbit).
    pub mismatch: f64,
    /// Interior nodes added where a segment amplified its own errors beyond
    /// Newton's tolerance (`nodes.rs`); 0 for one node per crossing.
    pub interior_nodes: usize,
    pub stats: Stats,
}

impl<const N: usize> Cycle<N> {
    /// The modulus of the leading non-trivial multiplier.
    pub fn leading_modulus(&self) -> f64 {
        self.multipliers
            .first()
            .map_or(0.0, |&(re, im)| re.hypot(im))
    }

    /// Stable as computed: the residual converged and every non-trivial multiplier lies
    /// below `1 − margin` in modulus. The margin is the caller's estimate of the multipliers'
    /// error, e.g. their change between two tolerances; the full monodromy's trivial
    /// multiplier is no such estimate where a segment's tangent run ends off its located
    /// crossing (`mismatch`): its `f` at the end then belongs to another point, an error
    /// the Poincaré map's projection removes.
    pub fn is_stable(&self, margin: f64) -> bool {
        self.converged && self.leading_modulus() < 1.0 - margin
    }

    /// The Floquet exponents from the Poincaré map's multipliers, descending: `ln|μ_i| / T`
    /// beside the trivial exponent, exactly 0. With each, whether it is resolved: a
    /// multiplier below the monodromy's resolution gives only an upper bound, the
    /// resolution's own `ln / T`.
    pub fn exponents(&self) -> Vec<(f64, bool)> {
        let res = self.floquet.resolution;
        let mut ex: Vec<(f64, bool)> = vec![(0.0, true)];
        ex.extend(self.multipliers.iter().map(|&(re, im)| {
            let m = re.hypot(im);
            if m >= res {
                (m.ln() / self.period, true)
            } else {
                (res.ln() / self.period, false)
            }
        }));
        ex.sort_by(|a, b| b.0.total_cmp(&a.0));
        ex
    }

    /// The largest change of the multipliers' moduli from `other`'s (the same cycle at
    /// another tolerance), by rank.
    pub fn multiplier_change(&self, other: &Cycle<N>) -> f64 {
        let m = |c: &(f64, f64)| c.0.hypot(c.1);
        self.multipliers
            .iter()
            .zip(&other.multipliers)
            .map(|(a, b)| (m(a) - m(b)).abs())
            .fold(0.0, f64::max)
    }
}

/// The least lag `q | m` at which the points repeat within `tol` (scaled).
fn least_lag<const N: usize>(xs: &[[f64; N]], scale: &[f64; N], tol: f64) -> usize {
    let m = xs.len();
    (1..m)
        .filter(|&q| m.is_multiple_of(q))
        .find(|&q| {
            (0..m).all(|j| {
                let (a, b) = (&xs[j], &xs[(j + q) % m]);
                (0..N).all(|i| (a[i] - b[i]).abs() <= tol * scale[i])
            })
        })
        .unwrap_or(m)
}

fn mat_mul<const N: usize>(a: &[[f64; N]; N], b: &[[f64; N]; N]) -> [[f64; N]; N] {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..N).map(|l| a[i][l] * b[l][j]).sum()))
}

/// The certificate of the cycle through `xs` (module docs), one period of `q` segments.
fn certify<const N: usize>(
    layout: &Layout,
    segs: &[SegmentMap<N>],
    tangent_rtol: f64,
) -> Result<(Vec<(f64, f64)>, Floquet), LyapunovError> {
    let k = layout.k;
    let id: [[f64; N]; N] = std::array::from_fn(|i| std::array::from_fn(|j| (i == j) as u8 as f64));
    let (mut dp, mut mono) = (id, id);
    for (j, s) in segs.iter().enumerate() {
        dp = mat_mul(&layout.jacobian(j, s), &dp);
        mono = mat_mul(&s.m, &mono);
    }
    let free: Vec<usize> = (0..N).filter(|&i| i != k).collect();
    let red = faer::Mat::<f64>::from_fn(free.len(), free.len(), |r, c| dp[free[r]][free[c]]);
    let ev = red
        .eigenvalues()
        .map_err(|e| LyapunovError::InvalidSettings {
            field: "shooting",
            reason: format!("eigenvalues of the Poincaré map failed: {e:?}"),
        })?;
    let mut mult: Vec<(f64, f64)> = ev.iter().map(|z| (z.re, z.im)).collect();
    mult.sort_by(|a, b| b.0.hypot(b.1).total_cmp(&a.0.hypot(a.1)));
    let full = Monodromy {
        period: segs.iter().map(|s| s.duration).sum(),
        m: mono,
        f0: segs[0].f_start,
        f_end: segs[segs.len() - 1].f_end,
        trace_integral: segs.iter().map(|s| s.trace_integral).sum(),
        closure: 0.0,
        stats: Stats::default(),
    };
    Ok((mult, analyse(&full, tangent_rtol)?))
}

/// Newton's method for the cycle through the seeds `xs` (consecutive crossings of the
/// section, e.g. from a trajectory's near-repeat; each projected onto the section), one
/// segment per seed, `durations` the seeds' times to the next seed (for the time limits).
/// `scale` sets the units of the residual per component.
pub fn shoot<P: JacobianDerivative<N>, const N: usize>(
    problem: &P,
    cfg: &RodasConfig,
    section: &CoordinateSection,
    seeds: &[[f64; N]],
    durations: &[f64],
    scale: &[f64; N],
    settings: &ShootingSettings,
) -> Result<Cycle<N>, LyapunovError> {
    let k = section.index;
    let mut stats = Stats::default();
    let (layout, mut xs, mut segs) = start(
        problem, cfg, section, seeds, durations, scale, settings, &mut stats,
    )?;
    let on_section = |xs: &[[f64; N]]| {
        (0..xs.len()).all(|j| !layout.on_section(j) || crosses(problem, section, &xs[j]))
    };
    let mut r = residual(&layout, &xs, &segs, scale);
    let mut residuals = vec![r];
    for _ in 0..settings.max_iterations {
        if r <= settings.tol {
            break;
        }
        let Some(dx) = newton_step(&layout, &xs, &segs, scale) else {
            break;
        };
        let mut lambda = 1.0;
        let mut taken = None;
        for _ in 0..=settings.max_halvings {
            let trial: Vec<[f64; N]> = xs
                .iter()
                .zip(&dx)
                .map(|(x, d)| std::array::from_fn(|i| x[i] + lambda * d[i]))
                .collect();
            if on_section(&trial) {
                if let Ok(ts) = maps(problem, cfg, section, &layout, &trial, &mut stats, None) {
                    let rt = residual(&layout, &trial, &ts, scale);
                    if rt < r {
                        taken = Some((trial, ts, rt));
                        break;
                    }
                }
            }
            lambda *= 0.5;
        }
        let Some((trial, ts, rt)) = taken else {
            break;
        };
        (xs, segs, r) = (trial, ts, rt);
        residuals.push(r);
    }
    let converged = r <= settings.tol;
    // The crossings, and the time from each to the next over the segments between them.
    let sec: Vec<usize> = (0..xs.len()).filter(|&j| layout.on_section(j)).collect();
    let points: Vec<[f64; N]> = sec.iter().map(|&j| xs[j]).collect();
    let q = least_lag(&points, scale, 1e3 * settings.tol.max(r));
    let upto = sec.get(q).copied().unwrap_or(xs.len());
    let durations: Vec<f64> = (0..q)
        .map(|c| {
            let end = sec.get(c + 1).copied().unwrap_or(xs.len());
            segs[sec[c]..end].iter().map(|s| s.duration).sum()
        })
        .collect();
    let (mult, floquet) = certify(&layout, &segs[..upto], cfg.common.tangent_rtol)?;
    let mismatch = segs
        .iter()
        .flat_map(|s| {
            (0..N)
                .filter(move |&i| i != k)
                .map(move |i| s.mismatch[i] / scale[i])
        })
        .fold(0.0, f64::max);
    Ok(Cycle {
        converged,
        residuals,
        crossings: q,
        period: floquet.period,
        points: points[..q].to_vec(),
        durations,
        multipliers: mult,
        floquet,
        mismatch,
        interior_nodes: layout.interior_nodes(),
        stats,
    })
}

/// A layout, its nodes and their segments' maps.
type Start<const N: usize> = (Layout, Vec<[f64; N]>, Vec<SegmentMap<N>>);

/// The seeds checked and put on the section, the layout (with interior nodes where
/// [`ShootingSettings::max_growth`] asks for them) and its segments' maps.
#[allow(clippy::too_many_arguments)]
fn start<P: JacobianDerivative<N>, const N: usize>(
    problem: &P,
    cfg: &RodasConfig,
    section: &CoordinateSection,
    seeds: &[[f64; N]],
    durations: &[f64],
    scale: &[f64; N],
    settings: &ShootingSettings,
    stats: &mut Stats,
) -> Result<Start<N>, LyapunovError> {
    let k = section.index;
    if seeds.is_empty() || seeds.len() != durations.len() || k >= N {
        return Err(LyapunovError::InvalidSettings {
            field: "seeds",
            reason: format!(
                "need one duration per seed and a section index below {N} (got {} seeds, {} \
                 durations, index {k})",
                seeds.len(),
                durations.len()
            ),
        });
    }
    let mut xs: Vec<[f64; N]> = seeds.to_vec();
    for x in &mut xs {
        x[k] = section.value;
    }
    if !xs.iter().all(|x| crosses(problem, section, x)) {
        return Err(LyapunovError::InvalidSettings {
            field: "seeds",
            reason: "a seed does not cross the section in the wanted direction".into(),
        });
    }
    let layout = Layout {
        ends: durations
            .iter()
            .map(|d| End::Crossing {
                t_max: (settings.time_factor * d).max(settings.t_min),
            })
            .collect(),
        k,
    };
    if !settings.max_growth.is_finite() {
        let segs = maps(problem, cfg, section, &layout, &xs, stats, None)?;
        return Ok((layout, xs, segs));
    }
    let mut tracks = vec![Track::default(); xs.len()];
    let segs = maps(
        problem,
        cfg,
        section,
        &layout,
        &xs,
        stats,
        Some(&mut tracks),
    )?;
    match split(problem, &layout, &xs, &segs, &tracks, scale, settings) {
        Some((layout, xs)) => {
            let segs = maps(problem, cfg, section, &layout, &xs, stats, None)?;
            Ok((layout, xs, segs))
        }
        None => Ok((layout, xs, segs)),
    }
}

/// The interior nodes and the 2-norm condition number of Newton's first matrix for the
/// seeds, as [`shoot`] would set them up: how well the shooting system determines its
/// unknowns (`examples/shoot_nodes.rs`, docs/long-cycle.md).
pub fn seed_condition<P: JacobianDerivative<N>, const N: usize>(
    problem: &P,
    cfg: &RodasConfig,
    section: &CoordinateSection,
    seeds: &[[f64; N]],
    durations: &[f64],
    scale: &[f64; N],
    settings: &ShootingSettings,
) -> Result<(usize, f64), LyapunovError> {
    let mut stats = Stats::default();
    let (layout, xs, segs) = start(
        problem, cfg, section, seeds, durations, scale, settings, &mut stats,
    )?;
    Ok((
        layout.interior_nodes(),
        condition(&layout, &xs, &segs, scale),
    ))
}

/// The layout with interior nodes in each seed segment whose two runs land further apart
/// than Newton's tolerance (`nodes.rs`), and the nodes' states from the tangent runs;
/// `None` where no segment needs one.
fn split<P: JacobianDerivative<N>, const N: usize>(
    problem: &P,
    layout: &Layout,
    xs: &[[f64; N]],
    segs: &[SegmentMap<N>],
    tracks: &[Track<N>],
    scale: &[f64; N],
    settings: &ShootingSettings,
) -> Option<(Layout, Vec<[f64; N]>)> {
    let k = layout.k;
    let rate = |y: &[f64; N]| {
        let mut jac = [[0.0; N]; N];
        problem.jacobian_inplace(y, &mut jac).ok()?;
        let ev = faer::Mat::<f64>::from_fn(N, N, |i, j| jac[i][j])
            .eigenvalues()
            .ok()?;
        Some(ev.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max))
    };
    let (mut ends, mut nodes) = (Vec::new(), Vec::new());
    let mut any = false;
    for (((end, x), seg), tr) in layout.ends.iter().zip(xs).zip(segs).zip(tracks) {
        nodes.push(*x);
        let off = (0..N)
            .filter(|&i| i != k)
            .any(|i| seg.mismatch[i] / scale[i] > settings.split_mismatch.unwrap_or(settings.tol));
        if off {
            let mut t = 0.0;
            for c in cuts(tr, rate, settings.max_growth, settings.max_nodes) {
                ends.push(End::Time(tr.t[c] - t));
                nodes.push(tr.y[c]);
                t = tr.t[c];
                any = true;
            }
        }
        ends.push(*end);
    }
    any.then_some((Layout { ends, k }, nodes))
}
