//! Numbers as the figures and the front end print them: short numbers, tick labels, and the
//! label of a parameter point.

/// A short number: `1e-4`, `0.1`, `4`.
pub fn num(x: f64) -> String {
    if x != 0.0 && (x.abs() < 0.05 || x.abs() >= 1e4) {
        format!("{x:e}")
    } else {
        format!("{}", (x * 1e6).round() / 1e6)
    }
}

/// How [`point_label`] writes the numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LabelStyle {
    /// `I` and `m` in full (`{:e}`), `V` as it prints: the point exactly, as the sweep
    /// commands log it (`I = 1e-2 kg m², m = 1e-1 kg, V = 1 m/s`).
    Exact,
    /// Every number by [`num`], for figure titles (`I = 1e-2 kg m², m = 0.1 kg, V = 1 m/s`).
    Short,
}

/// `I = … kg m², m = … kg, V = … m/s`.
pub fn point_label(inertia: f64, mass: f64, velocity: f64, style: LabelStyle) -> String {
    match style {
        LabelStyle::Exact => format!("I = {inertia:e} kg m², m = {mass:e} kg, V = {velocity} m/s"),
        LabelStyle::Short => format!(
            "I = {} kg m², m = {} kg, V = {} m/s",
            num(inertia),
            num(mass),
            num(velocity)
        ),
    }
}

/// `0.25`, `-3`, `1.5e-5`: linear tick labels without float noise.
pub(crate) fn linear_label(v: f64) -> String {
    let a = v.abs();
    if !v.is_finite() || a < 1e-12 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.1e}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

const SUPERSCRIPTS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];

/// `10⁻⁵`, `3·10⁻⁵`, or plain decimals near 1: log-axis tick labels.
pub(crate) fn tick_label(v: f64) -> String {
    if !(v.is_finite() && v > 0.0) {
        return String::new();
    }
    let e = v.log10().floor();
    let mut mant = v / 10f64.powf(e);
    let mut e = e as i32;
    if (mant - 10.0).abs() < 1e-6 {
        mant = 1.0;
        e += 1;
    }
    let mant_s = format!("{:.1}", mant);
    let mant_s = mant_s.trim_end_matches(".0");
    if (0..=1).contains(&e) {
        let s = format!("{}", (mant * 10f64.powi(e) * 100.0).round() / 100.0);
        return s;
    }
    let mut pow = String::from("10");
    if e < 0 {
        pow.push('⁻');
    }
    for d in e.unsigned_abs().to_string().bytes() {
        pow.push(SUPERSCRIPTS[(d - b'0') as usize]);
    }
    if mant_s == "1" {
        pow
    } else {
        format!("{mant_s}·{pow}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels() {
        assert_eq!(linear_label(0.30000000000000004), "0.3");
        assert_eq!(linear_label(250.0), "250");
        assert_eq!(linear_label(-1.5), "-1.5");
        assert_eq!(linear_label(1e-17), "0");
        assert_eq!(num(1e-4), "1e-4");
        assert_eq!(num(0.1), "0.1");
        assert_eq!(num(1e-2), "1e-2");
        assert_eq!(num(4.0), "4");
    }

    #[test]
    fn point_labels_in_both_styles() {
        assert_eq!(
            point_label(1e-2, 0.1, 1.0, LabelStyle::Exact),
            "I = 1e-2 kg m², m = 1e-1 kg, V = 1 m/s"
        );
        assert_eq!(
            point_label(1e-2, 0.1, 1.0, LabelStyle::Short),
            "I = 1e-2 kg m², m = 0.1 kg, V = 1 m/s"
        );
    }

    #[test]
    fn tick_labels() {
        assert_eq!(tick_label(1e-5), "10⁻⁵");
        assert_eq!(tick_label(1.0000000000000002e-3), "10⁻³");
        assert_eq!(tick_label(9.999999999999998e-3), "10⁻²");
        assert_eq!(tick_label(3e-4), "3·10⁻⁴");
        assert_eq!(tick_label(1.0), "1");
        assert_eq!(tick_label(0.1), "10⁻¹");
        assert_eq!(tick_label(20.0), "20");
        assert_eq!(tick_label(100.0), "10²");
    }
}
