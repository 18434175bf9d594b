//! Unit tests of the fit.
use super::*;
use crate::build::build;
use crate::input::{load, Source};

fn inputs() -> Inputs {
    inputs_with(&[])
}

/// The reference's model inputs with `--set` values.
fn inputs_with(sets: &[&str]) -> Inputs {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    build(&load(&Source::reference(), &sets).unwrap())
        .unwrap()
        .inputs
}

/// Measured points made by the model of `inp` at `currents`: each
/// period (Eq. 2's when `eq2`, else leftover heat's) times 1 + its noise.
fn model_points(inp: &Inputs, currents: &[f64], noise: &[f64], eq2: bool) -> Vec<Point> {
    let data: Vec<(f64, f64)> = currents
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let mut x = inp.clone();
            x.current_a = i;
            let p = crate::model::predict(&x);
            let t = if eq2 {
                p.t_osc_eq2_s
            } else {
                p.t_osc_leftover_s
            };
            (i, t.unwrap() * (1.0 + noise.get(k).copied().unwrap_or(0.0)))
        })
        .collect();
    pts(&data)
}

/// The fitted constants put into `inp` predict the fitted curve.
fn assert_apply_predicts_the_curve(inp: &Inputs, f: &Fit) {
    for i in [0.55, 0.6, 0.65] {
        let mut x = apply(inp, f);
        x.current_a = i;
        let t = crate::model::predict(&x).t_osc_leftover_s.unwrap();
        assert!((t - curve(inp, f, i).unwrap()).abs() < 1e-9, "{i} A");
    }
}

/// The ±1 % noise of the noisy data sets.
const NOISE: [f64; 6] = [0.01, -0.012, 0.008, -0.005, 0.011, -0.009];
/// The currents of the six-point data sets, A.
const SIX_A: [f64; 6] = [0.55, 0.57, 0.6, 0.62, 0.65, 0.7];

fn pts(v: &[(f64, f64)]) -> Vec<Point> {
    v.iter()
        .enumerate()
        .map(|(k, &(i, t))| Point {
            current_a: i,
            period_s: t,
            row: k + 2,
        })
        .collect()
}

#[test]
fn the_default_model_fits_both_measured_points() {
    let inp = inputs();
    let f = fit(&inp, &pts(&[(0.60, 3.93), (0.63, 3.15)])).unwrap();
    assert_eq!(f.model, "leftover");
    for (i, t) in crate::model::paper::MEASURED {
        let got = curve(&inp, &f, i).unwrap();
        assert!((got - t).abs() < 0.01 * t, "{i} A: {got} vs {t}");
    }
    assert!(f.comparison.is_none());
}

#[test]
fn the_two_measured_points_give_the_refit() {
    let eq2 = inputs_with(&["model.heat=eq2"]);
    let f = fit(&eq2, &pts(&[(0.60, 3.93), (0.63, 3.15)])).unwrap();
    assert!((f.c_th - 2.77e-2).abs() < 0.005e-2, "{}", f.c_th);
    assert!((f.lambda - 2.30e-2).abs() < 0.005e-2, "{}", f.lambda);
    assert!(f.rms_residual_s < 1e-6);
    assert!(f.c_th_uncertainty.is_none());
}

#[test]
fn noise_free_model_data_recovers_the_constants() {
    let inp = inputs();
    let f = fit(&inp, &model_points(&inp, &SIX_A, &[], false)).unwrap();
    assert!((f.c_th / 2.99e-2 - 1.0).abs() < 1e-4, "{}", f.c_th);
    assert!((f.lambda / 2.31e-2 - 1.0).abs() < 1e-4, "{}", f.lambda);
    assert!(f.r2.unwrap() > 0.999_999);
    let u = f.c_th_uncertainty.unwrap();
    assert!(u.is_finite() && u < 1e-6, "{u}");
    // Fitting r too finds the design's r = 3, and the comparison
    // prefers leftover heat over Eq. 2.
    let c = f.comparison.unwrap();
    assert!(
        (c.cooling_ratio / 3.0 - 1.0).abs() < 1e-3,
        "{}",
        c.cooling_ratio
    );
    assert!(c.rss_leftover < c.rss_eq2);
    assert_eq!(c.preferred, "leftover");
    assert!(c.p_value.unwrap() < 0.01, "{:?}", c.p_value);
    assert!(c.cooling_ratio_uncertainty.unwrap() < 0.01);
}

#[test]
fn the_snaps_are_taken_off_each_period_before_the_constants_are_fitted() {
    // Eq. 2 data with 0.1 s snaps (0.2 s of each period): the fit gives
    // back the paper's constants, and its curve the periods.
    let inp = inputs_with(&["model.heat=eq2", "model.snap_duration_s=0.1"]);
    let data = model_points(&inp, &SIX_A, &[], true);
    let f = fit(&inp, &data).unwrap();
    assert!((f.c_th / 2.99e-2 - 1.0).abs() < 1e-6, "{}", f.c_th);
    assert!((f.lambda / 2.31e-2 - 1.0).abs() < 1e-6, "{}", f.lambda);
    for p in &data {
        let t = curve(&inp, &f, p.current_a).unwrap();
        assert!((t - p.period_s).abs() < 1e-6, "{} A: {t}", p.current_a);
    }
}

#[test]
fn eq2_data_prefer_eq2_or_a_fast_cooling() {
    // Noisy Eq. 2 data: a fitted r comes out large (fast cooling).
    let inp = inputs();
    let data = model_points(&inp, &SIX_A, &NOISE, true);
    let c = fit(&inp, &data).unwrap().comparison.unwrap();
    assert!(c.cooling_ratio > 5.0, "{}", c.cooling_ratio);
    assert!(
        c.aic_leftover > c.aic_eq2 - 2.0,
        "{} vs {}",
        c.aic_leftover,
        c.aic_eq2
    );
}

#[test]
fn csv_errors_name_the_row() {
    let e = read_csv("d.csv", "current_a,period_s\n0.6,3.9\n0.63,abc\n").unwrap_err();
    assert!(
        e.to_string().contains("d.csv:3") && e.to_string().contains("abc"),
        "{e}"
    );
    let e = read_csv("d.csv", "current_a,period_s\n0.6,-3.9\n0.63,3\n").unwrap_err();
    assert!(
        e.to_string().contains("d.csv:2") && e.to_string().contains("positive"),
        "{e}"
    );
    let e = read_csv("d.csv", "current_a,period_s\n0.6,3.9\n").unwrap_err();
    assert!(e.to_string().contains("at least two rows"), "{e}");
    let e = read_csv("d.csv", "amps,seconds\n0.6,3.9\n").unwrap_err();
    assert!(e.to_string().contains("current_a"), "{e}");
    let ok = read_csv(
        "d.csv",
        "note,period_s,current_a\nx,3.93,0.6\ny,3.15,0.63\n",
    )
    .unwrap();
    assert_eq!(ok.len(), 2);
    assert_eq!(ok[1].current_a, 0.63);
}

/// The fit of [`noisy`] with the reference, made once for the tests that
/// read it (a fit with the comparison takes about a second unoptimised).
fn noisy_fit() -> &'static Fit {
    static FIT: std::sync::OnceLock<Fit> = std::sync::OnceLock::new();
    FIT.get_or_init(|| fit(&inputs(), &noisy()).unwrap())
}

/// Six points from the reference model at 0.55–0.70 A with ±1 % noise.
fn noisy() -> Vec<Point> {
    model_points(&inputs(), &SIX_A, &NOISE, false)
}

/// Residual sum of squares of the curve with `f`'s constants, s².
fn rss_of(inp: &Inputs, f: &Fit, points: &[Point]) -> f64 {
    points
        .iter()
        .map(|p| (curve(inp, f, p.current_a).unwrap() - p.period_s).powi(2))
        .sum()
}

#[test]
fn a_noisy_fit_reports_the_quality_of_its_own_curve() {
    let inp = inputs();
    let data = noisy();
    let f = noisy_fit();
    let n = data.len() as f64;
    let rss = rss_of(&inp, f, &data);
    let mean = data.iter().map(|p| p.period_s).sum::<f64>() / n;
    let tss: f64 = data.iter().map(|p| (p.period_s - mean).powi(2)).sum();
    assert!((f.rms_residual_s - (rss / n).sqrt()).abs() < 1e-12);
    assert!((f.r2.unwrap() - (1.0 - rss / tss)).abs() < 1e-12);
    assert!((f.tau_s - f.c_th / f.lambda).abs() < 1e-12);
    assert_eq!(
        (f.points, f.model.as_str(), f.cooling_ratio),
        (6, "leftover", Some(3.0))
    );
    // It is the least-squares fit: a 0.1 % change of either constant
    // (with τ following) fits worse.
    for (dc, dl) in [(1.001, 1.0), (0.999, 1.0), (1.0, 1.001), (1.0, 0.999)] {
        let mut g = f.clone();
        g.c_th *= dc;
        g.lambda *= dl;
        g.tau_s = g.c_th / g.lambda;
        assert!(rss_of(&inp, &g, &data) > rss, "{dc} {dl}");
    }
    // The fitted design predicts the fitted curve.
    assert_apply_predicts_the_curve(&inp, f);
}

#[test]
fn the_comparison_scores_both_models_on_the_same_points() {
    let inp = inputs();
    let data = noisy();
    let f = noisy_fit();
    let c = f.comparison.clone().unwrap();
    let n = 6.0;
    // The fit with r has its own constants and a free r: it fits at least
    // as well as r = 3, and its RSS is its curve's.
    let mut g = f.clone();
    g.c_th = c.c_th;
    g.lambda = c.lambda;
    g.tau_s = c.c_th / c.lambda;
    g.cooling_ratio = Some(c.cooling_ratio);
    let rss1 = rss_of(&inp, &g, &data);
    assert!(
        (rss1 - c.rss_leftover).abs() < 1e-12,
        "{rss1} {}",
        c.rss_leftover
    );
    assert!(c.rss_leftover < n * f.rms_residual_s.powi(2));
    // A slightly different r fits worse.
    for k in [1.02, 0.98] {
        let mut h = g.clone();
        h.cooling_ratio = Some(c.cooling_ratio * k);
        assert!(rss_of(&inp, &h, &data) > rss1, "{k}");
    }
    // Eq. 2's RSS is that of its own best constants: below the curve's
    // with the leftover fit's constants and no leftover heat.
    let mut e = f.clone();
    e.cooling_ratio = None;
    assert!(c.rss_eq2 < rss_of(&inp, &e, &data));
    assert!((c.aic_eq2 - (n * (c.rss_eq2 / n).ln() + 4.0)).abs() < 1e-9);
    assert!((c.aic_leftover - (n * (c.rss_leftover / n).ln() + 6.0)).abs() < 1e-9);
    let f_stat = (c.rss_eq2 - c.rss_leftover) / (c.rss_leftover / 3.0);
    assert!((c.f_statistic.unwrap() - f_stat).abs() < 1e-9);
    assert_eq!(c.preferred, "leftover");
}

#[test]
fn the_summary_and_the_fragment_print_the_fit() {
    // What `cutfold fit` prints and writes for the noisy points: every
    // number to the digits shown, uncertainties and the F test included.
    let f = noisy_fit();
    assert_eq!(
        summary(f),
        "fit of 6 points (leftover model, cooling ratio 3.000, other constants from the template):
  C_th   = 2.9701e-2 W·s/°C ± 2.321e-4
  lambda = 2.3153e-2 W/°C ± 3.676e-5
  tau    = 1.2828 s
  R²     = 0.999642; RMS residual 0.0390 s
  with the cooling ratio fitted too: r = 3.217 ± 6.095e-1, C_th = 2.9610e-2, lambda = 2.3164e-2
  AIC: Eq. 2 -31.108, leftover heat with r -33.285; F = 3.018, p = 0.1807; the data prefer leftover"
    );
    assert_eq!(
        fragment(f),
        "# Fitted by cutfold from 6 points (leftover model): R² = 0.999642, RMS residual 0.0390 s
[environment]
preset = \"custom\"
c_th_ws_per_c = 2.970057e-2
lambda_w_per_c = 2.315305e-2
cooling_ratio = 3.000000

[model]
heat = \"leftover\"
"
    );
}

#[test]
fn two_points_leave_no_degrees_of_freedom_and_eq2_no_cooling_ratio() {
    let eq2 = inputs_with(&["model.heat=eq2"]);
    let f = fit(&eq2, &pts(&[(0.60, 3.93), (0.63, 3.15)])).unwrap();
    let s = summary(&f);
    assert!(
        s.starts_with("fit of 2 points (eq2 model, other constants from the template):\n"),
        "{s}"
    );
    assert!(s.contains("W·s/°C (no degrees of freedom)\n"), "{s}");
    assert!(s.contains("W/°C (no degrees of freedom)\n"), "{s}");
    assert!(!s.contains("with the cooling ratio"), "{s}");
    let t = fragment(&f);
    assert!(
        !t.contains("cooling_ratio") && t.ends_with("[model]\nheat = \"eq2\"\n"),
        "{t}"
    );
    // Eq. 2 keeps the design's cooling time constant.
    let a = apply(&eq2, &f);
    assert_eq!(a.actuators[0].tau_cool_s, eq2.actuators[0].tau_cool_s);
    assert!((a.actuators[0].c_th_ws_per_c - f.c_th * 69.0 / eq2.reference_length_mm).abs() < 1e-15);
}

#[test]
fn csv_comments_are_skipped_and_one_current_or_too_many_rows_refused() {
    let ok = read_csv(
        "d.csv",
        "# bench log\ncurrent_a,period_s\n0.6,3.9\n# a retake\n0.63,3.1\n",
    )
    .unwrap();
    assert_eq!(ok.len(), 2);
    assert_eq!((ok[0].row, ok[1].row), (3, 5));
    let e = read_csv("d.csv", "current_a,period_s\n0.6,3.9\n0.6,3.8\n").unwrap_err();
    assert!(e.to_string().contains("same current"), "{e}");
    let mut big = String::from("current_a,period_s\n");
    for k in 0..=MAX_POINTS {
        big.push_str(&format!("{},4\n", 0.5 + k as f64 * 1e-5));
    }
    let e = read_csv("d.csv", &big).unwrap_err();
    assert!(
        e.to_string().contains("more than 10000 measured points"),
        "{e}"
    );
    assert!(
        e.to_string().contains(&format!("d.csv:{}", MAX_POINTS + 2)),
        "{e}"
    );
    big.truncate(big.trim_end().rfind('\n').unwrap() + 1);
    assert_eq!(read_csv("d.csv", &big).unwrap().len(), MAX_POINTS);
}

#[test]
fn constants_fitted_on_a_longer_actuator_are_given_at_the_reference_length() {
    // Model data from an 80 mm actuator (the constants scale with length
    // from the template's 69 mm): the fit gives them back at 69 mm.
    let inp = inputs_with(&["actuator.length_mm=80"]);
    assert_eq!(inp.actuators[0].length_mm, 80.0);
    let f = fit(&inp, &model_points(&inp, &[0.55, 0.6, 0.65], &[], false)).unwrap();
    assert!((f.c_th / 2.99e-2 - 1.0).abs() < 1e-4, "{}", f.c_th);
    assert!((f.lambda / 2.31e-2 - 1.0).abs() < 1e-4, "{}", f.lambda);
    let c = f.comparison.clone().unwrap();
    assert!((c.c_th / 2.99e-2 - 1.0).abs() < 1e-3, "{}", c.c_th);
    assert!((c.lambda / 2.31e-2 - 1.0).abs() < 1e-3, "{}", c.lambda);
    // Three points: r is fitted, but no degrees of freedom are left for an
    // F test or r's uncertainty.
    assert!(c.f_statistic.is_none() && c.p_value.is_none());
    assert!(c.cooling_ratio_uncertainty.is_none());
    // The fitted constants, put back at 80 mm, predict the fitted curve.
    assert_apply_predicts_the_curve(&inp, &f);
}

#[test]
fn periods_shorter_than_the_snaps_fit_no_constants() {
    // With 1 s snaps a period holds 2 s of snapping; measured periods of
    // 1.5 s leave no heating time to fit.
    let inp = inputs_with(&["model.snap_duration_s=1"]);
    let e = fit(&inp, &pts(&[(0.60, 1.5), (0.63, 1.4)])).unwrap_err();
    assert!(e.to_string().contains("no positive C_th and λ"), "{e}");
    assert!(e.to_string().contains("2.000 s of snaps"), "{e}");
}

#[test]
fn the_uncertainties_are_the_least_squares_covariance_of_the_curve() {
    // Noisy data on an 80 mm actuator: s² (JᵀJ)⁻¹ with J the derivatives of
    // the fitted curve in C_th and λ (taken here through `curve`, at the
    // reference length the constants are reported at) and s² = RSS/(n−2).
    let inp = inputs_with(&["actuator.length_mm=80"]);
    let data = model_points(&inp, &[0.55, 0.58, 0.6, 0.62, 0.65], &NOISE[..5], false);
    let f = fit(&inp, &data).unwrap();
    let at = |c: f64, l: f64, i: f64| {
        let mut g = f.clone();
        (g.c_th, g.lambda, g.tau_s) = (c, l, c / l);
        curve(&inp, &g, i).unwrap()
    };
    let (hc, hl) = (f.c_th * 1e-5, f.lambda * 1e-5);
    let mut jtj = [[0.0; 2]; 2];
    for p in &data {
        let i = p.current_a;
        let dc = (at(f.c_th + hc, f.lambda, i) - at(f.c_th - hc, f.lambda, i)) / (2.0 * hc);
        let dl = (at(f.c_th, f.lambda + hl, i) - at(f.c_th, f.lambda - hl, i)) / (2.0 * hl);
        jtj[0][0] += dc * dc;
        jtj[0][1] += dc * dl;
        jtj[1][1] += dl * dl;
    }
    let det = jtj[0][0] * jtj[1][1] - jtj[0][1] * jtj[0][1];
    let s2 = rss_of(&inp, &f, &data) / 3.0;
    let uc = (s2 * jtj[1][1] / det).sqrt();
    let ul = (s2 * jtj[0][0] / det).sqrt();
    let (gc, gl) = (f.c_th_uncertainty.unwrap(), f.lambda_uncertainty.unwrap());
    assert!((gc / uc - 1.0).abs() < 1e-4, "{gc} vs {uc}");
    assert!((gl / ul - 1.0).abs() < 1e-4, "{gl} vs {ul}");
}
