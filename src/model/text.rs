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
/// assert!(s.starts_with("predicted period 4.240 s at 0.600 A (leftover model"));
/// ```
#[must_use]
pub fn headline(inputs: &Inputs, p: &Prediction) -> String {
    match p.delay_s.or(p.t_osc_s) {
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
    if p.delay_s.or(p.t_osc_s).is_none() {
        for r in &p.reasons {
            let _ = write!(s, "\n{indent}{r}");
        }
    }
    s
}

/// The constants table `cutfold period` prints: half-periods, both heat
/// models, T_cool, the reset margin, power, notes, and every constant with
/// where it came from, and the snap predicted from geometry.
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
        "  T_cool (to the reset force, {:.1} % of N): {:.3} s",
        i.cooling_fraction * 100.0,
        p.t_cool_s
    );
    if let Some(st) = &p.stall {
        let _ = writeln!(
            s,
            "  reset margin: {:.4} N (reset force {:.4} N, calibrated - leftover {:.4} N); stalls above {}; zero-slack geometry: slack {:.3} mm, reset force {:.3} N",
            st.margin_n,
            st.reset_force_n,
            st.leftover_force_n,
            st.i_stall_a
                .map_or("20 A or more".to_string(), |v| format!("{v:.4} A")),
            st.geometric_slack_mm,
            st.geometric_reset_force_n
        );
    }
    for (k, w) in p.power_w.iter().enumerate() {
        let _ = writeln!(
            s,
            "  power, actuator {}: {:.3} W at ambient, {:.3} W at the threshold (R = {:.3} Ω)",
            k + 1,
            w.at_ambient_w,
            w.at_threshold_w,
            w.r_at_threshold_ohm
        );
    }
    for w in &p.warnings {
        let _ = writeln!(s, "  note: {w}");
    }
    s.push_str("constants used:\n");
    let src = |k: &str| i.sources.get(k).map(|s| s.to_string()).unwrap_or_default();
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
    let sp = &i.snap_prediction;
    let _ = writeln!(
        s,
        "  snap from geometry (ideal beam theory): F_snap {:.3} N (inextensible) to {:.3} N (mode 2 held) vs calibrated {:.3} N, ratio {:.2} to {:.2}; w_rise {:.3} mm vs {:.3} mm, ratio {:.3}",
        sp.f_snap_inextensible_n,
        sp.f_snap_mode2_held_n,
        sp.calibrated_f_snap_n,
        sp.f_snap_inextensible_ratio,
        sp.f_snap_mode2_held_ratio,
        sp.w_rise_mm,
        sp.calibrated_w_rise_mm,
        sp.w_rise_ratio
    );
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::{load, Source};

    fn built(name: &str) -> crate::build::Built {
        let src = Source::built_in(name).unwrap();
        crate::build::build(&load(&src, &[]).unwrap()).unwrap()
    }

    #[test]
    fn the_reference_says_its_period_and_the_switch_its_delay() {
        let b = built("oscillator");
        assert_eq!(
            headline(&b.inputs, &b.prediction),
            "predicted period 4.240 s at 0.600 A (leftover model, forced-air); oscillates above 0.5389 A"
        );
        let s = built("switch");
        assert_eq!(
            headline(&s.inputs, &s.prediction),
            "predicted delay 2.127 s at 0.600 A (leftover model, forced-air); opens above 0.5389 A"
        );
    }

    #[test]
    fn the_constants_table_gives_the_reference_numbers_once_per_switch() {
        let b = built("oscillator");
        let t = constants(&b.inputs, &b.prediction);
        for line in [
            "  half-periods: 2.120 s + 2.120 s",
            "  Eq. 2 (pulls from ambient): 4.255 s; leftover heat (steady state): 4.240 s",
            "  T_cool (to the reset force, 2.8 % of N): 1.546 s",
            "  power, actuator 2: 1.368 W at ambient, 1.368 W at the threshold (R = 3.800 Ω)",
            "  beam: span 40.000 mm [folded sheet], flat length 40.280 mm, precompression 0.2800 mm, rise 2.1305 mm",
            "  snap from geometry (ideal beam theory): F_snap 0.046 N (inextensible) to 0.168 N (mode 2 held) vs calibrated 0.420 N, ratio 0.11 to 0.40; w_rise -2.131 mm vs -2.120 mm, ratio 1.005",
        ] {
            assert!(t.lines().any(|l| l == line), "{line:?} not in\n{t}");
        }
        assert!(t.contains("reset margin: 0.0156 N") && t.contains("stalls above 0.6427 A"));
        assert!(
            t.contains("  actuator 2: L = 69.000 mm")
                && t.contains("  half 2: w_rise = -2.1200 mm")
        );
        // One switch: one actuator and one half, no half-periods.
        let s = built("switch");
        let t = constants(&s.inputs, &s.prediction);
        assert!(
            t.contains("  actuator 1: L = ") && !t.contains("  actuator 2:"),
            "{t}"
        );
        assert!(t.contains("  half 1: ") && !t.contains("  half 2:"), "{t}");
        assert!(!t.contains("half-periods"), "{t}");
        assert!(t.contains("Eq. 2 (pulls from ambient): none; leftover heat (steady state): none"));
    }

    #[test]
    fn the_verdict_lists_the_reasons_only_when_it_will_not_oscillate() {
        let b = built("oscillator");
        assert_eq!(
            verdict(&b.inputs, &b.prediction, "  - "),
            headline(&b.inputs, &b.prediction)
        );
        let src = Source::built_in("oscillator").unwrap();
        let low =
            crate::build::build(&load(&src, &["supply.current_a=0.5".into()]).unwrap()).unwrap();
        let reason = "supply current 0.500 A is below the threshold I_min = 0.5389 A: the actuator's steady thermal force 0.658 N never reaches the N = 0.764 N the snap needs";
        assert_eq!(
            verdict(&low.inputs, &low.prediction, "  - "),
            format!(
                "WILL NOT OSCILLATE at 0.500 A (threshold 0.5389 A):\n  - switch 1: {reason}\n  - switch 2: {reason}"
            )
        );
    }
}
