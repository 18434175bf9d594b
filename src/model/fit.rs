//! Least-squares fit of the actuator's thermal constants C_th and λ from
//! measured (current, period) pairs, with Eq. 2 and the design's other
//! constants.
//!
//! Eq. 2 is `T = −2 τ ln(1 − a N / I²)` with `τ = C_th/λ` and
//! `a = λ/(c_T R)`. For a fixed `a` the period is linear in `τ`, so the best
//! `τ` has a closed form and only `a` is searched (variable projection).
//! Written here rather than with a general solver because that search is
//! one-dimensional on a known interval `(0, min I²/N)`: golden-section
//! search needs no starting guess and cannot wander off the domain where
//! the logarithm exists, which a Levenberg–Marquardt start from the paper's
//! values could.

use super::Inputs;
use crate::error::{InputError, Location};
use serde::Serialize;

/// One measured point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// Supply current, A.
    pub current_a: f64,
    /// Measured period, s.
    pub period_s: f64,
    /// Data row (1-based line in the file), for messages.
    pub row: usize,
}

/// The fitted constants.
#[derive(Clone, Debug, Serialize)]
pub struct Fit {
    /// C_th at the reference actuator length, W·s/°C.
    pub c_th: f64,
    /// λ at the reference actuator length, W/°C.
    pub lambda: f64,
    /// Standard uncertainty of C_th (`None` with no degrees of freedom).
    pub c_th_uncertainty: Option<f64>,
    /// Standard uncertainty of λ.
    pub lambda_uncertainty: Option<f64>,
    /// Coefficient of determination (`None` when all periods are equal).
    pub r2: Option<f64>,
    /// Root-mean-square residual, s.
    pub rms_residual_s: f64,
    /// Number of points.
    pub points: usize,
    /// Heating time constant τ = C_th/λ, s.
    pub tau_s: f64,
}

/// Most measured points a fit reads.
pub const MAX_POINTS: usize = 10_000;

/// Reads `current_a,period_s` columns (more allowed, any order) from CSV.
pub fn read_csv(name: &str, text: &str) -> Result<Vec<Point>, InputError> {
    let at = |line: Option<usize>| Location {
        file: name.to_string(),
        line,
        column: None,
    };
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let headers = rdr
        .headers()
        .map_err(|e| InputError::Data {
            at: at(Some(1)),
            message: format!("cannot read the header: {e}"),
        })?
        .clone();
    let col = |name: &str| headers.iter().position(|h| h == name);
    let (ci, cp) = match (col("current_a"), col("period_s")) {
        (Some(a), Some(b)) => (a, b),
        _ => {
            return Err(InputError::Data {
                at: at(Some(1)),
                message: format!(
                    "expected columns `current_a` and `period_s`, found: {}",
                    headers.iter().collect::<Vec<_>>().join(", ")
                ),
            })
        }
    };
    let mut points = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| InputError::Data {
            at: at(e.position().map(|p| p.line() as usize)),
            message: e.to_string(),
        })?;
        let line = rec.position().map_or(0, |p| p.line() as usize);
        if points.len() == MAX_POINTS {
            return Err(InputError::Data {
                at: at(Some(line)),
                message: format!("more than {MAX_POINTS} measured points; fit a sample of them"),
            });
        }
        let cell = |i: usize, what: &str| -> Result<f64, InputError> {
            let s = rec.get(i).unwrap_or("");
            let v: f64 = s.parse().map_err(|_| InputError::Data {
                at: at(Some(line)),
                message: format!("{what}: expected a number, found {s:?}"),
            })?;
            if !v.is_finite() || v <= 0.0 {
                return Err(InputError::Data {
                    at: at(Some(line)),
                    message: format!("{what}: expected a positive number, found {s}"),
                });
            }
            Ok(v)
        };
        points.push(Point {
            current_a: cell(ci, "current_a")?,
            period_s: cell(cp, "period_s")?,
            row: line,
        });
    }
    if points.len() < 2 {
        return Err(InputError::Data {
            at: at(None),
            message: format!(
                "a fit of two constants needs at least two rows, found {}",
                points.len()
            ),
        });
    }
    let first = points[0].current_a;
    if points.iter().all(|p| (p.current_a - first).abs() < 1e-12) {
        return Err(InputError::Data {
            at: at(None),
            message: "all rows have the same current; C_th and λ cannot be told apart".into(),
        });
    }
    Ok(points)
}

/// Model period with `tau` and `a` for the design's two halves.
fn period(inp: &Inputs, tau: f64, a: f64, current_a: f64) -> Option<f64> {
    let i2 = current_a * current_a;
    let mut t = 0.0;
    for h in inp.halves.iter().take(inp.switches as usize) {
        let x = a * h.n_n / i2;
        if !(x > 0.0 && x < 1.0) {
            return None;
        }
        t += -tau * (1.0 - x).ln();
    }
    Some(t + 2.0 * inp.snap_duration_s)
}

/// Fits C_th and λ to `points`, keeping every other constant of `inp`.
/// Both actuators are assumed alike (the design's first actuator sets R).
pub fn fit(inp: &Inputs, points: &[Point]) -> Result<Fit, InputError> {
    let a0 = &inp.actuators[0];
    // λ and R scale with length: fitted values are reported at the
    // reference length the template's constants are given at.
    let scale = a0.length_mm / inp.reference_length_mm;
    let n_max = inp
        .halves
        .iter()
        .take(inp.switches as usize)
        .map(|h| h.n_n)
        .fold(0.0, f64::max);
    let i2_min = points
        .iter()
        .map(|p| p.current_a * p.current_a)
        .fold(f64::INFINITY, f64::min);
    // a < I²/N for every point, or some period would be infinite.
    let a_hi = i2_min / n_max;
    let snaps = 2.0 * inp.snap_duration_s;
    // Best τ for a given a (linear least squares through the origin).
    let tau_of = |a: f64| {
        let (mut num, mut den) = (0.0, 0.0);
        for p in points {
            let g = period(inp, 1.0, a, p.current_a)
                .map(|t| t - snaps)
                .unwrap_or(f64::NAN);
            num += (p.period_s - snaps) * g;
            den += g * g;
        }
        num / den
    };
    let rss = |a: f64| {
        let tau = tau_of(a);
        points
            .iter()
            .map(|p| {
                let t = period(inp, tau, a, p.current_a).unwrap_or(f64::INFINITY);
                (t - p.period_s).powi(2)
            })
            .sum::<f64>()
    };
    // Golden-section search on a in (0, a_hi); the RSS is smooth there.
    let (mut lo, mut hi) = (a_hi * 1e-6, a_hi * (1.0 - 1e-12));
    // Coarse scan first so the golden section starts near the minimum.
    let mut best = (f64::INFINITY, lo);
    for k in 1..400 {
        let a = lo + (hi - lo) * k as f64 / 400.0;
        let r = rss(a);
        if r < best.0 {
            best = (r, a);
        }
    }
    let step = (hi - lo) / 400.0;
    lo = (best.1 - step).max(lo);
    hi = (best.1 + step).min(hi);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (hi - g * (hi - lo), lo + g * (hi - lo));
    for _ in 0..200 {
        if rss(c) < rss(d) {
            hi = d;
        } else {
            lo = c;
        }
        c = hi - g * (hi - lo);
        d = lo + g * (hi - lo);
    }
    let a = 0.5 * (lo + hi);
    let tau = tau_of(a);
    if !(tau.is_finite() && tau > 0.0) {
        return Err(InputError::Data {
            at: Location {
                file: "fit".into(),
                line: None,
                column: None,
            },
            message:
                "no positive C_th and λ fit these points (periods must fall as the current rises)"
                    .into(),
        });
    }
    // Back to the constants at the design's length, then the reference.
    let lambda_here = a * a0.c_t_n_per_c * a0.r_ohm;
    let lambda = lambda_here / scale;
    let c_th = tau * lambda;
    let n = points.len();
    let r = rss(a);
    let mean = points.iter().map(|p| p.period_s).sum::<f64>() / n as f64;
    let tss: f64 = points.iter().map(|p| (p.period_s - mean).powi(2)).sum();
    let r2 = (tss > 0.0).then(|| 1.0 - r / tss);
    let (uc, ul) = uncertainties(inp, points, c_th, lambda, scale, r);
    Ok(Fit {
        c_th,
        lambda,
        c_th_uncertainty: uc,
        lambda_uncertainty: ul,
        r2,
        rms_residual_s: (r / n as f64).sqrt(),
        points: n,
        tau_s: tau,
    })
}

/// Standard uncertainties from the Jacobian at the optimum:
/// cov = s² (JᵀJ)⁻¹ with s² = RSS / (n − 2).
fn uncertainties(
    inp: &Inputs,
    points: &[Point],
    c_th: f64,
    lambda: f64,
    scale: f64,
    rss: f64,
) -> (Option<f64>, Option<f64>) {
    let n = points.len();
    if n <= 2 {
        return (None, None);
    }
    let a0 = &inp.actuators[0];
    let model = |c: f64, l: f64, i: f64| {
        let tau = c / l;
        let a = l * scale / (a0.c_t_n_per_c * a0.r_ohm);
        period(inp, tau, a, i)
    };
    let (hc, hl) = (c_th * 1e-6, lambda * 1e-6);
    let mut jtj = [[0.0f64; 2]; 2];
    for p in points {
        let i = p.current_a;
        let dc = (model(c_th + hc, lambda, i).unwrap_or(0.0)
            - model(c_th - hc, lambda, i).unwrap_or(0.0))
            / (2.0 * hc);
        let dl = (model(c_th, lambda + hl, i).unwrap_or(0.0)
            - model(c_th, lambda - hl, i).unwrap_or(0.0))
            / (2.0 * hl);
        jtj[0][0] += dc * dc;
        jtj[0][1] += dc * dl;
        jtj[1][1] += dl * dl;
    }
    jtj[1][0] = jtj[0][1];
    let det = jtj[0][0] * jtj[1][1] - jtj[0][1] * jtj[1][0];
    if det.abs() < f64::MIN_POSITIVE || !det.is_finite() {
        return (None, None);
    }
    let s2 = rss / (n - 2) as f64;
    let var_c = s2 * jtj[1][1] / det;
    let var_l = s2 * jtj[0][0] / det;
    let ok = |v: f64| (v.is_finite() && v >= 0.0).then(|| v.sqrt());
    (ok(var_c), ok(var_l))
}

/// The model inputs with the fitted C_th, λ and cooling constant in place
/// of the design's (scaled to each actuator's length).
#[must_use]
pub fn apply(inp: &Inputs, f: &Fit) -> Inputs {
    let mut fitted = inp.clone();
    let scale = fitted.actuators[0].length_mm / fitted.reference_length_mm;
    for a in &mut fitted.actuators {
        a.c_th_ws_per_c = f.c_th * scale;
        a.lambda_w_per_c = f.lambda * scale;
        a.tau_cool_s = f.tau_s;
    }
    fitted
}

/// The Eq. 2 period the fitted constants predict at `current_a`, s, for
/// the fit curve: `None` below the threshold.
#[must_use]
pub fn curve(fitted: &Inputs, current_a: f64) -> Option<f64> {
    let mut x = fitted.clone();
    x.current_a = current_a;
    super::predict_with(&x, false).t_osc_eq2_s
}

/// The fitted constants in words, as `cutfold fit` prints them.
#[must_use]
pub fn summary(f: &Fit) -> String {
    let pm = |u: Option<f64>| {
        u.map_or(" (no degrees of freedom)".to_string(), |u| {
            format!(" ± {u:.3e}")
        })
    };
    format!(
        "fit of {} points (Eq. 2, other constants from the template):\n  C_th   = {:.4e} W·s/°C{}\n  lambda = {:.4e} W/°C{}\n  tau    = {:.4} s\n  R²     = {}; RMS residual {:.4} s",
        f.points,
        f.c_th,
        pm(f.c_th_uncertainty),
        f.lambda,
        pm(f.lambda_uncertainty),
        f.tau_s,
        f.r2.map_or("n/a".to_string(), |r| format!("{r:.6}")),
        f.rms_residual_s
    )
}

/// The fitted constants as a template fragment (pass it back with
/// `--constants FILE`, or paste it into a template).
#[must_use]
pub fn fragment(f: &Fit) -> String {
    format!(
        "# Fitted by cutfold from {} points: R² = {}, RMS residual {:.4} s\n[environment]\npreset = \"custom\"\nc_th_ws_per_c = {:.6e}\nlambda_w_per_c = {:.6e}\n",
        f.points,
        f.r2.map_or("n/a".to_string(), |r| format!("{r:.6}")),
        f.rms_residual_s,
        f.c_th,
        f.lambda
    )
}

#[cfg(test)]
mod tests {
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
    fn the_two_measured_points_give_the_refit() {
        let f = fit(&inputs(), &pts(&[(0.60, 3.93), (0.63, 3.15)])).unwrap();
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
                (i, crate::model::predict(&x).t_osc_eq2_s.unwrap())
            })
            .collect();
        let f = fit(&inp, &pts(&data)).unwrap();
        assert!((f.c_th / 2.99e-2 - 1.0).abs() < 1e-4, "{}", f.c_th);
        assert!((f.lambda / 2.31e-2 - 1.0).abs() < 1e-4, "{}", f.lambda);
        assert!(f.r2.unwrap() > 0.999_999);
        let u = f.c_th_uncertainty.unwrap();
        assert!(u.is_finite() && u < 1e-6, "{u}");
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
}
