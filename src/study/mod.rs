//! Design studies on top of the model: sweeps over any parameter and the
//! inverse problem (which value gives a target period).
//!
//! A [`Study`] builds the design once. Evaluating a changed value takes the
//! cheapest correct path: the supply current only changes the model's
//! inputs; other model keys (actuator constants, environment, measured beam
//! values, actuator length, whose layout follows it exactly) re-resolve the
//! inputs from the design; geometry keys (`parts.*`, anything else) rebuild
//! the whole sheet.

pub mod table;

use crate::build::{build, Built};
use crate::error::{Error, InputError};
use crate::input::{self, Design, Source};
use crate::model::{self, Prediction};

/// A design and the base build the study varies.
pub struct Study {
    source: Source,
    fragments: Vec<Source>,
    sets: Vec<String>,
    /// The base design.
    pub design: Design,
    /// The base build.
    pub built: Built,
}

/// How a key is re-evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Path {
    /// Only the supply current changes.
    Current,
    /// Model inputs are re-resolved from the design.
    Model,
    /// The sheet is rebuilt.
    Rebuild,
}

/// The evaluation path for a key.
#[must_use]
pub fn path_of(key: &str) -> Path {
    match key {
        "supply.current_a" => Path::Current,
        k if k.starts_with("actuator.")
            || k.starts_with("environment.")
            || k.starts_with("beam.")
            || k.starts_with("model.")
            || k == "material.thickness_mm"
            || k == "material.youngs_modulus_mpa" =>
        {
            Path::Model
        }
        _ => Path::Rebuild,
    }
}

fn set_f64(d: &mut Design, key: &str, v: f64) -> bool {
    let slot: &mut f64 = match key {
        "supply.current_a" => &mut d.supply.current_a,
        "actuator.length_mm" => &mut d.actuator.length_mm,
        "actuator.reference_length_mm" => &mut d.actuator.reference_length_mm,
        "actuator.resistance_ohm" => &mut d.actuator.resistance_ohm,
        "actuator.stiffness_n_per_mm" => &mut d.actuator.stiffness_n_per_mm,
        "actuator.thermal_force_n_per_c" => &mut d.actuator.thermal_force_n_per_c,
        "material.thickness_mm" => &mut d.material.thickness_mm,
        "material.youngs_modulus_mpa" => &mut d.material.youngs_modulus_mpa,
        "model.cooling_fraction" => &mut d.model.cooling_fraction,
        "model.snap_duration_s" => &mut d.model.snap_duration_s,
        _ => {
            let opt: &mut Option<f64> = match key {
                "actuator.second_length_mm" => &mut d.actuator.second_length_mm,
                "environment.c_th_ws_per_c" => &mut d.environment.c_th_ws_per_c,
                "environment.lambda_w_per_c" => &mut d.environment.lambda_w_per_c,
                "environment.cooling_time_constant_s" => &mut d.environment.cooling_time_constant_s,
                "beam.w_rise_mm" => &mut d.beam.w_rise_mm,
                "beam.w_snap_mm" => &mut d.beam.w_snap_mm,
                "beam.w_snap_back_mm" => &mut d.beam.w_snap_back_mm,
                "beam.f_snap_n" => &mut d.beam.f_snap_n,
                "beam.f_snap_back_n" => &mut d.beam.f_snap_back_n,
                _ => return false,
            };
            *opt = Some(v);
            return true;
        }
    };
    *slot = v;
    true
}

impl Study {
    /// Loads and builds the base design (template, constant fragments,
    /// overrides).
    pub fn new(source: Source, fragments: Vec<Source>, sets: Vec<String>) -> Result<Study, Error> {
        let design = input::load_with(&source, &fragments, &sets)?;
        let built = build(&design)?;
        Ok(Study {
            source,
            fragments,
            sets,
            design,
            built,
        })
    }

    /// Prediction with `values` (key, value) applied on top of the base.
    /// `full = false` skips words and the stall-current search.
    pub fn evaluate(&self, values: &[(String, f64)], full: bool) -> Result<Prediction, Error> {
        let worst = values
            .iter()
            .map(|(k, _)| path_of(k))
            .fold(Path::Current, |a, b| match (a, b) {
                (Path::Rebuild, _) | (_, Path::Rebuild) => Path::Rebuild,
                (Path::Model, _) | (_, Path::Model) => Path::Model,
                _ => Path::Current,
            });
        match worst {
            Path::Current => {
                let mut inp = self.built.inputs.clone();
                for (_, v) in values {
                    check_value("supply.current_a", *v)?;
                    inp.current_a = *v;
                }
                Ok(model::predict_with(&inp, full))
            }
            Path::Model => {
                let mut d = self.design.clone();
                for (k, v) in values {
                    if !set_f64(&mut d, k, *v) {
                        return self.rebuild(values, full);
                    }
                }
                input::check(&d).map_err(vary_error)?;
                let mut derived = self.derived();
                derived.actuator_length_mm = [
                    d.actuator.length_mm,
                    d.actuator.second_length_mm.unwrap_or(d.actuator.length_mm),
                ];
                derived.beam.thickness_mm = d.material.thickness_mm;
                derived.beam.youngs_modulus_mpa = d.material.youngs_modulus_mpa;
                let inp = model::resolve(&d, &derived);
                Ok(model::predict_with(&inp, full))
            }
            Path::Rebuild => self.rebuild(values, full),
        }
    }

    fn derived(&self) -> model::DerivedGeometry {
        let b = &self.built;
        model::DerivedGeometry {
            actuator_length_mm: [
                b.inputs.actuators[0].length_mm,
                b.inputs.actuators[1].length_mm,
            ],
            switches: b.inputs.switches,
            preload_n: [b.inputs.halves[0].preload_n, b.inputs.halves[1].preload_n],
            beam: b.inputs.beam,
        }
    }

    fn rebuild(&self, values: &[(String, f64)], full: bool) -> Result<Prediction, Error> {
        let mut sets = self.sets.clone();
        sets.extend(values.iter().map(|(k, v)| format!("{k}={v}")));
        let d = input::load_with(&self.source, &self.fragments, &sets).map_err(|e| match e {
            // The values varied here arrive as overrides; say so.
            InputError::Value {
                mut at,
                key,
                message,
            } if at.file == "--set" => {
                at.file = "--vary".into();
                InputError::Value { at, key, message }
            }
            other => other,
        })?;
        // A study needs the prediction only: skip the tolerance Monte Carlo.
        let mut d = d;
        d.tolerance.samples = 0;
        let b = build(&d)?;
        Ok(if full {
            b.prediction
        } else {
            model::predict_with(&b.inputs, false)
        })
    }

    /// Solves for the value of `key` in `[lo, hi]` that gives `target_s`.
    ///
    /// Scans the range (the period need not be monotonic in every key),
    /// then bisects the first sign change of T − target. Returns every
    /// solution found, in order, or an explanation when there is none.
    pub fn solve(
        &self,
        key: &str,
        target_s: f64,
        lo: f64,
        hi: f64,
        samples: usize,
    ) -> Result<Solution, Error> {
        let f = |v: f64| -> Option<f64> {
            self.evaluate(&[(key.to_string(), v)], false)
                .ok()
                .and_then(|p| p.t_osc_s)
                .map(|t| t - target_s)
        };
        let n = samples.max(8);
        let xs: Vec<f64> = (0..=n)
            .map(|k| lo + (hi - lo) * k as f64 / n as f64)
            .collect();
        let ys: Vec<Option<f64>> = xs.iter().map(|&x| f(x)).collect();
        let mut roots = Vec::new();
        for k in 0..n {
            if let (Some(a), Some(b)) = (ys[k], ys[k + 1]) {
                if a == 0.0 {
                    roots.push(xs[k]);
                } else if a.signum() != b.signum() {
                    let (mut l, mut h, mut fl) = (xs[k], xs[k + 1], a);
                    for _ in 0..100 {
                        let m = 0.5 * (l + h);
                        match f(m) {
                            Some(fm) if fm.signum() == fl.signum() => {
                                l = m;
                                fl = fm;
                            }
                            Some(_) => h = m,
                            None => break,
                        }
                    }
                    roots.push(0.5 * (l + h));
                }
            }
        }
        if let Some(&last) = ys.last() {
            if last == Some(0.0) {
                roots.push(hi);
            }
        }
        let periods: Vec<f64> = ys.iter().flatten().map(|d| d + target_s).collect();
        let range = (
            periods.iter().copied().fold(f64::INFINITY, f64::min),
            periods.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        );
        Ok(Solution {
            key: key.to_string(),
            target_s,
            values: roots,
            searched: (lo, hi),
            reachable_s: (!periods.is_empty()).then_some(range),
            oscillating_samples: periods.len(),
            samples: n + 1,
        })
    }
}

/// Answer of [`Study::solve`].
#[derive(Clone, Debug, serde::Serialize)]
pub struct Solution {
    /// Key solved for.
    pub key: String,
    /// Target period, s.
    pub target_s: f64,
    /// Values that give the target, in increasing order.
    pub values: Vec<f64>,
    /// Range searched.
    pub searched: (f64, f64),
    /// Shortest and longest period found in the range, s (`None`: it never
    /// oscillates there).
    pub reachable_s: Option<(f64, f64)>,
    /// Samples of the scan that oscillate.
    pub oscillating_samples: usize,
    /// Samples in the scan.
    pub samples: usize,
}

impl Solution {
    /// Why no value works, in words with numbers (`None` if one does).
    #[must_use]
    pub fn explain(&self) -> Option<String> {
        if !self.values.is_empty() {
            return None;
        }
        Some(match self.reachable_s {
            None => format!(
                "no value of {} from {} to {} makes the design oscillate",
                self.key, self.searched.0, self.searched.1
            ),
            Some((lo, hi)) => format!(
                "no value of {} from {} to {} gives {:.3} s: periods there run from {:.3} s to {:.3} s",
                self.key, self.searched.0, self.searched.1, self.target_s, lo, hi
            ),
        })
    }
}

impl Study {
    /// A sensible range to search `key` in when the user gives none: from
    /// the threshold current to the stall current (or three times the
    /// threshold) for the current, 20–500 mm for actuator lengths, half to
    /// twice the design's value otherwise.
    pub fn default_range(&self, key: &str) -> Result<(f64, f64), Error> {
        let p = &self.built.prediction;
        let needs_range = |why: &str| {
            Error::Input(InputError::Value {
                at: crate::error::Location {
                    file: "--for".into(),
                    line: None,
                    column: None,
                },
                key: key.to_string(),
                message: format!("{why}; give --range LO:HI"),
            })
        };
        Ok(match key {
            "supply.current_a" => {
                let lo = p.i_min_a.unwrap_or(0.01) * (1.0 + 1e-6);
                let hi = p
                    .stall
                    .as_ref()
                    .and_then(|s| s.i_stall_a)
                    .unwrap_or(lo * 3.0);
                (lo, hi.max(lo * 1.01))
            }
            "actuator.length_mm" | "actuator.second_length_mm" => (20.0, 500.0),
            _ => {
                let base = lookup(&self.built, key)
                    .ok_or_else(|| needs_range("not a numeric key of this design"))?;
                if base == 0.0 {
                    return Err(needs_range("its value is 0"));
                }
                let (a, b) = (base * 0.5, base * 2.0);
                (a.min(b), a.max(b))
            }
        })
    }
}

/// The numeric value of a dotted key in a built design's parameters.
#[must_use]
pub fn lookup(built: &Built, key: &str) -> Option<f64> {
    let params = crate::export::json::parameters(built);
    let mut v = &params;
    for seg in key.split('.') {
        v = v.get(seg)?;
    }
    v.as_f64()
}

/// A value a sweep or solve set that is out of range.
fn vary_error(e: crate::error::Invalid) -> Error {
    Error::Input(InputError::Value {
        at: crate::error::Location {
            file: "--vary".into(),
            line: None,
            column: None,
        },
        key: e.key,
        message: e.message,
    })
}

fn check_value(key: &str, v: f64) -> Result<(), Error> {
    input::check_range(key, v, 0.0, 20.0, "A").map_err(vary_error)
}

/// Most points of a sweep of the supply current alone (the model's cheap
/// path: a few seconds).
pub const MAX_SWEEP_POINTS: usize = 5_000_000;
/// Most points of a sweep that changes other model constants.
pub const MAX_MODEL_SWEEP_POINTS: usize = 1_000_000;
/// Most points of a sweep that rebuilds the sheet at every point.
pub const MAX_REBUILD_SWEEP_POINTS: usize = 20_000;

/// The number of points of a sweep over `vary`, checked against the limit
/// for the slowest path any of its keys takes; the error names the limit.
pub fn sweep_points(vary: &[Vary]) -> Result<usize, Error> {
    let total: f64 = vary.iter().map(|v| v.count() as f64).product();
    let (limit, what) = match vary.iter().map(|v| path_of(&v.key)).max() {
        Some(Path::Rebuild) => (MAX_REBUILD_SWEEP_POINTS, "a sweep that rebuilds the sheet"),
        Some(Path::Model) => (MAX_MODEL_SWEEP_POINTS, "a sweep of model constants"),
        _ => (MAX_SWEEP_POINTS, "a sweep"),
    };
    if total > limit as f64 {
        let args: Vec<String> = vary
            .iter()
            .map(|v| format!("{}={}:{}:{}", v.key, v.from, v.to, v.step))
            .collect();
        return Err(Error::Input(InputError::Value {
            at: crate::error::Location {
                file: format!("--vary {}", args.join(" --vary ")),
                line: None,
                column: None,
            },
            key: vary
                .iter()
                .map(|v| v.key.as_str())
                .collect::<Vec<_>>()
                .join(" × "),
            message: format!("{total:.0} points, more than the {limit} {what} may have"),
        }));
    }
    Ok(total as usize)
}

/// A range to sweep: `KEY=FROM:TO:STEP`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Vary {
    /// Dotted key.
    pub key: String,
    /// First value.
    pub from: f64,
    /// Last value (included when the step lands on it).
    pub to: f64,
    /// Step (> 0).
    pub step: f64,
}

impl Vary {
    /// Parses `KEY=FROM:TO:STEP`.
    pub fn parse(arg: &str) -> Result<Vary, InputError> {
        let bad = |why: &str| InputError::Value {
            at: crate::error::Location {
                file: format!("--vary {arg}"),
                line: None,
                column: None,
            },
            key: arg.split('=').next().unwrap_or("").to_string(),
            message: format!(
                "{why}; expected KEY=FROM:TO:STEP, e.g. supply.current_a=0.53:0.66:0.005"
            ),
        };
        let (key, spec) = arg.split_once('=').ok_or_else(|| bad("no `=`"))?;
        let key_ok = !key.trim().is_empty()
            && key.trim().split('.').all(|s| {
                !s.is_empty()
                    && s.chars()
                        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            });
        if !key_ok {
            return Err(bad("no valid KEY before `=`"));
        }
        let parts: Vec<&str> = spec.split(':').collect();
        if parts.len() != 3 {
            return Err(bad("expected three numbers"));
        }
        let num = |s: &str| s.trim().parse::<f64>().ok().filter(|v| v.is_finite());
        let (from, to, step) = match (num(parts[0]), num(parts[1]), num(parts[2])) {
            (Some(a), Some(b), Some(c)) => (a, b, c),
            _ => return Err(bad("FROM, TO and STEP must be numbers")),
        };
        if step <= 0.0 || to < from {
            return Err(bad("STEP must be positive and TO at least FROM"));
        }
        let v = Vary {
            key: key.trim().to_string(),
            from,
            to,
            step,
        };
        // Counted in floating point first: a tiny step must not overflow.
        let n = ((to - from) / step + 1e-9).floor() + 1.0;
        if n.is_nan() || n > MAX_SWEEP_POINTS as f64 {
            return Err(bad(&format!(
                "{n:.3e} points, more than the {MAX_SWEEP_POINTS} a sweep may have"
            )));
        }
        Ok(v)
    }

    /// Number of values.
    #[must_use]
    pub fn count(&self) -> usize {
        ((self.to - self.from) / self.step + 1e-9).floor() as usize + 1
    }

    /// The k-th value.
    #[must_use]
    pub fn value(&self, k: usize) -> f64 {
        // Computed from k, not accumulated, so values never drift.
        let v = self.from + self.step * k as f64;
        (v * 1e12).round() / 1e12
    }
}

/// One row of a sweep.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Row {
    /// Values of the varied keys, in `--vary` order (held in the row
    /// itself up to two keys: a sweep of a million points allocates
    /// nothing per point).
    pub values: smallvec::SmallVec<[f64; 2]>,
    /// Predicted period, s.
    pub t_osc_s: Option<f64>,
    /// Whether it oscillates.
    pub oscillates: bool,
    /// Threshold current, A.
    pub i_min_a: Option<f64>,
    /// What stops it, if anything.
    pub limit: Option<&'static str>,
    /// Eq. 2 period, s.
    pub t_osc_eq2_s: Option<f64>,
    /// Leftover-heat period, s.
    pub t_osc_leftover_s: Option<f64>,
    /// Reset margin (reset force minus leftover force), N.
    pub stall_margin_n: Option<f64>,
}

/// Points evaluated per chunk of a streamed sweep: the chunk is spread over
/// the cores, then handed on in order (memory stays at two chunks: one
/// computed while the one before is written).
pub const SWEEP_CHUNK: usize = 1 << 15;

/// Runs a 1-D or 2-D sweep; `progress` is called with the number of points
/// done, now and then. Holds every row: for large sweeps use
/// [`sweep_chunks`].
pub fn sweep(study: &Study, vary: &[Vary], progress: &dyn Fn(usize)) -> Result<Vec<Row>, Error> {
    let mut rows = Vec::new();
    sweep_chunks(study, vary, progress, &mut |chunk| {
        rows.extend_from_slice(chunk);
        Ok(())
    })?;
    Ok(rows)
}

/// Checks both ends of every range, so a bad range fails at once instead
/// of after a million points (and before any file is opened).
pub fn check_sweep(study: &Study, vary: &[Vary]) -> Result<(), Error> {
    sweep_points(vary)?;
    for v in vary {
        for x in [v.from, v.value(v.count() - 1)] {
            study.evaluate(&[(v.key.clone(), x)], false)?;
        }
    }
    Ok(())
}

/// Runs a 1-D or 2-D sweep and hands the rows to `sink` in order, a chunk
/// of at most [`SWEEP_CHUNK`] rows at a time, as they are computed. Each
/// chunk's points are evaluated on all cores (rayon) while `sink` takes
/// the chunk before; the rows and their order do not depend on the
/// threads. Stops at the first error in point order (or the first the
/// sink returns): no chunk after it reaches the sink.
pub fn sweep_chunks(
    study: &Study,
    vary: &[Vary],
    progress: &dyn Fn(usize),
    sink: &mut (dyn FnMut(&[Row]) -> Result<(), Error> + Send),
) -> Result<(), Error> {
    use rayon::prelude::*;
    let dims: Vec<usize> = vary.iter().map(Vary::count).collect();
    check_sweep(study, vary)?;
    let total: usize = dims.iter().product();
    // Sweeps of the current alone reuse one set of inputs (the common case,
    // and the one that must reach millions of points in seconds).
    let current_only = vary.len() == 1 && path_of(&vary[0].key) == Path::Current;
    let point = |inp: &mut model::Inputs, n: usize| -> Result<Row, Error> {
        if current_only {
            let v = vary[0].value(n);
            check_value(&vary[0].key, v)?;
            inp.current_a = v;
            return Ok(row(smallvec::smallvec![v], model::outcome(inp)));
        }
        let mut rest = n;
        let mut pairs = Vec::with_capacity(vary.len());
        for (v, &d) in vary.iter().zip(&dims).rev() {
            let k = rest % d;
            rest /= d;
            pairs.push((v.key.clone(), v.value(k)));
        }
        pairs.reverse();
        let p = study.evaluate(&pairs, false)?;
        Ok(row(pairs.iter().map(|&(_, v)| v).collect(), p.outcome()))
    };
    let chunk = |from: usize| -> Result<Vec<Row>, Error> {
        let end = (from + SWEEP_CHUNK).min(total);
        (from..end)
            .into_par_iter()
            .map_init(|| study.built.inputs.clone(), point)
            .collect::<Vec<Result<Row, Error>>>()
            .into_iter()
            .collect()
    };
    // A pipeline of two: the sink writes one chunk while the cores
    // compute the next (writing alone would leave a core idle). The sink
    // still sees every chunk in order, and no chunk after an error.
    let mut ready = chunk(0);
    let mut done = 0;
    while done < total {
        let rows = ready?;
        let next = done + rows.len();
        let (computed, sunk) = rayon::join(|| (next < total).then(|| chunk(next)), || sink(&rows));
        sunk?;
        done = next;
        progress(done);
        ready = computed.unwrap_or_else(|| Ok(Vec::new()));
    }
    progress(total);
    Ok(())
}

fn row(values: smallvec::SmallVec<[f64; 2]>, p: model::Outcome) -> Row {
    Row {
        values,
        t_osc_s: p.t_osc_s,
        oscillates: p.oscillates,
        i_min_a: p.i_min_a,
        limit: p.limit.map(crate::model::Reason::code),
        t_osc_eq2_s: p.t_osc_eq2_s,
        t_osc_leftover_s: p.t_osc_leftover_s,
        stall_margin_n: p.stall_margin_n,
    }
}
