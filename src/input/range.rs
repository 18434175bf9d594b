//! Range checks shared by the design, the components and the machine
//! profiles: every number finite and inside its stated range.

use super::Invalid;

/// A value and the range it must lie in, as an error message.
#[must_use]
pub fn range_message(value: f64, lo: f64, hi: f64, unit: &str) -> String {
    let n = |v: f64| {
        let s = format!("{v:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    };
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    format!(
        "expected a number from {} to {}{unit}, found {value}",
        n(lo),
        n(hi)
    )
}

/// Checks `lo <= v <= hi` (and finite) for a key.
pub fn check_range(key: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<(), Invalid> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(Invalid::new(key, range_message(v, lo, hi, unit)))
    }
}
