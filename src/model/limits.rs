//! One limits model: when the oscillator runs and why it does not.
//!
//! `period`, `sweep`, `solve`, the sheet annotation and `simulate` all ask
//! this module, so they give the same verdict with the same [`Reason`]:
//!
//! - **threshold**: the pulling actuator, alone on the supply, must heat
//!   until its thermal force reaches the net force N of its half;
//! - **reset** (the upper limit): when one actuator snaps the beam, the
//!   released one must have cooled so far that its leftover thermal force is
//!   below `f · N` (`model.cooling_fraction`, calibrated, see
//!   `docs/model.md`). Otherwise, pulled taut again by the snap, it closes
//!   its contact while the other is still closed: the current splits between
//!   the two actuators (each gets a quarter of the power when they are
//!   alike), their pulls converge, and the two taut actuators hold the beam
//!   midway: a **stall**;
//! - **static**: a beam that is not precompressed is not bistable; a snap
//!   that needs no force (N ≤ 0) cannot be timed.
//!
//! The steady state is the leftover-heat one of [`super::thermal`]: each
//! pull starts where the cooling left it. [`super::simulate`] integrates the
//! same equations (power laws, contact rule, current splitting) in time.

use super::thermal::{self, Half, PowerLaw};
use super::Inputs;
use serde::Serialize;

/// Why a design does not run (one code per verdict).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Reason {
    /// The beam strip is not longer than its clamp span.
    NotBistable,
    /// A snap needs no actuator force (N ≤ 0).
    NoForce,
    /// The supply cannot heat the pulling actuator to its threshold.
    BelowThreshold,
    /// The released actuator re-closes its contact before the other snaps
    /// (or heat accumulates): both pull, the beam stops midway.
    Stall,
}

impl Reason {
    /// The short code used in reports and CSV files.
    #[must_use]
    pub fn code(self) -> &'static str {
        match self {
            Reason::NotBistable => "not-bistable",
            Reason::NoForce => "no-force",
            Reason::BelowThreshold => "below-threshold",
            Reason::Stall => "stall",
        }
    }
}

/// The supply as the model sees it, beside [`Inputs::current_a`] (the
/// current of a current source, the default).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SupplyModel {
    /// Voltage of a voltage source, V (`None`: current source).
    pub voltage_v: Option<f64>,
    /// Internal resistance of the voltage source, Ω.
    pub internal_ohm: f64,
    /// Resistance of one closed contact, Ω (in series with its actuator).
    pub contact_ohm: f64,
}

/// Power law of actuator `k` while only its own contact is closed.
#[must_use]
pub fn law_alone(inp: &Inputs, k: usize) -> PowerLaw {
    let a = &inp.actuators[k];
    let s = &inp.supply;
    match s.voltage_v {
        None => a.current_law(inp.current_a),
        Some(v) => {
            let series = s.internal_ohm + s.contact_ohm;
            if a.alpha_per_c == 0.0 {
                let i = v / (series + a.r_ohm);
                a.current_law(i)
            } else {
                PowerLaw::Divider {
                    voltage_v: v,
                    series_ohm: series,
                }
            }
        }
    }
}

/// Joule power of each actuator with both contacts closed (the current
/// splits by the branches' resistances), W.
#[must_use]
pub fn powers_both_w(inp: &Inputs, theta_c: [f64; 2]) -> [f64; 2] {
    let s = &inp.supply;
    let r = [
        inp.actuators[0].r_at_ohm(theta_c[0]),
        inp.actuators[1].r_at_ohm(theta_c[1]),
    ];
    let z = [r[0] + s.contact_ohm, r[1] + s.contact_ohm];
    let zp = z[0] * z[1] / (z[0] + z[1]);
    let total = match s.voltage_v {
        None => inp.current_a,
        Some(v) => v / (s.internal_ohm + zp),
    };
    let v_branch = total * zp;
    [
        (v_branch / z[0]).powi(2) * r[0],
        (v_branch / z[1]).powi(2) * r[1],
    ]
}

/// A verdict that needs no heating: not bistable, or no force.
#[must_use]
pub fn static_limit(inp: &Inputs) -> Option<Reason> {
    if inp.beam.precompression_mm() <= 0.0 {
        return Some(Reason::NotBistable);
    }
    if inp
        .halves
        .iter()
        .take(inp.switches as usize)
        .any(|h| h.n_n <= 0.0)
    {
        return Some(Reason::NoForce);
    }
    None
}

/// Pull time of half `k` from ambient with its contact alone closed, s.
#[must_use]
pub fn pull_from_ambient_s(inp: &Inputs, k: usize) -> Option<f64> {
    let a = &inp.actuators[k];
    let n = inp.halves[k].n_n;
    a.heat_time_s(&law_alone(inp, k), 0.0, a.theta_for_c(n))
}

/// Leftover thermal force at which a released actuator's contact closes
/// again, for the actuator of half `k`, N.
#[must_use]
pub fn reset_force_n(inp: &Inputs, k: usize) -> f64 {
    inp.cooling_fraction * inp.halves[k].n_n
}

/// Everything the verdict rests on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Verdict {
    /// Why it does not run; `None`: it runs.
    pub reason: Option<Reason>,
    /// Pulls from ambient of half 1 and 2, s (Eq. 2's halves at α = 0).
    pub ambient_halves_s: Option<[f64; 2]>,
    /// Steady half-periods with leftover heat, s.
    pub steady_halves_s: Option<[f64; 2]>,
    /// Smallest reset margin over the halves: reset force minus the
    /// released actuator's leftover force when the other snaps, N
    /// (negative: it stalls). `None` for one switch or no pull.
    pub reset_margin_n: Option<f64>,
    /// Largest leftover force of a released actuator at the other's snap,
    /// N.
    pub leftover_force_n: Option<f64>,
}

/// The verdict at the inputs' supply.
#[must_use]
pub fn evaluate(inp: &Inputs) -> Verdict {
    let mut v = Verdict {
        reason: static_limit(inp),
        ambient_halves_s: None,
        steady_halves_s: None,
        reset_margin_n: None,
        leftover_force_n: None,
    };
    if v.reason.is_some() {
        return v;
    }
    let two = inp.switches == 2;
    let p1 = pull_from_ambient_s(inp, 0);
    let p2 = if two {
        pull_from_ambient_s(inp, 1)
    } else {
        Some(0.0)
    };
    let (Some(p1), Some(p2)) = (p1, p2) else {
        v.reason = Some(Reason::BelowThreshold);
        return v;
    };
    v.ambient_halves_s = Some([p1, p2]);
    if !two {
        return v;
    }
    let half = |k: usize| Half {
        actuator: &inp.actuators[k],
        law: law_alone(inp, k),
        n_n: inp.halves[k].n_n,
    };
    let s = inp.snap_duration_s;
    match thermal::steady_halves_after_s(&half(0), &half(1), s, p1) {
        Some((t1, t2)) => {
            v.steady_halves_s = Some([t1, t2]);
            // Released actuator o at the snap of half k: it snapped, the
            // snap took s, then half k pulled for t_k.
            let left = |o: usize, t_k: f64| {
                let a = &inp.actuators[o];
                inp.halves[o].n_n * (-(t_k + s) / a.tau_cool_s).exp()
            };
            let l2 = left(1, t1);
            let l1 = left(0, t2);
            let margin = (reset_force_n(inp, 1) - l2).min(reset_force_n(inp, 0) - l1);
            v.leftover_force_n = Some(l1.max(l2));
            v.reset_margin_n = Some(margin);
            if margin <= 0.0 {
                v.reason = Some(Reason::Stall);
            }
        }
        None => {
            // Heat accumulates: the released actuator never cools.
            let n = inp.halves[0].n_n.max(inp.halves[1].n_n);
            v.leftover_force_n = Some(n);
            v.reset_margin_n = Some(-(1.0 - inp.cooling_fraction) * n);
            v.reason = Some(Reason::Stall);
        }
    }
    v
}

/// Upper end of current searches, A.
pub const MAX_CURRENT_A: f64 = 20.0;

/// The current window `[I_min, I_stall]` of a current source, A: the
/// threshold, and the current above which the reset fails (`None`: not
/// below [`MAX_CURRENT_A`], or one switch). A voltage-source design is
/// evaluated as if driven by a current source.
pub fn current_window_a(inp: &Inputs) -> Option<(f64, Option<f64>)> {
    if static_limit(inp).is_some() {
        return None;
    }
    let mut x = inp.clone();
    x.supply.voltage_v = None;
    let two = inp.switches == 2;
    let lo = (0..inp.switches as usize)
        .map(|k| inp.actuators[k].i_min_a(inp.halves[k].n_n))
        .fold(0.0, f64::max);
    if !(lo.is_finite() && lo > 0.0) {
        return None;
    }
    if !two {
        return Some((lo, None));
    }
    let margin = |i: f64| {
        let mut y = x.clone();
        y.current_a = i;
        let v = evaluate(&y);
        match (v.reason, v.reset_margin_n) {
            (Some(Reason::BelowThreshold), _) => 1.0,
            (_, Some(m)) => m,
            _ => 1.0,
        }
    };
    let start = lo * (1.0 + 1e-9);
    if margin(MAX_CURRENT_A) > 0.0 {
        return Some((lo, None));
    }
    if margin(start) <= 0.0 {
        return Some((lo, Some(start)));
    }
    // The margin falls as the current rises (shorter halves, less time to
    // cool): its zero is the stall current.
    Some((lo, thermal::root(start, MAX_CURRENT_A, margin)))
}
