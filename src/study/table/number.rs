//! Numbers in sweep tables: the standard formatter's digits, through zmij.

use std::fmt::Write as _;

/// Whether no two shortest decimal forms of `v` are equally close to it
/// (then every correct shortest formatter writes the same digits). A tie
/// needs the exact decimal expansion to be at most 18 digits long: an
/// integer of 18 or more digits, or m·2^-k with m·5^k below 10^18.
pub(super) fn tie_free(v: f64) -> bool {
    let bits = v.abs().to_bits();
    let (exp, frac) = ((bits >> 52) as i64, bits & ((1 << 52) - 1));
    let (mut m, mut e) = if exp == 0 {
        (frac, -1074)
    } else {
        (frac | (1 << 52), exp - 1075)
    };
    if m == 0 {
        return true;
    }
    let z = m.trailing_zeros();
    m >>= z;
    e += z as i64;
    if e >= 0 {
        // An integer: exact digits are its own.
        return v.abs() < 1e17;
    }
    let k = (-e) as u32;
    if k > 26 {
        return true;
    }
    (m as u128) * 5u128.pow(k) >= 1_000_000_000_000_000_000
}

/// Appends `v` exactly as `format!("{v}")` would (shortest round-trip
/// digits, never an exponent), through zmij: the standard formatter is the
/// slowest part of a million-row table. zmij (the formatter serde_json
/// uses, so already built) gives the same shortest digits; only its
/// notation differs (`1.0`, `1e-7`, `1e+16`), which is rewritten here
/// (tested against the standard formatter).
pub(super) fn num(s: &mut String, v: f64) {
    if !v.is_finite() || !tie_free(v) {
        let _ = write!(s, "{v}");
        return;
    }
    let mut b = zmij::Buffer::new();
    let r = b.format_finite(v);
    // zmij's exponent, if any, is one of its last five bytes (`e-324` is
    // the longest): scanned by byte, since `str::find` with a char sets
    // up a searcher that costs more than the whole number.
    let tail = r.len().saturating_sub(5);
    let Some(e) = r.as_bytes()[tail..]
        .iter()
        .position(|&b| b == b'e')
        .map(|k| tail + k)
    else {
        s.push_str(r.strip_suffix(".0").unwrap_or(r));
        return;
    };
    let exp: i32 = r[e + 1..].parse().unwrap_or(0);
    let mant = &r[..e];
    let (neg, mant) = match mant.strip_prefix('-') {
        Some(m) => (true, m),
        None => (false, mant),
    };
    let (int, frac) = mant.split_once('.').unwrap_or((mant, ""));
    let digits: String = int.chars().chain(frac.chars()).collect();
    // The decimal point sits after `point` digits.
    let point = int.len() as i32 + exp;
    if neg {
        s.push('-');
    }
    if point <= 0 {
        s.push_str("0.");
        s.extend(std::iter::repeat_n('0', (-point) as usize));
        s.push_str(&digits);
    } else if point as usize >= digits.len() {
        s.push_str(&digits);
        s.extend(std::iter::repeat_n('0', point as usize - digits.len()));
    } else {
        s.push_str(&digits[..point as usize]);
        s.push('.');
        s.push_str(&digits[point as usize..]);
    }
}
