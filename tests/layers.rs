//! The library's layers point one way. Each top-level module of `src/` has
//! a place in [`LAYERS`], lowest first; a module may use its own layer and
//! the ones below it, never one above. The checker reads every `use
//! crate::…` and `crate::…::` path outside comments and test modules
//! (`#[cfg(test)]` blocks and `tests.rs` files may reach up: they are not
//! part of what the library depends on).
//!
//! `cli` is the binary (`src/main.rs` and `src/cli/`): the top, it may use
//! everything.

use std::collections::BTreeMap;
use std::path::Path;

/// The layers, lowest first. Data flows up this list: a template is read
/// (`input`), turned into parts (`components`, whose structures the
/// `mechanics` check reads) joined into a net (`compose`, `sheet`), folded,
/// predicted (`model`), posed in its stable states and checked for
/// assembly and collisions, built, planned for a machine (`fab`), written
/// (`export`), placed on stock (`panel`) and studied (`study`, `plot`).
/// Every check reports a `finding`.
const LAYERS: &[&str] = &[
    "error",
    "input",
    "geom",
    "sheet",
    "finding",
    "mechanics",
    "compose",
    "components",
    "folded",
    "model",
    "states",
    "assembly",
    "collide",
    "circuit",
    "build",
    "fab",
    "export",
    "panel",
    "study",
    "plot",
    "serve",
    "cli",
];

/// The top-level module a source file belongs to (`src/fab/drc.rs` ->
/// `fab`, `src/main.rs` -> `cli`).
fn module_of(rel: &str) -> Option<String> {
    let rel = rel.strip_prefix("src/")?;
    if rel == "main.rs" {
        return Some("cli".into());
    }
    if rel == "lib.rs" {
        return None;
    }
    let first = rel.split('/').next()?;
    Some(first.trim_end_matches(".rs").to_string())
}

/// The top-level modules a line's `crate::` paths name.
fn crate_refs(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = line;
    while let Some(i) = rest.find("crate::") {
        // `cutfold::crate::` cannot occur; `$crate::` is a macro's.
        let before = &rest[..i];
        rest = &rest[i + "crate::".len()..];
        if before.ends_with('$') || before.ends_with(|c: char| c.is_alphanumeric() || c == '_') {
            continue;
        }
        if let Some(group) = rest.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            for name in group[..end].split(',') {
                let name = name.trim().split("::").next().unwrap_or("").trim();
                if !name.is_empty() {
                    out.push(name.to_string());
                }
            }
        } else {
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            if !name.is_empty() {
                out.push(name);
            }
        }
    }
    out
}

/// Every use of a higher layer: `file:line: a -> b`.
fn back_edges(files: &[(String, String)], layers: &[&str]) -> Vec<String> {
    let rank: BTreeMap<&str, usize> = layers.iter().enumerate().map(|(i, l)| (*l, i)).collect();
    let mut out = Vec::new();
    for (rel, text) in files {
        let Some(module) = module_of(rel) else {
            continue;
        };
        // A module's `tests.rs` is its unit tests.
        if rel.ends_with("/tests.rs") {
            continue;
        }
        let Some(&own) = rank.get(module.as_str()) else {
            out.push(format!("{rel}: module `{module}` has no layer"));
            continue;
        };
        if module == "cli" {
            continue;
        }
        for (n, line) in text.lines().enumerate() {
            let code = line.trim_start();
            if code.starts_with("#[cfg(test)]") {
                break;
            }
            if code.starts_with("//") {
                continue;
            }
            for r in crate_refs(code) {
                match rank.get(r.as_str()) {
                    Some(&other) if other > own => {
                        out.push(format!("{rel}:{}: {module} -> {r}", n + 1));
                    }
                    _ => {}
                }
            }
        }
    }
    out
}

fn sources(dir: &Path, root: &Path, out: &mut Vec<(String, String)>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            sources(&p, root, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            let rel = p
                .strip_prefix(root)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/");
            out.push((rel, std::fs::read_to_string(&p).unwrap()));
        }
    }
}

#[test]
fn every_module_uses_only_its_own_layer_and_those_below() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    sources(&root.join("src"), root, &mut files);
    assert!(files.len() > 30, "found only {} source files", files.len());
    let edges = back_edges(&files, LAYERS);
    assert!(edges.is_empty(), "back-edges:\n{}", edges.join("\n"));
}

#[test]
fn the_checker_finds_a_back_edge() {
    let fixture = vec![
        (
            "src/fab/order.rs".to_string(),
            "use super::Item;\nuse crate::export::DOCUMENT_ORDER;\n".to_string(),
        ),
        (
            "src/model/fit.rs".to_string(),
            "use crate::{error::InputError, build};\n// crate::export in a comment\n#[cfg(test)]\nmod tests { use crate::study; }\n"
                .to_string(),
        ),
        (
            "src/export/svg.rs".to_string(),
            "use crate::fab::Plan;\nlet x = crate::geom::snap(1.0);\n".to_string(),
        ),
    ];
    let edges = back_edges(&fixture, LAYERS);
    assert_eq!(
        edges,
        vec![
            "src/fab/order.rs:2: fab -> export".to_string(),
            "src/model/fit.rs:1: model -> build".to_string(),
        ]
    );
}

#[test]
fn an_unknown_module_is_reported() {
    let fixture = vec![("src/extra.rs".to_string(), String::new())];
    assert_eq!(
        back_edges(&fixture, LAYERS),
        vec!["src/extra.rs: module `extra` has no layer".to_string()]
    );
}
