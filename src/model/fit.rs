//! Least-squares fit of the actuator's thermal constants C_th and λ (and,
//! with three or more points, the cooling ratio r = τ/τ_c) from measured
//! (current, period) pairs, with the design's heat model and other
//! constants.
//!
//! Both heat models give a half-period `τ · h(x, r)` with `τ = C_th/λ`,
//! `x = a N / I²` and `a = λ/(c_T R)`: Eq. 2 is `h = −ln(1 − x)` (r = ∞),
//! leftover heat solves `(1 − u^(1+r)) / (1 − u) = 1/x`, `h = −ln u`. For
//! fixed `a` and `r` the period is linear in `τ`, so the best `τ` has a
//! closed form and only `a` is searched (variable projection); r is
//! searched outside that on a log scale. The fit assumes a current source
//! and α = 0 (as the paper's data were taken).
//! Written here rather than with a general solver because that search is
//! one-dimensional on a known interval `(0, min I²/N)`: golden-section
//! search needs no starting guess and cannot wander off the domain where
//! the logarithm exists, which a Levenberg–Marquardt start from the paper's
//! values could.

use super::thermal::symmetric_leftover_half_s;
use super::Inputs;
use crate::error::{InputError, Location};
use serde::Serialize;
use statrs::distribution::{ContinuousCDF, FisherSnedecor};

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
    /// Heat model of this fit: `eq2` or `leftover`.
    pub model: String,
    /// Cooling ratio r = τ/τ_c used (`None`: Eq. 2, instant cooling).
    pub cooling_ratio: Option<f64>,
    /// With three or more points: r fitted too, and which model the data
    /// prefer.
    pub comparison: Option<Comparison>,
}

/// Eq. 2 (2 constants) against leftover heat with a fitted cooling ratio
/// (3 constants) on the same points.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// Residual sum of squares of the Eq. 2 fit, s².
    pub rss_eq2: f64,
    /// Residual sum of squares with r fitted, s².
    pub rss_leftover: f64,
    /// Akaike information criterion, n ln(RSS/n) + 2k, of the Eq. 2 fit.
    pub aic_eq2: f64,
    /// AIC of the fit with r.
    pub aic_leftover: f64,
    /// F statistic of the extra constant (`None` with three points).
    pub f_statistic: Option<f64>,
    /// Probability of an F this large if Eq. 2 were right.
    pub p_value: Option<f64>,
    /// Fitted cooling ratio r = τ/τ_c.
    pub cooling_ratio: f64,
    /// Standard uncertainty of r (`None` with three points).
    pub cooling_ratio_uncertainty: Option<f64>,
    /// C_th of the fit with r, W·s/°C (reference length).
    pub c_th: f64,
    /// λ of the fit with r, W/°C.
    pub lambda: f64,
    /// `eq2` or `leftover`: the lower AIC.
    pub preferred: String,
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
    // The line a record is on: the reader counts neither the comment
    // lines before it nor, in its position, skips them, so step from
    // where it started reading past any comment or blank line.
    let lines: Vec<(usize, &str)> = {
        let mut at = 0;
        text.split_inclusive('\n')
            .map(|l| {
                let here = at;
                at += l.len();
                (here, l)
            })
            .collect()
    };
    let line_of = |p: &csv::Position| {
        // 1-based: the line holding the byte, then past comments and blanks.
        let mut k = lines.partition_point(|&(s, _)| s <= p.byte() as usize);
        while k < lines.len() && {
            let t = lines[k - 1].1.trim();
            t.is_empty() || t.starts_with('#')
        } {
            k += 1;
        }
        k
    };
    let mut points = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| InputError::Data {
            at: at(e.position().map(line_of)),
            message: e.to_string(),
        })?;
        let line = rec.position().map_or(0, line_of);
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

/// Half-period over τ: Eq. 2 (`r = None`) or leftover heat with ratio r.
fn half_over_tau(x: f64, r: Option<f64>) -> Option<f64> {
    if !(x > 0.0 && x < 1.0) {
        return None;
    }
    match r {
        None => Some(-(1.0 - x).ln()),
        Some(r) => symmetric_leftover_half_s(x, 1.0, 1.0 / r),
    }
}

/// Model period with `tau`, `a` and cooling ratio `r` for the design's
/// halves.
fn period(inp: &Inputs, tau: f64, a: f64, r: Option<f64>, current_a: f64) -> Option<f64> {
    let i2 = current_a * current_a;
    let mut t = 0.0;
    for h in inp.halves.iter().take(inp.switches as usize) {
        t += tau * half_over_tau(a * h.n_n / i2, r)?;
    }
    Some(t + 2.0 * inp.snap_duration_s)
}

/// The design's cooling ratio: `None` for Eq. 2.
fn design_ratio(inp: &Inputs) -> Option<f64> {
    let a = &inp.actuators[0];
    (inp.heat_model != crate::input::HeatModel::Eq2).then(|| a.tau_s() / a.tau_cool_s)
}

/// The fitted curve: the period at `current_a` with the fit's constants.
#[must_use]
pub fn curve(inp: &Inputs, f: &Fit, current_a: f64) -> Option<f64> {
    let a0 = &inp.actuators[0];
    let scale = a0.length_mm / inp.reference_length_mm;
    let a = f.lambda * scale / (a0.c_t_n_per_c * a0.r_ohm);
    period(inp, f.tau_s, a, f.cooling_ratio, current_a)
}

/// Best τ and a for a fixed r, with the residual sum of squares.
fn fit_fixed(inp: &Inputs, points: &[Point], r: Option<f64>) -> (f64, f64, f64) {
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
            let g = period(inp, 1.0, a, r, p.current_a)
                .map(|t| t - snaps)
                .unwrap_or(f64::NAN);
            num += (p.period_s - snaps) * g;
            den += g * g;
        }
        num / den
    };
    let rss = |a: f64| {
        let tau = tau_of(a);
        let v = points
            .iter()
            .map(|p| {
                let t = period(inp, tau, a, r, p.current_a).unwrap_or(f64::INFINITY);
                (t - p.period_s).powi(2)
            })
            .sum::<f64>();
        if v.is_nan() {
            f64::INFINITY
        } else {
            v
        }
    };
    // Golden-section search on a in (0, a_hi); the RSS is smooth there.
    let (lo, hi) = (a_hi * 1e-6, a_hi * (1.0 - 1e-12));
    // Coarse scan first so the golden section starts near the minimum.
    let mut best = (f64::INFINITY, lo);
    for k in 1..COARSE_A {
        let a = lo + (hi - lo) * k as f64 / COARSE_A as f64;
        let r = rss(a);
        if r < best.0 {
            best = (r, a);
        }
    }
    let step = (hi - lo) / COARSE_A as f64;
    let a = golden_min(
        &rss,
        (best.1 - step).max(lo),
        (best.1 + step).min(hi),
        GOLDEN_A,
    );
    (tau_of(a), a, rss(a))
}

/// Points of the coarse scan in `a` before the golden section.
const COARSE_A: usize = 200;
/// Golden-section steps in `a`: each keeps 0.618 of the bracket, so 60
/// take two coarse steps (1 % of the range) below 1e-14 of it.
const GOLDEN_A: usize = 60;

/// The minimum of `f` on [lo, hi] by golden-section search in `steps`
/// steps, one evaluation each (the other inner point is kept); the middle
/// of the last bracket.
fn golden_min(f: &dyn Fn(f64) -> f64, mut lo: f64, mut hi: f64, steps: usize) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..steps {
        if fc < fd {
            hi = d;
            (d, fd) = (c, fc);
            c = hi - g * (hi - lo);
            fc = f(c);
        } else {
            lo = c;
            (c, fc) = (d, fd);
            d = lo + g * (hi - lo);
            fd = f(d);
        }
    }
    0.5 * (lo + hi)
}

/// Fits r as well (golden section on ln r over [0.2, 1000]), s.
fn fit_ratio(inp: &Inputs, points: &[Point]) -> (f64, f64, f64, f64) {
    let f = |lr: f64| fit_fixed(inp, points, Some(lr.exp())).2;
    let (lo, hi) = (0.2f64.ln(), 1000f64.ln());
    let mut best = (f64::INFINITY, lo);
    for k in 0..=24 {
        let l = lo + (hi - lo) * k as f64 / 24.0;
        let v = f(l);
        if v < best.0 {
            best = (v, l);
        }
    }
    let step = (hi - lo) / 24.0;
    // 40 steps take the bracket (0.55 in ln r) to 2e-9.
    let r = golden_min(&f, (best.1 - step).max(lo), (best.1 + step).min(hi), 40).exp();
    let (tau, a, rss) = fit_fixed(inp, points, Some(r));
    (tau, a, r, rss)
}

/// Fits C_th and λ to `points` with the design's heat model, keeping every
/// other constant of `inp`; with three or more points also fits the
/// cooling ratio and compares with Eq. 2. Both actuators are assumed alike
/// (the design's first actuator sets R).
pub fn fit(inp: &Inputs, points: &[Point]) -> Result<Fit, InputError> {
    let a0 = &inp.actuators[0];
    // λ and R scale with length: fitted values are reported at the
    // reference length the template's constants are given at.
    let scale = a0.length_mm / inp.reference_length_mm;
    let ratio = design_ratio(inp);
    let (tau, a, r) = fit_fixed(inp, points, ratio);
    if !(tau.is_finite() && tau > 0.0) {
        return Err(InputError::Data {
            at: Location {
                file: "fit".into(),
                line: None,
                column: None,
            },
            message: format!(
                "no positive C_th and λ fit these points: each period must be longer than its {:.3} s of snaps (2 × model.snap_duration_s) and fall as the current rises",
                2.0 * inp.snap_duration_s
            ),
        });
    }
    // Back to the constants at the design's length, then the reference.
    let lambda_here = a * a0.c_t_n_per_c * a0.r_ohm;
    let lambda = lambda_here / scale;
    let c_th = tau * lambda;
    let n = points.len();
    let lambda_of = |a: f64| a * a0.c_t_n_per_c * a0.r_ohm / scale;
    let comparison = (n >= 3).then(|| {
        let (_, _, rss0) = fit_fixed(inp, points, None);
        let (tau1, a1, r1, rss1) = fit_ratio(inp, points);
        let aic = |rss: f64, k: f64| n as f64 * (rss.max(1e-300) / n as f64).ln() + 2.0 * k;
        let dof = n as f64 - 3.0;
        let f_stat = (n > 3 && rss1 > 0.0).then(|| ((rss0 - rss1).max(0.0)) / (rss1 / dof));
        let p_value =
            f_stat.and_then(|f| FisherSnedecor::new(1.0, dof).ok().map(|d| 1.0 - d.cdf(f)));
        let (aic0, aic1) = (aic(rss0, 2.0), aic(rss1, 3.0));
        let lambda1 = lambda_of(a1);
        Comparison {
            rss_eq2: rss0,
            rss_leftover: rss1,
            aic_eq2: aic0,
            aic_leftover: aic1,
            f_statistic: f_stat,
            p_value,
            cooling_ratio: r1,
            cooling_ratio_uncertainty: ratio_uncertainty(inp, points, tau1, a1, r1, rss1),
            c_th: tau1 * lambda1,
            lambda: lambda1,
            preferred: if aic1 < aic0 { "leftover" } else { "eq2" }.to_string(),
        }
    });
    let mean = points.iter().map(|p| p.period_s).sum::<f64>() / n as f64;
    let tss: f64 = points.iter().map(|p| (p.period_s - mean).powi(2)).sum();
    let r2 = (tss > 0.0).then(|| 1.0 - r / tss);
    let (uc, ul) = uncertainties(inp, points, c_th, lambda, scale, r, ratio);
    Ok(Fit {
        c_th,
        lambda,
        c_th_uncertainty: uc,
        lambda_uncertainty: ul,
        r2,
        rms_residual_s: (r / n as f64).sqrt(),
        points: n,
        tau_s: tau,
        model: if ratio.is_some() { "leftover" } else { "eq2" }.to_string(),
        cooling_ratio: ratio,
        comparison,
    })
}

/// Standard uncertainty of r from the 3-constant Jacobian (in τ, a, r):
/// cov = s² (JᵀJ)⁻¹, s² = RSS / (n − 3).
fn ratio_uncertainty(
    inp: &Inputs,
    points: &[Point],
    tau: f64,
    a: f64,
    r: f64,
    rss: f64,
) -> Option<f64> {
    let n = points.len();
    if n <= 3 {
        return None;
    }
    let p = [tau, a, r];
    let model = |q: [f64; 3], i: f64| period(inp, q[0], q[1], Some(q[2]), i).unwrap_or(f64::NAN);
    let mut jtj = [[0.0f64; 3]; 3];
    for pt in points {
        let mut row = [0.0; 3];
        for (k, v) in row.iter_mut().enumerate() {
            let h = p[k] * 1e-6;
            let (mut up, mut dn) = (p, p);
            up[k] += h;
            dn[k] -= h;
            *v = (model(up, pt.current_a) - model(dn, pt.current_a)) / (2.0 * h);
        }
        for i in 0..3 {
            for j in 0..3 {
                jtj[i][j] += row[i] * row[j];
            }
        }
    }
    // (JᵀJ)⁻¹[2][2] by cofactors.
    let m = jtj;
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if !(det.is_finite() && det.abs() > f64::MIN_POSITIVE) {
        return None;
    }
    let inv22 = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det;
    let var = rss / (n - 3) as f64 * inv22;
    (var.is_finite() && var >= 0.0).then(|| var.sqrt())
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
    ratio: Option<f64>,
) -> (Option<f64>, Option<f64>) {
    let n = points.len();
    if n <= 2 {
        return (None, None);
    }
    let a0 = &inp.actuators[0];
    let model = |c: f64, l: f64, i: f64| {
        let tau = c / l;
        let a = l * scale / (a0.c_t_n_per_c * a0.r_ohm);
        period(inp, tau, a, ratio, i)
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

/// The model inputs with the fitted C_th, λ and cooling time constant
/// τ_c = τ / r in place of the design's (scaled to each actuator's
/// length), so that they predict the fitted curve. An Eq. 2 fit (no
/// cooling ratio) keeps the design's τ_c.
#[must_use]
pub fn apply(inp: &Inputs, f: &Fit) -> Inputs {
    let mut fitted = inp.clone();
    let scale = fitted.actuators[0].length_mm / fitted.reference_length_mm;
    for a in &mut fitted.actuators {
        a.c_th_ws_per_c = f.c_th * scale;
        a.lambda_w_per_c = f.lambda * scale;
        if let Some(r) = f.cooling_ratio {
            a.tau_cool_s = f.tau_s / r;
        }
    }
    fitted
}

/// The fitted constants in words, as `cutfold fit` prints them: the
/// constants with their uncertainties, the fit's quality and, with three
/// points or more, the comparison of Eq. 2 with a fitted cooling ratio.
#[must_use]
pub fn summary(f: &Fit) -> String {
    use std::fmt::Write;
    let pm = |u: Option<f64>| {
        u.map_or(" (no degrees of freedom)".to_string(), |u| {
            format!(" ± {u:.3e}")
        })
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "fit of {} points ({} model{}, other constants from the template):",
        f.points,
        f.model,
        f.cooling_ratio
            .map_or(String::new(), |r| format!(", cooling ratio {r:.3}"))
    );
    let _ = writeln!(
        s,
        "  C_th   = {:.4e} W·s/°C{}",
        f.c_th,
        pm(f.c_th_uncertainty)
    );
    let _ = writeln!(
        s,
        "  lambda = {:.4e} W/°C{}",
        f.lambda,
        pm(f.lambda_uncertainty)
    );
    let _ = writeln!(s, "  tau    = {:.4} s", f.tau_s);
    let _ = write!(
        s,
        "  R²     = {}; RMS residual {:.4} s",
        f.r2.map_or("n/a".to_string(), |r| format!("{r:.6}")),
        f.rms_residual_s
    );
    if let Some(c) = &f.comparison {
        let _ = write!(
            s,
            "\n  with the cooling ratio fitted too: r = {:.3}{}, C_th = {:.4e}, lambda = {:.4e}",
            c.cooling_ratio,
            pm(c.cooling_ratio_uncertainty),
            c.c_th,
            c.lambda
        );
        let _ = write!(
            s,
            "\n  AIC: Eq. 2 {:.3}, leftover heat with r {:.3}; F = {}, p = {}; the data prefer {}",
            c.aic_eq2,
            c.aic_leftover,
            c.f_statistic
                .map_or("n/a".to_string(), |v| format!("{v:.3}")),
            c.p_value.map_or("n/a".to_string(), |v| format!("{v:.4}")),
            c.preferred
        );
    }
    s
}

/// The fitted constants as a template fragment (pass it back with
/// `--constants FILE`, or paste it into a template).
#[must_use]
pub fn fragment(f: &Fit) -> String {
    let mut s = format!(
        "# Fitted by cutfold from {} points ({} model): R² = {}, RMS residual {:.4} s\n[environment]\npreset = \"custom\"\nc_th_ws_per_c = {:.6e}\nlambda_w_per_c = {:.6e}\n",
        f.points,
        f.model,
        f.r2.map_or("n/a".to_string(), |r| format!("{r:.6}")),
        f.rms_residual_s,
        f.c_th,
        f.lambda
    );
    if let Some(r) = f.cooling_ratio {
        s.push_str(&format!("cooling_ratio = {r:.6}\n"));
    }
    s.push_str(&format!("\n[model]\nheat = \"{}\"\n", f.model));
    s
}

#[cfg(test)]
mod tests;
