//! Tolerance and sensitivity: how far the period can move when the sheet,
//! the folds and the actuator are only as good as their tolerances.
//!
//! A seeded Monte Carlo draws every declared tolerance (`[tolerance]` in the
//! template) uniformly within ± its half-width, re-resolves the model inputs
//! and evaluates the same model as `period` (fast path: no words, no
//! window search). The 5th and 95th percentiles of the periods of the
//! samples that still run give the 90 % band. The random stream is
//! ChaCha8 (rand's portable, documented generator) seeded with
//! `tolerance.seed`, so a seed gives the same band on every platform.
//!
//! Sensitivities are logarithmic derivatives d ln T / d ln x by central
//! differences (±0.1 %), ranked by magnitude.

use super::{predict_with, resolve, resolve_recording, DerivedGeometry, Prediction, Reason};
use crate::input::Design;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;

/// One input's logarithmic sensitivity.
#[derive(Clone, Debug, Serialize)]
pub struct Sensitivity {
    /// The input, as a template key (or a derived length).
    pub input: String,
    /// d ln T / d ln x (dimensionless): 1 % more x gives this many % more
    /// period.
    pub d_ln_t_d_ln_x: f64,
}

/// Result of a tolerance analysis.
#[derive(Clone, Debug, Serialize)]
pub struct Analysis {
    /// 5th and 95th percentile of the period (the delay for one switch),
    /// s; `None` when fewer than 20 samples run.
    pub t_osc_band_s: Option<[f64; 2]>,
    /// Median period, s.
    pub t_osc_median_s: Option<f64>,
    /// Fraction of samples that still run (oscillate, or open).
    pub running_fraction: f64,
    /// Samples that do not run, by reason code.
    pub not_running: BTreeMap<&'static str, u32>,
    /// Number of samples.
    pub samples: u32,
    /// Seed of the random stream.
    pub seed: u64,
    /// Sensitivities, largest magnitude first.
    pub sensitivities: Vec<Sensitivity>,
}

/// The period (or a single switch's delay) of a prediction, s.
fn time_of(p: &Prediction) -> Option<f64> {
    p.t_osc_s.or(p.delay_s)
}

/// Height of the beam clamp above the walls' base folds, mm: a wall folded
/// δ past upright moves its clamp by this times sin δ.
fn clamp_height_mm(design: &Design) -> f64 {
    design
        .parts
        .values()
        .find(|t| t.get("kind").and_then(|v| v.as_str()) == Some("beam-frame"))
        .and_then(|t| t.get("wall_height_mm"))
        .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
        .unwrap_or(14.0)
}

/// The inputs the analysis varies, as offsets from the nominal design.
#[derive(Clone, Copy, Debug, Default)]
struct Offsets {
    /// Added to the beam strip's flat length, mm.
    flat_mm: f64,
    /// Added to the clamp span, mm.
    span_mm: f64,
    /// Added to each actuator's length, mm.
    actuator_mm: [f64; 2],
    /// Relative changes of R, k, C_th, λ.
    r: f64,
    k: f64,
    c_th: f64,
    lambda: f64,
}

/// A design stripped to what the model reads, with C_th and λ pinned to
/// their resolved values (so presets are not re-solved per sample).
fn model_design(design: &Design, derived: &DerivedGeometry) -> Design {
    let mut d = design.clone();
    d.parts.clear();
    d.joins.clear();
    let inp = resolve(&d, derived);
    let a = &inp.actuators[0];
    let s = a.length_mm / inp.reference_length_mm;
    d.environment.c_th_ws_per_c = Some(a.c_th_ws_per_c / s);
    d.environment.lambda_w_per_c = Some(a.lambda_w_per_c / s);
    d
}

fn evaluate(base: &Design, derived: &DerivedGeometry, o: &Offsets) -> Option<f64> {
    let p = predict_at(&mut base.clone(), base, derived, o);
    time_of(&p)
}

/// The prediction with the offsets `o` applied to `base`; `d` is scratch
/// space (a copy of `base`, so no sample clones the design), every varied
/// value in it set afresh from `base`.
fn predict_at(d: &mut Design, base: &Design, derived: &DerivedGeometry, o: &Offsets) -> Prediction {
    let mut g = *derived;
    g.beam.flat_length_mm += o.flat_mm;
    g.beam.span_mm += o.span_mm;
    for k in 0..2 {
        g.actuator_length_mm[k] += o.actuator_mm[k];
    }
    d.actuator.resistance_ohm = base.actuator.resistance_ohm * (1.0 + o.r);
    d.actuator.stiffness_n_per_mm = base.actuator.stiffness_n_per_mm * (1.0 + o.k);
    let (env, base_env) = (&mut d.environment, &base.environment);
    env.c_th_ws_per_c = base_env.c_th_ws_per_c.map(|v| v * (1.0 + o.c_th));
    env.lambda_w_per_c = base_env.lambda_w_per_c.map(|v| v * (1.0 + o.lambda));
    predict_with(&resolve_recording(d, &g, false), false)
}

/// Percentile `q` (0–1) of sorted values, linear between ranks.
fn percentile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo as f64)
}

/// Runs the Monte Carlo and the sensitivities for a built design.
pub fn analyse(design: &Design, derived: &DerivedGeometry) -> Analysis {
    let tol = &design.tolerance;
    let base = model_design(design, derived);
    let clamp = clamp_height_mm(design);
    let mut rng = ChaCha8Rng::seed_from_u64(tol.seed);
    let mut u = move |half: f64| half * (2.0 * rng.random::<f64>() - 1.0);
    // The draws in stream order, then the samples on all cores (the
    // results are gathered in draw order, so the band does not depend on
    // the threads).
    let mut draws = Vec::with_capacity(tol.samples as usize);
    for _ in 0..tol.samples {
        let fold = |d: f64| clamp * d.to_radians().sin();
        draws.push(Offsets {
            flat_mm: u(tol.cut_mm),
            span_mm: u(tol.cut_mm) + fold(u(tol.fold_deg)) + fold(u(tol.fold_deg)),
            actuator_mm: [u(tol.cut_mm), u(tol.cut_mm)],
            r: u(tol.resistance_rel),
            k: u(tol.stiffness_rel),
            c_th: u(tol.c_th_rel),
            lambda: u(tol.lambda_rel),
        });
    }
    let results: Vec<(Option<f64>, Option<Reason>)> = draws
        .par_iter()
        .map_init(
            || base.clone(),
            |d, o| {
                let p = predict_at(d, &base, derived, o);
                (time_of(&p), p.limit)
            },
        )
        .collect();
    let mut times = Vec::with_capacity(results.len());
    let mut not_running = BTreeMap::new();
    for (t, limit) in results {
        match (t, limit) {
            (Some(t), _) => times.push(t),
            (None, r) => {
                *not_running
                    .entry(r.map_or("none", |r| r.code()))
                    .or_insert(0) += 1
            }
        }
    }
    times.sort_by(f64::total_cmp);
    let band = (times.len() >= 20).then(|| [percentile(&times, 0.05), percentile(&times, 0.95)]);
    Analysis {
        t_osc_band_s: band,
        t_osc_median_s: (!times.is_empty()).then(|| percentile(&times, 0.5)),
        running_fraction: if tol.samples == 0 {
            0.0
        } else {
            times.len() as f64 / tol.samples as f64
        },
        not_running,
        samples: tol.samples,
        seed: tol.seed,
        sensitivities: sensitivities(&base, derived),
    }
}

/// d ln T / d ln x of every varied input, largest first.
fn sensitivities(base: &Design, derived: &DerivedGeometry) -> Vec<Sensitivity> {
    const H: f64 = 1e-3;
    let mut out = Vec::new();
    let mut push = |name: &str, f: &dyn Fn(f64) -> Option<f64>| {
        if let (Some(up), Some(dn)) = (f(H), f(-H)) {
            let v = (up.ln() - dn.ln()) / ((1.0 + H).ln() - (1.0 - H).ln());
            if v.is_finite() {
                out.push(Sensitivity {
                    input: name.to_string(),
                    d_ln_t_d_ln_x: v,
                });
            }
        }
    };
    let g = derived;
    let at = |o: Offsets| evaluate(base, derived, &o);
    push("beam flat length", &|h| {
        at(Offsets {
            flat_mm: g.beam.flat_length_mm * h,
            ..Offsets::default()
        })
    });
    push("clamp span", &|h| {
        at(Offsets {
            span_mm: g.beam.span_mm * h,
            ..Offsets::default()
        })
    });
    push("actuator length", &|h| {
        at(Offsets {
            actuator_mm: [g.actuator_length_mm[0] * h, g.actuator_length_mm[1] * h],
            ..Offsets::default()
        })
    });
    let rel = |f: fn(&mut Offsets, f64)| {
        move |h: f64| {
            let mut o = Offsets::default();
            f(&mut o, h);
            at(o)
        }
    };
    push("actuator.resistance_ohm", &rel(|o, h| o.r = h));
    push("actuator.stiffness_n_per_mm", &rel(|o, h| o.k = h));
    push("environment.c_th_ws_per_c", &rel(|o, h| o.c_th = h));
    push("environment.lambda_w_per_c", &rel(|o, h| o.lambda = h));
    let scaled = |set: fn(&mut Design, f64)| {
        move |h: f64| {
            let mut d = base.clone();
            set(&mut d, 1.0 + h);
            time_of(&predict_with(&resolve(&d, derived), false))
        }
    };
    push("supply.current_a", &scaled(|d, s| d.supply.current_a *= s));
    push(
        "actuator.thermal_force_n_per_c",
        &scaled(|d, s| d.actuator.thermal_force_n_per_c *= s),
    );
    push(
        "environment.cooling_ratio",
        &scaled(|d, s| d.environment.cooling_ratio *= s),
    );
    out.sort_by(|a, b| {
        b.d_ln_t_d_ln_x
            .abs()
            .total_cmp(&a.d_ln_t_d_ln_x.abs())
            .then_with(|| a.input.cmp(&b.input))
    });
    out
}

/// The band for the sheet annotation, e.g. `tolerances: 90 % band
/// 3.40-5.60 s`, with
/// the share of samples that run when some do not.
#[must_use]
pub fn band_text(a: &Analysis) -> Option<String> {
    a.t_osc_band_s.map(|[lo, hi]| {
        let share = if a.running_fraction < 1.0 {
            format!(" ({:.0} % of samples run)", a.running_fraction * 100.0)
        } else {
            String::new()
        };
        format!("tolerances: 90 % band {lo:.2}-{hi:.2} s{share}")
    })
}

/// The analysis as text for people: band, share that runs, sensitivities.
#[must_use]
pub fn report_text(a: &Analysis) -> String {
    let mut s = format!(
        "{} samples (seed {}): {:.1} % run; ",
        a.samples,
        a.seed,
        a.running_fraction * 100.0
    );
    match (a.t_osc_band_s, a.t_osc_median_s) {
        (Some([lo, hi]), Some(m)) => {
            s.push_str(&format!("median {m:.3} s, 90 % band {lo:.3}-{hi:.3} s\n"))
        }
        _ => s.push_str("too few run for a band\n"),
    }
    for (code, n) in &a.not_running {
        s.push_str(&format!("  {n} samples do not run: {code}\n"));
    }
    s.push_str("sensitivities d ln T / d ln x, largest first:\n");
    for x in &a.sensitivities {
        s.push_str(&format!("  {:>9.3}  {}\n", x.d_ln_t_d_ln_x, x.input));
    }
    s
}

#[cfg(test)]
mod tests {

    use super::{band_text, percentile, report_text, Analysis, Sensitivity};
    use crate::input::Design;
    use std::collections::BTreeMap;

    fn analysis(band: Option<[f64; 2]>, running: f64) -> Analysis {
        Analysis {
            t_osc_band_s: band,
            t_osc_median_s: band.map(|_| 4.5),
            running_fraction: running,
            not_running: BTreeMap::from([("stall", 50)]),
            samples: 200,
            seed: 7,
            sensitivities: vec![
                Sensitivity {
                    input: "clamp span".into(),
                    d_ln_t_d_ln_x: -2.5,
                },
                Sensitivity {
                    input: "environment.c_th_ws_per_c".into(),
                    d_ln_t_d_ln_x: 1.0,
                },
            ],
        }
    }

    #[test]
    fn the_band_on_the_sheet_gives_the_share_that_runs_only_when_some_do_not() {
        let a = analysis(Some([3.4, 5.6]), 1.0);
        assert_eq!(band_text(&a).unwrap(), "tolerances: 90 % band 3.40-5.60 s");
        let a = analysis(Some([3.4, 5.6]), 0.75);
        assert_eq!(
            band_text(&a).unwrap(),
            "tolerances: 90 % band 3.40-5.60 s (75 % of samples run)"
        );
        assert_eq!(band_text(&analysis(None, 0.05)), None);
    }

    #[test]
    fn the_report_gives_the_band_what_does_not_run_and_the_sensitivities() {
        assert_eq!(
            report_text(&analysis(Some([3.4, 5.6]), 0.75)),
            "200 samples (seed 7): 75.0 % run; median 4.500 s, 90 % band 3.400-5.600 s\n  \
             50 samples do not run: stall\n\
             sensitivities d ln T / d ln x, largest first:\n     \
             -2.500  clamp span\n      \
             1.000  environment.c_th_ws_per_c\n"
        );
        let text = report_text(&analysis(None, 0.05));
        assert!(
            text.starts_with("200 samples (seed 7): 5.0 % run; too few run for a band\n"),
            "{text}"
        );
    }

    #[test]
    fn percentiles_interpolate_between_ranks() {
        let v = [1.0, 2.0, 3.0, 5.0];
        assert_eq!(percentile(&v, 0.0), 1.0);
        assert_eq!(percentile(&v, 0.5), 2.5);
        assert_eq!(percentile(&v, 1.0), 5.0);
        // Rank 2.7: 70 % of the way from 3 to 5.
        assert!((percentile(&v, 0.9) - 4.4).abs() < 1e-12);
    }

    /// The reference with no spread in anything, `samples` samples and an
    /// actuator `length_mm` long.
    fn without_spread(samples: u32, length_mm: f64) -> crate::build::Built {
        let mut d = Design::reference();
        d.actuator.length_mm = length_mm;
        d.tolerance = crate::input::Tolerances {
            cut_mm: 0.0,
            fold_deg: 0.0,
            resistance_rel: 0.0,
            stiffness_rel: 0.0,
            c_th_rel: 0.0,
            lambda_rel: 0.0,
            samples,
            seed: 1,
        };
        crate::build::build(&d).unwrap()
    }

    #[test]
    fn without_spread_every_sample_runs_at_the_nominal_period() {
        // Also for an actuator longer than the one its constants were
        // measured on (69 mm): the samples scale C_th and λ as the
        // nominal does.
        for length in [69.0, 72.0] {
            let b = without_spread(20, length);
            let t = b.prediction.t_osc_s.unwrap();
            let a = &b.tolerance;
            let [lo, hi] = a.t_osc_band_s.unwrap();
            assert!(
                (lo - t).abs() < 1e-9 && (hi - t).abs() < 1e-9,
                "{lo} {hi} {t}"
            );
            assert!((a.t_osc_median_s.unwrap() - t).abs() < 1e-9);
            assert_eq!(a.running_fraction, 1.0);
            assert!(a.not_running.is_empty());
        }
    }

    #[test]
    fn twenty_samples_make_a_band_and_nineteen_do_not() {
        let a = without_spread(20, 69.0).tolerance;
        assert!(a.t_osc_band_s.is_some());
        let a = without_spread(19, 69.0).tolerance;
        assert_eq!(a.t_osc_band_s, None);
        assert!((a.t_osc_median_s.unwrap() - 4.2396).abs() < 1e-4);
        let a = without_spread(0, 69.0).tolerance;
        assert_eq!((a.running_fraction, a.t_osc_median_s), (0.0, None));
    }

    #[test]
    fn the_reference_band_what_does_not_run_and_the_sensitivities() {
        // What `cutfold tolerance` prints for the reference (seed 1, 1000
        // samples): the clamp span's ±2° wall folds stop four samples in
        // five.
        let a = crate::build::build(&Design::reference()).unwrap().tolerance;
        let [lo, hi] = a.t_osc_band_s.unwrap();
        assert!(
            (lo - 3.263).abs() < 1e-3 && (hi - 11.130).abs() < 1e-3,
            "{lo} {hi}"
        );
        assert!((a.t_osc_median_s.unwrap() - 5.018).abs() < 1e-3);
        assert_eq!(a.running_fraction, 0.213);
        assert_eq!(
            a.not_running,
            BTreeMap::from([
                ("below-threshold", 348),
                ("not-bistable", 258),
                ("stall", 181)
            ])
        );
        let expect = [
            ("clamp span", -190.807),
            ("beam flat length", 189.038),
            ("supply.current_a", -5.183),
            ("actuator.thermal_force_n_per_c", -2.591),
            ("actuator.resistance_ohm", -2.591),
            ("environment.lambda_w_per_c", 1.591),
            ("actuator length", -1.168),
            ("actuator.stiffness_n_per_mm", 1.168),
            ("environment.c_th_ws_per_c", 1.000),
            ("environment.cooling_ratio", 0.018),
        ];
        assert_eq!(a.sensitivities.len(), expect.len());
        for (name, v) in expect {
            let s = a.sensitivities.iter().find(|s| s.input == name).unwrap();
            assert!(
                (s.d_ln_t_d_ln_x - v).abs() < 1e-3,
                "{name}: {}",
                s.d_ln_t_d_ln_x
            );
        }
        let mags: Vec<f64> = a
            .sensitivities
            .iter()
            .map(|s| s.d_ln_t_d_ln_x.abs())
            .collect();
        assert!(mags.windows(2).all(|w| w[0] >= w[1]), "{mags:?}");
    }

    #[test]
    fn taller_walls_widen_the_band_a_fold_tolerance_gives() {
        // A wall folded δ past upright moves the clamp by its height × sin δ.
        let width = |wall: f64| {
            let mut d = Design::reference();
            d.tolerance = crate::input::Tolerances {
                cut_mm: 0.0,
                fold_deg: 0.05,
                resistance_rel: 0.0,
                stiffness_rel: 0.0,
                c_th_rel: 0.0,
                lambda_rel: 0.0,
                samples: 100,
                seed: 1,
            };
            d.parts.get_mut("frame").unwrap()["wall_height_mm"] = toml::Value::Float(wall);
            let [lo, hi] = crate::build::build(&d)
                .unwrap()
                .tolerance
                .t_osc_band_s
                .unwrap();
            hi - lo
        };
        let (w14, w28) = (width(14.0), width(28.0));
        assert!(w14 > 0.0 && w28 > 1.5 * w14, "{w14} {w28}");
    }

    #[test]
    fn template_defaults_are_the_model_constants() {
        let d = crate::input::Design::reference();
        assert_eq!(
            d.environment.cooling_ratio,
            super::super::paper::COOLING_RATIO
        );
        assert_eq!(
            d.model.cooling_fraction,
            super::super::paper::RESET_FRACTION
        );
        let m = crate::input::ModelOptions::default();
        assert_eq!(m.cooling_fraction, super::super::paper::RESET_FRACTION);
        let e = crate::input::Environment::default();
        assert_eq!(e.cooling_ratio, super::super::paper::COOLING_RATIO);
    }
}
