//! Design templates: TOML files that declare a design, plus `--set key=value`
//! overrides.
//!
//! Loading runs in one direction: text -> syntax check (with positions) ->
//! table -> overrides -> typed [`Design`] (unknown keys are errors) -> range
//! checks. Every error names the file, line:column where there is one, and the
//! dotted key path.

use crate::error::{InputError, Location};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The reference oscillator template, built in so `cutfold build` works with
/// no file at all.
pub const REFERENCE_TEMPLATE: &str = include_str!("../templates/oscillator.toml");
/// The name the built-in template reports in messages.
pub const REFERENCE_NAME: &str = "<built-in templates/oscillator.toml>";

/// A template's text and the name to report it by.
#[derive(Clone, Debug)]
pub struct Source {
    /// File path as given, or [`REFERENCE_NAME`].
    pub name: String,
    /// TOML text.
    pub text: String,
}

impl Source {
    /// Reads a template file.
    pub fn from_file(path: &str) -> Result<Source, InputError> {
        let text = std::fs::read_to_string(path).map_err(|source| InputError::Read {
            file: path.to_string(),
            source,
        })?;
        Ok(Source {
            name: path.to_string(),
            text,
        })
    }

    /// The built-in reference oscillator.
    pub fn reference() -> Source {
        Source {
            name: REFERENCE_NAME.to_string(),
            text: REFERENCE_TEMPLATE.to_string(),
        }
    }
}

/// A whole design as declared by a template.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// Name and description.
    pub design: DesignInfo,
    /// Sheet material.
    #[serde(default)]
    pub material: Material,
    /// Power supply.
    #[serde(default)]
    pub supply: Supply,
    /// Cooling environment.
    #[serde(default)]
    pub environment: Environment,
    /// CSCP actuator.
    #[serde(default)]
    pub actuator: Actuator,
    /// Measured beam characteristics (override the geometry model).
    #[serde(default)]
    pub beam: BeamMeasured,
    /// Period model options.
    #[serde(default)]
    pub model: ModelOptions,
    /// Parts by instance name; each table has a `kind` and that component's
    /// parameters.
    #[serde(default)]
    pub parts: BTreeMap<String, toml::Table>,
    /// How parts join, in placement order.
    #[serde(default)]
    pub joins: Vec<JoinSpec>,
}

impl Design {
    /// The built-in reference oscillator, as a value to edit from a design
    /// script.
    pub fn reference() -> Design {
        load(&Source::reference(), &[]).expect("the built-in template is valid")
    }

    /// Adds (or replaces) part `name` with a component's parameters.
    pub fn set_part<C: crate::components::Component>(&mut self, name: &str, params: &C) {
        let mut t = toml::Table::try_from(params).unwrap_or_default();
        t.insert("kind".into(), toml::Value::String(C::KIND.into()));
        self.parts.insert(name.to_string(), t);
    }

    /// Appends a join: `child` (`part.port`) on `parent` with a fold.
    pub fn join(&mut self, parent: &str, child: &str, fold_deg: f64, offset_mm: f64) {
        self.joins.push(JoinSpec {
            parent: parent.into(),
            child: child.into(),
            fold_deg,
            offset_mm,
        });
    }
}

/// Design name and description.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DesignInfo {
    /// Output file stem, e.g. `oscillator`.
    pub name: String,
    /// One line for people.
    #[serde(default)]
    pub description: String,
}

/// Sheet material.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Material {
    /// What to buy.
    pub film: String,
    /// Film thickness, mm.
    pub thickness_mm: f64,
    /// Young's modulus, MPa.
    pub youngs_modulus_mpa: f64,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            film: "DuraLar polyester film".into(),
            thickness_mm: 0.127,
            youngs_modulus_mpa: 4000.0,
        }
    }
}

/// Constant-current supply.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Supply {
    /// Supply current, A.
    pub current_a: f64,
}

impl Default for Supply {
    fn default() -> Self {
        Supply { current_a: 0.60 }
    }
}

/// Cooling environment of the actuators.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Environment {
    /// `forced-air` (the paper's fit), `water`, or `custom`.
    pub preset: String,
    /// Heat capacity C_th at the reference actuator length, W·s/°C
    /// (required for `custom`, overrides the preset otherwise).
    pub c_th_ws_per_c: Option<f64>,
    /// Heat loss coefficient λ at the reference actuator length, W/°C.
    pub lambda_w_per_c: Option<f64>,
    /// Cooling time constant of a released actuator, s (default: C_th/λ).
    pub cooling_time_constant_s: Option<f64>,
}

impl Default for Environment {
    fn default() -> Self {
        Environment {
            preset: "forced-air".into(),
            c_th_ws_per_c: None,
            lambda_w_per_c: None,
            cooling_time_constant_s: None,
        }
    }
}

/// The CSCP actuator (conductive super-coiled polymer).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Actuator {
    /// Tied length between the knots, mm. The layout places the contacts
    /// so the anchors are this far apart with the beam in the rest state
    /// that makes the actuator taut: tied at this length it has no preload.
    pub length_mm: f64,
    /// Length of switch 2's actuator when it differs (asymmetric
    /// oscillator), mm.
    pub second_length_mm: Option<f64>,
    /// Length actually tied when it differs from the layout's `length_mm`,
    /// mm: the stretch (anchor distance minus this) is a preload of
    /// −k × stretch that the model takes into the force balance.
    pub tie_length_mm: Option<f64>,
    /// Same for switch 2 (defaults to `tie_length_mm` when both actuators
    /// share one length), mm.
    pub second_tie_length_mm: Option<f64>,
    /// Length at which the constants below were measured, mm.
    pub reference_length_mm: f64,
    /// Electrical resistance at the reference length, Ω (scales with length).
    pub resistance_ohm: f64,
    /// Spring constant k at the reference length, N/mm (negative: tension
    /// falls as it shortens; scales with 1/length).
    pub stiffness_n_per_mm: f64,
    /// Thermal force coefficient c_T, N/°C.
    pub thermal_force_n_per_c: f64,
}

impl Default for Actuator {
    fn default() -> Self {
        Actuator {
            length_mm: 69.0,
            second_length_mm: None,
            tie_length_mm: None,
            second_tie_length_mm: None,
            reference_length_mm: 69.0,
            resistance_ohm: 3.8,
            stiffness_n_per_mm: -0.28,
            thermal_force_n_per_c: 1.6e-2,
        }
    }
}

/// Measured beam characteristics; any given here overrides the value the
/// geometry model derives.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct BeamMeasured {
    /// Centre position of the arch apex before a pull, mm (negative).
    pub w_rise_mm: Option<f64>,
    /// Snap-through position, mm (negative: before flat).
    pub w_snap_mm: Option<f64>,
    /// Snap-back position, mm (positive, mirrored frame of switch 2).
    pub w_snap_back_mm: Option<f64>,
    /// Snap-through force, N.
    pub f_snap_n: Option<f64>,
    /// Snap-back force, N.
    pub f_snap_back_n: Option<f64>,
}

/// Options of the period model.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ModelOptions {
    /// `eq2` (the paper's: each pull starts at ambient) or `leftover`
    /// (steady state: each pull starts warm).
    pub heat: String,
    /// Fraction of the threshold force below which a released actuator
    /// counts as cooled (defines T_cool).
    pub cooling_fraction: f64,
    /// Duration of one snap, s, added twice per period.
    pub snap_duration_s: f64,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            heat: "eq2".into(),
            cooling_fraction: 0.25,
            snap_duration_s: 0.0,
        }
    }
}

/// One join: the child part's port on the parent's port, with a fold.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct JoinSpec {
    /// `part.port` of the placed parent.
    pub parent: String,
    /// `part.port` of the part being placed.
    pub child: String,
    /// Fold angle, degrees; valley positive, mountain negative.
    pub fold_deg: f64,
    /// Shift along the parent port from centred, mm.
    #[serde(default)]
    pub offset_mm: f64,
}

/// Loads a template with `--set` overrides and checks every value.
pub fn load(source: &Source, sets: &[String]) -> Result<Design, InputError> {
    load_with(source, &[], sets)
}

/// Deep-merges `from` into `into` (tables merge, values replace).
fn merge(into: &mut toml::Table, from: toml::Table) {
    for (k, v) in from {
        match (into.get_mut(&k), v) {
            (Some(toml::Value::Table(a)), toml::Value::Table(b)) => merge(a, b),
            (_, v) => {
                into.insert(k, v);
            }
        }
    }
}

fn syntax_error(source: &Source, e: &toml::de::Error) -> InputError {
    InputError::Syntax {
        at: locate(source, e.span().map(|s| s.start)),
        message: e.message().trim().to_string(),
    }
}

/// Parses TOML twice: with positions (for messages) and as a table.
pub fn parse(
    source: &Source,
) -> Result<(toml::Spanned<toml::de::DeTable<'_>>, toml::Table), InputError> {
    let spans = toml::de::DeTable::parse(&source.text).map_err(|e| syntax_error(source, &e))?;
    let table = toml::from_str(&source.text).map_err(|e| syntax_error(source, &e))?;
    Ok((spans, table))
}

/// Reads a TOML file into `T` (unknown keys are errors when `T` denies
/// them), then runs `check`; every error carries its line:column and key.
pub fn read<T: serde::de::DeserializeOwned>(
    source: &Source,
    check: impl Fn(&T) -> Result<(), (String, String)>,
) -> Result<T, InputError> {
    let (spans, table) = parse(source)?;
    let v: T = serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
        let key = e.path().to_string();
        value_error(
            source,
            &spans,
            &[],
            &key,
            e.inner().message().trim().to_string(),
        )
    })?;
    check(&v).map_err(|(key, message)| value_error(source, &spans, &[], &key, message))?;
    Ok(v)
}

/// Leaf key paths of a table, dotted.
fn leaf_keys(t: &toml::Table, prefix: &str, out: &mut Vec<String>) {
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

/// Loads a template, merges constant fragments (`--constants FILE`, e.g.
/// the output of `cutfold fit`) over it, then applies `--set` overrides.
pub fn load_with(
    source: &Source,
    fragments: &[Source],
    sets: &[String],
) -> Result<Design, InputError> {
    let mut frag_keys: Vec<(usize, String)> = Vec::new();
    let mut merged = Vec::new();
    for (i, f) in fragments.iter().enumerate() {
        let (_, t) = parse(f)?;
        let mut keys = Vec::new();
        leaf_keys(&t, "", &mut keys);
        frag_keys.extend(keys.into_iter().map(|k| (i, k)));
        merged.push(t);
    }
    let (spans, mut table) = parse(source)?;
    for t in merged {
        merge(&mut table, t);
    }
    let mut set_keys = Vec::new();
    for arg in sets {
        let (key, value) = parse_set(arg)?;
        insert_path(&mut table, &key, value).map_err(|message| InputError::Value {
            at: set_location(),
            key: key.clone(),
            message,
        })?;
        set_keys.push(key);
    }
    // A key a fragment set (and no --set overrode) is reported in the
    // fragment's file.
    let located = |key: &str, message: String| -> InputError {
        let in_set = set_keys
            .iter()
            .any(|s| s == key || key.starts_with(&format!("{s}.")));
        if !in_set {
            if let Some((i, _)) = frag_keys.iter().find(|(_, k)| k == key) {
                let f = &fragments[*i];
                if let Ok(sp) = toml::de::DeTable::parse(&f.text) {
                    return InputError::Value {
                        at: locate(f, find_span(&sp, key)),
                        key: key.to_string(),
                        message,
                    };
                }
            }
        }
        value_error(source, &spans, &set_keys, key, message)
    };
    let design: Design =
        serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
            let key = e.path().to_string();
            let message = e.inner().message().trim().to_string();
            located(&key, message)
        })?;
    check(&design).map_err(|(key, message)| located(&key, message))?;
    Ok(design)
}

/// Builds a value error for `key`, located in `--set` when an override set
/// it, else in the file.
pub fn value_error(
    source: &Source,
    spans: &toml::Spanned<toml::de::DeTable<'_>>,
    set_keys: &[String],
    key: &str,
    message: String,
) -> InputError {
    let from_set = set_keys.iter().any(|s| {
        s == key || key.starts_with(&format!("{s}.")) || s.starts_with(&format!("{key}."))
    });
    let at = if from_set {
        set_location()
    } else {
        locate(source, find_span(spans, key))
    };
    InputError::Value {
        at,
        key: key.to_string(),
        message,
    }
}

fn set_location() -> Location {
    Location {
        file: "--set".into(),
        line: None,
        column: None,
    }
}

/// Line and column (1-based) of a byte offset.
pub fn locate(source: &Source, offset: Option<usize>) -> Location {
    let (line, column) = match offset {
        Some(off) => {
            let off = off.min(source.text.len());
            let before = &source.text[..off];
            let line = before.matches('\n').count() + 1;
            let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            (Some(line), Some(col))
        }
        None => (None, None),
    };
    Location {
        file: source.name.clone(),
        line,
        column,
    }
}

/// Byte offset of the deepest existing key along a dotted path like
/// `parts.frame.span_mm` or `joins[1].fold_deg`.
pub fn find_span(spans: &toml::Spanned<toml::de::DeTable<'_>>, key: &str) -> Option<usize> {
    let mut best = None;
    let mut table = Some(spans.get_ref());
    let mut value: Option<&toml::Spanned<toml::de::DeValue<'_>>> = None;
    for seg in split_path(key) {
        match seg {
            PathSeg::Key(k) => {
                let t = match (table, value) {
                    (Some(t), None) => t,
                    (_, Some(v)) => match v.get_ref() {
                        toml::de::DeValue::Table(t) => t,
                        _ => return best,
                    },
                    _ => return best,
                };
                let hit = t.iter().find(|(name, _)| name.get_ref().as_ref() == k);
                match hit {
                    Some((name, v)) => {
                        best = Some(name.span().start);
                        value = Some(v);
                        table = None;
                    }
                    None => return best,
                }
            }
            PathSeg::Index(i) => {
                let Some(v) = value else { return best };
                match v.get_ref() {
                    toml::de::DeValue::Array(a) => match a.get(i) {
                        Some(item) => {
                            best = Some(item.span().start);
                            value = Some(item);
                        }
                        None => return best,
                    },
                    _ => return best,
                }
            }
        }
    }
    best
}

enum PathSeg<'a> {
    Key(&'a str),
    Index(usize),
}

fn split_path(key: &str) -> Vec<PathSeg<'_>> {
    let mut out = Vec::new();
    for part in key.split('.') {
        let mut rest = part;
        if let Some(i) = rest.find('[') {
            if i > 0 {
                out.push(PathSeg::Key(&rest[..i]));
            }
            rest = &rest[i..];
            while let Some(stripped) = rest.strip_prefix('[') {
                let end = stripped.find(']').unwrap_or(stripped.len());
                if let Ok(n) = stripped[..end].parse() {
                    out.push(PathSeg::Index(n));
                }
                rest = stripped.get(end + 1..).unwrap_or("");
            }
        } else if !rest.is_empty() {
            out.push(PathSeg::Key(rest));
        }
    }
    out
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

fn insert_path(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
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

/// A value and the range it must lie in, as an error message.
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
pub fn check_range(
    key: &str,
    v: f64,
    lo: f64,
    hi: f64,
    unit: &str,
) -> Result<(), (String, String)> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err((key.to_string(), range_message(v, lo, hi, unit)))
    }
}

/// Checks every value of a design; the error is (key, message).
pub fn check(d: &Design) -> Result<(), (String, String)> {
    if d.design.name.is_empty()
        || !d
            .design
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
    {
        return Err((
            "design.name".into(),
            format!(
                "expected a file-name-safe name (letters, digits, - and _), found {:?}",
                d.design.name
            ),
        ));
    }
    check_range(
        "material.thickness_mm",
        d.material.thickness_mm,
        0.01,
        2.0,
        "mm",
    )?;
    check_range(
        "material.youngs_modulus_mpa",
        d.material.youngs_modulus_mpa,
        1.0,
        1.0e6,
        "MPa",
    )?;
    check_range("supply.current_a", d.supply.current_a, 0.0, 20.0, "A")?;
    check_range(
        "actuator.length_mm",
        d.actuator.length_mm,
        10.0,
        500.0,
        "mm",
    )?;
    if let Some(l) = d.actuator.second_length_mm {
        check_range("actuator.second_length_mm", l, 10.0, 500.0, "mm")?;
    }
    for (key, v) in [
        ("actuator.tie_length_mm", d.actuator.tie_length_mm),
        (
            "actuator.second_tie_length_mm",
            d.actuator.second_tie_length_mm,
        ),
    ] {
        if let Some(l) = v {
            check_range(key, l, 10.0, 500.0, "mm")?;
        }
    }
    check_range(
        "actuator.reference_length_mm",
        d.actuator.reference_length_mm,
        1.0,
        1000.0,
        "mm",
    )?;
    check_range(
        "actuator.resistance_ohm",
        d.actuator.resistance_ohm,
        1e-3,
        1e4,
        "Ω",
    )?;
    check_range(
        "actuator.stiffness_n_per_mm",
        d.actuator.stiffness_n_per_mm,
        -100.0,
        0.0,
        "N/mm",
    )?;
    check_range(
        "actuator.thermal_force_n_per_c",
        d.actuator.thermal_force_n_per_c,
        1e-6,
        10.0,
        "N/°C",
    )?;
    match d.environment.preset.as_str() {
        "forced-air" | "water" => {}
        "custom" => {
            if d.environment.c_th_ws_per_c.is_none() || d.environment.lambda_w_per_c.is_none() {
                return Err((
                    "environment.preset".into(),
                    "`custom` needs environment.c_th_ws_per_c and environment.lambda_w_per_c"
                        .into(),
                ));
            }
        }
        other => {
            return Err((
                "environment.preset".into(),
                format!("expected one of forced-air, water, custom, found {other:?}"),
            ))
        }
    }
    if let Some(c) = d.environment.c_th_ws_per_c {
        check_range("environment.c_th_ws_per_c", c, 1e-6, 100.0, "W·s/°C")?;
    }
    if let Some(l) = d.environment.lambda_w_per_c {
        check_range("environment.lambda_w_per_c", l, 1e-6, 100.0, "W/°C")?;
    }
    if let Some(t) = d.environment.cooling_time_constant_s {
        check_range("environment.cooling_time_constant_s", t, 1e-3, 1e4, "s")?;
    }
    let b = &d.beam;
    if let Some(v) = b.w_rise_mm {
        check_range("beam.w_rise_mm", v, -50.0, -0.01, "mm")?;
    }
    if let Some(v) = b.w_snap_mm {
        check_range("beam.w_snap_mm", v, -50.0, 0.0, "mm")?;
        if let Some(r) = b.w_rise_mm {
            if v <= r {
                return Err((
                    "beam.w_snap_mm".into(),
                    format!("expected a snap position past the apex (greater than beam.w_rise_mm = {r}), found {v}"),
                ));
            }
        }
    }
    if let Some(v) = b.w_snap_back_mm {
        check_range("beam.w_snap_back_mm", v, 0.0, 50.0, "mm")?;
    }
    if let Some(v) = b.f_snap_n {
        check_range("beam.f_snap_n", v, 1e-6, 100.0, "N")?;
    }
    if let Some(v) = b.f_snap_back_n {
        check_range("beam.f_snap_back_n", v, 1e-6, 100.0, "N")?;
    }
    match d.model.heat.as_str() {
        "eq2" | "leftover" => {}
        other => {
            return Err((
                "model.heat".into(),
                format!("expected eq2 or leftover, found {other:?}"),
            ))
        }
    }
    check_range(
        "model.cooling_fraction",
        d.model.cooling_fraction,
        1e-6,
        0.999,
        "",
    )?;
    check_range(
        "model.snap_duration_s",
        d.model.snap_duration_s,
        0.0,
        10.0,
        "s",
    )?;
    for (name, part) in &d.parts {
        if !part.contains_key("kind") {
            return Err((
                format!("parts.{name}.kind"),
                "every part needs a `kind` (e.g. beam-frame, biased-contact)".into(),
            ));
        }
    }
    for (i, j) in d.joins.iter().enumerate() {
        for (field, v) in [("parent", &j.parent), ("child", &j.child)] {
            if v.split_once('.').is_none() {
                return Err((
                    format!("joins[{i}].{field}"),
                    format!("expected `part.port`, found {v:?}"),
                ));
            }
        }
        check_range(
            &format!("joins[{i}].fold_deg"),
            j.fold_deg,
            -180.0,
            180.0,
            "degrees",
        )?;
    }
    Ok(())
}

/// Where the key `key` is: `--set` if an override set it, else its line and
/// column in the template (the deepest part of the path that exists).
pub fn locate_key(source: &Source, sets: &[String], key: &str) -> Location {
    let set_keys: Vec<String> = sets
        .iter()
        .filter_map(|s| s.split_once('=').map(|(k, _)| k.trim().to_string()))
        .collect();
    match toml::de::DeTable::parse(&source.text) {
        Ok(spans) => match value_error(source, &spans, &set_keys, key, String::new()) {
            InputError::Value { at, .. } => at,
            _ => locate(source, None),
        },
        Err(_) => locate(source, None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn src(text: &str) -> Source {
        Source {
            name: "t.toml".into(),
            text: text.into(),
        }
    }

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

    #[test]
    fn locate_counts_lines_and_columns() {
        let s = src("a = 1\nbb = 2\n");
        let at = locate(&s, Some(7));
        assert_eq!((at.line, at.column), (Some(2), Some(2)));
    }

    #[test]
    fn split_path_handles_indices() {
        let segs = split_path("joins[2].fold_deg");
        assert!(matches!(segs[0], PathSeg::Key("joins")));
        assert!(matches!(segs[1], PathSeg::Index(2)));
        assert!(matches!(segs[2], PathSeg::Key("fold_deg")));
    }
}
