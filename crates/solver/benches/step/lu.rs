//! The hand-written 4×4 LU against faer 0.24's low-level in-place LU and its high-level API.

use crate::setup::POOL;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::lu::partial_pivoting::{factor as faer_factor, solve as faer_solve};
use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, Par};
use peel_solver::linalg::Lu;

/// faer's low-level LU with everything preallocated: matrix, permutations, scratch.
pub struct FaerLowLevel {
    pub lu: Mat<f64>,
    rhs: Mat<f64>,
    perm: [usize; 4],
    perm_inv: [usize; 4],
    buf: MemBuffer,
}

impl FaerLowLevel {
    pub fn new() -> Self {
        let req = StackReq::any_of(&[
            faer_factor::lu_in_place_scratch::<usize, f64>(4, 4, Par::Seq, Default::default()),
            faer_solve::solve_in_place_scratch::<usize, f64>(4, 1, Par::Seq),
        ]);
        FaerLowLevel {
            lu: Mat::zeros(4, 4),
            rhs: Mat::zeros(4, 1),
            perm: [0; 4],
            perm_inv: [0; 4],
            buf: MemBuffer::new(req),
        }
    }

    /// Factor `a`, then solve for each of `bs` in turn (stage by stage, as Rodas does).
    #[inline]
    pub fn factor_and_solve(&mut self, a: &[[f64; 4]; 4], bs: &mut [[f64; 4]]) {
        for r in 0..4 {
            for c in 0..4 {
                self.lu[(r, c)] = a[r][c];
            }
        }
        let stack = MemStack::new(&mut self.buf);
        let (_, perm) = faer_factor::lu_in_place(
            self.lu.as_mut(),
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            stack,
            Default::default(),
        );
        for b in bs.iter_mut() {
            for r in 0..4 {
                self.rhs[(r, 0)] = b[r];
            }
            // L (unit lower) and U share the factored matrix; each solve reads its triangle.
            faer_solve::solve_in_place(
                self.lu.as_ref(),
                self.lu.as_ref(),
                perm,
                self.rhs.as_mut(),
                Par::Seq,
                stack,
            );
            for r in 0..4 {
                b[r] = self.rhs[(r, 0)];
            }
        }
    }
}

/// faer's high-level API: `partial_piv_lu()` and `Solve::solve_in_place` (allocating).
#[inline]
pub fn faer_high_level(a: &[[f64; 4]; 4], bs: &mut [[f64; 4]]) {
    let plu = MatRef::from_row_major_slice(a.as_flattened(), 4, 4).partial_piv_lu();
    for b in bs.iter_mut() {
        let mut rhs = Mat::<f64>::from_fn(4, 1, |r, _| b[r]);
        plu.solve_in_place(&mut rhs);
        for r in 0..4 {
            b[r] = rhs[(r, 0)];
        }
    }
}

#[inline]
pub fn hand_lu(a: &[[f64; 4]; 4], bs: &mut [[f64; 4]]) {
    let mut lu = Lu::<4>::zeroed();
    assert!(lu.factor(a));
    for b in bs.iter_mut() {
        lu.solve(b);
    }
}

/// The three LU implementations agree on the benchmarked systems.
pub fn check_lu_agree(mats: &[[[f64; 4]; 4]], rhs: &[[f64; 4]]) {
    let mut ll = FaerLowLevel::new();
    for (a, b) in mats.iter().zip(rhs) {
        let (mut x1, mut x2, mut x3) = ([*b], [*b], [*b]);
        hand_lu(a, &mut x1);
        ll.factor_and_solve(a, &mut x2);
        faer_high_level(a, &mut x3);
        // Residual check of the hand LU, then agreement of the others with it.
        let scale = x1[0].iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
        for r in 0..4 {
            let ax: f64 = (0..4).map(|c| a[r][c] * x1[0][c]).sum();
            let row: f64 = (0..4).map(|c| (a[r][c] * x1[0][c]).abs()).sum::<f64>() + b[r].abs();
            assert!((ax - b[r]).abs() <= 1e-12 * row, "hand LU residual");
            assert!(
                (x1[0][r] - x2[0][r]).abs() <= 1e-10 * scale,
                "faer low-level differs"
            );
            assert!(
                (x1[0][r] - x3[0][r]).abs() <= 1e-10 * scale,
                "faer high-level differs"
            );
        }
    }
}

/// Stage right-hand sides for the "+ 6 solves" variants: six different vectors.
pub fn six(rhs: &[[f64; 4]], i: usize) -> [[f64; 4]; 6] {
    std::array::from_fn(|k| rhs[(i + 97 * k) % POOL])
}
