//! Parameter expressions: any number in a template may be written as a
//! string starting with `=`, an expression of other values of the design,
//! e.g. `slot_length_mm = "= parts.paddle.blade_width_mm + 2 * clearance_mm"`.
//!
//! A name is a dotted key path of the (expanded) design (`supply.current_a`,
//! `parts.osc.frame.span_mm`) or, without a dot, an entry of `[params]`.
//! Expressions are evaluated in dependency order with evalexpr; a cycle, an
//! unknown name, a result that is not a finite number are errors at the
//! expression's key that name the chain of keys involved.

use crate::error::Invalid;
use evalexpr::{
    build_operator_tree, ContextWithMutableVariables, DefaultNumericTypes, HashMapContext, Node,
    Value,
};
use std::collections::BTreeMap;

/// Most expressions one design may hold.
pub const MAX_EXPRESSIONS: usize = 1_000;
/// Longest expression, characters.
pub const MAX_EXPRESSION_CHARS: usize = 500;

/// Where a value sits: a key path of tables and array indices.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Seg {
    Key(String),
    Index(usize),
}

fn path_text(path: &[Seg]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Seg::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// Every `"= …"` string in the table, with its key path.
fn collect(v: &toml::Value, path: &mut Vec<Seg>, out: &mut Vec<(Vec<Seg>, String)>) {
    match v {
        toml::Value::String(s) if s.trim_start().starts_with('=') => {
            out.push((path.clone(), s.trim_start()[1..].trim().to_string()));
        }
        toml::Value::Table(t) => {
            for (k, v) in t {
                path.push(Seg::Key(k.clone()));
                collect(v, path, out);
                path.pop();
            }
        }
        toml::Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                path.push(Seg::Index(i));
                collect(v, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

/// The value at a dotted name. Part names of included templates hold dots
/// themselves (`osc.frame`), so each level takes the longest key that
/// matches the next segments.
fn lookup<'a>(root: &'a toml::Table, name: &str) -> Option<(&'a toml::Value, Vec<Seg>)> {
    let segs: Vec<&str> = name.split('.').collect();
    let mut table = root;
    let mut path = Vec::new();
    let mut i = 0;
    while i < segs.len() {
        let mut found = None;
        for j in (i + 1..=segs.len()).rev() {
            let key = segs[i..j].join(".");
            if let Some(v) = table.get(&key) {
                found = Some((j, key, v));
                break;
            }
        }
        let (j, key, v) = found?;
        path.push(Seg::Key(key));
        if j == segs.len() {
            return Some((v, path));
        }
        table = v.as_table()?;
        i = j;
    }
    None
}

fn set(root: &mut toml::Table, path: &[Seg], value: toml::Value) {
    let mut cur: &mut toml::Value = match &path[0] {
        Seg::Key(k) => match root.get_mut(k) {
            Some(v) => v,
            None => return,
        },
        Seg::Index(_) => return,
    };
    for seg in &path[1..] {
        cur = match (seg, cur) {
            (Seg::Key(k), toml::Value::Table(t)) => match t.get_mut(k) {
                Some(v) => v,
                None => return,
            },
            (Seg::Index(i), toml::Value::Array(a)) => match a.get_mut(*i) {
                Some(v) => v,
                None => return,
            },
            _ => return,
        };
    }
    *cur = value;
}

/// Integer literals as floats: evalexpr divides integers as integers
/// (`10 / 4` is 2), which no length or current wants. A literal is a run
/// of digits not inside a name; one without `.` or an exponent gets `.0`.
fn floats(expr: &str) -> String {
    let chars: Vec<char> = expr.chars().collect();
    let mut out = String::with_capacity(expr.len() + 8);
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let in_name =
            i > 0 && (chars[i - 1].is_alphanumeric() || chars[i - 1] == '_' || chars[i - 1] == '.');
        if c.is_ascii_digit() && !in_name {
            let start = i;
            while i < chars.len()
                && (chars[i].is_ascii_digit()
                    || chars[i] == '.'
                    || chars[i] == 'e'
                    || chars[i] == 'E'
                    || ((chars[i] == '-' || chars[i] == '+') && matches!(chars[i - 1], 'e' | 'E')))
            {
                i += 1;
            }
            let lit: String = chars[start..i].iter().collect();
            out.push_str(&lit);
            if !lit.contains(['.', 'e', 'E']) {
                out.push_str(".0");
            }
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

/// The name an identifier stands for: dotted names as they are, bare
/// ones in `[params]`.
fn full_name(id: &str) -> String {
    if id.contains('.') {
        id.to_string()
    } else {
        format!("params.{id}")
    }
}

/// Evaluates every expression of `table` in place. Errors name the
/// expression's key and, for cycles and unknown names, the chain.
pub fn evaluate(table: &mut toml::Table) -> Result<(), Invalid> {
    let mut found = Vec::new();
    collect(
        &toml::Value::Table(table.clone()),
        &mut Vec::new(),
        &mut found,
    );
    if found.is_empty() {
        return Ok(());
    }
    if found.len() > MAX_EXPRESSIONS {
        return Err(Invalid::new(
            "",
            format!("more than {MAX_EXPRESSIONS} expressions"),
        ));
    }
    let mut exprs: BTreeMap<String, (Vec<Seg>, String, Node<DefaultNumericTypes>)> =
        BTreeMap::new();
    for (path, text) in found {
        let key = path_text(&path);
        if text.chars().count() > MAX_EXPRESSION_CHARS {
            return Err(Invalid::new(
                key,
                format!("expected an expression of at most {MAX_EXPRESSION_CHARS} characters"),
            ));
        }
        let tree = build_operator_tree::<DefaultNumericTypes>(&floats(&text)).map_err(|e| {
            Invalid::new(
                key.clone(),
                format!("cannot read the expression `{text}`: {e}"),
            )
        })?;
        exprs.insert(key, (path, text, tree));
    }
    // Depth-first in key order: dependencies first, cycles found on the
    // way with the chain that closes them.
    let keys: Vec<String> = exprs.keys().cloned().collect();
    let mut done: BTreeMap<String, f64> = BTreeMap::new();
    for k in &keys {
        let mut chain = Vec::new();
        eval_key(k, table, &exprs, &mut done, &mut chain)?;
    }
    for (k, v) in done {
        let path = &exprs[&k].0;
        // Whole numbers become integers, so counts (`switches`) read too.
        let value = if v.fract() == 0.0 && v.abs() < 9.0e15 {
            toml::Value::Integer(v as i64)
        } else {
            toml::Value::Float(v)
        };
        set(table, path, value);
    }
    Ok(())
}

fn eval_key(
    key: &str,
    table: &toml::Table,
    exprs: &BTreeMap<String, (Vec<Seg>, String, Node<DefaultNumericTypes>)>,
    done: &mut BTreeMap<String, f64>,
    chain: &mut Vec<String>,
) -> Result<f64, Invalid> {
    if let Some(v) = done.get(key) {
        return Ok(*v);
    }
    if let Some(pos) = chain.iter().position(|c| c == key) {
        let mut cycle: Vec<String> = chain[pos..].to_vec();
        cycle.push(key.to_string());
        return Err(Invalid::new(
            chain[pos].clone(),
            format!(
                "expressions depend on each other in a circle: {}",
                cycle.join(" -> ")
            ),
        ));
    }
    let (_, text, tree) = &exprs[key];
    chain.push(key.to_string());
    let mut ctx = HashMapContext::<DefaultNumericTypes>::new();
    for id in tree.iter_variable_identifiers() {
        let name = full_name(id);
        let v = if exprs.contains_key(&name) {
            eval_key(&name, table, exprs, done, chain)?
        } else {
            match lookup(table, &name) {
                Some((toml::Value::Float(f), _)) => *f,
                Some((toml::Value::Integer(i), _)) => *i as f64,
                Some((other, _)) => {
                    return Err(Invalid::new(
                        key,
                        format!("`{id}` in `{text}` is {other}, not a number"),
                    ))
                }
                None => {
                    let via = if chain.len() > 1 {
                        format!(" (via {})", chain.join(" -> "))
                    } else {
                        String::new()
                    };
                    return Err(Invalid::new(
                        chain[0].clone(),
                        format!(
                            "`{id}` in `{text}` names no value of this design{via}; a name is a dotted key the template sets, or an entry of [params]"
                        ),
                    ));
                }
            }
        };
        ctx.set_value(id.to_string(), Value::Float(v))
            .map_err(|e| Invalid::new(key, e.to_string()))?;
    }
    let v = match tree.eval_with_context(&ctx) {
        Ok(Value::Float(f)) => f,
        Ok(Value::Int(i)) => i as f64,
        Ok(other) => {
            return Err(Invalid::new(
                key,
                format!("`{text}` gives {other}, not a number"),
            ))
        }
        Err(e) => return Err(Invalid::new(key, format!("`{text}`: {e}"))),
    };
    if !v.is_finite() {
        return Err(Invalid::new(
            key,
            format!(
                "`{text}` gives {v}{}, not a finite number (a division by zero?)",
                if chain.len() > 1 {
                    format!(" via {}", chain.join(" -> "))
                } else {
                    String::new()
                }
            ),
        ));
    }
    chain.pop();
    done.insert(key.to_string(), v);
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> toml::Table {
        toml::from_str(text).unwrap()
    }

    #[test]
    fn expressions_follow_their_dependencies() {
        let mut t = table(
            "[params]\nclearance_mm = 0.5\ngap = \"= clearance_mm * 3\"\n[parts.paddle]\nblade_width_mm = 12.0\n[parts.frame]\nslot_width_mm = \"= parts.paddle.blade_width_mm + 2 * gap\"\nhalf = \"= 10 / 4\"\n",
        );
        evaluate(&mut t).unwrap();
        assert_eq!(t["parts"]["frame"]["slot_width_mm"].as_integer(), Some(15));
        assert_eq!(t["parts"]["frame"]["half"].as_float(), Some(2.5));
        assert_eq!(t["params"]["gap"].as_float(), Some(1.5));
    }

    #[test]
    fn part_names_with_dots_are_found() {
        let mut t = toml::Table::new();
        let mut parts = toml::Table::new();
        parts.insert(
            "osc.frame".into(),
            toml::Value::Table(table("span_mm = 40.0")),
        );
        parts.insert(
            "tab".into(),
            toml::Value::Table(table("w = \"= parts.osc.frame.span_mm / 8\"")),
        );
        t.insert("parts".into(), toml::Value::Table(parts));
        evaluate(&mut t).unwrap();
        assert_eq!(t["parts"]["tab"]["w"].as_integer(), Some(5));
    }

    #[test]
    fn cycles_unknown_names_and_infinities_are_named() {
        let mut t = table("[params]\na = \"= b + 1\"\nb = \"= c * 2\"\nc = \"= a\"\n");
        let e = evaluate(&mut t).unwrap_err();
        assert_eq!(e.key, "params.a");
        assert!(
            e.message
                .contains("params.a -> params.b -> params.c -> params.a"),
            "{}",
            e.message
        );
        let mut t = table("[params]\na = \"= b + 1\"\nb = \"= nothing * 2\"\n");
        let e = evaluate(&mut t).unwrap_err();
        assert_eq!(e.key, "params.a");
        assert!(
            e.message.contains("`nothing`") && e.message.contains("via params.a -> params.b"),
            "{}",
            e.message
        );
        let mut t = table("[supply]\ncurrent_a = \"= 1 / 0\"\n");
        let e = evaluate(&mut t).unwrap_err();
        assert_eq!(e.key, "supply.current_a");
        assert!(
            e.message.contains("inf") && e.message.contains("division by zero"),
            "{}",
            e.message
        );
    }

    #[test]
    fn literals_become_floats_outside_names() {
        assert_eq!(floats("10 / 4"), "10.0 / 4.0");
        assert_eq!(floats("a2 + 1e3 + 2.5 + x_1"), "a2 + 1e3 + 2.5 + x_1");
        assert_eq!(floats("parts.s2.w * 3"), "parts.s2.w * 3.0");
    }
}
