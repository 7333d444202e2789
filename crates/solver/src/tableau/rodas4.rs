//! Rodas4: a 6-stage, order-4, L-stable, stiffly accurate Rosenbrock method with an embedded
//! order-3 error estimate and an order-3 dense output.
//!
//! Coefficients: Hairer & Wanner, *Solving ODEs II*, Sect. VI.4, method RODAS (the
//! `METH = 1` set of Hairer's `rodas.f`, `ROCOE`), in the transformed variables of
//! Sect. IV.7, Eq. (7.25) (the parent module's docs):
//! `y1 = y0 + Σ_{j≤4} a_5j k_j + k_5 + k_6`, `err = k_6`, `d3 = 0`. The coefficients are kept
//! digit for digit as published, trailing zeros included.

use super::{pad, pad_row, Tableau};

/// Number of stages.
const S: usize = 6;

const GAMMA: f64 = 0.25;

/// `ALPHA[i][j]`: stage point `X_i = y0 + Σ_j ALPHA[i][j] k_j`. Row 5 is row 4 plus `k_4`,
/// and the solution adds `k_5` to row 5 (the method is stiffly accurate).
#[allow(clippy::excessive_precision)]
const ALPHA: [[f64; S]; S] = {
    let a51 = 1.221224509226641;
    let a52 = 6.019134481288629;
    let a53 = 12.53708332932087;
    let a54 = -0.6878860361058950;
    [
        [0.0; S],
        [1.544, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.9466785280815826, 0.2557011698983284, 0.0, 0.0, 0.0, 0.0],
        [
            3.314825187068521,
            2.896124015972201,
            0.9986419139977817,
            0.0,
            0.0,
            0.0,
        ],
        [a51, a52, a53, a54, 0.0, 0.0],
        [a51, a52, a53, a54, 1.0, 0.0],
    ]
};

/// Solution weights: `y1 = y0 + Σ B[j] k_j`.
const B: [f64; S] = [ALPHA[5][0], ALPHA[5][1], ALPHA[5][2], ALPHA[5][3], 1.0, 1.0];

/// `C[i][j]`, the coefficients of `(1/h) M k_j` in stage `i`.
#[allow(clippy::excessive_precision)]
const C: [[f64; S]; S] = [
    [0.0; S],
    [-5.6688, 0.0, 0.0, 0.0, 0.0, 0.0],
    [-2.430093356833875, -0.2063599157091915, 0.0, 0.0, 0.0, 0.0],
    [
        -0.1073529058151375,
        -9.594562251023355,
        -20.47028614809616,
        0.0,
        0.0,
        0.0,
    ],
    [
        7.496443313967647,
        -10.24680431464352,
        -33.99990352819905,
        11.70890893206160,
        0.0,
        0.0,
    ],
    [
        8.083246795921522,
        -7.981132988064893,
        -31.52159432874371,
        16.31930543123136,
        -6.058818238834054,
        0.0,
    ],
];

/// Dense-output coefficients (Hairer's `rodas.f`, `METH = 1`).
#[allow(clippy::excessive_precision)]
const H: [[f64; 5]; 2] = [
    [
        10.12623508344586,
        -7.487995877610167,
        -34.80091861555747,
        -7.992771707568823,
        1.025137723295662,
    ],
    [
        -0.6762803392801253,
        6.087714651680015,
        16.43084320892478,
        24.76722511418386,
        -6.594389125716872,
    ],
];

pub(crate) const TABLEAU: Tableau = Tableau {
    stages: S,
    gamma: GAMMA,
    alpha: pad(ALPHA),
    c: pad(C),
    b: pad_row(B),
    dense: [pad_row(H[0]), pad_row(H[1]), [0.0; super::SMAX]],
    dense_rows: 2,
    order: 4,
    err_exponent: 4,
};
