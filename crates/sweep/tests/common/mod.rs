//! What the sweep's tests compare their exponents with.

/// λ1 at the paper's chaotic point (I, m, V) = (1e-2, 0.1, 1) and its error, from an
/// independent run at a tolerance a hundred times tighter than the classifier's:
/// `peel lyapunov -I 1e-2 -m 0.1 -V 1 -k 2 --rtol 1e-10 --atol 1e-12 --tangent-tol 1e-9
/// --t-end 1000` (the zero exact, 20 blocks) gave λ1 = 4.3885 ± 0.0458 1/s
/// (results/paper/convergence/E-zero-k2-rtol10.lyapunov.json; 2000 s at rtol 1e-8 gave
/// 4.3778 ± 0.0360). The paper's Fig. 3(e) says "about 4.4".
pub const CHAOTIC_LAMBDA1: (f64, f64) = (4.3885, 0.0458);

/// The standard error of a `t`-second estimate of λ1 at the chaotic point: the reference's,
/// scaled by sqrt(1000 / t), as the error of a time average over a chaotic orbit falls (the
/// committed running estimates fall as T^(-0.51): results/paper/REPRODUCTION.md, claim 1).
/// At the classifier's first look (200 s) it is 0.10 1/s, below the 0.16 the classifier
/// reports (the larger of its section batches and time blocks).
pub fn chaotic_stderr(t: f64) -> f64 {
    CHAOTIC_LAMBDA1.1 * (1000.0 / t).sqrt()
}

/// Whether `lambda1`, measured over `t` seconds at the chaotic point, is the reference's
/// within 4 standard errors of a `t`-second estimate (the reference's own error, 0.046, is
/// small beside it and counted in).
pub fn chaotic_lambda1_agrees(lambda1: f64, t: f64) -> Result<(), String> {
    let (want, se_ref) = CHAOTIC_LAMBDA1;
    let tol = 4.0 * chaotic_stderr(t).hypot(se_ref);
    if (lambda1 - want).abs() < tol {
        Ok(())
    } else {
        Err(format!(
            "λ1 = {lambda1} over {t} s, want {want} ± {tol} (4 standard errors)"
        ))
    }
}
