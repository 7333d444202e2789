//! The tape model written again from the equations of De & Ananthakrishna (2005), Eqs.
//! (4)–(6), (8) and the peel force (9) (numbered as in the paper; see docs/model.md), the
//! way a user of a general-purpose solver would write it: plain `f64`, `powf` for the
//! fractional powers, the Jacobian derived by hand. Used by the diffsol runs; `main.rs` checks it against
//! `peel_model::TapeModel` point by point before anything is timed.

/// `(I, m, V)` and the constants `k`, `R`, `l`.
#[derive(Clone, Copy, Debug)]
pub struct Tape {
    pub inertia: f64,
    pub mass: f64,
    pub velocity: f64,
    pub k: f64,
    pub r: f64,
    pub l: f64,
    /// `415 - 45 V^0.4 - 0.35 V^2.15`.
    sqrt_coeff: f64,
    /// `2 V^1.5`.
    offset: f64,
}

impl Tape {
    pub fn new(inertia: f64, mass: f64, velocity: f64, k: f64, r: f64, l: f64) -> Self {
        Self {
            inertia,
            mass,
            velocity,
            k,
            r,
            l,
            sqrt_coeff: 415.0 - 45.0 * velocity.powf(0.4) - 0.35 * velocity.powf(2.15),
            offset: 2.0 * velocity.powf(1.5),
        }
    }

    /// Eq. (9): `f(v, V)` and `∂f/∂v`. NaN for `v <= 0` (outside the model's domain), which
    /// makes the solver's Newton iteration fail and the step be retried smaller.
    #[inline]
    pub fn force(&self, v: f64) -> (f64, f64) {
        if v <= 0.0 {
            return (f64::NAN, f64::NAN);
        }
        let p34 = v.powf(0.34);
        let p16 = v.powf(0.16);
        let s = v.sqrt();
        let e = (v / 7.7).exp();
        let f = 402.0 * p34 + 171.0 * p16 + 68.0 * e - self.offset - self.sqrt_coeff * s;
        let df = 402.0 * 0.34 * p34 / v + 171.0 * 0.16 * p16 / v + 68.0 / 7.7 * e
            - 0.5 * self.sqrt_coeff / s;
        (f, df)
    }

    /// `(sin α, cos α, L, cos θ)`.
    #[inline]
    fn geometry(&self, alpha: f64) -> (f64, f64, f64, f64) {
        let (sa, ca) = alpha.sin_cos();
        let len = (self.l * self.l - 2.0 * self.l * self.r * ca + self.r * self.r).sqrt();
        (sa, ca, len, -self.l * sa / len)
    }

    /// Eqs. (4)–(6) and (8).
    #[inline]
    pub fn rhs(&self, y: &[f64], dy: &mut [f64]) {
        let (alpha, omega, u, v) = (y[0], y[1], y[2], y[3]);
        let (r, l, i, m) = (self.r, self.l, self.inertia, self.mass);
        let (_, ca, len, c) = self.geometry(alpha);
        let (f, _) = self.force(v);
        let adot = omega - v / r;
        let d = 1.0 - c;
        dy[0] = adot;
        dy[1] = r / i * c / d * f;
        dy[2] = self.velocity - v - r * c * adot;
        dy[3] = (self.k * u / m - f / (m * d) - (r * c).powi(2) * f / (i * d)
            + r / len * adot * adot * (l * ca - r * c * c))
            / d;
    }

    /// `∂(rhs)/∂y`, row-major. With `D = 1 - c`, `G = l cos α - R c²`:
    /// `∂c/∂α = -G/L` (from `∂L/∂α = -R c`), `∂G/∂α = -l sin α - 2 R c ∂c/∂α`.
    #[inline]
    pub fn jacobian(&self, y: &[f64]) -> [[f64; 4]; 4] {
        let (alpha, omega, u, v) = (y[0], y[1], y[2], y[3]);
        let (r, l, i, m, k) = (self.r, self.l, self.inertia, self.mass, self.k);
        let (sa, ca, len, c) = self.geometry(alpha);
        let (f, df) = self.force(v);
        let adot = omega - v / r;
        let d = 1.0 - c;
        let g = l * ca - r * c * c;
        let dc = -g / len;
        let dg = -l * sa - 2.0 * r * c * dc;
        // d(G/L)/dα = G'/L - G L'/L², L' = -R c.
        let dgl = dg / len + g * r * c / (len * len);
        // Coefficient of f in the bracket of v̇: (1/m + R² c²/I) / D.
        let a = 1.0 / m + r * r * c * c / i;
        let bracket = k * u / m - f * a / d + r / len * adot * adot * g;
        // d(a/D)/dα = (2 R² c c'/I) / D + a c' / D².
        let da_d = 2.0 * r * r * c * dc / (i * d) + a * dc / (d * d);
        let dbracket_da = -f * da_d + r * adot * adot * dgl;
        [
            [0.0, 1.0, 0.0, -1.0 / r],
            [r / i * f * dc / (d * d), 0.0, 0.0, r / i * c / d * df],
            [-r * dc * adot, -r * c, 0.0, -1.0 + c],
            [
                dbracket_da / d + bracket * dc / (d * d),
                2.0 * r / len * adot * g / d,
                k / (m * d),
                (-df * a / d - 2.0 * adot * g / len) / d,
            ],
        ]
    }
}
