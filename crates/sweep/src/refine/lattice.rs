//! The lattice of a refined sweep: every point any level can reach, named by integer
//! coordinates ([`Node`]), and the cells between them ([`Cell`]).
//!
//! Along a refined axis with coarse values `x_0 < … < x_{n-1}`, the finest level `L` puts
//! `2^L` steps into each coarse interval, evenly in log coordinates: node `g = j·2^L + k`
//! (`0 ≤ k < 2^L`) has the value `x_j` itself for `k = 0` (so the coarse points are the
//! definition's, bit for bit) and otherwise `exp(ln x_j + (k/2^L)(ln x_{j+1} − ln x_j))`
//! rounded to 12 significant digits, like the generated axis values. `k/2^L` is exact in
//! binary floating point, so a node's value depends only on where it lies, not on `L`:
//! a sweep refined further reaches the same points.

use peel_model::Params;

use crate::key::PointKey;

use crate::axis::round12;
use crate::SweepDefinition;

/// One refined axis: its coarse values and their logarithms.
#[derive(Debug, Clone)]
struct AxisNodes {
    coarse: Vec<f64>,
    ln: Vec<f64>,
}

impl AxisNodes {
    fn new(coarse: Vec<f64>) -> AxisNodes {
        let ln = coarse.iter().map(|x| x.ln()).collect();
        AxisNodes { coarse, ln }
    }

    /// The coarse interval and the fraction of it of node `g`.
    fn locate(&self, g: u64, levels: u32) -> (usize, f64) {
        let j = (g >> levels) as usize;
        let k = g & ((1u64 << levels) - 1);
        (j, k as f64 / (1u64 << levels) as f64)
    }

    fn value(&self, g: u64, levels: u32) -> f64 {
        let (j, s) = self.locate(g, levels);
        if s == 0.0 {
            self.coarse[j]
        } else {
            round12((self.ln[j] + s * (self.ln[j + 1] - self.ln[j])).exp())
        }
    }

    /// `log10` of node `g`'s position, unrounded: where it is drawn.
    fn log10(&self, g: u64, levels: u32) -> f64 {
        let (j, s) = self.locate(g, levels);
        let ln = if s == 0.0 {
            self.ln[j]
        } else {
            self.ln[j] + s * (self.ln[j + 1] - self.ln[j])
        };
        ln / std::f64::consts::LN_10
    }

    /// The last node index.
    fn last(&self, levels: u32) -> u64 {
        ((self.coarse.len() as u64).saturating_sub(1)) << levels
    }
}

/// A point of the lattice: the index of its velocity and its integer coordinates along I
/// and m at the finest level. The order (V, I, m) is that of the values, so sorting nodes
/// sorts points as `points.jsonl` is sorted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Node {
    pub v: usize,
    pub i: u64,
    pub m: u64,
}

/// A cell: the square of side `size` (finest steps) whose lower corner (smallest I and m)
/// is `corner`. A level-`ℓ` cell has side `2^(L−ℓ)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Cell {
    pub corner: Node,
    pub size: u64,
}

impl Cell {
    fn at(&self, di: u64, dm: u64) -> Node {
        Node {
            v: self.corner.v,
            i: self.corner.i + di,
            m: self.corner.m + dm,
        }
    }

    /// The corners: (I, m) = (lo, lo), (lo, hi), (hi, lo), (hi, hi).
    pub fn corners(&self) -> [Node; 4] {
        let s = self.size;
        [self.at(0, 0), self.at(0, s), self.at(s, 0), self.at(s, s)]
    }

    /// The centre, which is evaluated exactly when the cell is split.
    pub fn center(&self) -> Node {
        self.at(self.size / 2, self.size / 2)
    }

    /// The points a split adds: the centre and the midpoints of the four edges.
    pub fn midpoints(&self) -> [Node; 5] {
        let (s, h) = (self.size, self.size / 2);
        [
            self.at(h, h),
            self.at(h, 0),
            self.at(h, s),
            self.at(0, h),
            self.at(s, h),
        ]
    }

    /// The four cells of half the side that a split makes, in the order of [`Cell::corners`].
    pub fn children(&self) -> [Cell; 4] {
        let h = self.size / 2;
        [(0, 0), (0, h), (h, 0), (h, h)].map(|(di, dm)| Cell {
            corner: self.at(di, dm),
            size: h,
        })
    }
}

/// The lattice of a sweep: its velocities, the coarse values of I and m, and the levels.
#[derive(Debug, Clone)]
pub struct Lattice {
    pub levels: u32,
    velocities: Vec<f64>,
    inertia: AxisNodes,
    mass: AxisNodes,
}

impl Lattice {
    /// The lattice of `def`: its refinement's levels, or 0 (the grid alone) for a sweep
    /// that is not refined.
    pub fn of(def: &SweepDefinition) -> Lattice {
        Lattice {
            levels: def.refine.as_ref().map_or(0, |r| r.levels),
            velocities: def.axes.velocity.values(),
            inertia: AxisNodes::new(def.axes.inertia.values()),
            mass: AxisNodes::new(def.axes.mass.values()),
        }
    }

    pub fn velocities(&self) -> &[f64] {
        &self.velocities
    }

    /// The side of a coarse cell in finest steps.
    pub fn coarse_size(&self) -> u64 {
        1u64 << self.levels
    }

    /// The parameters of `n`, valid by construction (axis values are finite and > 0).
    pub fn params(&self, n: &Node) -> Params {
        Params::new(
            self.inertia.value(n.i, self.levels),
            self.mass.value(n.m, self.levels),
            self.velocities[n.v],
        )
        .expect("lattice values are finite and > 0")
    }

    /// `n`'s key in a points file: the bits of (velocity, inertia, mass).
    pub fn key(&self, n: &Node) -> PointKey {
        PointKey::of(&self.params(n))
    }

    /// `log10 I` of the node `i` along I, unrounded.
    pub fn log10_inertia(&self, i: u64) -> f64 {
        self.inertia.log10(i, self.levels)
    }

    /// `log10 m` of the node `m` along m, unrounded.
    pub fn log10_mass(&self, m: u64) -> f64 {
        self.mass.log10(m, self.levels)
    }

    /// The last node along I and along m.
    pub fn last_node(&self) -> (u64, u64) {
        (self.inertia.last(self.levels), self.mass.last(self.levels))
    }

    /// The coarse points of velocity `v`, in (I, m) order.
    pub fn coarse_nodes(&self, v: usize) -> impl Iterator<Item = Node> + '_ {
        let s = self.coarse_size();
        let (ni, nm) = (
            self.inertia.coarse.len() as u64,
            self.mass.coarse.len() as u64,
        );
        (0..ni).flat_map(move |i| {
            (0..nm).map(move |m| Node {
                v,
                i: i * s,
                m: m * s,
            })
        })
    }

    /// The coarse cells of velocity `v` (none when I or m has a single value).
    pub fn coarse_cells(&self, v: usize) -> impl Iterator<Item = Cell> + '_ {
        let s = self.coarse_size();
        let (ni, nm) = (
            self.inertia.coarse.len() as u64,
            self.mass.coarse.len() as u64,
        );
        (0..ni.saturating_sub(1)).flat_map(move |i| {
            (0..nm.saturating_sub(1)).map(move |m| Cell {
                corner: Node {
                    v,
                    i: i * s,
                    m: m * s,
                },
                size: s,
            })
        })
    }

    /// The level of a cell of side `size`.
    pub fn level_of_size(&self, size: u64) -> u32 {
        self.levels - size.trailing_zeros()
    }

    /// The points of a full grid at the finest spacing: what refinement saves against.
    pub fn full_grid_points(&self) -> u64 {
        let n = |a: &AxisNodes| a.last(self.levels) + 1;
        self.velocities.len() as u64 * n(&self.inertia) * n(&self.mass)
    }

    /// The leaf cells of velocity `v`'s mesh: a cell is split when its centre is evaluated
    /// (`evaluated`), as the refinement splits it, so the mesh of a results directory
    /// follows from its points alone.
    pub fn leaves(&self, v: usize, evaluated: impl Fn(&Node) -> bool) -> Vec<Cell> {
        let mut out = Vec::new();
        let mut stack: Vec<Cell> = self.coarse_cells(v).collect();
        stack.reverse();
        while let Some(c) = stack.pop() {
            if c.size > 1 && evaluated(&c.center()) {
                stack.extend(c.children().into_iter().rev());
            } else {
                out.push(c);
            }
        }
        out
    }
}
