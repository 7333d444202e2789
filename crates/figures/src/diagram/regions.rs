//! The filled regions of a phase diagram: every leaf cell of a sweep's mesh (the grid's
//! cells, split where the refinement split them) coloured by the classes of its corners,
//! and the boundaries between classes at the finest level.
//!
//! A leaf cell whose four corners have one class is one region of that class. Any other
//! leaf (a cell of the finest level, or one left unsplit by `max_points`) is cut into
//! quadrants, each of the class of its own corner: the nearest evaluated point decides, so
//! a boundary runs half-way between two points of different classes, at the resolution of
//! the cell. The mesh follows from the points alone ([`Lattice::leaves`]: a cell is split
//! exactly when its centre was evaluated), so any results directory can be drawn,
//! complete or not.
//!
//! Boundaries are found on the quadrants: with `u = 2g` for the finest node `g`, a quadrant
//! of a leaf of side `s` is an `s × s` block of units; each block's upper sides are walked
//! against the blocks beyond them, of whatever size, and a side between two known classes
//! that differ is a boundary segment.

use std::collections::HashMap;

use peel_sweep::refine::{Cell, Lattice, Node};
use peel_sweep::PointKey;
use peel_sweep::{Class, PointResult};
use serde::Serialize;

/// A filled rectangle, in `log10` coordinates: `m` across, `I` up, as in the diagram.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fill {
    pub m0: f64,
    pub m1: f64,
    pub i0: f64,
    pub i1: f64,
    pub class: Class,
}

/// A boundary segment between two classes, in `log10` coordinates `(m, I)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Segment {
    pub from: (f64, f64),
    pub to: (f64, f64),
}

/// The regions of one panel (one V).
#[derive(Debug, Clone, Default, Serialize)]
pub struct PanelRegions {
    pub velocity: f64,
    pub fills: Vec<Fill>,
    pub boundaries: Vec<Segment>,
    /// Leaf cells of the mesh.
    pub cells: usize,
}

/// One quadrant block, in units: `[i0, i1) × [m0, m1)`, with its corner's class.
#[derive(Debug, Clone, Copy)]
struct Block {
    i0: u64,
    i1: u64,
    m0: u64,
    m1: u64,
    class: Option<Class>,
}

/// The mesh of one V with the classes of its points.
struct Mesh<'a> {
    lattice: &'a Lattice,
    v: usize,
    classes: &'a HashMap<PointKey, Class>,
}

impl Mesh<'_> {
    fn class(&self, n: &Node) -> Option<Class> {
        self.classes.get(&self.lattice.key(n)).copied()
    }

    fn split(&self, c: &Cell) -> bool {
        c.size > 1 && self.class(&c.center()).is_some()
    }

    /// The quadrant of `leaf` on the upper or lower side of each axis.
    fn quadrant(&self, leaf: &Cell, hi_i: bool, hi_m: bool) -> Block {
        let s = leaf.size;
        let corner = Node {
            v: self.v,
            i: leaf.corner.i + if hi_i { s } else { 0 },
            m: leaf.corner.m + if hi_m { s } else { 0 },
        };
        let (i0, m0) = (
            2 * leaf.corner.i + if hi_i { s } else { 0 },
            2 * leaf.corner.m + if hi_m { s } else { 0 },
        );
        Block {
            i0,
            i1: i0 + s,
            m0,
            m1: m0 + s,
            class: self.class(&corner),
        }
    }

    /// The block holding the unit square whose lower corner is `(ui, um)`, if inside.
    fn block_at(&self, ui: u64, um: u64) -> Option<Block> {
        let (li, lm) = self.lattice.last_node();
        if ui >= 2 * li || um >= 2 * lm {
            return None;
        }
        let s = self.lattice.coarse_size();
        let mut c = Cell {
            corner: Node {
                v: self.v,
                i: (ui / (2 * s)) * s,
                m: (um / (2 * s)) * s,
            },
            size: s,
        };
        while self.split(&c) {
            let h = c.size / 2;
            let (di, dm) = (ui - 2 * c.corner.i >= c.size, um - 2 * c.corner.m >= c.size);
            c = Cell {
                corner: Node {
                    v: self.v,
                    i: c.corner.i + if di { h } else { 0 },
                    m: c.corner.m + if dm { h } else { 0 },
                },
                size: h,
            };
        }
        Some(self.quadrant(
            &c,
            ui - 2 * c.corner.i >= c.size,
            um - 2 * c.corner.m >= c.size,
        ))
    }

    /// `log10 I` at unit `u` along I (odd units are the midlines of finest cells).
    fn log_i(&self, u: u64) -> f64 {
        if u.is_multiple_of(2) {
            self.lattice.log10_inertia(u / 2)
        } else {
            0.5 * (self.lattice.log10_inertia(u / 2) + self.lattice.log10_inertia(u / 2 + 1))
        }
    }

    fn log_m(&self, u: u64) -> f64 {
        if u.is_multiple_of(2) {
            self.lattice.log10_mass(u / 2)
        } else {
            0.5 * (self.lattice.log10_mass(u / 2) + self.lattice.log10_mass(u / 2 + 1))
        }
    }

    fn fill(&self, b: &Block, class: Class) -> Fill {
        Fill {
            m0: self.log_m(b.m0),
            m1: self.log_m(b.m1),
            i0: self.log_i(b.i0),
            i1: self.log_i(b.i1),
            class,
        }
    }

    /// The boundary segments on the upper sides of `b`: against the blocks beyond its upper
    /// I side, then beyond its upper m side.
    fn boundaries(&self, b: &Block, out: &mut Vec<Segment>) {
        let Some(class) = b.class else { return };
        let differs = |n: &Block| n.class.is_some_and(|c| c != class);
        let mut um = b.m0;
        while um < b.m1 {
            let Some(n) = self.block_at(b.i1, um) else {
                break;
            };
            let end = n.m1.min(b.m1);
            if differs(&n) {
                out.push(Segment {
                    from: (self.log_m(um), self.log_i(b.i1)),
                    to: (self.log_m(end), self.log_i(b.i1)),
                });
            }
            um = end;
        }
        let mut ui = b.i0;
        while ui < b.i1 {
            let Some(n) = self.block_at(ui, b.m1) else {
                break;
            };
            let end = n.i1.min(b.i1);
            if differs(&n) {
                out.push(Segment {
                    from: (self.log_m(b.m1), self.log_i(ui)),
                    to: (self.log_m(b.m1), self.log_i(end)),
                });
            }
            ui = end;
        }
    }

    fn panel(&self) -> PanelRegions {
        let leaves = self.lattice.leaves(self.v, |n| self.class(n).is_some());
        let mut out = PanelRegions {
            velocity: self.lattice.velocities()[self.v],
            cells: leaves.len(),
            ..Default::default()
        };
        for leaf in &leaves {
            let quads = [(false, false), (false, true), (true, false), (true, true)]
                .map(|(hi, hm)| self.quadrant(leaf, hi, hm));
            let first = quads[0].class;
            if let Some(c) = first.filter(|_| quads.iter().all(|q| q.class == first)) {
                let whole = Block {
                    i0: quads[0].i0,
                    i1: quads[3].i1,
                    m0: quads[0].m0,
                    m1: quads[3].m1,
                    class: first,
                };
                out.fills.push(self.fill(&whole, c));
            } else {
                for q in &quads {
                    if let Some(c) = q.class {
                        out.fills.push(self.fill(q, c));
                    }
                }
            }
            for q in &quads {
                self.boundaries(q, &mut out.boundaries);
            }
        }
        out
    }
}

/// The regions of every panel of a sweep on `lattice` with results `points`.
pub fn regions(lattice: &Lattice, points: &[PointResult]) -> Vec<PanelRegions> {
    let classes: HashMap<PointKey, Class> = points
        .iter()
        .map(|r| (PointKey::of_record(r), r.class))
        .collect();
    (0..lattice.velocities().len())
        .map(|v| {
            Mesh {
                lattice,
                v,
                classes: &classes,
            }
            .panel()
        })
        .collect()
}
