//! Tick label formats.

/// Tick label with about three significant digits for ticks `step` apart, without "-0".
pub(crate) fn auto(v: f64, step: f64) -> String {
    let decimals = if step > 0.0 && step.is_finite() {
        (1.0 - step.log10().floor()).clamp(0.0, 6.0) as usize
    } else {
        2
    };
    let s = format!("{:.*}", decimals, v + 0.0);
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// Tick label rounded to `decimals` decimals, without the "-0.00" that rounding a tiny negative
/// gives.
pub(crate) fn fixed(v: f64, decimals: u8) -> String {
    let scale = 10f64.powi(i32::from(decimals));
    let r = (v * scale).round() / scale;
    // Adding 0.0 turns -0.0 into 0.0.
    format!("{:.*}", usize::from(decimals), r + 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_labels_follow_the_step() {
        assert_eq!(auto(1234.5678, 200.0), "1235");
        assert_eq!(auto(0.5, 0.2), "0.50");
        assert_eq!(auto(0.123_456, 0.001), "0.1235");
        assert_eq!(auto(-0.0001, 0.2), "0.00");
        assert_eq!(auto(-0.3, 0.2), "-0.30");
        assert_eq!(auto(1.0, 0.0), "1.00");
    }

    #[test]
    fn fixed_labels_round_and_drop_the_minus_of_zero() {
        assert_eq!(fixed(0.123, 2), "0.12");
        assert_eq!(fixed(-0.004, 2), "0.00");
        assert_eq!(fixed(-0.006, 2), "-0.01");
        assert_eq!(fixed(2.5, 0), "3");
    }
}
