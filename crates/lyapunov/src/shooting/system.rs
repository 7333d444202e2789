//! The multiple-shooting system over a layout of nodes: section nodes (on `Σ`, `N − 1`
//! unknowns) and interior nodes (`nodes.rs`, `N` unknowns), one segment from each node to
//! the next, cyclically. A segment that ends on a crossing has the `N − 1` residual rows off
//! the section's coordinate and the projected Jacobian `DP`; one that ends after a fixed time
//! has `N` rows and the flow Jacobian `M` (module docs of `shooting`).

use peel_solver::{JacobianDerivative, RodasConfig, Stats};

use super::nodes::Track;
use super::segment::{segment, timed, SegmentMap};
use super::CoordinateSection;
use crate::LyapunovError;

/// How a segment ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum End {
    /// At its first crossing of the section, within `t_max`.
    Crossing { t_max: f64 },
    /// After a fixed time.
    Time(f64),
}

/// The segments' ends; node `j` is where segment `j` starts. Node 0 and every node after a
/// crossing lie on the section; the last segment ends on a crossing.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Layout {
    pub ends: Vec<End>,
    /// The section's coordinate.
    pub k: usize,
}

impl Layout {
    pub fn len(&self) -> usize {
        self.ends.len()
    }

    pub fn on_section(&self, j: usize) -> bool {
        j == 0 || matches!(self.ends[j - 1], End::Crossing { .. })
    }

    /// The unknown coordinates of node `j`.
    pub fn free<const N: usize>(&self, j: usize) -> Vec<usize> {
        let k = self.k;
        (0..N).filter(|&i| i != k || !self.on_section(j)).collect()
    }

    pub fn interior_nodes(&self) -> usize {
        (0..self.len()).filter(|&j| !self.on_section(j)).count()
    }

    /// The segment's Jacobian from its start's unknowns to its end's.
    pub fn jacobian<const N: usize>(&self, j: usize, seg: &SegmentMap<N>) -> [[f64; N]; N] {
        match self.ends[j] {
            End::Crossing { .. } => seg.section_jacobian(self.k),
            End::Time(_) => seg.m,
        }
    }
}

/// Every segment's map at the nodes `xs`; with `tracks`, each tangent run recorded.
pub(super) fn maps<P: JacobianDerivative<N>, const N: usize>(
    problem: &P,
    cfg: &RodasConfig,
    section: &CoordinateSection,
    layout: &Layout,
    xs: &[[f64; N]],
    stats: &mut Stats,
    mut tracks: Option<&mut Vec<Track<N>>>,
) -> Result<Vec<SegmentMap<N>>, LyapunovError> {
    let mut out = Vec::with_capacity(xs.len());
    for (j, (x, end)) in xs.iter().zip(&layout.ends).enumerate() {
        let s = match *end {
            End::Crossing { t_max } => {
                let tr = tracks.as_deref_mut().map(|v| &mut v[j]);
                segment(problem, cfg, section, *x, 1, t_max, tr)?
            }
            End::Time(d) => timed(problem, cfg, *x, d)?,
        };
        *stats += s.stats;
        out.push(s);
    }
    Ok(out)
}

/// `max_j |R_j| / scale` over each segment's residual rows.
pub(super) fn residual<const N: usize>(
    layout: &Layout,
    xs: &[[f64; N]],
    segs: &[SegmentMap<N>],
    scale: &[f64; N],
) -> f64 {
    let m = xs.len();
    let mut r = 0.0f64;
    for j in 0..m {
        let next = (j + 1) % m;
        for i in layout.free::<N>(next) {
            r = r.max((segs[j].landing[i] - xs[next][i]).abs() / scale[i]);
        }
    }
    r
}

/// Newton's step `J_j δ_j − δ_{j+1} = −R_j` for the whole cyclic system, in scaled
/// coordinates, by LU with partial pivoting (faer); `None` when singular as computed.
pub(super) fn newton_step<const N: usize>(
    layout: &Layout,
    xs: &[[f64; N]],
    segs: &[SegmentMap<N>],
    scale: &[f64; N],
) -> Option<Vec<[f64; N]>> {
    use faer::linalg::solvers::Solve;
    let (a, b, free, off) = system(layout, xs, segs, scale);
    let m = xs.len();
    let x = a.partial_piv_lu().solve(&b);
    let mut out = vec![[0.0; N]; m];
    for (j, o) in out.iter_mut().enumerate() {
        for (r, &i) in free[j].iter().enumerate() {
            let v = x[(off[j] + r, 0)];
            if !v.is_finite() {
                return None;
            }
            o[i] = v * scale[i];
        }
    }
    Some(out)
}

/// The 2-norm condition number of Newton's matrix at `xs` (faer's singular values).
pub(super) fn condition<const N: usize>(
    layout: &Layout,
    xs: &[[f64; N]],
    segs: &[SegmentMap<N>],
    scale: &[f64; N],
) -> f64 {
    let (a, ..) = system(layout, xs, segs, scale);
    a.singular_values().map_or(f64::INFINITY, |sv| {
        let hi = sv.iter().copied().fold(0.0, f64::max);
        let lo = sv.iter().copied().fold(f64::INFINITY, f64::min);
        hi / lo
    })
}

type System = (faer::Mat<f64>, faer::Mat<f64>, Vec<Vec<usize>>, Vec<usize>);

/// Newton's matrix and right-hand side, the free coordinates of each node and the offsets
/// of their unknowns.
fn system<const N: usize>(
    layout: &Layout,
    xs: &[[f64; N]],
    segs: &[SegmentMap<N>],
    scale: &[f64; N],
) -> System {
    let m = xs.len();
    let free: Vec<Vec<usize>> = (0..m).map(|j| layout.free::<N>(j)).collect();
    // Unknowns node by node; rows segment by segment, segment j's being its end node's.
    let (mut off, mut roff) = (vec![0; m + 1], vec![0; m + 1]);
    for j in 0..m {
        off[j + 1] = off[j] + free[j].len();
        roff[j + 1] = roff[j] + free[(j + 1) % m].len();
    }
    let n = off[m];
    let mut a = faer::Mat::<f64>::zeros(n, n);
    let mut b = faer::Mat::<f64>::zeros(n, 1);
    for j in 0..m {
        let dp = layout.jacobian(j, &segs[j]);
        let next = (j + 1) % m;
        for (r, &i) in free[next].iter().enumerate() {
            let row = roff[j] + r;
            for (c, &l) in free[j].iter().enumerate() {
                a[(row, off[j] + c)] += dp[i][l] * scale[l] / scale[i];
            }
            a[(row, off[next] + r)] -= 1.0;
            b[(row, 0)] = -(segs[j].landing[i] - xs[next][i]) / scale[i];
        }
    }
    (a, b, free, off)
}
