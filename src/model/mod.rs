//! The period model: how fast a design oscillates and whether it will.
//!
//! Reads the design (template values and the geometry derived from the
//! folded sheet), never the exporters. See `docs/model.md` for every
//! equation, its assumptions and its sources.

pub mod beam;
pub mod fit;
pub mod limits;
pub mod simulate;
pub mod text;
pub mod thermal;
pub mod tolerance;

use crate::input::{Design, HeatModel, Preset};
use beam::{snap_from_geometry, BeamGeometry};
pub use limits::{Reason, SupplyModel};
use serde::Serialize;
use std::borrow::Cow;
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
    /// Default cooling ratio r = τ/τ_c: a released actuator cools three
    /// times faster than it heats. The two measured periods (3.93 s at
    /// 0.60 A, 3.15 s at 0.63 A, ratio 1.248) need r ≥ 3; r = 1 gives a
    /// ratio of 1.42 (`docs/model.md`).
    pub const COOLING_RATIO: f64 = 3.0;
    /// Default reset fraction f: a released actuator's contact closes again
    /// when its leftover thermal force is at least f·N as the other snaps.
    /// Calibrated, not derived: with [`COOLING_RATIO`] and the C_th, λ
    /// fitted to the two measured periods (2.877e−2 W·s/°C, 2.254e−2 W/°C)
    /// it puts the stall at 0.635 A, between the highest current the paper
    /// ran (0.63 A) and the next step; the paper's own constants then stall
    /// above 0.643 A.
    pub const RESET_FRACTION: f64 = 0.0278;
    /// Measured periods of the prototype in forced air: (current A, s).
    pub const MEASURED: [(f64, f64); 2] = [(0.60, 3.93), (0.63, 3.15)];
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
    /// Snap characteristics predicted by ideal beam theory beside the
    /// calibrated ones.
    pub snap_prediction: beam::SnapPrediction,
    /// `eq2` or `leftover`.
    pub heat_model: HeatModel,
    /// Reset fraction f: a released actuator must cool below f·N before
    /// the other snaps (defines T_cool and the stall).
    pub cooling_fraction: f64,
    /// Supply kind, contact resistance.
    pub supply: SupplyModel,
    /// Snap duration added twice per period, s.
    pub snap_duration_s: f64,
    /// Environment preset name.
    pub environment: Preset,
    /// Source of each input: `measured` (template), `geometry` (derived from
    /// the sheet), `default` (built-in constant), `template`.
    /// (Static keys and mostly static texts: the tolerance analysis
    /// resolves the inputs a thousand times per build.)
    pub sources: BTreeMap<&'static str, Cow<'static, str>>,
}

/// λ of the `water` preset: the value that makes Eq. 2 give the measured
/// 1.21 s at 1.58 A with the paper's other constants (C_th unchanged).
#[must_use]
pub fn water_lambda_w_per_c() -> f64 {
    let a = crate::input::Actuator::default();
    let n = beam::measured::F_SNAP_N
        - a.stiffness_n_per_mm * (beam::measured::W_SNAP_MM - beam::measured::W_RISE_MM);
    let period = |lambda: f64| {
        let c = ActuatorConstants {
            length_mm: a.reference_length_mm,
            r_ohm: a.resistance_ohm,
            alpha_per_c: 0.0,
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
#[must_use]
pub fn resolve(design: &Design, derived: &DerivedGeometry) -> Inputs {
    resolve_recording(design, derived, true)
}

/// [`resolve`] with `sources` left empty when `record` is false: the
/// tolerance analysis resolves a thousand variants of one design and reads
/// only the numbers.
pub(crate) fn resolve_recording(
    design: &Design,
    derived: &DerivedGeometry,
    record: bool,
) -> Inputs {
    let mut sources = BTreeMap::new();
    let mut src = |k: &'static str, v: Cow<'static, str>| {
        if record {
            sources.insert(k, v);
        }
    };
    let env = &design.environment;
    let c_th_ref = match env.c_th_ws_per_c {
        Some(v) => {
            src("c_th", "template".into());
            v
        }
        None => {
            src("c_th", format!("default ({} preset)", env.preset).into());
            paper::C_TH_WS_PER_C
        }
    };
    let lambda_ref = match env.lambda_w_per_c {
        Some(v) => {
            src("lambda", "template".into());
            v
        }
        None => {
            src("lambda", format!("default ({} preset)", env.preset).into());
            match env.preset {
                Preset::Water => water_lambda_w_per_c(),
                Preset::ForcedAir | Preset::Custom => paper::LAMBDA_W_PER_C,
            }
        }
    };
    let a = &design.actuator;
    for k in ["r", "k", "c_t"] {
        src(k, "template (scaled to the actuator length)".into());
    }
    src("actuator_length", "geometry (folded sheet)".into());
    let constants = |length_mm: f64| {
        let s = length_mm / a.reference_length_mm;
        let c_th = c_th_ref * s;
        let lambda = lambda_ref * s;
        ActuatorConstants {
            length_mm,
            r_ohm: a.resistance_ohm * s,
            alpha_per_c: a.alpha_per_c,
            k_n_per_mm: a.stiffness_n_per_mm / s,
            c_t_n_per_c: a.thermal_force_n_per_c,
            c_th_ws_per_c: c_th,
            lambda_w_per_c: lambda,
            tau_cool_s: env
                .cooling_time_constant_s
                .unwrap_or(c_th / lambda / env.cooling_ratio),
        }
    };
    src(
        "tau_cool",
        if env.cooling_time_constant_s.is_some() {
            "template"
        } else {
            "C_th/λ divided by environment.cooling_ratio"
        }
        .into(),
    );
    let actuators = [
        constants(derived.actuator_length_mm[0]),
        constants(derived.actuator_length_mm[1]),
    ];

    let geo = snap_from_geometry(&derived.beam);
    let m = &design.beam;
    let pick = |v: Option<f64>, g: f64| v.unwrap_or(g);
    let tag = |v: Option<f64>| if v.is_some() { "measured" } else { "geometry" };
    src("w_rise", tag(m.w_rise_mm).into());
    src("w_snap", tag(m.w_snap_mm).into());
    src("f_snap", tag(m.f_snap_n).into());
    src(
        "w_snap_back",
        if m.w_snap_back_mm.is_some() {
            "measured"
        } else {
            "geometry (mirror of w_snap)"
        }
        .into(),
    );
    src(
        "f_snap_back",
        if m.f_snap_back_n.is_some() {
            "measured"
        } else {
            "same as f_snap"
        }
        .into(),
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
    src(
        "preload",
        "geometry (anchor distance minus tied length)".into(),
    );
    src("current", "template".into());
    Inputs {
        current_a: design.supply.current_a,
        switches: derived.switches,
        actuators,
        reference_length_mm: a.reference_length_mm,
        halves,
        beam: derived.beam,
        snap_prediction: beam::predict_snap(&derived.beam),
        heat_model: design.model.heat,
        cooling_fraction: design.model.cooling_fraction,
        supply: SupplyModel {
            voltage_v: design.supply.voltage_v,
            internal_ohm: design.supply.internal_ohm,
            contact_ohm: design.supply.contact_ohm,
        },
        snap_duration_s: design.model.snap_duration_s,
        environment: env.preset,
        sources,
    }
}

/// The reset (upper) limit: the released actuator must cool below the
/// reset force before the other snaps.
#[derive(Clone, Debug, Serialize)]
pub struct Stall {
    /// Largest leftover thermal force of a released actuator when the
    /// other snaps, steady state, N.
    pub leftover_force_n: f64,
    /// Force below which a released contact stays open, f·N, N.
    pub reset_force_n: f64,
    /// Reset force minus leftover force, N (negative: the beam stalls).
    pub margin_n: f64,
    /// Current above which the beam stalls, A (`None`: not below 20 A).
    pub i_stall_a: Option<f64>,
    /// Slack of the released actuator at the other's snap from the beam
    /// geometry alone (zero slack at its rest state), mm.
    pub geometric_slack_mm: f64,
    /// The reset force that slack would give, |k| × slack, N: above N, so
    /// ideal rigid contacts would never re-close (`reset_force_n` is
    /// calibrated, see docs/model.md).
    pub geometric_reset_force_n: f64,
}

/// Joule power of one actuator while its contact is closed, W.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ActuatorPower {
    /// At ambient (start of a pull from cold), W.
    pub at_ambient_w: f64,
    /// At the threshold temperature (the snap), W.
    pub at_threshold_w: f64,
    /// Resistance at the threshold temperature, Ω.
    pub r_at_threshold_ohm: f64,
}

/// The model's answer for one design.
#[derive(Clone, Debug, Serialize)]
pub struct Prediction {
    /// Heat model that gives `t_osc_s`.
    pub model: HeatModel,
    /// Supply current, A.
    pub current_a: f64,
    /// Predicted oscillation period, s (`None` when it does not oscillate,
    /// and for a single switch).
    pub t_osc_s: Option<f64>,
    /// Single switch: delay from power-on until it opens, s.
    pub delay_s: Option<f64>,
    /// Half-periods (switch 1 pulling, switch 2 pulling), s.
    pub half_periods_s: Option<[f64; 2]>,
    /// Fraction of the period switch 1 pulls.
    pub duty_cycle: Option<f64>,
    /// Threshold current, A (the larger of the two switches'); `None` when
    /// no current can work (the beam is not bistable).
    pub i_min_a: Option<f64>,
    /// Whether the design oscillates (always `false` for a single switch:
    /// it opens once, see `delay_s`).
    pub oscillates: bool,
    /// Why it does not, in words with numbers.
    pub reasons: Vec<String>,
    /// What limits the prediction, in words with numbers.
    pub warnings: Vec<String>,
    /// What stops it: one code per verdict; `None` if it runs.
    pub limit: Option<Reason>,
    /// Eq. 2 period (each pull from ambient), s.
    pub t_osc_eq2_s: Option<f64>,
    /// Steady period with leftover heat, s.
    pub t_osc_leftover_s: Option<f64>,
    /// Time for a released actuator to cool from the threshold to the
    /// reset force, s: each half-period must be at least this long.
    pub t_cool_s: f64,
    /// Reset limit (two switches).
    pub stall: Option<Stall>,
    /// Current window `[I_min, I_stall]`, A (upper end `None`: no stall
    /// below 20 A); `None` when there is no threshold.
    pub window_a: Option<(f64, Option<f64>)>,
    /// Joule power per actuator while it pulls, W.
    pub power_w: Vec<ActuatorPower>,
}

impl Prediction {
    /// Whether the design does its job: it oscillates, or (one switch) it
    /// opens after `delay_s`.
    #[must_use]
    pub fn works(&self) -> bool {
        self.oscillates || self.delay_s.is_some()
    }

    /// The verdict and the periods a sweep row holds.
    #[must_use]
    pub fn outcome(&self) -> Outcome {
        Outcome {
            t_osc_s: self.t_osc_s,
            oscillates: self.oscillates,
            i_min_a: self.i_min_a,
            limit: self.limit,
            t_osc_eq2_s: self.t_osc_eq2_s,
            t_osc_leftover_s: self.t_osc_leftover_s,
            stall_margin_n: self.stall.as_ref().map(|s| s.margin_n),
        }
    }
}

/// The verdict and the periods of one design: what [`predict_with`] and
/// [`outcome`] both build on, so a sweep row and a prediction agree.
struct Core {
    v: limits::Verdict,
    two: bool,
    i_min: Option<f64>,
    eq2: Option<f64>,
    leftover: Option<f64>,
    halves_used: Option<[f64; 2]>,
    runs: bool,
    oscillates: bool,
    t_osc: Option<f64>,
}

fn core(inp: &Inputs) -> Core {
    let two = inp.switches == 2;
    let used = if two { 2 } else { 1 };
    let v = limits::evaluate(inp);
    let i_min = (0..used)
        .map(|k| inp.actuators[k].i_min_a(inp.halves[k].n_n))
        .fold(0.0, f64::max);
    let i_min =
        (limits::static_limit(inp).is_none() && i_min.is_finite() && i_min > 0.0).then_some(i_min);
    let snaps = 2.0 * inp.snap_duration_s;
    let eq2 = v
        .ambient_halves_s
        .map(|[a, b]| a + b + if two { snaps } else { snaps / 2.0 });
    let leftover = v.steady_halves_s.map(|[a, b]| a + b + snaps);
    let halves_used = match inp.heat_model {
        HeatModel::Eq2 => v.ambient_halves_s,
        HeatModel::Leftover => v.steady_halves_s,
    };
    let runs = v.reason.is_none();
    let oscillates = runs && two && halves_used.is_some();
    let t_osc = if oscillates {
        match inp.heat_model {
            HeatModel::Eq2 => eq2,
            HeatModel::Leftover => leftover,
        }
    } else {
        None
    };
    Core {
        v,
        two,
        i_min,
        eq2,
        leftover,
        halves_used,
        runs,
        oscillates,
        t_osc,
    }
}

/// What a sweep row holds: the verdict and the periods of
/// [`predict_with`], without the words, the current window, T_cool or the
/// power (a sweep of millions of points needs only these).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    /// Predicted period, s ([`Prediction::t_osc_s`]).
    pub t_osc_s: Option<f64>,
    /// Whether it oscillates.
    pub oscillates: bool,
    /// Threshold current, A.
    pub i_min_a: Option<f64>,
    /// What stops it; `None` if it runs.
    pub limit: Option<Reason>,
    /// Eq. 2 period, s (two switches).
    pub t_osc_eq2_s: Option<f64>,
    /// Steady period with leftover heat, s.
    pub t_osc_leftover_s: Option<f64>,
    /// Reset margin ([`Stall::margin_n`]), N.
    pub stall_margin_n: Option<f64>,
}

/// The [`Outcome`] of the inputs: the same numbers as
/// `predict_with(inp, false).outcome()`, for less work.
#[must_use]
pub fn outcome(inp: &Inputs) -> Outcome {
    core(inp).outcome()
}

impl Core {
    /// The row's numbers; [`predict_with`] takes its own from here too.
    fn outcome(&self) -> Outcome {
        Outcome {
            t_osc_s: self.t_osc,
            oscillates: self.oscillates,
            i_min_a: self.i_min,
            limit: self.v.reason,
            t_osc_eq2_s: if self.two { self.eq2 } else { None },
            t_osc_leftover_s: self.leftover,
            stall_margin_n: self.v.leftover_force_n.and(self.v.reset_margin_n),
        }
    }
}

/// Evaluates the model with every message and the stall current.
#[must_use]
pub fn predict(inp: &Inputs) -> Prediction {
    predict_with(inp, true)
}

/// Evaluates the model; `full = false` skips the current-window search and
/// the words (for sweeps over millions of points): `limit` still says what
/// stops oscillation.
pub fn predict_with(inp: &Inputs, full: bool) -> Prediction {
    let i = inp.current_a;
    let c = core(inp);
    let o = c.outcome();
    let Core {
        v,
        two,
        eq2,
        leftover,
        halves_used,
        runs,
        oscillates,
        ..
    } = c;
    let used = if two { 2 } else { 1 };
    let delay = if runs && !two { eq2 } else { None };
    let half_periods = if oscillates { halves_used } else { None };
    let t_cool = (0..used)
        .map(|k| inp.actuators[k].cool_time_s(inp.cooling_fraction))
        .fold(0.0, f64::max);
    let window = if full {
        limits::current_window_a(inp)
    } else {
        None
    };
    // Released actuator o at the snap of half k, in o's own frame: it sits
    // at −w_snap_k and was slack-free at its own w_rise.
    let [h1, h2] = &inp.halves;
    let slack = (-h1.w_snap_mm - h2.w_rise_mm).min(-h2.w_snap_mm - h1.w_rise_mm);
    let k_abs = inp.actuators[0]
        .k_n_per_mm
        .abs()
        .min(inp.actuators[1].k_n_per_mm.abs());
    let stall = match (v.leftover_force_n, v.reset_margin_n) {
        (Some(l), Some(m)) => Some(Stall {
            leftover_force_n: l,
            reset_force_n: l + m,
            margin_n: m,
            i_stall_a: window.and_then(|w| w.1),
            geometric_slack_mm: slack,
            geometric_reset_force_n: k_abs * slack,
        }),
        _ => None,
    };
    let mut reasons = Vec::new();
    let mut warnings = Vec::new();
    if full {
        reasons = reason_words(inp, &v, stall.as_ref());
        if two && runs && inp.heat_model == HeatModel::Eq2 {
            if let Some(t) = leftover {
                warnings.push(format!(
                    "Eq. 2 assumes each pull starts at ambient; with the released actuator cooling at τ_c = {:.3} s the steady period is {t:.3} s",
                    inp.actuators[0].tau_cool_s
                ));
            }
        }
    }
    let power_w = (0..used)
        .map(|k| {
            let a = &inp.actuators[k];
            let law = limits::law_alone(inp, k);
            let th = a.theta_for_c(inp.halves[k].n_n.max(0.0));
            ActuatorPower {
                at_ambient_w: a.power_w(&law, 0.0),
                at_threshold_w: a.power_w(&law, th),
                r_at_threshold_ohm: a.r_at_ohm(th),
            }
        })
        .collect();
    Prediction {
        model: inp.heat_model,
        current_a: i,
        t_osc_s: o.t_osc_s,
        delay_s: delay,
        half_periods_s: half_periods,
        duty_cycle: half_periods.map(|[x, y]| x / (x + y)),
        i_min_a: o.i_min_a,
        oscillates: o.oscillates,
        reasons,
        warnings,
        limit: o.limit,
        t_osc_eq2_s: o.t_osc_eq2_s,
        t_osc_leftover_s: o.t_osc_leftover_s,
        t_cool_s: t_cool,
        stall,
        window_a: window,
        power_w,
    }
}

/// The reasons of a verdict in words with numbers.
fn reason_words(inp: &Inputs, v: &limits::Verdict, stall: Option<&Stall>) -> Vec<String> {
    let mut out = Vec::new();
    let g = &inp.beam;
    match v.reason {
        None => {}
        Some(Reason::NotBistable) => out.push(format!(
            "the beam is not precompressed: flat length {:.3} mm is not longer than the clamp span {:.3} mm, so it is not bistable",
            g.flat_length_mm, g.span_mm
        )),
        Some(Reason::NoForce) => {
            for (k, h) in inp.halves.iter().enumerate().take(inp.switches as usize) {
                if h.n_n <= 0.0 {
                    out.push(format!(
                        "switch {}: the snap needs no actuator force (N = {:.4} N); check the beam values",
                        k + 1,
                        h.n_n
                    ));
                }
            }
        }
        Some(Reason::BelowThreshold) => {
            for k in 0..inp.switches as usize {
                if limits::pull_from_ambient_s(inp, k).is_some() {
                    continue;
                }
                let a = &inp.actuators[k];
                let h = &inp.halves[k];
                let law = limits::law_alone(inp, k);
                // Steady thermal force where the heating rate reaches zero.
                let steady = match law {
                    thermal::PowerLaw::Linear { p0_w, p1_w_per_c } => {
                        a.c_t_n_per_c * p0_w / (a.lambda_w_per_c - p1_w_per_c)
                    }
                    _ => f64::NAN,
                };
                out.push(format!(
                    "switch {}: supply current {:.3} A is below the threshold I_min = {:.4} A: the actuator's steady thermal force {} never reaches the N = {:.3} N the snap needs",
                    k + 1,
                    inp.current_a,
                    a.i_min_a(h.n_n),
                    if steady.is_finite() && steady > 0.0 {
                        format!("{steady:.3} N")
                    } else {
                        "(voltage source)".to_string()
                    },
                    h.n_n
                ));
            }
        }
        Some(Reason::Stall) => {
            let above = stall
                .and_then(|s| s.i_stall_a)
                .map_or("stall".to_string(), |v| format!("stall above {v:.3} A"));
            match (v.steady_halves_s, stall) {
                (Some(_), Some(s)) => out.push(format!(
                    "at {:.3} A the released actuator still pulls {:.4} N as the other snaps (its contact re-closes above {:.4} N): both contacts close, the current splits and the beam stops midway ({above})",
                    inp.current_a, s.leftover_force_n, s.reset_force_n
                )),
                _ => out.push(format!(
                    "at {:.3} A the released actuator never cools before the other snaps: heat accumulates, both contacts stay closed and the beam stops midway ({above})",
                    inp.current_a
                )),
            }
        }
    }
    out
}

/// A current for messages: four decimals, or `none` when there is none.
#[must_use]
pub fn amps(v: Option<f64>) -> String {
    v.map_or("none".to_string(), |a| format!("{a:.4}"))
}

#[cfg(test)]
mod tests {
    use crate::input::{load, Source};

    #[test]
    fn the_water_preset_gives_the_measured_underwater_period() {
        // λ of the water preset is chosen so that Eq. 2 gives the paper's
        // 1.21 s at 1.58 A; it comes out 0.195 W/°C.
        let lambda = super::water_lambda_w_per_c();
        assert!((lambda - 0.1950).abs() < 5e-4, "{lambda}");
        let sets = [
            "environment.preset=water",
            "supply.current_a=1.58",
            "model.heat=eq2",
        ]
        .map(String::from);
        let b = crate::build::build(&load(&Source::reference(), &sets).unwrap()).unwrap();
        assert_eq!(b.inputs.actuators[0].lambda_w_per_c, lambda);
        let t = b.prediction.t_osc_eq2_s.unwrap();
        assert!((t - 1.21).abs() < 1e-6, "{t}");
    }

    #[test]
    fn an_actuator_tied_short_starts_under_tension_and_needs_less_force() {
        // Tied 0.5 mm shorter than its 69 mm anchors, the actuator is
        // stretched about 0.5 mm at rest: a preload of 0.141 N that the pull
        // no longer has to add, so N falls by as much (and 2.5 mN more:
        // the shorter actuator is a little stiffer) and so does the
        // threshold.
        let inputs = |sets: &[&str]| {
            let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
            crate::build::build(&load(&Source::reference(), &sets).unwrap())
                .unwrap()
                .inputs
        };
        let free = inputs(&[]);
        let tied = inputs(&["actuator.tie_length_mm=68.5"]);
        for k in 0..2 {
            let (f, t) = (&free.halves[k], &tied.halves[k]);
            assert_eq!(f.preload_n, 0.0);
            assert!((t.preload_n - 0.141).abs() < 1e-3, "{}", t.preload_n);
            let drop = f.n_n - t.n_n;
            assert!(
                (drop - t.preload_n).abs() < 5e-3,
                "{drop} vs {}",
                t.preload_n
            );
        }
        let (i_free, i_tied) = (
            super::predict(&free).i_min_a.unwrap(),
            super::predict(&tied).i_min_a.unwrap(),
        );
        assert!(i_tied < i_free, "{i_tied} vs {i_free}");
    }

    #[test]
    fn a_sweep_row_says_what_the_prediction_says() {
        // The sweep's shorter path gives the same numbers to the bit as the
        // full prediction, for every template, both heat models and
        // currents below the threshold, in the window and past the stall.
        let mut verdicts = std::collections::BTreeSet::new();
        for (name, _) in crate::input::include::BUILT_IN {
            for heat in ["eq2", "leftover"] {
                let sets = [format!("model.heat={heat}")];
                let src = Source::built_in(name).unwrap();
                let mut inp = crate::build::build(&load(&src, &sets).unwrap())
                    .unwrap()
                    .inputs;
                for k in 0..=60 {
                    inp.current_a = 0.3 + 0.02 * f64::from(k);
                    let full = super::predict(&inp);
                    assert_eq!(
                        super::outcome(&inp),
                        full.outcome(),
                        "{name} {heat} {}",
                        inp.current_a
                    );
                    verdicts.insert(full.limit.map_or("runs", super::Reason::code));
                }
            }
        }
        assert_eq!(
            verdicts.into_iter().collect::<Vec<_>>(),
            vec!["below-threshold", "runs", "stall"]
        );
    }
}
