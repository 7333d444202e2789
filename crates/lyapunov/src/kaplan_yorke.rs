//! The Kaplan–Yorke dimension of a spectrum.

/// The Kaplan–Yorke (Lyapunov) dimension `j + Σ_{i≤j} λ_i / |λ_{j+1}|`, `j` the largest
/// index with a non-negative partial sum (Kaplan & Yorke 1979). `exps` descending.
pub fn kaplan_yorke(exps: &[f64]) -> f64 {
    let mut sum = 0.0;
    for (j, &l) in exps.iter().enumerate() {
        if sum + l < 0.0 {
            return if l == 0.0 {
                j as f64
            } else {
                j as f64 + sum / l.abs()
            };
        }
        sum += l;
    }
    exps.len() as f64
}

#[cfg(test)]
mod tests {
    use super::kaplan_yorke;

    #[test]
    fn interpolates_where_the_partial_sum_turns_negative() {
        // Lorenz (Sprott 2003): 2 + 0.9056/14.5723.
        let d = kaplan_yorke(&[0.9056, 0.0, -14.5723]);
        assert!((d - (2.0 + 0.9056 / 14.5723)).abs() < 1e-15, "{d}");
        // A stable fixed point has dimension 0, a volume-expanding spectrum the full one.
        assert_eq!(kaplan_yorke(&[-1.0, -2.0]), 0.0);
        assert_eq!(kaplan_yorke(&[0.5, -0.1, -0.2]), 3.0);
        // A limit cycle: the zero exponent is the whole first dimension.
        assert_eq!(kaplan_yorke(&[0.0, -1.0]), 1.0);
    }
}
