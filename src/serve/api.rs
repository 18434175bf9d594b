//! The JSON API under the page: templates, schema, build, predict, sweep
//! and files. Every design is read by [`crate::input::load_with`] with the
//! request's `set` list as `--set` overrides, so every value is checked and
//! every error worded as the command line words it.

use super::{assets, schema};
use crate::build::Built;
use crate::error::{BuildError, InputError};
use crate::export::{self, dxf::Version as DxfVersion, Format};
use crate::fab::Profile;
use crate::input::{self, Origins, Source};
use crate::model::text;
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use axum::Json;
use serde::Deserialize;
use serde_json::{json, Value};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// Most `set` overrides in one request.
pub const MAX_SETS: usize = 500;
/// Most points of a sweep.
pub const MAX_SWEEP_POINTS: usize = 2000;

/// What the handlers share: the template given at start and the schema
/// of each template once computed.
pub struct State {
    extra: Option<(String, Source)>,
    schemas: Mutex<HashMap<String, Arc<Value>>>,
}

impl State {
    /// The schema of a template, computed once per template name.
    pub fn schema(&self, name: &str, source: &Source) -> Result<Arc<Value>, ApiError> {
        if let Some(v) = self.schemas.lock().ok().and_then(|c| c.get(name).cloned()) {
            return Ok(v);
        }
        let v = Arc::new(schema::of(source).map_err(ApiError::input)?);
        if let Ok(mut cache) = self.schemas.lock() {
            cache.insert(name.to_string(), v.clone());
        }
        Ok(v)
    }

    /// The state with the command line's template, if any.
    #[must_use]
    pub fn new(extra: Option<Source>) -> State {
        let extra = extra.map(|s| {
            let stem = std::path::Path::new(&s.name)
                .file_stem()
                .map(|x| x.to_string_lossy().to_string())
                .unwrap_or_else(|| "given".into());
            (stem, s)
        });
        State {
            extra,
            schemas: Mutex::new(HashMap::new()),
        }
    }

    /// Template names for the picker, the given one first.
    #[must_use]
    pub fn template_names(&self) -> Vec<String> {
        let mut v: Vec<String> = self.extra.iter().map(|(n, _)| n.clone()).collect();
        for n in assets::names() {
            if !v.iter().any(|x| x == n) {
                v.push(n.to_string());
            }
        }
        v
    }

    /// The template a request names (default: the given one, else the
    /// oscillator). Names are looked up, never opened as paths.
    pub fn source(&self, name: Option<&str>) -> Result<Source, ApiError> {
        let name = match name {
            Some(n) => n,
            None => self
                .extra
                .as_ref()
                .map(|(n, _)| n.as_str())
                .unwrap_or("oscillator"),
        };
        if let Some((n, s)) = &self.extra {
            if n == name {
                return Ok(s.clone());
            }
        }
        assets::template(name).ok_or_else(|| ApiError {
            status: StatusCode::NOT_FOUND,
            message: format!(
                "unknown template {:?}; expected one of {}",
                name.chars().take(80).collect::<String>(),
                self.template_names().join(", ")
            ),
            key: Some("template".into()),
        })
    }
}

/// An error answer: a 4xx (or 500) with the command line's message and,
/// when it is about one key, that key.
#[derive(Debug)]
pub struct ApiError {
    /// HTTP status.
    pub status: StatusCode,
    /// The message `cutfold` would print after `error: `.
    pub message: String,
    /// The dotted key it is about (`supply.current_a`, `template`,
    /// `profile`), when there is one.
    pub key: Option<String>,
}

impl ApiError {
    fn bad(message: impl std::fmt::Display, key: Option<&str>) -> ApiError {
        ApiError {
            status: StatusCode::BAD_REQUEST,
            message: message.to_string(),
            key: key.map(str::to_string),
        }
    }

    fn input(e: InputError) -> ApiError {
        let key = match &e {
            InputError::Value { key, .. } => Some(key.clone()),
            InputError::SetSyntax { arg } => arg.split_once('=').map(|(k, _)| k.trim().to_string()),
            _ => None,
        };
        ApiError {
            status: StatusCode::BAD_REQUEST,
            message: e.to_string(),
            key,
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        (
            self.status,
            Json(json!({ "error": self.message, "key": self.key })),
        )
            .into_response()
    }
}

/// The settings of one request: a template name, `--set` style overrides,
/// the machine profile and the DXF version. As a JSON body, or as the
/// query string `template=…&set=key=value&set=…&profile=…&dxf_version=…`
/// (the page's own address uses the same form).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    /// Built-in template name (see `GET /api/templates`).
    pub template: Option<String>,
    /// Overrides, each `key=value` as after `--set`.
    #[serde(default)]
    pub set: Vec<String>,
    /// Built-in machine profile name (default `plain`).
    pub profile: Option<String>,
    /// `r2000` (default) or `r12`.
    pub dxf_version: Option<String>,
    /// Sweep: lowest current, A.
    pub from_a: Option<f64>,
    /// Sweep: highest current, A.
    pub to_a: Option<f64>,
    /// Sweep: number of points.
    pub points: Option<usize>,
}

impl Settings {
    /// Reads settings from a query string; unknown names are errors.
    pub fn from_query(q: &str) -> Result<Settings, ApiError> {
        let mut s = Settings::default();
        let num = |k: &str, v: &str| -> Result<f64, ApiError> {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    ApiError::bad(
                        format!("{k}: expected a finite number, found {v:?}"),
                        Some(k),
                    )
                })
        };
        for (k, v) in form_urlencoded::parse(q.as_bytes()) {
            match &*k {
                "template" => s.template = Some(v.into_owned()),
                "set" => s.set.push(v.into_owned()),
                "profile" => s.profile = Some(v.into_owned()),
                "dxf_version" => s.dxf_version = Some(v.into_owned()),
                "from_a" => s.from_a = Some(num(&k, &v)?),
                "to_a" => s.to_a = Some(num(&k, &v)?),
                "points" => s.points = Some(num(&k, &v)? as usize),
                other => {
                    return Err(ApiError::bad(
                        format!(
                            "unknown setting {:?}; expected template, set, profile, dxf_version, from_a, to_a or points",
                            other.chars().take(80).collect::<String>()
                        ),
                        None,
                    ))
                }
            }
        }
        Ok(s)
    }
}

/// A design read and built for a request, with how to make its files.
pub struct Loaded {
    /// The built design.
    pub built: Built,
    /// The machine profile.
    pub profile: Profile,
    /// The DXF version.
    pub dxf_version: DxfVersion,
}

/// Reads, checks and builds the design a request describes, as `cutfold
/// build TEMPLATE --set … --profile … --dxf-version …` would.
pub fn load(state: &State, s: &Settings) -> Result<Loaded, ApiError> {
    if s.set.len() > MAX_SETS {
        return Err(ApiError::bad(
            format!(
                "expected at most {MAX_SETS} overrides, found {}",
                s.set.len()
            ),
            None,
        ));
    }
    let profile_name = s.profile.as_deref().unwrap_or("plain");
    let profile = Profile::built_in(profile_name).ok_or_else(|| {
        ApiError::bad(
            format!(
                "--profile: {:?} is not a built-in profile ({})",
                profile_name.chars().take(80).collect::<String>(),
                crate::fab::profile::BUILT_IN.join(", ")
            ),
            Some("profile"),
        )
    })?;
    let dxf_version: DxfVersion = s
        .dxf_version
        .as_deref()
        .unwrap_or("r2000")
        .parse()
        .map_err(|e| ApiError::bad(format!("--dxf-version: {e}"), Some("dxf_version")))?;
    let source = state.source(s.template.as_deref())?;
    let design = input::load_with(&source, &[], &s.set).map_err(ApiError::input)?;
    let origins = Origins::new(&source, &[], &s.set).map_err(ApiError::input)?;
    let built = crate::build::build(&design).map_err(|e| {
        let key = match &e {
            BuildError::Parameter { key, .. } => Some(key.clone()),
            _ => None,
        };
        let status = match e {
            BuildError::Overlap(_) => StatusCode::UNPROCESSABLE_ENTITY,
            _ => StatusCode::BAD_REQUEST,
        };
        ApiError {
            status,
            message: origins.build_message(&e),
            key,
        }
    })?;
    Ok(Loaded {
        built,
        profile,
        dxf_version,
    })
}

fn options(l: &Loaded, formats: Vec<Format>) -> export::Options {
    export::Options {
        profile: l.profile.clone(),
        preview: false,
        dxf_version: l.dxf_version,
        dxf_curves: None,
        formats,
    }
}

/// Every file `cutfold build` writes for these settings, as (name,
/// bytes); a design-rule error is a 422 with the command line's message.
pub fn files(l: &Loaded) -> Result<Vec<(String, Vec<u8>)>, ApiError> {
    let unprocessable = |m: String| ApiError {
        status: StatusCode::UNPROCESSABLE_ENTITY,
        message: m,
        key: None,
    };
    let (plan, findings) = crate::fab::drc::gate(&l.built, &l.profile, None)
        .map_err(|e| unprocessable(e.to_string()))?;
    export::render(&l.built, &plan, &findings, &options(l, Vec::new()))
        .map_err(|e| unprocessable(e.to_string()))
}

/// The prediction as the page shows it: the library's prediction (every
/// field), the verdict sentence and the report's period block.
#[must_use]
pub fn prediction(b: &Built) -> Value {
    let p = &b.prediction;
    json!({
        "design": b.design.design.name,
        "headline": text::headline(&b.inputs, p),
        "verdict": text::verdict(&b.inputs, p, "  - "),
        "prediction": p,
    })
}

/// The build answer: the sheet's SVG (as `cutfold build` writes it), the
/// design-rule findings placed on it, the prediction and the folded faces.
#[must_use]
pub fn build_answer(l: &Loaded) -> Value {
    let b = &l.built;
    let (plan, findings) = crate::fab::drc::check_all(&b.sheet, &l.profile, None);
    let svg = plan.as_ref().and_then(|plan| {
        export::render(b, plan, &findings, &options(l, vec![Format::Svg]))
            .ok()
            .and_then(|f| f.into_iter().next())
            .map(|(_, bytes)| String::from_utf8_lossy(&bytes).into_owned())
    });
    let page = export::Page::of(b);
    let placed: Vec<Value> = findings
        .iter()
        .map(|f| {
            let q = page.to_page(kurbo::Point::new(f.at_mm.0, f.at_mm.1));
            json!({
                "finding": f,
                "text": f.to_string(),
                "svg_xy_mm": [q.x, page.height_mm() - q.y],
            })
        })
        .collect();
    // What `drc::gate` would refuse, from the check already made (the same
    // rule as the gate: any error, or no plan).
    let errors: Vec<_> = findings
        .iter()
        .filter(|f| f.severity == crate::fab::drc::Severity::Error)
        .cloned()
        .collect();
    let gate = (plan.is_none() || !errors.is_empty()).then(|| {
        crate::fab::drc::Failed {
            design: b.sheet.design.clone(),
            profile: l.profile.name.clone(),
            errors,
        }
        .to_string()
    });
    let mut v = prediction(b);
    v["svg"] = json!(svg);
    v["findings"] = json!(placed);
    v["cuttable"] = json!(gate.is_none());
    v["gate"] = json!(gate);
    v["folded"] = folded(b);
    v
}

/// Every face of the folded shape as a 3-D polygon, mm, z up.
#[must_use]
pub fn folded(b: &Built) -> Value {
    let faces: Vec<Value> = b
        .sheet
        .faces
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let pts: Vec<[f64; 3]> = f
                .outline
                .flatten(export::obj::TOLERANCE_MM * 4.0)
                .iter()
                .map(|p| {
                    let q = b.folded.point(i, *p);
                    let r = |v: f64| (v * 1e3).round() / 1e3;
                    [r(q.x), r(q.y), r(q.z)]
                })
                .collect();
            json!({ "part": f.part, "face": f.name, "points": pts })
        })
        .collect();
    json!({ "faces": faces, "unreached": b.folded.unreached })
}

/// The period against the supply current around the operating point.
pub fn sweep(l: &Loaded, s: &Settings) -> Result<Value, ApiError> {
    let p = &l.built.prediction;
    let hi_default = p
        .window_a
        .and_then(|(_, hi)| hi)
        .unwrap_or_else(|| p.i_min_a.unwrap_or(0.5) * 1.4)
        .max(p.current_a * 1.1);
    let from = s.from_a.unwrap_or_else(|| p.i_min_a.unwrap_or(0.0) * 0.95);
    let to = s.to_a.unwrap_or(hi_default * 1.05);
    let points = s.points.unwrap_or(120);
    if !(from.is_finite()
        && to.is_finite()
        && (0.0..=20.0).contains(&from)
        && to > from
        && to <= 20.0)
    {
        return Err(ApiError::bad(
            format!("expected 0 <= from_a < to_a <= 20 A, found {from} to {to}"),
            Some("from_a"),
        ));
    }
    if !(2..=MAX_SWEEP_POINTS).contains(&points) {
        return Err(ApiError::bad(
            format!("points: expected 2 to {MAX_SWEEP_POINTS}, found {points}"),
            Some("points"),
        ));
    }
    let mut inp = l.built.inputs.clone();
    let rows: Vec<Value> = (0..points)
        .map(|k| {
            let i = from + (to - from) * k as f64 / (points - 1) as f64;
            inp.current_a = i;
            let q = crate::model::predict_with(&inp, false);
            json!({ "current_a": i, "t_osc_s": q.t_osc_s, "limit": q.limit })
        })
        .collect();
    Ok(json!({
        "current_a": p.current_a,
        "t_osc_s": p.t_osc_s,
        "i_min_a": p.i_min_a,
        "window_a": p.window_a,
        "rows": rows,
    }))
}
