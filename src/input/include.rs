//! Templates as parts: `[parts.osc] template = "oscillator"` brings in that
//! design's parts and joins under the prefix `osc.`, so a swimmer is the
//! oscillator plus what is its own.
//!
//! An include's table holds `template` (a built-in name, or a path relative
//! to the including file), an optional `set` table of overrides by dotted
//! key (`"supply.current_a" = 0.58`, or nested tables), and optional part
//! overrides named after the included template's parts (`[parts.osc.frame]
//! beam_width_mm = 12`, the same key path `--set parts.osc.frame.…` uses
//! and every message reports). Includes nest to any depth; a template that
//! includes itself, directly or not, is refused with the chain.
//!
//! The included design's design-level sections (`design`, `material`,
//! `supply`, `environment`, `actuator`, `beam`, `model`, `tolerance`,
//! `params`) are the
//! defaults of the including one: for each include, its own sections, then
//! the including template's, then the include's `set`. The first include
//! (in name order) gives the whole design's sections; each include's
//! effective sections are kept as a [`Unit`] for the parts under its
//! prefix (their actuators, their period).

use super::set::{insert_path, merge};
use super::source::{parse, Source};
use crate::error::{InputError, Location};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Every template shipped with cutfold, by name: what `template = "…"`
/// finds when no file of that name sits beside the including template.
pub const BUILT_IN: &[(&str, &str)] = &[
    (
        "oscillator",
        include_str!("../../templates/oscillator.toml"),
    ),
    ("switch", include_str!("../../templates/switch.toml")),
    (
        "asymmetric-oscillator",
        include_str!("../../templates/asymmetric-oscillator.toml"),
    ),
    ("swimmer", include_str!("../../templates/swimmer.toml")),
    (
        "led-flasher",
        include_str!("../../templates/led-flasher.toml"),
    ),
    ("stirrer", include_str!("../../templates/stirrer.toml")),
    (
        "twin-oscillator",
        include_str!("../../templates/twin-oscillator.toml"),
    ),
];

/// Keys of a design table that are sections, not parts or joins.
pub const SECTIONS: &[&str] = &[
    "design",
    "material",
    "supply",
    "environment",
    "actuator",
    "beam",
    "model",
    "tolerance",
    "params",
];

/// Deepest nesting of templates in templates.
pub const MAX_DEPTH: usize = 8;

/// One included template after expansion: its prefix and the sections
/// (as a table) that hold for the parts under it.
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    /// The include's part name, e.g. `osc` (nested: `outer.osc`).
    pub prefix: String,
    /// Its effective design-level sections.
    pub sections: toml::Table,
    /// The ports it exposes, as flat `part.port` names.
    pub ports: BTreeMap<String, String>,
}

/// A template table with every include expanded.
#[derive(Clone, Debug, Default)]
pub struct Expanded {
    /// The flat table: sections, prefixed parts, joins, ports.
    pub table: toml::Table,
    /// The includes, in name order (nested ones with their full prefix).
    pub units: Vec<Unit>,
    /// Included sources, by prefix, for messages.
    pub sources: Vec<(String, Source)>,
}

fn error(at: &Source, key: &str, message: String) -> InputError {
    InputError::Value {
        at: Location {
            file: at.name.clone(),
            line: None,
            column: None,
        },
        key: key.to_string(),
        message,
    }
}

/// Finds an included template: a file beside the including one (the name
/// as given, or with `.toml`), else a built-in template of that name.
fn find(name: &str, from: &Source) -> Option<Source> {
    let base = Path::new(&from.name).parent().map(Path::to_path_buf);
    let is_file = !from.name.starts_with('<');
    if is_file {
        let dir = base.unwrap_or_else(|| PathBuf::from("."));
        for candidate in [dir.join(name), dir.join(format!("{name}.toml"))] {
            if candidate.is_file() {
                return Source::from_file(&candidate.to_string_lossy()).ok();
            }
        }
    }
    Source::built_in(name)
}

/// Expands every include of `table` (read from `source`). `stack` holds
/// the templates being expanded, outermost first, to refuse cycles.
pub fn expand(
    table: toml::Table,
    source: &Source,
    stack: &mut Vec<String>,
) -> Result<Expanded, InputError> {
    let mut table = table;
    let Some(toml::Value::Table(parts)) = table.remove("parts") else {
        return Ok(Expanded {
            table,
            ..Expanded::default()
        });
    };
    let (includes, own_parts): (Vec<_>, Vec<_>) = parts
        .into_iter()
        .partition(|(_, v)| matches!(v, toml::Value::Table(t) if t.contains_key("template")));
    if includes.is_empty() {
        table.insert(
            "parts".into(),
            toml::Value::Table(own_parts.into_iter().collect()),
        );
        return Ok(Expanded {
            table,
            ..Expanded::default()
        });
    }
    if stack.len() >= MAX_DEPTH {
        return Err(error(
            source,
            "parts",
            format!(
                "templates nest deeper than {MAX_DEPTH}: {}",
                stack.join(" -> ")
            ),
        ));
    }
    let own_sections: toml::Table = SECTIONS
        .iter()
        .filter_map(|k| table.get(*k).map(|v| (k.to_string(), v.clone())))
        .collect();
    // What passes down to the includes: plain values only. An expression
    // is evaluated in the design that writes it, over its own names.
    let passed_down = without_expressions(&own_sections);
    let mut out = Expanded::default();
    let mut flat_parts: toml::Table = own_parts.into_iter().collect();
    let mut joins: Vec<toml::Value> = Vec::new();
    // Exposed ports of each include, already in flat names.
    let mut exposed: BTreeMap<String, BTreeMap<String, String>> = BTreeMap::new();
    let mut first_sections: Option<toml::Table> = None;
    for (prefix, value) in includes {
        let key = format!("parts.{prefix}");
        let toml::Value::Table(mut inc) = value else {
            unreachable!("partitioned on tables")
        };
        if !prefix
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
        {
            return Err(error(
                source,
                &key,
                format!("expected a part name of letters, digits, - and _, found {prefix:?}"),
            ));
        }
        let name = match inc.remove("template") {
            Some(toml::Value::String(s)) => s,
            other => {
                return Err(error(
                    source,
                    &format!("{key}.template"),
                    format!(
                        "expected a template name or path, found {}",
                        other.map_or("nothing".into(), |v| v.to_string())
                    ),
                ))
            }
        };
        let sub = find(&name, source).ok_or_else(|| {
            error(
                source,
                &format!("{key}.template"),
                format!(
                    "no template {name:?} beside {} nor built in (built in: {})",
                    source.name,
                    BUILT_IN.iter().map(|b| b.0).collect::<Vec<_>>().join(", ")
                ),
            )
        })?;
        let id = sub.name.clone();
        if stack.contains(&id) {
            let mut chain = stack.clone();
            chain.push(id);
            return Err(error(
                source,
                &format!("{key}.template"),
                format!("a template may not include itself: {}", chain.join(" -> ")),
            ));
        }
        let (_, mut sub_table) = parse(&sub)?;
        // Overrides: `set` by dotted key, then part tables.
        let set = match inc.remove("set") {
            None => toml::Table::new(),
            Some(toml::Value::Table(t)) => t,
            Some(v) => {
                return Err(error(
                    source,
                    &format!("{key}.set"),
                    format!("expected a table of overrides, found {v}"),
                ))
            }
        };
        let mut set_table = toml::Table::new();
        for (k, v) in set {
            insert_path(&mut set_table, &k, v)
                .map_err(|m| error(source, &format!("{key}.set.{k}"), m))?;
        }
        let sub_parts = sub_table
            .get("parts")
            .and_then(|p| p.as_table())
            .cloned()
            .unwrap_or_default();
        for (part, over) in inc {
            if !sub_parts.contains_key(&part) {
                return Err(error(
                    source,
                    &format!("{key}.{part}"),
                    format!(
                        "{name} has no part `{part}` (it has: {})",
                        sub_parts.keys().cloned().collect::<Vec<_>>().join(", ")
                    ),
                ));
            }
            let mut t = toml::Table::new();
            t.insert(part, over);
            let mut p = toml::Table::new();
            p.insert("parts".into(), toml::Value::Table(t));
            merge(&mut sub_table, p);
        }
        // Sections: the template's, then ours, then the include's `set`.
        let set_parts = set_table.remove("parts");
        merge(&mut sub_table, passed_down.clone());
        merge(&mut sub_table, set_table);
        if let Some(p) = set_parts {
            let mut t = toml::Table::new();
            t.insert("parts".into(), p);
            merge(&mut sub_table, t);
        }
        stack.push(id);
        let inner = expand(sub_table, &sub, stack)?;
        stack.pop();
        let mut inner_table = inner.table;
        // The included template's expressions, in its own names (its
        // [params] may come from ours: that is how values pass down).
        super::expr::evaluate(&mut inner_table).map_err(|e| {
            let at = match toml::de::DeTable::parse(&sub.text) {
                Ok(sp) => super::locate(&sub, super::find_span(&sp, &e.key)),
                Err(_) => super::locate(&sub, None),
            };
            InputError::Value {
                at,
                key: format!("{key} ({}): {}", name, e.key),
                message: e.message,
            }
        })?;
        let sections: toml::Table = SECTIONS
            .iter()
            .filter_map(|k| inner_table.get(*k).map(|v| (k.to_string(), v.clone())))
            .collect();
        if first_sections.is_none() {
            first_sections = Some(sections.clone());
        }
        let unit_at = out.units.len();
        out.units.push(Unit {
            prefix: prefix.clone(),
            sections,
            ports: BTreeMap::new(),
        });
        for u in inner.units {
            out.units.push(Unit {
                prefix: format!("{prefix}.{}", u.prefix),
                sections: u.sections,
                ports: u
                    .ports
                    .into_iter()
                    .map(|(k, v)| (k, format!("{prefix}.{v}")))
                    .collect(),
            });
        }
        out.sources.push((prefix.clone(), sub.clone()));
        for (p, s) in inner.sources {
            out.sources.push((format!("{prefix}.{p}"), s));
        }
        if let Some(toml::Value::Table(ps)) = inner_table.remove("parts") {
            for (n, v) in ps {
                flat_parts.insert(format!("{prefix}.{n}"), v);
            }
        }
        if let Some(toml::Value::Array(js)) = inner_table.remove("joins") {
            for j in js {
                joins.push(prefix_join(j, &prefix));
            }
        }
        let ports: BTreeMap<String, String> = match inner_table.remove("ports") {
            Some(toml::Value::Table(t)) => t
                .into_iter()
                .filter_map(|(k, v)| v.as_str().map(|s| (k, format!("{prefix}.{s}"))))
                .collect(),
            _ => BTreeMap::new(),
        };
        out.units[unit_at].ports.clone_from(&ports);
        exposed.insert(prefix, ports);
    }
    // Our own joins may name an include's exposed ports.
    if let Some(toml::Value::Array(js)) = table.remove("joins") {
        for (i, mut j) in js.into_iter().enumerate() {
            if let toml::Value::Table(t) = &mut j {
                for end in ["parent", "child"] {
                    if let Some(toml::Value::String(s)) = t.get(end).cloned() {
                        let r = resolve_port(&s, &exposed)
                            .map_err(|m| error(source, &format!("joins[{i}].{end}"), m))?;
                        t.insert(end.into(), toml::Value::String(r));
                    }
                }
            }
            joins.push(j);
        }
    }
    if let Some(toml::Value::Table(ports)) = table.get_mut("ports") {
        for (k, v) in ports.iter_mut() {
            if let toml::Value::String(s) = v {
                *s = resolve_port(s, &exposed)
                    .map_err(|m| error(source, &format!("ports.{k}"), m))?;
            }
        }
    }
    // The first include's sections under ours (with our expressions).
    let mut flat = first_sections.unwrap_or_default();
    merge(&mut flat, own_sections);
    for (k, v) in table {
        if !SECTIONS.contains(&k.as_str()) {
            flat.insert(k, v);
        }
    }
    flat.insert("parts".into(), toml::Value::Table(flat_parts));
    flat.insert("joins".into(), toml::Value::Array(joins));
    out.table = flat;
    Ok(out)
}

/// `inc.port` through the include's exposed ports to a flat `part.port`;
/// anything else as it is.
fn resolve_port(
    end: &str,
    exposed: &BTreeMap<String, BTreeMap<String, String>>,
) -> Result<String, String> {
    let Some((inc, port)) = end.split_once('.') else {
        return Ok(end.to_string());
    };
    match exposed.get(inc) {
        None => Ok(end.to_string()),
        Some(ports) => match ports.get(port) {
            Some(flat) => Ok(flat.clone()),
            // `inc.part.port` names an inside part directly.
            None if port.contains('.') => Ok(end.to_string()),
            None => Err(format!(
                "`{inc}` exposes no port `{port}` (it exposes: {})",
                if ports.is_empty() {
                    "none".to_string()
                } else {
                    ports.keys().cloned().collect::<Vec<_>>().join(", ")
                }
            )),
        },
    }
}

fn without_expressions(t: &toml::Table) -> toml::Table {
    t.iter()
        .filter_map(|(k, v)| match v {
            toml::Value::String(s) if s.trim_start().starts_with('=') => None,
            toml::Value::Table(inner) => {
                Some((k.clone(), toml::Value::Table(without_expressions(inner))))
            }
            v => Some((k.clone(), v.clone())),
        })
        .collect()
}

fn prefix_join(mut j: toml::Value, prefix: &str) -> toml::Value {
    if let toml::Value::Table(t) = &mut j {
        for end in ["parent", "child"] {
            if let Some(toml::Value::String(s)) = t.get_mut(end) {
                *s = format!("{prefix}.{s}");
            }
        }
    }
    j
}

impl super::Design {
    /// Brings `other` in as a part named `prefix`, as `[parts.PREFIX]
    /// template = …` does in a template: its parts and joins under
    /// `PREFIX.`, its sections kept for those parts, its exposed ports
    /// reachable as `PREFIX.port` in [`super::Design::join`].
    ///
    /// ```
    /// use cutfold::input::{load, Design, Source};
    /// let osc = load(&Source::built_in("oscillator").unwrap(), &[]).unwrap();
    /// let mut d = osc.clone();
    /// d.include("osc2", &osc);
    /// assert!(d.parts.contains_key("osc2.frame"));
    /// assert_eq!(d.port("osc2.bottom"), "osc2.frame.bottom");
    /// ```
    pub fn include(&mut self, prefix: &str, other: &super::Design) {
        for (n, t) in &other.parts {
            self.parts.insert(format!("{prefix}.{n}"), t.clone());
        }
        for j in &other.joins {
            let mut j = j.clone();
            j.parent = format!("{prefix}.{}", j.parent);
            j.child = format!("{prefix}.{}", j.child);
            self.joins.push(j);
        }
        let mut sections = other.clone();
        sections.parts.clear();
        sections.joins.clear();
        sections.units.clear();
        self.units.push(super::Unit {
            prefix: prefix.to_string(),
            design: Box::new(sections),
            ports: other
                .ports
                .iter()
                .map(|(k, v)| (k.clone(), format!("{prefix}.{v}")))
                .collect(),
        });
        for u in &other.units {
            self.units.push(super::Unit {
                prefix: format!("{prefix}.{}", u.prefix),
                design: u.design.clone(),
                ports: u
                    .ports
                    .iter()
                    .map(|(k, v)| (k.clone(), format!("{prefix}.{v}")))
                    .collect(),
            });
        }
    }

    /// `PREFIX.port` through an include's exposed ports to its flat
    /// `part.port`; any other name as it is.
    #[must_use]
    pub fn port(&self, end: &str) -> String {
        if let Some((prefix, port)) = end.rsplit_once('.') {
            if let Some(u) = self.units.iter().find(|u| u.prefix == prefix) {
                if let Some(flat) = u.ports.get(port) {
                    return flat.clone();
                }
            }
        }
        end.to_string()
    }
}
