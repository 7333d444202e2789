//! The Rosenbrock methods the integrator can run, as coefficient tables in the transformed
//! variables of Hairer & Wanner II, Sect. IV.7, Eq. (7.25): with `W = M/(hγ) − J(y0)`,
//!
//! ```text
//! W k_i = f(y0 + Σ_{j<i} a_ij k_j) + (1/h) M Σ_{j<i} c_ij k_j,     i = 1..s
//! y1    = y0 + Σ_j b_j k_j,        err = k_s,
//! y(t0 + θh) = (1−θ) y0 + θ (y1 + (1−θ)(d1 + θ (d2 + θ d3))),   d_r = Σ_j h_rj k_j.
//! ```
//!
//! Both methods are stiffly accurate with the same shape: the last two (Rodas4) or three
//! (Rodas5P) stage points are the previous one plus the previous increment, `y1` adds the last
//! increment `k_s`, and the embedded solution is the last stage point, so the error estimate is
//! `k_s` alone. The problem is autonomous, so the `γ_i h² f_t` terms vanish.
//!
//! - [`Method::Rodas4`]: Hairer & Wanner II, Sect. VI.4 (`rodas.f`), 6 stages, order 4,
//!   embedded order 3, dense output of order 3 (`d3 = 0`).
//! - [`Method::Rodas5p`]: Steinebach, *Construction of Rosenbrock–Wanner method Rodas5P and
//!   numerical benchmarks within the Julia Differential Equations package*, BIT Numer. Math.
//!   63 (2023) 27; 8 stages, order 5, embedded order 4, dense output of order 4. It keeps
//!   Rodas5's structure (Di Marzo 1993; Hairer & Wanner's `rodas5`) with coefficients chosen
//!   for smaller error constants and order 3 for the Prothero–Robinson model.
//!
//! `conditions` (tests) recovers each method's original coefficients and checks its order
//! conditions tree by tree, its L-stability and its dense output.

use serde::{Deserialize, Serialize};

#[cfg(test)]
mod conditions;
mod rodas4;
mod rodas5p;

/// The largest number of stages of any method here (the workspace is sized by it).
pub(crate) const SMAX: usize = 8;

/// A Rosenbrock method's coefficients (see the module docs); rows and columns past `stages`
/// are zero.
#[derive(Debug)]
pub(crate) struct Tableau {
    pub stages: usize,
    pub gamma: f64,
    pub alpha: [[f64; SMAX]; SMAX],
    pub c: [[f64; SMAX]; SMAX],
    pub b: [f64; SMAX],
    /// `h_rj`: `d_r = Σ_j h_rj k_j` of the dense output …
    pub dense: [[f64; SMAX]; 3],
    /// … of which the first this many rows are not zero (2 for Rodas4: `d3 = 0`).
    pub dense_rows: usize,
    /// Classical order of the solution.
    pub order: i32,
    /// The error estimate `k_s` is `O(h^q)` with this `q` (the embedded order + 1): the step
    /// controllers use `err^(-1/q)`.
    pub err_exponent: i32,
}

/// A method known at compile time: the stage loops are generic over it, so its coefficients
/// are constants there (the zero ones drop out and the loops unroll) and the runtime choice of
/// [`Method`] is one `match` per step attempt.
pub(crate) trait Scheme {
    const TAB: Tableau;
}

pub(crate) struct Rodas4;
impl Scheme for Rodas4 {
    const TAB: Tableau = rodas4::TABLEAU;
}

pub(crate) struct Rodas5p;
impl Scheme for Rodas5p {
    const TAB: Tableau = rodas5p::TABLEAU;
}

/// Which Rosenbrock method steps the integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Rodas4: 6 stages (5 right-hand sides), order 4 with an order-3 error estimate.
    #[default]
    Rodas4,
    /// Rodas5P: 8 stages (7 right-hand sides), order 5 with an order-4 error estimate; fewer
    /// steps at tight tolerances (BENCHMARKS.md).
    Rodas5p,
}

impl Method {
    pub const ALL: [Method; 2] = [Method::Rodas4, Method::Rodas5p];

    pub(crate) fn tableau(self) -> &'static Tableau {
        match self {
            Method::Rodas4 => &<Rodas4 as Scheme>::TAB,
            Method::Rodas5p => &<Rodas5p as Scheme>::TAB,
        }
    }

    /// Classical order of the method.
    pub fn order(self) -> i32 {
        self.tableau().order
    }

    /// Number of stages (linear solves per step for the state).
    pub fn stages(self) -> usize {
        self.tableau().stages
    }

    pub fn name(self) -> &'static str {
        match self {
            Method::Rodas4 => "rodas4",
            Method::Rodas5p => "rodas5p",
        }
    }

    /// For `skip_serializing_if`: the default is left out of serialised settings.
    pub fn is_default(&self) -> bool {
        *self == Method::default()
    }
}

impl std::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| format!("unknown method {s:?} (rodas4 or rodas5p)"))
    }
}

/// Pads a `K × K` table into the `SMAX × SMAX` layout.
pub(crate) const fn pad<const K: usize>(m: [[f64; K]; K]) -> [[f64; SMAX]; SMAX] {
    let mut out = [[0.0; SMAX]; SMAX];
    let mut i = 0;
    while i < K {
        let mut j = 0;
        while j < K {
            out[i][j] = m[i][j];
            j += 1;
        }
        i += 1;
    }
    out
}

/// Pads a `K`-vector into the `SMAX` layout.
pub(crate) const fn pad_row<const K: usize>(v: [f64; K]) -> [f64; SMAX] {
    let mut out = [0.0; SMAX];
    let mut j = 0;
    while j < K {
        out[j] = v[j];
        j += 1;
    }
    out
}
