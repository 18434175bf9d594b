//! `--set KEY=VALUE` overrides and `--constants` fragments merged into a
//! template's table.

use crate::error::InputError;

/// Deep-merges `from` into `into` (tables merge, values replace).
pub(super) fn merge(into: &mut toml::Table, from: toml::Table) {
    for (k, v) in from {
        match (into.get_mut(&k), v) {
            (Some(toml::Value::Table(a)), toml::Value::Table(b)) => merge(a, b),
            (_, v) => {
                into.insert(k, v);
            }
        }
    }
}

/// Leaf key paths of a table, dotted.
pub(super) fn leaf_keys(t: &toml::Table, prefix: &str, out: &mut Vec<String>) {
    for (k, v) in t {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(inner) => leaf_keys(inner, &key, out),
            _ => out.push(key),
        }
    }
}

/// Splits `key=value`; the value is read as a TOML value when it is one
/// (`0.58`, `true`, `"text"`, `[1, 2]`), else taken as a bare string
/// (`water`).
pub fn parse_set(arg: &str) -> Result<(String, toml::Value), InputError> {
    let (key, raw) = arg.split_once('=').ok_or_else(|| InputError::SetSyntax {
        arg: arg.to_string(),
    })?;
    let key = key.trim();
    let valid_key = !key.is_empty()
        && key.split('.').all(|s| {
            !s.is_empty()
                && s.chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        });
    if !valid_key {
        return Err(InputError::SetSyntax {
            arg: arg.to_string(),
        });
    }
    let raw = raw.trim();
    let value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()));
    Ok((key.to_string(), value))
}

pub(super) fn insert_path(
    table: &mut toml::Table,
    key: &str,
    value: toml::Value,
) -> Result<(), String> {
    let segs: Vec<&str> = key.split('.').collect();
    let mut t = table;
    for (i, seg) in segs.iter().enumerate() {
        if i + 1 == segs.len() {
            t.insert(seg.to_string(), value);
            return Ok(());
        }
        let entry = t
            .entry(seg.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = match entry {
            toml::Value::Table(inner) => inner,
            _ => {
                return Err(format!(
                    "`{}` is a value, not a table, so `{key}` cannot be set",
                    segs[..=i].join(".")
                ))
            }
        };
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_values_parse_as_toml_or_string() {
        let (k, v) = parse_set("supply.current_a=0.58").unwrap();
        assert_eq!(k, "supply.current_a");
        assert_eq!(v.as_float(), Some(0.58));
        let (_, v) = parse_set("environment.preset=water").unwrap();
        assert_eq!(v.as_str(), Some("water"));
        assert!(parse_set("nokey").is_err());
        assert!(parse_set("=3").is_err());
        assert!(parse_set("a..b=3").is_err());
    }
}
