//! The JSON report: design, sheet size, prediction, model inputs, folded
//! geometry and every parameter. Floats are rounded to 10 significant
//! digits so last-bit differences of a platform's maths library never
//! change the file.

use super::Page;
use crate::build::Built;
use crate::fab::drc::Finding;
use crate::fab::Plan;
use serde_json::{json, Value};

/// The report as a JSON value, with the plain profile's plan.
#[must_use]
pub fn report(built: &Built) -> Value {
    let plain = crate::fab::Profile::default();
    let plan = crate::fab::plan_or_plain(&built.sheet, &plain);
    let findings = crate::fab::drc::check_design(built, &plain, None);
    report_with(built, &plan, &findings)
}

/// Every template value and every part parameter with its defaults filled
/// in, as JSON.
#[must_use]
pub fn parameters(built: &Built) -> Value {
    let mut parameters = serde_json::to_value(&built.design).unwrap_or(Value::Null);
    if let Value::Object(m) = &mut parameters {
        m.insert(
            "parts".into(),
            serde_json::to_value(&built.parts).unwrap_or(Value::Null),
        );
    }
    parameters
}

/// The report for a plan (profile, job statistics) and its design-rule
/// findings.
#[must_use]
pub fn report_with(built: &Built, plan: &Plan, findings: &[Finding]) -> Value {
    let page = Page::of(built);
    let p = &built.prediction;
    let s = &built.sheet;
    let loops = s.boundary_loops();
    let cut_mm: f64 = loops.iter().map(|c| c.perimeter_mm()).sum::<f64>()
        + s.holes
            .iter()
            .map(|h| h.contour.perimeter_mm())
            .sum::<f64>();
    let parameters = parameters(built);
    let mut v = json!({
        "design": built.design.design.name,
        "tool": {"name": "cutfold", "version": env!("CARGO_PKG_VERSION")},
        "sheet": {
            "width_mm": page.width_mm(),
            "height_mm": page.height_mm(),
            "faces": s.faces.len(),
            "folds": s.folds.len(),
            "holes": s.holes.len(),
            "outer_contours": loops.iter().filter(|c| c.is_ccw()).count(),
            "cut_length_mm": cut_mm,
        },
        "period": p,
        "tolerance": built.tolerance,
        "model_inputs": built.inputs,
        "folded": built.folded_report,
        "mechanics": built.mechanics,
        "circuit": built.circuit,
        "fabrication": {
            "job": plan.stats,
            "drc": findings,
        },
        "parameters": parameters,
    });
    // A design of several oscillators reports each one.
    if !built.oscillators.is_empty() {
        v["oscillators"] = built
            .oscillators
            .iter()
            .map(|o| {
                json!({
                    "part": o.part,
                    "prefix": o.prefix,
                    "verdict": crate::model::text::headline(&o.inputs, &o.prediction),
                    "period": o.prediction,
                    "model_inputs": o.inputs,
                    "folded": o.folded_report,
                })
            })
            .collect();
    }
    round(v)
}

/// The report as pretty-printed text with a final newline.
#[must_use]
pub fn to_string(built: &Built) -> String {
    let mut s = serde_json::to_string_pretty(&report(built)).unwrap_or_default();
    s.push('\n');
    s
}

/// The report for a plan and its findings, as text.
#[must_use]
pub fn to_string_with(built: &Built, plan: &Plan, findings: &[Finding]) -> String {
    let mut s =
        serde_json::to_string_pretty(&report_with(built, plan, findings)).unwrap_or_default();
    s.push('\n');
    s
}

/// The compact text embedded in the SVG `<metadata>`: design, tool,
/// prediction and parameters.
#[must_use]
pub fn metadata_string(built: &Built, plan: &Plan) -> String {
    let r = report_with(built, plan, &[]);
    let keep = json!({
        "design": r["design"],
        "tool": r["tool"],
        "period": {
            "t_osc_s": r["period"]["t_osc_s"],
            "i_min_a": r["period"]["i_min_a"],
            "current_a": r["period"]["current_a"],
            "oscillates": r["period"]["oscillates"],
            "model": r["period"]["model"],
        },
        "profile": plan.stats.profile,
        "parameters": r["parameters"],
    });
    serde_json::to_string(&keep).unwrap_or_default()
}

/// Rounds every float to 10 significant digits; non-finite numbers cannot
/// occur (serde_json writes them as null).
pub fn round(v: Value) -> Value {
    match v {
        Value::Number(n) if n.is_f64() => {
            let f = n.as_f64().unwrap_or(0.0);
            if f == 0.0 || !f.is_finite() {
                return json!(0.0);
            }
            let r: f64 = format!("{:.9e}", f).parse().unwrap_or(f);
            json!(r)
        }
        Value::Array(a) => Value::Array(a.into_iter().map(round).collect()),
        Value::Object(m) => Value::Object(m.into_iter().map(|(k, v)| (k, round(v))).collect()),
        other => other,
    }
}
