//! The prediction in words, written once: the sheet annotation, the build
//! sheet and the command line all say it with these functions.

use super::{amps, Inputs, Prediction};
use std::fmt::Write;

/// The one-line verdict: the period (or, for a single switch, the delay)
/// with its current, model and environment and the threshold; or that the
/// design will not oscillate. The reasons follow separately
/// ([`Prediction::reasons`]).
///
/// ```
/// let d = cutfold::input::Design::reference();
/// let b = cutfold::build::build(&d).unwrap();
/// let s = cutfold::model::text::headline(&b.inputs, &b.prediction);
/// assert!(s.starts_with("predicted period 4.255 s at 0.600 A"));
/// ```
#[must_use]
pub fn headline(inputs: &Inputs, p: &Prediction) -> String {
    match p.t_osc_s {
        Some(t) if inputs.switches == 1 => format!(
            "predicted delay {:.3} s at {:.3} A ({} model, {}); opens above {} A",
            t,
            p.current_a,
            p.model,
            inputs.environment,
            amps(p.i_min_a)
        ),
        Some(t) => format!(
            "predicted period {:.3} s at {:.3} A ({} model, {}); oscillates above {} A",
            t,
            p.current_a,
            p.model,
            inputs.environment,
            amps(p.i_min_a)
        ),
        None => format!(
            "WILL NOT OSCILLATE at {:.3} A (threshold {} A):",
            p.current_a,
            amps(p.i_min_a)
        ),
    }
}

/// The verdict and, when it will not oscillate, one line per reason
/// (each indented by `indent`).
#[must_use]
pub fn verdict(inputs: &Inputs, p: &Prediction, indent: &str) -> String {
    let mut s = headline(inputs, p);
    if p.t_osc_s.is_none() {
        for r in &p.reasons {
            let _ = write!(s, "\n{indent}{r}");
        }
    }
    s
}

/// The constants table `cutfold period` prints: half-periods, both heat
/// models, T_cool, the stall margin, notes, and every constant with where
/// it came from.
#[must_use]
pub fn constants(i: &Inputs, p: &Prediction) -> String {
    let mut s = String::new();
    if let Some([a, b]) = p.half_periods_s {
        let _ = writeln!(s, "  half-periods: {a:.3} s + {b:.3} s");
    }
    let opt = |v: Option<f64>| v.map_or("none".to_string(), |t| format!("{t:.3} s"));
    let _ = writeln!(
        s,
        "  Eq. 2 (pulls from ambient): {}; leftover heat (steady state): {}",
        opt(p.t_osc_eq2_s),
        opt(p.t_osc_leftover_s)
    );
    let _ = writeln!(
        s,
        "  T_cool (to {:.0} % of threshold): {:.3} s{}",
        i.cooling_fraction * 100.0,
        p.t_cool_s,
        if p.cooling_ok {
            ""
        } else {
            " (longer than a half-period)"
        }
    );
    if let Some(st) = &p.stall {
        let _ = writeln!(
            s,
            "  stall margin: {:.4} N/mm (beam falling stiffness {:.4} - actuators {:.4}); stalls above {}",
            st.margin_n_per_mm,
            st.falling_stiffness_n_per_mm,
            st.centring_stiffness_n_per_mm,
            st.i_stall_a.map_or("20 A or more".to_string(), |v| format!("{v:.4} A"))
        );
    }
    for w in &p.warnings {
        let _ = writeln!(s, "  note: {w}");
    }
    s.push_str("constants used:\n");
    let src = |k: &str| i.sources.get(k).cloned().unwrap_or_default();
    for (n, a) in i.actuators.iter().enumerate().take(i.switches as usize) {
        let _ = writeln!(
            s,
            "  actuator {}: L = {:.3} mm [{}], R = {:.4} Ω, k = {:.4} N/mm, c_T = {} N/°C [{}]",
            n + 1,
            a.length_mm,
            src("actuator_length"),
            a.r_ohm,
            a.k_n_per_mm,
            a.c_t_n_per_c,
            src("r"),
        );
        let _ = writeln!(
            s,
            "              C_th = {:.5} W·s/°C [{}], λ = {:.5} W/°C [{}], τ = {:.4} s, τ_cool = {:.4} s [{}]",
            a.c_th_ws_per_c,
            src("c_th"),
            a.lambda_w_per_c,
            src("lambda"),
            a.tau_s(),
            a.tau_cool_s,
            src("tau_cool")
        );
    }
    for (n, h) in i.halves.iter().enumerate().take(i.switches as usize) {
        let _ = writeln!(
            s,
            "  half {}: w_rise = {:.4} mm [{}], w_snap = {:.4} mm [{}], F_snap = {:.4} N [{}], N = {:.4} N",
            n + 1,
            h.w_rise_mm,
            src("w_rise"),
            h.w_snap_mm,
            src(if n == 0 { "w_snap" } else { "w_snap_back" }),
            h.f_snap_n,
            src(if n == 0 { "f_snap" } else { "f_snap_back" }),
            h.n_n
        );
    }
    let b = &i.beam;
    let _ = writeln!(
        s,
        "  beam: span {:.3} mm [folded sheet], flat length {:.3} mm, precompression {:.4} mm, rise {:.4} mm",
        b.span_mm,
        b.flat_length_mm,
        b.precompression_mm(),
        b.rise_mm()
    );
    s
}
