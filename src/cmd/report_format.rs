//! How `peel report` writes numbers and tables: to fixed significant digits, so that the
//! same results give the same bytes on every machine.

/// The median of `values` (the mean of the middle two for an even count); `None` if empty.
pub fn median(mut values: Vec<f64>) -> Option<f64> {
    values.sort_by(f64::total_cmp);
    match values.len() {
        0 => None,
        n if n % 2 == 1 => Some(values[n / 2]),
        n => Some(0.5 * (values[n / 2 - 1] + values[n / 2])),
    }
}

/// A table row of these cells.
pub fn row(cells: &[&str]) -> Vec<String> {
    cells.iter().map(|c| c.to_string()).collect()
}

/// A Markdown table, the first row its header.
pub fn table(rows: &[Vec<String>]) -> String {
    let mut out = String::new();
    for (i, r) in rows.iter().enumerate() {
        out.push_str(&format!("| {} |\n", r.join(" | ")));
        if i == 0 {
            out.push_str(&format!("|{}\n", "---|".repeat(r.len())));
        }
    }
    out
}

/// A coordinate to three significant digits, as the docs write them: `1e-3`, `1.33e-4`,
/// `0.056`, `4`.
pub fn coord(x: f64) -> String {
    if x != 0.0 && (x.abs() < 0.05 || x.abs() >= 1e4) {
        let s = format!("{x:.2e}");
        let (mant, exp) = s.split_once('e').expect("an exponent");
        let mant = mant.trim_end_matches('0').trim_end_matches('.');
        format!("{mant}e{exp}")
    } else {
        let s = sig(x, 3);
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
}

/// `x` to `n` significant digits: fixed notation from 1e-3 to 1e5, else `4.87e9`.
pub fn sig(x: f64, n: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let e = format!("{:.*e}", n.max(1) - 1, x);
    let exp: i32 = e
        .split_once('e')
        .and_then(|(_, p)| p.parse().ok())
        .expect("an exponent");
    if (-3..5).contains(&exp) {
        let rounded: f64 = e.parse().expect("a number");
        let decimals = (n as i32 - 1 - exp).max(0) as usize;
        format!("{rounded:.decimals$}")
    } else {
        e
    }
}

/// A value with its standard error, the error to two significant digits and the value to
/// the same decimal place: `4.44 ± 0.16`, `0.0116 ± 0.0012`.
pub fn with_error(v: f64, s: f64) -> String {
    let se = sig(s, 2);
    if se.contains('e') {
        return format!("{} ± {se}", sig(v, 4));
    }
    let decimals = se.split_once('.').map_or(0, |(_, d)| d.len());
    format!("{v:.decimals$} ± {se}")
}

/// Seconds: whole and grouped from 1000 s (`12 761`), else to three significant digits.
pub fn secs(x: f64) -> String {
    if x.abs() >= 1000.0 {
        let r = x.round();
        let g = grouped(r.abs() as u64);
        if r < 0.0 {
            format!("-{g}")
        } else {
            g
        }
    } else {
        sig(x, 3)
    }
}

/// An integer with its thousands separated by spaces: `1 606 069`.
pub fn grouped(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, ch) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(' ');
        }
        out.push(ch);
    }
    out
}

/// `w` as a share of `total`: `13.1 %`.
pub fn percent(w: f64, total: f64) -> String {
    if total > 0.0 {
        format!("{:.1} %", 100.0 * w / total)
    } else {
        "–".into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_to_fixed_digits() {
        assert_eq!(sig(4.4412345, 4), "4.441");
        assert_eq!(sig(9.99996, 4), "10.00");
        assert_eq!(sig(0.0115678, 3), "0.0116");
        assert_eq!(sig(4.87e9, 3), "4.87e9");
        assert_eq!(sig(-235350.0, 4), "-2.354e5");
        assert_eq!(sig(0.23425504, 6), "0.234255");
        assert_eq!(with_error(4.441122, 0.157931), "4.44 ± 0.16");
        assert_eq!(with_error(0.0115678, 0.0012), "0.0116 ± 0.0012");
        assert_eq!(with_error(-16.07731, 0.00113), "-16.0773 ± 0.0011");
        assert_eq!(with_error(-220409.0, 630.0), "-220409 ± 630");
        assert_eq!(secs(12761.4), "12 761");
        assert_eq!(secs(39.66), "39.7");
        assert_eq!(grouped(1606069), "1 606 069");
        assert_eq!(grouped(999), "999");
        assert_eq!(coord(1e-3), "1e-3");
        assert_eq!(coord(1.3335214321633237e-4), "1.33e-4");
        assert_eq!(coord(0.056234), "0.0562");
        assert_eq!(coord(0.1), "0.1");
        assert_eq!(coord(4.0), "4");
    }

    #[test]
    fn tables_have_a_header_rule() {
        let t = table(&[row(&["a", "b"]), row(&["1", "2"])]);
        assert_eq!(t, "| a | b |\n|---|---|\n| 1 | 2 |\n");
    }
}
