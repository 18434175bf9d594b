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
    let valid_key = !key.is_empty() && key.split('.').all(|s| segment(s).is_some());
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

/// One segment of a key path: a name, and an index when it names one
/// entry of a list of tables (`joins[0]`). `None` when it is neither.
fn segment(s: &str) -> Option<(&str, Option<usize>)> {
    let name_ok = |n: &str| {
        !n.is_empty()
            && n.chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    };
    match s.strip_suffix(']').and_then(|r| r.split_once('[')) {
        Some((name, idx)) if name_ok(name) && idx.bytes().all(|b| b.is_ascii_digit()) => {
            Some((name, Some(idx.parse().ok()?)))
        }
        None if name_ok(s) => Some((s, None)),
        _ => None,
    }
}

pub(super) fn insert_path(
    table: &mut toml::Table,
    key: &str,
    value: toml::Value,
) -> Result<(), String> {
    let segs: Vec<&str> = key.split('.').collect();
    let mut t = table;
    for (i, seg) in segs.iter().enumerate() {
        let last = i + 1 == segs.len();
        let entry = match segment(seg) {
            Some((name, Some(idx))) => {
                let here = segs[..i]
                    .iter()
                    .chain([&name])
                    .copied()
                    .collect::<Vec<_>>()
                    .join(".");
                let list = match t.get_mut(name) {
                    Some(toml::Value::Array(list)) => list,
                    _ => return Err(format!("`{here}` is not a list, so `{key}` cannot be set")),
                };
                let n = list.len();
                let slot = list.get_mut(idx).ok_or_else(|| {
                    format!("`{here}` has {n} entries (counted from 0), so `{key}` cannot be set")
                })?;
                if last {
                    *slot = value;
                    return Ok(());
                }
                slot
            }
            _ => {
                if last {
                    t.insert(seg.to_string(), value);
                    return Ok(());
                }
                t.entry(seg.to_string())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            }
        };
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
        assert_eq!(
            parse_set("joins[1].offset_mm=2").unwrap().0,
            "joins[1].offset_mm"
        );
        for bad in [
            "joins[].x=1",
            "joins[a].x=1",
            "[0].x=1",
            "joins[0]x.y=1",
            "joins[-1].x=1",
        ] {
            assert!(parse_set(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn an_index_sets_one_entry_of_a_list_of_tables() {
        let mut t: toml::Table =
            toml::from_str("[[joins]]\noffset_mm = 1.0\n[[joins]]\noffset_mm = 2.0\n").unwrap();
        insert_path(&mut t, "joins[1].offset_mm", toml::Value::Float(5.0)).unwrap();
        let offsets: Vec<f64> = t["joins"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| j["offset_mm"].as_float().unwrap())
            .collect();
        assert_eq!(offsets, [1.0, 5.0]);
        assert_eq!(
            insert_path(&mut t, "joins[2].offset_mm", toml::Value::Float(5.0)).unwrap_err(),
            "`joins` has 2 entries (counted from 0), so `joins[2].offset_mm` cannot be set"
        );
        assert_eq!(
            insert_path(&mut t, "supply[0].x", toml::Value::Float(5.0)).unwrap_err(),
            "`supply` is not a list, so `supply[0].x` cannot be set"
        );
    }
}
