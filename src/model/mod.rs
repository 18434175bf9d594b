//! The period model: how fast a design oscillates and whether it will.
//!
//! Reads the design (template values and the geometry derived from the
//! folded sheet), never the exporters. See `docs/model.md` for every
//! equation, its assumptions and its sources.

pub mod beam;
pub mod fit;
pub mod simulate;

pub mod thermal;

use crate::template::Design;
use beam::{snap_from_geometry, BeamGeometry};
use serde::Serialize;
use std::collections::BTreeMap;
pub use thermal::ActuatorConstants;

/// Fitted actuator constants of the paper (forced air, 69.0 mm actuator).
pub mod paper {
    /// Heat capacity C_th, W·s/°C.
    pub const C_TH_WS_PER_C: f64 = 2.99e-2;
    /// Heat loss coefficient λ, forced air, W/°C.
    pub const LAMBDA_W_PER_C: f64 = 2.31e-2;
    /// Measured point that calibrates the `water` preset: current, A.
    pub const WATER_CURRENT_A: f64 = 1.58;
    /// Measured period under water at [`WATER_CURRENT_A`], s.
    pub const WATER_PERIOD_S: f64 = 1.21;
}

/// What the model needs from the built sheet.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DerivedGeometry {
    /// Actuator lengths between anchors in the assembled state, mm
    /// (switch 1, switch 2).
    pub actuator_length_mm: [f64; 2],
    /// Number of switches (1 = one-shot switch, 2 = oscillator).
    pub switches: u32,
    /// Tension of each actuator at rest from a tie shorter than its anchor
    /// distance, −k × stretch, N (0 when tied to the anchor distance).
    pub preload_n: [f64; 2],
    /// Beam geometry, span from the folded state.
    pub beam: BeamGeometry,
}

/// Snap characteristics for one half-period (one pulling actuator), in that
/// actuator's frame (w positive toward it).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SnapHalf {
    /// Apex position before the pull, mm.
    pub w_rise_mm: f64,
    /// Snap position, mm.
    pub w_snap_mm: f64,
    /// Snap force, N.
    pub f_snap_n: f64,
    /// Actuator tension at rest (preload from tying), N.
    pub preload_n: f64,
    /// Net force the actuator must add, N = F_snap − k (w_snap − w_rise)
    /// − preload, N.
    pub n_n: f64,
}

/// Everything the model computes from, with where each value came from.
#[derive(Clone, Debug, Serialize)]
pub struct Inputs {
    /// Supply current, A.
    pub current_a: f64,
    /// Number of switches.
    pub switches: u32,
    /// Actuator of switch 1 and 2.
    pub actuators: [ActuatorConstants; 2],
    /// Length the template's actuator constants are given at, mm.
    pub reference_length_mm: f64,
    /// Snap of half 1 (switch 1 pulling) and half 2.
    pub halves: [SnapHalf; 2],
    /// Beam geometry used.
    pub beam: BeamGeometry,
    /// `eq2` or `leftover`.
    pub heat_model: String,
    /// Cooling fraction f defining T_cool.
    pub cooling_fraction: f64,
    /// Snap duration added twice per period, s.
    pub snap_duration_s: f64,
    /// Environment preset name.
    pub environment: String,
    /// Source of each input: `measured` (template), `geometry` (derived from
    /// the sheet), `default` (built-in constant), `template`.
    pub sources: BTreeMap<String, String>,
}

/// λ of the `water` preset: the value that makes Eq. 2 give the measured
/// 1.21 s at 1.58 A with the paper's other constants (C_th unchanged).
pub fn water_lambda_w_per_c() -> f64 {
    let a = crate::template::Actuator::default();
    let n = beam::measured::F_SNAP_N
        - a.stiffness_n_per_mm * (beam::measured::W_SNAP_MM - beam::measured::W_RISE_MM);
    let period = |lambda: f64| {
        let c = ActuatorConstants {
            length_mm: a.reference_length_mm,
            r_ohm: a.resistance_ohm,
            k_n_per_mm: a.stiffness_n_per_mm,
            c_t_n_per_c: a.thermal_force_n_per_c,
            c_th_ws_per_c: paper::C_TH_WS_PER_C,
            lambda_w_per_c: lambda,
            tau_cool_s: 1.0,
        };
        c.pull_from_ambient_s(n, paper::WATER_CURRENT_A)
            .map_or(f64::INFINITY, |h| 2.0 * h)
    };
    // The period rises monotonically with λ at fixed current; beyond the
    // threshold it is infinite, so clamp it for the root finder.
    let f = |l: f64| period(l).min(1e6) - paper::WATER_PERIOD_S;
    thermal::root(1e-4, 10.0, f).unwrap_or(f64::NAN)
}

/// Resolves the model inputs of a design.
pub fn resolve(design: &Design, derived: &DerivedGeometry) -> Inputs {
    let mut sources = BTreeMap::new();
    let mut src = |k: &str, v: &str| {
        sources.insert(k.to_string(), v.to_string());
    };
    let env = &design.environment;
    let (c_th_ref, lambda_ref) = match env.preset.as_str() {
        "water" => (paper::C_TH_WS_PER_C, water_lambda_w_per_c()),
        _ => (paper::C_TH_WS_PER_C, paper::LAMBDA_W_PER_C),
    };
    let c_th_ref = match env.c_th_ws_per_c {
        Some(v) => {
            src("c_th", "template");
            v
        }
        None => {
            src("c_th", &format!("default ({} preset)", env.preset));
            c_th_ref
        }
    };
    let lambda_ref = match env.lambda_w_per_c {
        Some(v) => {
            src("lambda", "template");
            v
        }
        None => {
            src("lambda", &format!("default ({} preset)", env.preset));
            lambda_ref
        }
    };
    let a = &design.actuator;
    for k in ["r", "k", "c_t"] {
        src(k, "template (scaled to the actuator length)");
    }
    src("actuator_length", "geometry (folded sheet)");
    let constants = |length_mm: f64| {
        let s = length_mm / a.reference_length_mm;
        let c_th = c_th_ref * s;
        let lambda = lambda_ref * s;
        ActuatorConstants {
            length_mm,
            r_ohm: a.resistance_ohm * s,
            k_n_per_mm: a.stiffness_n_per_mm / s,
            c_t_n_per_c: a.thermal_force_n_per_c,
            c_th_ws_per_c: c_th,
            lambda_w_per_c: lambda,
            tau_cool_s: env.cooling_time_constant_s.unwrap_or(c_th / lambda),
        }
    };
    src(
        "tau_cool",
        if env.cooling_time_constant_s.is_some() {
            "template"
        } else {
            "default (C_th/λ)"
        },
    );
    let actuators = [
        constants(derived.actuator_length_mm[0]),
        constants(derived.actuator_length_mm[1]),
    ];

    let geo = snap_from_geometry(&derived.beam);
    let m = &design.beam;
    let pick = |v: Option<f64>, g: f64| v.unwrap_or(g);
    let tag = |v: Option<f64>| if v.is_some() { "measured" } else { "geometry" };
    src("w_rise", tag(m.w_rise_mm));
    src("w_snap", tag(m.w_snap_mm));
    src("f_snap", tag(m.f_snap_n));
    src(
        "w_snap_back",
        if m.w_snap_back_mm.is_some() {
            "measured"
        } else {
            "geometry (mirror of w_snap)"
        },
    );
    src(
        "f_snap_back",
        if m.f_snap_back_n.is_some() {
            "measured"
        } else {
            "same as f_snap"
        },
    );
    let w_rise = pick(m.w_rise_mm, geo.w_rise_mm);
    let w_snap = pick(m.w_snap_mm, geo.w_snap_mm);
    let f_snap = pick(m.f_snap_n, geo.f_snap_n);
    // Snap-back is measured in the mirrored frame (positive); in switch 2's
    // own frame it is negative like w_snap.
    let w_back = -m.w_snap_back_mm.unwrap_or(-w_snap);
    let f_back = m.f_snap_back_n.unwrap_or(f_snap);
    // A preloaded actuator starts the pull already under tension: it has
    // that much less to add.
    let half = |w_s: f64, f: f64, k: f64, pre: f64| SnapHalf {
        w_rise_mm: w_rise,
        w_snap_mm: w_s,
        f_snap_n: f,
        preload_n: pre,
        n_n: f - k * (w_s - w_rise) - pre,
    };
    let halves = [
        half(
            w_snap,
            f_snap,
            actuators[0].k_n_per_mm,
            derived.preload_n[0],
        ),
        half(
            w_back,
            f_back,
            actuators[1].k_n_per_mm,
            derived.preload_n[1],
        ),
    ];
    src("preload", "geometry (anchor distance minus tied length)");
    src("current", "template");
    Inputs {
        current_a: design.supply.current_a,
        switches: derived.switches,
        actuators,
        reference_length_mm: a.reference_length_mm,
        halves,
        beam: derived.beam,
        heat_model: design.model.heat.clone(),
        cooling_fraction: design.model.cooling_fraction,
        snap_duration_s: design.model.snap_duration_s,
        environment: env.preset.clone(),
        sources,
    }
}

/// Stall check: the released actuator still holds part of its pull when
/// the other one pulls, so the beam sees a centring spring.
#[derive(Clone, Debug, Serialize)]
pub struct Stall {
    /// Beam's falling (negative) stiffness between the snap points, N/mm.
    pub falling_stiffness_n_per_mm: f64,
    /// Centring stiffness of the actuators at this current, N/mm.
    pub centring_stiffness_n_per_mm: f64,
    /// Falling minus centring stiffness, N/mm (negative: the beam stalls).
    pub margin_n_per_mm: f64,
    /// Current above which the beam stalls, A (`None`: not below 20 A).
    pub i_stall_a: Option<f64>,
}

/// The model's answer for one design.
#[derive(Clone, Debug, Serialize)]
pub struct Prediction {
    /// Heat model that gives `t_osc_s`.
    pub model: String,
    /// Supply current, A.
    pub current_a: f64,
    /// Predicted oscillation period, s (`None` when it does not oscillate;
    /// for a single switch: the delay until it opens).
    pub t_osc_s: Option<f64>,
    /// Half-periods (switch 1 pulling, switch 2 pulling), s.
    pub half_periods_s: Option<[f64; 2]>,
    /// Fraction of the period switch 1 pulls.
    pub duty_cycle: Option<f64>,
    /// Threshold current, A (the larger of the two switches'); `None` when
    /// no current can work (the beam is not bistable).
    pub i_min_a: Option<f64>,
    /// Whether the design oscillates (a single switch: whether it opens).
    pub oscillates: bool,
    /// Why it does not, in words with numbers.
    pub reasons: Vec<String>,
    /// What limits the prediction, in words with numbers.
    pub warnings: Vec<String>,
    /// Short code of what stops oscillation: `not-bistable`, `no-force`,
    /// `below-threshold`, `no-steady-state`, `stall`; `None` if it runs.
    pub limit: Option<&'static str>,
    /// Eq. 2 period (each pull from ambient), s.
    pub t_osc_eq2_s: Option<f64>,
    /// Steady period with leftover heat, s.
    pub t_osc_leftover_s: Option<f64>,
    /// Cooling time of a released actuator to the cooling fraction, s.
    pub t_cool_s: f64,
    /// Whether each half-period is at least T_cool.
    pub cooling_ok: bool,
    /// Stall margin.
    pub stall: Option<Stall>,
    /// Current window `[I_min, I_stall]`, A (upper end `None`: no stall
    /// below 20 A); `None` when there is no threshold.
    pub window_a: Option<(f64, Option<f64>)>,
}

/// Upper end of current searches, A.
const MAX_CURRENT_A: f64 = 20.0;

/// Evaluates the model with every message and the stall current.
pub fn predict(inp: &Inputs) -> Prediction {
    predict_with(inp, true)
}

/// Evaluates the model; `full = false` skips the stall-current search and
/// the words (for sweeps over millions of points): `limit` still says what
/// stops oscillation.
pub fn predict_with(inp: &Inputs, full: bool) -> Prediction {
    let i = inp.current_a;
    let [a1, a2] = &inp.actuators;
    let [h1, h2] = &inp.halves;
    let two = inp.switches == 2;
    let i_min = if two {
        a1.i_min_a(h1.n_n).max(a2.i_min_a(h2.n_n))
    } else {
        a1.i_min_a(h1.n_n)
    };
    let i_min =
        (i_min.is_finite() && i_min > 0.0 && inp.beam.precompression_mm() > 0.0).then_some(i_min);
    let mut reasons = Vec::new();
    let mut warnings = Vec::new();
    let mut limit: Option<&'static str> = None;
    let g = &inp.beam;
    let bistable = g.precompression_mm() > 0.0;
    if !bistable {
        limit = limit.or(Some("not-bistable"));
        if full {
            reasons.push(format!(
            "the beam is not precompressed: flat length {:.3} mm is not longer than the clamp span {:.3} mm, so it is not bistable",
            g.flat_length_mm, g.span_mm
        ));
        }
    }
    for (k, (a, h)) in [(a1, h1), (a2, h2)]
        .iter()
        .enumerate()
        .take(inp.switches as usize)
    {
        if h.n_n <= 0.0 {
            limit = limit.or(Some("no-force"));
            if full {
                reasons.push(format!(
                "switch {}: the snap needs no actuator force (N = {:.4} N); check the beam values",
                k + 1,
                h.n_n
            ));
            }
        } else if a.x(h.n_n, i) >= 1.0 {
            limit = limit.or(Some("below-threshold"));
            let steady = a.c_t_n_per_c * i * i * a.r_ohm / a.lambda_w_per_c;
            if full {
                reasons.push(format!(
                "switch {}: supply current {:.3} A is below the threshold I_min = {:.4} A: the actuator's steady thermal force c_T·I²R/λ = {:.3} N never reaches the N = {:.3} N the snap needs",
                k + 1,
                i,
                a.i_min_a(h.n_n),
                steady,
                h.n_n
            ));
            }
        }
    }
    let can_pull = limit.is_none() && i > 0.0;
    let snaps = 2.0 * inp.snap_duration_s;
    let (eq2, eq2_halves) = if can_pull {
        let p1 = a1.pull_from_ambient_s(h1.n_n, i);
        let p2 = if two {
            a2.pull_from_ambient_s(h2.n_n, i)
        } else {
            Some(0.0)
        };
        match (p1, p2) {
            (Some(p1), Some(p2)) => (
                Some(p1 + p2 + if two { snaps } else { snaps / 2.0 }),
                Some([p1, p2]),
            ),
            _ => (None, None),
        }
    } else {
        (None, None)
    };
    let steady = if can_pull && two {
        thermal::steady_halves_s(a1, h1.n_n, a2, h2.n_n, i)
    } else {
        None
    };
    let leftover = steady.map(|(x, y)| x + y + snaps);
    if can_pull && two && steady.is_none() {
        let msg = if !full {
            String::new()
        } else {
            format!(
            "at {i:.3} A the released actuator does not cool below the threshold before the other one snaps (leftover-heat model has no steady state): heat accumulates until both stay taut"
        )
        };
        if inp.heat_model == "leftover" {
            limit = limit.or(Some("no-steady-state"));
            reasons.push(msg);
        } else {
            warnings.push(msg);
        }
    }

    let t_cool = a1.cool_time_s(inp.cooling_fraction).max(if two {
        a2.cool_time_s(inp.cooling_fraction)
    } else {
        0.0
    });
    let halves_used = match inp.heat_model.as_str() {
        "leftover" => steady.map(|(x, y)| [x, y]),
        _ => eq2_halves,
    };
    let cooling_ok = match halves_used {
        Some([x, y]) if two => x.min(y) >= t_cool,
        _ => true,
    };
    if !cooling_ok {
        if let Some([x, y]) = halves_used {
            if full {
                warnings.push(format!(
                "a half-period of {:.3} s is shorter than T_cool = {:.3} s (time for a released actuator's leftover force to fall to {:.0} % of the threshold): each pull starts warm; the leftover-heat model predicts {}",
                x.min(y),
                t_cool,
                inp.cooling_fraction * 100.0,
                leftover.map_or("no steady oscillation".to_string(), |t| format!("{t:.3} s"))
            ));
            }
        }
    }

    let stall = if two && bistable {
        Some(stall_check(inp, i, full, steady))
    } else {
        None
    };
    if let Some(s) = &stall {
        if can_pull && s.margin_n_per_mm < 0.0 {
            limit = limit.or(Some("stall"));
            if full {
                reasons.push(format!(
                "at {:.3} A the two taut actuators act as a {:.3} N/mm centring spring, stiffer than the beam's falling stiffness {:.3} N/mm: the beam stops midway (stall{})",
                i,
                s.centring_stiffness_n_per_mm,
                s.falling_stiffness_n_per_mm,
                s.i_stall_a.map_or(String::new(), |v| format!(" above {v:.3} A"))
            ));
            }
        }
    }
    let oscillates = limit.is_none() && halves_used.is_some();
    if !full {
        reasons.clear();
        warnings.clear();
    }
    let t_osc = if oscillates {
        match inp.heat_model.as_str() {
            "leftover" => leftover,
            _ => eq2,
        }
    } else {
        None
    };
    let half_periods = if oscillates { halves_used } else { None };
    Prediction {
        model: inp.heat_model.clone(),
        current_a: i,
        t_osc_s: t_osc,
        half_periods_s: half_periods,
        duty_cycle: half_periods.filter(|_| two).map(|[x, y]| x / (x + y)),
        i_min_a: i_min,
        oscillates,
        reasons,
        warnings,
        limit,
        t_osc_eq2_s: eq2,
        t_osc_leftover_s: leftover,
        t_cool_s: t_cool,
        cooling_ok,
        window_a: i_min.map(|lo| (lo, stall.as_ref().and_then(|s| s.i_stall_a))),
        stall,
    }
}

/// Falling stiffness of the beam between its snap points, N/mm: the force
/// swings from +F_snap to −F_snap_back over the distance between them.
fn falling_stiffness(inp: &Inputs) -> f64 {
    let [h1, h2] = &inp.halves;
    (h1.f_snap_n + h2.f_snap_n) / (h1.w_snap_mm.abs() + h2.w_snap_mm.abs())
}

/// Centring stiffness at `current_a`: the pulling actuator's |k| plus the
/// released one's |k| times the fraction of its pull it still holds when
/// the next pull starts (leftover heat, steady state; 1 when no steady
/// state exists).
fn centring_stiffness(inp: &Inputs, steady: Option<(f64, f64)>) -> f64 {
    let [a1, a2] = &inp.actuators;
    let k = a1.k_n_per_mm.abs().max(a2.k_n_per_mm.abs());
    let held = match steady {
        Some((t1, t2)) => (-t1 / a2.tau_cool_s).exp().max((-t2 / a1.tau_cool_s).exp()),
        None => 1.0,
    };
    k * (1.0 + held)
}

fn stall_check(inp: &Inputs, current_a: f64, search: bool, steady: Option<(f64, f64)>) -> Stall {
    let fall = falling_stiffness(inp);
    let [a1, a2] = &inp.actuators;
    let [h1, h2] = &inp.halves;
    let margin = |i: f64| {
        fall - centring_stiffness(inp, thermal::steady_halves_s(a1, h1.n_n, a2, h2.n_n, i))
    };
    let i_min = a1.i_min_a(h1.n_n).max(a2.i_min_a(h2.n_n));
    let i_stall = if !(search && i_min.is_finite() && i_min > 0.0) || margin(MAX_CURRENT_A) > 0.0 {
        None
    } else {
        // The held fraction rises with current, so the margin falls: its
        // zero above I_min is the stall current.
        let lo = i_min * (1.0 + 1e-9);
        if margin(lo) <= 0.0 {
            Some(lo)
        } else {
            thermal::root(lo, MAX_CURRENT_A, margin)
        }
    };
    // The steady state at this current was solved already (when it pulls).
    let steady = steady.or_else(|| thermal::steady_halves_s(a1, h1.n_n, a2, h2.n_n, current_a));
    let centring = centring_stiffness(inp, steady);
    Stall {
        falling_stiffness_n_per_mm: fall,
        centring_stiffness_n_per_mm: centring,
        margin_n_per_mm: fall - centring,
        i_stall_a: i_stall,
    }
}

/// A current for messages: four decimals, or `none` when there is none.
pub fn amps(v: Option<f64>) -> String {
    v.map_or("none".to_string(), |a| format!("{a:.4}"))
}
