//! The torus certificate on the tape: at (I, m, V) = (1e-3, 0.1, 2), a torus of the paper
//! grid, the weighted Birkhoff averages of the section points decide `quasi_periodic` by the
//! second look (400 s of measurement) on Rodas4, where the exponents' band alone decides only
//! at the last horizon (6400 s). One start and no re-check keep the test to about a minute of
//! CPU (release mode), still too long for the quick command: it is `#[ignore]`d in `slow`, run
//! by `just test-slow`, which CI runs after the quick command.
//!
//! On Rodas4, not the default NDF: the NDF's section points there scatter about the torus by
//! its local errors, which depend on its step-size and order history and so do not lie on one
//! smooth invariant circle, and the digits stop at 7.9–9.5 over all six looks at rtol 1e-8,
//! below `birkhoff_torus_digits` = 10 (the record of the point in `results/paper-fig5`), so
//! the exponents decide it there at 6400 s (docs/classifier.md).

use peel_model::Params;
use peel_sweep::record::{Indication, StartKind};
use peel_sweep::{classify, Class, ClassifierSettings};

fn settings() -> ClassifierSettings {
    ClassifierSettings {
        integrator: peel_solver::Integrator::Rosenbrock,
        starts: vec![StartKind::FixedPoint],
        recheck_factor: 0.0,
        ..ClassifierSettings::default()
    }
}

mod slow {
    use super::*;

    /// With the certificate: `quasi_periodic` by the second horizon (400 s; measured: 9.3 digits
    /// at 200 s with 3620 points per half, 10.1 at 400 s, against `birkhoff_torus_digits` = 10),
    /// the leading exponent's interval about 0; the indicator says regular. Without it and with
    /// the measurement cut at 400 s, the exponents' band (±0.075 there, against `zero_tol` =
    /// 0.01) decides nothing: the certificate, not the exponents, decided.
    #[test]
    #[ignore = "slow: about a minute of CPU; run by `just test-slow`"]
    fn birkhoff_averages_certify_the_torus_by_the_second_look() {
        let p = Params::new(1e-3, 0.1, 2.0).unwrap();
        let s = settings();
        let r = classify(&p, &s);
        for l in &r.evidence.chain {
            eprintln!("  {l}");
        }
        assert_eq!(r.class, Class::QuasiPeriodic, "{:?}", r.evidence.chain);
        let ex = r.evidence.exponents.as_ref().unwrap();
        for l in &ex.looks {
            eprintln!(
                "  look at {:.0} s: λa = {:.4} ± {:.4}, Birkhoff {:?} digits at N = {:?}",
                l.t, l.exponents[0], l.bounds[0], l.birkhoff_digits, l.birkhoff_n
            );
        }
        assert!(ex.torus_certificate, "{ex:?}");
        let by = 2.0 * s.lyap_min_s;
        assert!(ex.decided_at.is_some_and(|h| h <= by), "{ex:?}");
        let look = ex.looks.last().unwrap();
        assert_eq!(look.decided, None, "the exponents alone decided nothing");
        assert!(look.exponents[0].abs() <= look.bounds[0], "{look:?}");
        assert!(look.birkhoff_digits.unwrap() >= s.birkhoff_torus_digits);
        let b = r.evidence.birkhoff.as_ref().unwrap();
        assert_eq!(b.indicates, Indication::Regular);
        assert!(b.value.n >= s.birkhoff_min_points, "{:?}", b.value);
        // The look closes at the first section crossing past its horizon.
        assert!(r.t_measured < by + 5.0, "{}", r.t_measured);

        let without = ClassifierSettings {
            torus_certificate: false,
            lyap_max_s: 2.0 * s.lyap_min_s,
            ..s.clone()
        };
        let q = classify(&p, &without);
        assert_eq!(q.class, Class::Undecided, "{:?}", q.evidence.chain);
        let ex = q.evidence.exponents.as_ref().unwrap();
        assert!(!ex.torus_certificate && ex.decided_at.is_none(), "{ex:?}");
        // The digits are the same indication without the certificate deciding.
        let b = q.evidence.birkhoff.as_ref().unwrap();
        assert_eq!(b.indicates, Indication::Regular, "{:?}", b.value);
    }
}
