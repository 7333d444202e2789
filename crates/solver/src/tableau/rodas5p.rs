//! Rodas5P: an 8-stage, order-5, L-stable, stiffly accurate Rosenbrock method with an embedded
//! order-4 error estimate and an order-4 dense output.
//!
//! Coefficients: Steinebach, BIT Numer. Math. 63 (2023) 27, Table 2 and its dense-output
//! coefficients, in the transformed variables of Hairer & Wanner II, Sect. IV.7, Eq. (7.25)
//! (the parent module's docs), as OrdinaryDiffEq.jl distributes them (`Rodas5PTableau`),
//! 16–17 significant digits. Stages 7 and 8 are at the previous stage point plus the previous
//! increment, `y1 = X_8 + k_8` and `err = k_8` (Rodas5's structure, Hairer & Wanner's
//! `rodas5`). `conditions` checks all 17 order conditions up to order 5 on them.

use super::{pad, pad_row, Tableau};

const S: usize = 8;

#[allow(clippy::excessive_precision)]
const GAMMA: f64 = 0.21193756319429014;

/// `a_6j`: the sixth stage point; stages 7 and 8 and the solution add `k_6`, `k_7`, `k_8`.
#[allow(clippy::excessive_precision)]
const A6: [f64; 5] = [
    -7.502846399306121,
    2.561846144803919,
    -11.627539656261098,
    -0.18268767659942256,
    0.030198172008377946,
];

#[allow(clippy::excessive_precision)]
const ALPHA: [[f64; S]; S] = [
    [0.0; S],
    [3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [
        2.849394379747939,
        0.45842242204463923,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        -6.954028509809101,
        2.489845061869568,
        -10.358996098473584,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        2.8029986275628964,
        0.5072464736228206,
        -0.3988312541770524,
        -0.04721187230404641,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [A6[0], A6[1], A6[2], A6[3], A6[4], 0.0, 0.0, 0.0],
    [A6[0], A6[1], A6[2], A6[3], A6[4], 1.0, 0.0, 0.0],
    [A6[0], A6[1], A6[2], A6[3], A6[4], 1.0, 1.0, 0.0],
];

const B: [f64; S] = [A6[0], A6[1], A6[2], A6[3], A6[4], 1.0, 1.0, 1.0];

#[allow(clippy::excessive_precision)]
const C: [[f64; S]; S] = [
    [0.0; S],
    [-14.155112264123755, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [
        -17.97296035885952,
        -2.859693295451294,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        147.12150275711716,
        -1.41221402718213,
        71.68940251302358,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        165.43517024871676,
        -0.4592823456491126,
        42.90938336958603,
        -5.961986721573306,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        24.854864614690072,
        -3.0009227002832186,
        47.4931110020768,
        5.5814197821558125,
        -0.6610691825249471,
        0.0,
        0.0,
        0.0,
    ],
    [
        30.91273214028599,
        -3.1208243349937974,
        77.79954646070892,
        34.28646028294783,
        -19.097331116725623,
        -28.087943162872662,
        0.0,
        0.0,
    ],
    [
        37.80277123390563,
        -3.2571969029072276,
        112.26918849496327,
        66.9347231244047,
        -40.06618937091002,
        -54.66780262877968,
        -9.48861652309627,
        0.0,
    ],
];

/// Dense-output coefficients `h_2j`, `h_3j`, `h_4j` (the `d1`, `d2`, `d3` rows).
#[allow(clippy::excessive_precision)]
const H: [[f64; S]; 3] = [
    [
        25.948786856663858,
        -2.5579724845846235,
        10.433815404888879,
        -2.3679251022685204,
        0.524948541321073,
        1.1241088310450404,
        0.4272876194431874,
        -0.17202221070155493,
    ],
    [
        -9.91568850695171,
        -0.9689944594115154,
        3.0438037242978453,
        -24.495224566215796,
        20.176138334709044,
        15.98066361424651,
        -6.789040303419874,
        -6.710236069923372,
    ],
    [
        11.419903575922262,
        2.8879645146136994,
        72.92137995996029,
        80.12511834622643,
        -52.072871366152654,
        -59.78993625266729,
        -0.15582684282751913,
        4.883087185713722,
    ],
];

pub(crate) const TABLEAU: Tableau = Tableau {
    stages: S,
    gamma: GAMMA,
    alpha: pad(ALPHA),
    c: pad(C),
    b: pad_row(B),
    dense: [pad_row(H[0]), pad_row(H[1]), pad_row(H[2])],
    dense_rows: 3,
    order: 5,
    err_exponent: 5,
};
