//! Input: design templates (TOML files that declare a design), `--set
//! key=value` overrides and `--constants` fragments, the design schema and
//! the range checks every layer above uses.
//!
//! Loading runs in one direction: text -> syntax check (with positions) ->
//! table -> overrides -> typed [`Design`] (unknown keys are errors) -> range
//! checks. Every error names the file, line:column where there is one, and the
//! dotted key path.

mod check;
pub mod expr;
pub mod include;
mod range;
mod schema;
mod set;
mod source;

pub use crate::error::Invalid;
use crate::error::{InputError, Location};
pub use check::check;
pub use range::{check_range, range_message};
pub use schema::*;
pub use set::parse_set;
use set::{insert_path, leaf_keys, merge};
pub use source::{find_span, locate, parse, read, Source, REFERENCE_NAME, REFERENCE_TEMPLATE};

/// Loads a template with `--set` overrides and checks every value.
pub fn load(source: &Source, sets: &[String]) -> Result<Design, InputError> {
    load_with(source, &[], sets)
}

/// Loads a template, merges constant fragments (`--constants FILE`, e.g.
/// the output of `cutfold fit`) over it, then applies `--set` overrides.
pub fn load_with(
    source: &Source,
    fragments: &[Source],
    sets: &[String],
) -> Result<Design, InputError> {
    let mut merged = Vec::new();
    for f in fragments {
        merged.push(parse(f)?.1);
    }
    let (_, mut table) = parse(source)?;
    for t in merged {
        merge(&mut table, t);
    }
    let origins = Origins::new(source, fragments, sets)?;
    // A --set into a part the design does not have is a typo, unless the
    // same overrides give that new part its kind.
    let parts: Vec<String> = table
        .get("parts")
        .and_then(|p| p.as_table())
        .map(|t| t.keys().cloned().collect())
        .unwrap_or_default();
    for (key, arg) in &origins.sets {
        let Some(rest) = key.strip_prefix("parts.") else {
            continue;
        };
        let part = rest.split('.').next().unwrap_or("");
        let gives_kind = origins
            .sets
            .iter()
            .any(|(k, _)| *k == format!("parts.{part}.kind") || *k == format!("parts.{part}"));
        if !parts.iter().any(|p| p == part) && !gives_kind {
            return Err(InputError::Value {
                at: set_location(arg),
                key: format!("parts.{part}"),
                message: format!(
                    "this design has no part `{part}` (it has: {}; parts of an included template are named through it, e.g. parts.osc.frame)",
                    parts.join(", ")
                ),
            });
        }
    }
    for (key, arg) in &origins.sets {
        let (_, value) = parse_set(arg)?;
        insert_path(&mut table, key, value).map_err(|message| InputError::Value {
            at: set_location(arg),
            key: key.clone(),
            message,
        })?;
    }
    let error = |e: Invalid| InputError::Value {
        at: origins.locate(&e.key),
        key: e.key,
        message: e.message,
    };
    // Includes first (their messages located like any other key), then
    // expressions over the whole expanded design.
    let mut stack = vec![source.name.clone()];
    let expanded = include::expand(table, source, &mut stack).map_err(|e| match e {
        InputError::Value { at, key, message } if at.file == source.name && at.line.is_none() => {
            error(Invalid { key, message })
        }
        e => e,
    })?;
    let mut table = expanded.table;
    expr::evaluate(&mut table).map_err(error)?;
    finite(&toml::Value::Table(table.clone()), "").map_err(error)?;
    let read = |t: toml::Table| -> Result<Design, InputError> {
        serde_path_to_error::deserialize(toml::Value::Table(t)).map_err(|e| {
            error(Invalid::new(
                e.path().to_string(),
                e.inner().message().trim().to_string(),
            ))
        })
    };
    let mut design = read(table)?;
    check(&design).map_err(error)?;
    for u in expanded.units {
        let mut unit = read(u.sections)?;
        // A unit holds sections only: its parts are in the whole design.
        unit.parts.clear();
        unit.joins.clear();
        design.units.push(Unit {
            prefix: u.prefix,
            design: Box::new(unit),
            ports: u.ports,
        });
    }
    Ok(design)
}

/// Every float in the table is finite: NaN and ±inf are refused wherever
/// they stand, before any range check can compare against them.
fn finite(v: &toml::Value, key: &str) -> Result<(), Invalid> {
    match v {
        toml::Value::Float(f) if !f.is_finite() => Err(Invalid::new(
            key,
            format!("expected a finite number, found {f}"),
        )),
        toml::Value::Table(t) => t.iter().try_for_each(|(k, v)| {
            let key = if key.is_empty() {
                k.clone()
            } else {
                format!("{key}.{k}")
            };
            finite(v, &key)
        }),
        toml::Value::Array(a) => a
            .iter()
            .enumerate()
            .try_for_each(|(i, v)| finite(v, &format!("{key}[{i}]"))),
        _ => Ok(()),
    }
}

/// Where each value of a loaded design came from: the template, a
/// `--constants` fragment or a `--set` override. Messages about a key name
/// the place that gave it its value.
#[derive(Clone, Debug)]
pub struct Origins<'a> {
    source: &'a Source,
    /// Included templates by prefix, innermost (longest) first.
    includes: Vec<(String, Source)>,
    fragments: Vec<(&'a Source, Vec<String>)>,
    /// `(key, whole argument)` of each `--set`, in order.
    sets: Vec<(String, String)>,
}

impl<'a> Origins<'a> {
    /// The origins of a design loaded from `source`, `fragments` and
    /// `sets` (as given to [`load_with`]).
    pub fn new(
        source: &'a Source,
        fragments: &'a [Source],
        sets: &[String],
    ) -> Result<Origins<'a>, InputError> {
        let mut frags = Vec::new();
        for f in fragments {
            let (_, t) = parse(f)?;
            let mut keys = Vec::new();
            leaf_keys(&t, "", &mut keys);
            frags.push((f, keys));
        }
        let mut set_keys = Vec::new();
        for arg in sets {
            let (key, _) = parse_set(arg)?;
            set_keys.push((key, arg.clone()));
        }
        // The includes, for keys whose value comes from one of them.
        let mut includes = parse(source)
            .ok()
            .and_then(|(_, t)| include::expand(t, source, &mut vec![source.name.clone()]).ok())
            .map(|e| e.sources)
            .unwrap_or_default();
        includes.sort_by_key(|(p, _)| std::cmp::Reverse(p.len()));
        Ok(Origins {
            source,
            includes,
            fragments: frags,
            sets: set_keys,
        })
    }

    /// Origins when everything came from the template itself.
    #[must_use]
    pub fn template_only(source: &'a Source) -> Origins<'a> {
        Origins {
            source,
            includes: Vec::new(),
            fragments: Vec::new(),
            sets: Vec::new(),
        }
    }

    /// The template's name as given (its path, or the built-in name).
    #[must_use]
    pub fn name(&self) -> &str {
        &self.source.name
    }

    /// A build error as the command line reports it: a parameter error
    /// located where its value came from, any other error after the
    /// template's name.
    #[must_use]
    pub fn build_message(&self, e: &crate::error::BuildError) -> String {
        match e {
            crate::error::BuildError::Parameter { key, message } => {
                let at = self.locate(key);
                format!("{at}: key `{key}`: {message}")
            }
            _ => format!("{}: {e}", self.name()),
        }
    }

    /// Where the value of `key` (a dotted path such as
    /// `parts.frame.span_mm` or `joins[1].fold_deg`) came from: the last
    /// `--set` that touches it, else the last fragment that holds it, else
    /// its line and column in the template (the deepest part of the path
    /// that exists there).
    #[must_use]
    pub fn locate(&self, key: &str) -> Location {
        let touches = |s: &str| {
            s == key
                || key.starts_with(&format!("{s}."))
                || key.starts_with(&format!("{s}["))
                || s.starts_with(&format!("{key}."))
        };
        if let Some((_, arg)) = self.sets.iter().rev().find(|(s, _)| touches(s)) {
            return set_location(arg);
        }
        for (f, keys) in self.fragments.iter().rev() {
            if keys.iter().any(|k| touches(k)) {
                if let Ok(sp) = toml::de::DeTable::parse(&f.text) {
                    return locate(f, find_span(&sp, key));
                }
            }
        }
        // A part of an included template: in its file, unless the
        // including template itself writes that very key.
        if !holds(self.source, key) {
            for (prefix, src) in &self.includes {
                if let Some(rest) = key.strip_prefix(&format!("parts.{prefix}.")) {
                    let inner = format!("parts.{rest}");
                    if holds(src, &inner) {
                        if let Ok(sp) = toml::de::DeTable::parse(&src.text) {
                            return locate(src, find_span(&sp, &inner));
                        }
                    }
                }
            }
        }
        match toml::de::DeTable::parse(&self.source.text) {
            Ok(spans) => locate(self.source, find_span(&spans, key)),
            Err(_) => locate(self.source, None),
        }
    }
}

/// Whether `source` writes `key` itself (every segment of the path).
fn holds(source: &Source, key: &str) -> bool {
    let Ok((_, t)) = parse(source) else {
        return false;
    };
    let mut v = toml::Value::Table(t);
    for seg in key.split('.') {
        let name = seg.split('[').next().unwrap_or(seg);
        match v.get(name) {
            Some(inner) => v = inner.clone(),
            None => return false,
        }
    }
    true
}

/// A value error for `key` of a file read on its own (a profile), at the
/// key's line and column. Designs, with their overrides, locate through
/// [`Origins`].
#[must_use]
pub fn value_error(
    source: &Source,
    spans: &toml::Spanned<toml::de::DeTable<'_>>,
    key: &str,
    message: String,
) -> InputError {
    InputError::Value {
        at: locate(source, find_span(spans, key)),
        key: key.to_string(),
        message,
    }
}

fn set_location(arg: &str) -> Location {
    // A long value is shortened: the message names it, it need not repeat it.
    let shown: String = if arg.chars().count() > 80 {
        arg.chars().take(77).chain("...".chars()).collect()
    } else {
        arg.to_string()
    };
    Location {
        file: format!("--set {shown}"),
        line: None,
        column: None,
    }
}
