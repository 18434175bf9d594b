//! The design schema of a template as the page's form needs it: every key
//! with its value, type, unit and allowed range.
//!
//! The ranges are the library's own: each number is tried with an
//! out-of-range value through the same loader and build the command line
//! uses, and the range is read back from the error
//! ([`crate::input::range_message`]). So a range changed in a range check
//! is the range the page shows, and no number is written twice.

use crate::error::{BuildError, InputError};
use crate::input::{self, Source};
use serde_json::{json, Value};

/// A value far outside every range, to read a key's range from its error.
const PROBE: f64 = 1.0e12;

/// The unit of a key, from the suffix its name carries.
#[must_use]
pub fn unit_of(key: &str) -> &'static str {
    const UNITS: &[(&str, &str)] = &[
        ("_n_per_mm", "N/mm"),
        ("_ws_per_c", "W·s/°C"),
        ("_w_per_c", "W/°C"),
        ("_n_per_c", "N/°C"),
        ("_mm", "mm"),
        ("_deg", "degrees"),
        ("_mpa", "MPa"),
        ("_ohm", "Ω"),
        ("_a", "A"),
        ("_s", "s"),
        ("_n", "N"),
        ("_v", "V"),
    ];
    let leaf = key.rsplit('.').next().unwrap_or(key);
    UNITS
        .iter()
        .find(|(s, _)| leaf.ends_with(s))
        .map(|(_, u)| *u)
        .unwrap_or("")
}

/// `(lo, hi)` from a range message ("expected a number from LO to HI …").
#[must_use]
pub fn parse_range(message: &str) -> Option<(f64, f64)> {
    let rest = &message[message.find("expected a number from ")? + 23..];
    let (lo, rest) = rest.split_once(" to ")?;
    let hi: String = rest
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.' || *c == '-' || *c == 'e')
        .collect();
    // The message rounds bounds to three decimals (1e-6 reads as 0): the
    // range shown is the one the message states.
    let lo = lo.trim().parse().ok()?;
    Some((lo, hi.parse().ok()?))
}

/// The choices an enumerated key accepts, from serde's "unknown variant
/// `x`, expected one of `a`, `b`" (or "expected `a` or `b`") message.
#[must_use]
pub fn parse_choices(message: &str) -> Vec<String> {
    let Some(i) = message
        .find("unknown variant")
        .and_then(|i| message[i..].find("expected").map(|j| i + j))
    else {
        return Vec::new();
    };
    message[i..]
        .split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

/// The message loading and building with `set` gives for `key`, if any.
fn error_for(source: &Source, key: &str, set: &str) -> Option<String> {
    let sets = [set.to_string()];
    match input::load_with(source, &[], &sets) {
        Err(InputError::Value {
            key: k, message, ..
        }) if k == key => Some(message),
        Err(_) => None,
        Ok(d) => match crate::build::build(&d) {
            Err(BuildError::Parameter { key: k, message }) if k == key => Some(message),
            _ => None,
        },
    }
}

fn leaves(v: &Value, prefix: &str, out: &mut Vec<(String, Value)>) {
    match v {
        Value::Object(m) => {
            for (k, v) in m {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                leaves(v, &key, out);
            }
        }
        _ => out.push((prefix.to_string(), v.clone())),
    }
}

/// The schema of a template: `{"template": name, "keys": [{key, value,
/// type, unit, min, max, choices, optional}]}`. Parts' parameters appear
/// with every default filled in; `kind`, arrays and joins are listed as
/// read-only (`type: "fixed"`).
pub fn of(source: &Source) -> Result<Value, InputError> {
    let design = input::load(source, &[])?;
    let mut top = serde_json::to_value(&design).unwrap_or(Value::Null);
    let parts = crate::build::build(&design)
        .ok()
        .map(|b| serde_json::to_value(&b.parts).unwrap_or(Value::Null));
    if let Value::Object(m) = &mut top {
        m.remove("joins");
        if let Some(p) = parts {
            m.insert("parts".into(), p);
        }
    }
    let mut all = Vec::new();
    leaves(&top, "", &mut all);
    let optional_numbers = [
        "environment.c_th_ws_per_c",
        "environment.lambda_w_per_c",
        "environment.cooling_time_constant_s",
        "actuator.second_length_mm",
        "beam.w_rise_mm",
        "beam.w_snap_mm",
        "beam.w_snap_back_mm",
        "beam.f_snap_n",
        "beam.f_snap_back_n",
    ];
    let keys: Vec<Value> = all
        .into_iter()
        .map(|(key, value)| {
            let unit = unit_of(&key);
            let optional = value.is_null();
            let ty = match &value {
                _ if key.ends_with(".kind") || key == "design.name" => "fixed",
                Value::Number(_) => "number",
                Value::Null if optional_numbers.contains(&key.as_str()) => "number",
                Value::Bool(_) => "bool",
                Value::String(_) => "text",
                _ => "fixed",
            };
            let mut entry = json!({
                "key": key, "value": value, "type": ty, "unit": unit, "optional": optional,
            });
            if ty == "number" {
                let range = [PROBE, -PROBE].iter().find_map(|v| {
                    error_for(source, &key, &format!("{key}={v:e}"))
                        .as_deref()
                        .and_then(parse_range)
                });
                if let Some((lo, hi)) = range {
                    entry["min"] = json!(lo);
                    entry["max"] = json!(hi);
                }
            }
            if ty == "text" {
                let choices = error_for(source, &key, &format!("{key}=\"?\""))
                    .map(|m| parse_choices(&m))
                    .unwrap_or_default();
                if !choices.is_empty() {
                    entry["type"] = json!("choice");
                    entry["choices"] = json!(choices);
                }
            }
            entry
        })
        .collect();
    Ok(json!({ "template": source.name, "keys": keys }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_read_back_from_the_range_message() {
        let m = crate::input::range_message(99.0, 0.0, 20.0, "A");
        assert_eq!(parse_range(&m), Some((0.0, 20.0)));
        let m = crate::input::range_message(-3.0, 0.01, 2.0, "mm");
        assert_eq!(parse_range(&m), Some((0.01, 2.0)));
        let m = crate::input::range_message(1e12, -100.0, 0.0, "N/mm");
        assert_eq!(parse_range(&m), Some((-100.0, 0.0)));
        assert_eq!(parse_range("expected a file-name-safe name"), None);
    }

    #[test]
    fn choices_are_read_from_serde_messages() {
        assert_eq!(
            parse_choices("unknown variant `?`, expected one of `forced-air`, `water`, `custom`"),
            ["forced-air", "water", "custom"]
        );
        assert_eq!(
            parse_choices("unknown variant `?`, expected `eq2` or `leftover`"),
            ["eq2", "leftover"]
        );
        assert!(parse_choices("expected a number from 0 to 20 A, found 99").is_empty());
    }

    #[test]
    fn units_follow_the_key_suffix() {
        assert_eq!(unit_of("supply.current_a"), "A");
        assert_eq!(unit_of("actuator.stiffness_n_per_mm"), "N/mm");
        assert_eq!(unit_of("environment.c_th_ws_per_c"), "W·s/°C");
        assert_eq!(unit_of("parts.frame.wall_fold_deg"), "degrees");
        assert_eq!(unit_of("model.cooling_fraction"), "");
    }
}
