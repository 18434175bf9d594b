//! Unit tests of the fit.
use super::*;
use crate::build::build;
use crate::input::{load, Source};

fn inputs() -> Inputs {
    build(&load(&Source::reference(), &[]).unwrap())
        .unwrap()
        .inputs
}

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
    let eq2 = build(&load(&Source::reference(), &["model.heat=eq2".into()]).unwrap())
        .unwrap()
        .inputs;
    let f = fit(&eq2, &pts(&[(0.60, 3.93), (0.63, 3.15)])).unwrap();
    assert!((f.c_th - 2.77e-2).abs() < 0.005e-2, "{}", f.c_th);
    assert!((f.lambda - 2.30e-2).abs() < 0.005e-2, "{}", f.lambda);
    assert!(f.rms_residual_s < 1e-6);
    assert!(f.c_th_uncertainty.is_none());
}

#[test]
fn noise_free_model_data_recovers_the_constants() {
    let inp = inputs();
    let data: Vec<(f64, f64)> = [0.55, 0.57, 0.6, 0.62, 0.65, 0.7]
        .iter()
        .map(|&i| {
            let mut x = inp.clone();
            x.current_a = i;
            (i, crate::model::predict(&x).t_osc_leftover_s.unwrap())
        })
        .collect();
    let f = fit(&inp, &pts(&data)).unwrap();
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
fn eq2_data_prefer_eq2_or_a_fast_cooling() {
    // Noisy Eq. 2 data: a fitted r comes out large (fast cooling).
    let inp = inputs();
    let noise = [0.01, -0.012, 0.008, -0.005, 0.011, -0.009];
    let data: Vec<(f64, f64)> = [0.55, 0.57, 0.6, 0.62, 0.65, 0.7]
        .iter()
        .zip(noise)
        .map(|(&i, e)| {
            let mut x = inp.clone();
            x.current_a = i;
            (
                i,
                crate::model::predict(&x).t_osc_eq2_s.unwrap() * (1.0 + e),
            )
        })
        .collect();
    let c = fit(&inp, &pts(&data)).unwrap().comparison.unwrap();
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
