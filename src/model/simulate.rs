//! Time-domain simulation of the oscillator: both actuators'
//! temperatures, the beam's state machine and the contacts, integrating
//! the equations of [`super::limits`] in time.
//!
//! A pulling actuator (its contact closed) heats,
//! `C_th dθ/dt = P(θ) − λθ`, with the power law of the supply
//! ([`limits::law_alone`]); a released one cools, `dθ/dt = −θ/τ_c`.
//! Both are integrated together with classic fourth-order Runge–Kutta at a
//! fixed step. When the pulling actuator's thermal force reaches N (located
//! within the step by linear interpolation) the contact rule decides: if
//! the released actuator's leftover force is below the reset force the
//! beam snaps (both contacts open for `snap_duration_s`, then the other
//! pulls); otherwise its contact closes again, both actuators are taut and
//! share the current ([`limits::powers_both_w`]), and the beam stays
//! midway unless the net pull `c_T (θ_p − θ_o)` ever reaches N: a stall.
//! The beam centre is quasi-static between snaps: it moves from `w_rise`
//! toward `w_snap` in proportion to the net pull over N.
//!
//! Independent of the closed forms on purpose (numerical integration, event
//! detection), so agreement between the two is a real check.

use super::limits::{self, Reason};
use super::Inputs;
use serde::Serialize;

/// One sample of the trace.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Sample {
    /// Time since power-on, s.
    pub t_s: f64,
    /// Beam centre position, mm (positive toward switch 1's actuator).
    pub w_mm: f64,
    /// Temperature rise of actuator 1 and 2 above ambient, °C.
    pub theta_c: [f64; 2],
    /// Whether contact 1 and 2 are closed.
    pub closed: [bool; 2],
}

/// Result of a simulation.
#[derive(Clone, Debug, Serialize)]
pub struct Simulation {
    /// Samples every `sample_dt_s`.
    pub trace: Vec<Sample>,
    /// Snap times and which switch pulled (1 or 2), s.
    pub snaps: Vec<(f64, u8)>,
    /// Periods between successive snaps of switch 1, s.
    pub periods_s: Vec<f64>,
    /// Mean of the last periods once settled, s.
    pub steady_period_s: Option<f64>,
    /// Time from power-on to the first snap, s (for a single switch: its
    /// delay).
    pub first_snap_s: Option<f64>,
    /// First full period, s: `periods_s[0]`, from switch 1's first snap to
    /// its second.
    pub first_period_s: Option<f64>,
    /// Time from power-on until periods stay within 1 % of steady, s.
    pub transient_s: Option<f64>,
    /// Time at which both contacts closed and the beam stalled, s.
    pub stalled_at_s: Option<f64>,
    /// What stops it, found by the integration (the same codes as the
    /// closed forms); `None` while it runs.
    pub reason: Option<Reason>,
    /// Whether a steady oscillation was found.
    pub oscillates: bool,
    /// Integration step, s.
    pub dt_s: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    /// One contact closed, that actuator pulls.
    Pull,
    /// Both contacts open for the time left, s.
    Snap(f64),
    /// Both contacts closed.
    Stalled,
}

/// Most trace rows a simulation may write (duration / sample interval):
/// about 100 MB of CSV.
pub const MAX_TRACE_ROWS: usize = 2_000_000;
/// Most integration steps a simulation may take (a few seconds of work).
pub const MAX_STEPS: u64 = 100_000_000;

/// The integration step for these inputs and sampling interval, s.
#[must_use]
pub fn time_step_s(inp: &Inputs, sample_dt_s: f64) -> f64 {
    let tau_min = inp
        .actuators
        .iter()
        .map(|a| a.tau_s().min(a.tau_cool_s))
        .fold(f64::INFINITY, f64::min);
    // 200 steps per time constant keep RK4's error far below 1e-6.
    (tau_min / 200.0).min(sample_dt_s).max(1e-6)
}

/// Integration steps a run of `duration_s` takes.
#[must_use]
pub fn step_count(inp: &Inputs, duration_s: f64, sample_dt_s: f64) -> f64 {
    (duration_s / time_step_s(inp, sample_dt_s)).ceil()
}

/// Runs the simulation for `duration_s` with output every `sample_dt_s`.
#[must_use]
pub fn simulate(inp: &Inputs, duration_s: f64, sample_dt_s: f64) -> Simulation {
    let acts = inp.actuators;
    let n = [inp.halves[0].n_n, inp.halves[1].n_n];
    let two = inp.switches == 2;
    let laws = [limits::law_alone(inp, 0), limits::law_alone(inp, 1)];
    let dt = time_step_s(inp, sample_dt_s);
    let mut out = Simulation {
        trace: Vec::new(),
        snaps: Vec::new(),
        periods_s: Vec::new(),
        steady_period_s: None,
        first_snap_s: None,
        first_period_s: None,
        transient_s: None,
        stalled_at_s: None,
        reason: limits::static_limit(inp),
        oscillates: false,
        dt_s: dt,
    };
    if out.reason.is_some() {
        return out;
    }
    let deriv = |th: [f64; 2], phase: Phase, pulling: usize| -> [f64; 2] {
        let mut d = [0.0; 2];
        let both = if phase == Phase::Stalled {
            limits::powers_both_w(inp, th)
        } else {
            [0.0; 2]
        };
        for k in 0..2 {
            let a = &acts[k];
            d[k] = match phase {
                Phase::Pull if k == pulling => a.heating_rate(&laws[k], th[k]),
                Phase::Stalled => (both[k] - a.lambda_w_per_c * th[k]) / a.c_th_ws_per_c,
                _ => -th[k] / a.tau_cool_s,
            };
        }
        d
    };
    let rk4 = |th: [f64; 2], phase: Phase, pulling: usize, h: f64| -> [f64; 2] {
        let add = |x: [f64; 2], k: [f64; 2], s: f64| [x[0] + s * k[0], x[1] + s * k[1]];
        let k1 = deriv(th, phase, pulling);
        let k2 = deriv(add(th, k1, 0.5 * h), phase, pulling);
        let k3 = deriv(add(th, k2, 0.5 * h), phase, pulling);
        let k4 = deriv(add(th, k3, h), phase, pulling);
        [
            th[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
            th[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
        ]
    };
    // Net pull of the pulling actuator over its N: the snap is at 1.
    let pull = |th: [f64; 2], phase: Phase, p: usize| {
        let o = p ^ 1;
        let opp = if phase == Phase::Stalled {
            acts[o].c_t_n_per_c * th[o]
        } else {
            0.0
        };
        (acts[p].c_t_n_per_c * th[p] - opp) / n[p]
    };
    let position = |p: usize, f: f64| {
        let h = &inp.halves[p];
        let w = h.w_rise_mm + (h.w_snap_mm - h.w_rise_mm) * f.clamp(0.0, 1.0);
        if p == 0 {
            w
        } else {
            -w
        }
    };
    let mut theta = [0.0f64; 2];
    let mut pulling = 0usize;
    let mut phase = Phase::Pull;
    let mut t = 0.0f64;
    let mut next_sample = 0.0f64;
    let steps = (duration_s / dt).ceil() as u64;
    let mut done = false;
    for _ in 0..=steps {
        if t >= next_sample - 1e-12 {
            let w = match phase {
                Phase::Snap(left) => {
                    let from = position(pulling ^ 1, 1.0);
                    let to = position(pulling, 0.0);
                    let s = 1.0 - left / inp.snap_duration_s.max(1e-12);
                    from + (to - from) * s
                }
                _ => position(pulling, pull(theta, phase, pulling)),
            };
            out.trace.push(Sample {
                t_s: t,
                w_mm: w,
                theta_c: theta,
                closed: match phase {
                    Phase::Pull => [pulling == 0, pulling == 1],
                    Phase::Snap(_) => [false, false],
                    Phase::Stalled => [true, true],
                },
            });
            next_sample += sample_dt_s;
        }
        if t >= duration_s || done {
            break;
        }
        // One step, split at events.
        let mut left = dt;
        while left > 0.0 {
            match phase {
                Phase::Snap(s_left) => {
                    let h = s_left.min(left);
                    theta = rk4(theta, phase, pulling, h);
                    left -= h;
                    phase = if s_left - h <= 1e-15 {
                        Phase::Pull
                    } else {
                        Phase::Snap(s_left - h)
                    };
                }
                Phase::Pull | Phase::Stalled => {
                    let new = rk4(theta, phase, pulling, left);
                    let (f0, f1) = (pull(theta, phase, pulling), pull(new, phase, pulling));
                    if f1 < 1.0 {
                        theta = new;
                        break;
                    }
                    // Linear interpolation of the crossing inside the step.
                    let frac = ((1.0 - f0) / (f1 - f0)).clamp(0.0, 1.0);
                    let h = frac * left;
                    theta = rk4(theta, phase, pulling, h);
                    let t_event = t + (dt - left) + h;
                    left -= h;
                    let o = pulling ^ 1;
                    let leftover = acts[o].c_t_n_per_c * theta[o];
                    if two && phase == Phase::Pull && leftover >= limits::reset_force_n(inp, o) {
                        // The released contact closes again: both pull.
                        phase = Phase::Stalled;
                        out.stalled_at_s.get_or_insert(t_event);
                        continue;
                    }
                    out.snaps.push((t_event, pulling as u8 + 1));
                    if !two {
                        done = true;
                        break;
                    }
                    pulling = o;
                    phase = if inp.snap_duration_s > 0.0 {
                        Phase::Snap(inp.snap_duration_s)
                    } else {
                        Phase::Pull
                    };
                }
            }
        }
        t += dt;
    }
    let ones: Vec<f64> = out.snaps.iter().filter(|s| s.1 == 1).map(|s| s.0).collect();
    out.periods_s = ones.windows(2).map(|w| w[1] - w[0]).collect();
    out.first_snap_s = out.snaps.first().map(|s| s.0);
    out.first_period_s = out.periods_s.first().copied();
    let (steady, transient) = settle(&out.periods_s, &ones);
    out.steady_period_s = steady;
    out.transient_s = transient;
    out.oscillates = two && steady.is_some() && phase != Phase::Stalled;
    if phase == Phase::Stalled {
        out.reason = Some(Reason::Stall);
        out.steady_period_s = None;
    } else if out.snaps.is_empty() {
        // No snap: below the threshold when the pulling actuator has
        // settled short of it (its heating rate has died away).
        let a = &acts[pulling];
        let rate = a.heating_rate(&laws[pulling], theta[pulling]);
        let settled = rate * a.tau_s() < 1e-3 * a.theta_for_c(n[pulling]);
        if settled && pull(theta, phase, pulling) < 1.0 {
            out.reason = Some(Reason::BelowThreshold);
        }
    }
    out
}

/// Steady period (mean of the last three periods) and the time after which
/// every period stays within 1 % of it.
fn settle(periods: &[f64], ones: &[f64]) -> (Option<f64>, Option<f64>) {
    if periods.len() < 4 {
        return (None, None);
    }
    let tail = &periods[periods.len() - 3..];
    let steady = tail.iter().sum::<f64>() / tail.len() as f64;
    let mut from = periods.len();
    for (k, p) in periods.iter().enumerate().rev() {
        if (p - steady).abs() > 0.01 * steady {
            break;
        }
        from = k;
    }
    // Period k runs from ones[k] to ones[k+1].
    (Some(steady), ones.get(from).copied())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::build::build;
    use crate::input::{load, Source};

    fn inputs(sets: &[&str]) -> Inputs {
        template_inputs(Source::reference(), sets)
    }

    /// The one-switch template's inputs with `--set` values.
    fn switch_inputs(sets: &[&str]) -> Inputs {
        template_inputs(Source::built_in("switch").unwrap(), sets)
    }

    fn template_inputs(src: Source, sets: &[&str]) -> Inputs {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        build(&load(&src, &sets).unwrap()).unwrap().inputs
    }

    #[test]
    fn steady_period_agrees_with_the_leftover_closed_form() {
        // The last with a snap that ends part-way through a step.
        for (i, snap) in [("0.56", "0"), ("0.60", "0"), ("0.63", "0"), ("0.60", "0.1")] {
            let inp = inputs(&[
                &format!("supply.current_a={i}"),
                &format!("model.snap_duration_s={snap}"),
            ]);
            let sim = simulate(&inp, 80.0, 0.05);
            let p = crate::model::predict(&inp);
            let closed = p.t_osc_leftover_s.unwrap();
            let steady = sim.steady_period_s.unwrap();
            // RK4 at 200 steps per time constant: within 0.2 ppm here.
            assert!(
                (steady - closed).abs() < 1e-5 * closed,
                "{i} A: {steady} vs {closed}"
            );
        }
    }

    #[test]
    fn fast_cooling_gives_eq2() {
        let inp = inputs(&["environment.cooling_time_constant_s=0.01"]);
        let sim = simulate(&inp, 60.0, 0.05);
        let eq2 = crate::model::predict(&inp).t_osc_eq2_s.unwrap();
        let steady = sim.steady_period_s.unwrap();
        assert!((steady - eq2).abs() < 0.01 * eq2, "{steady} vs {eq2}");
    }

    #[test]
    fn first_pull_starts_from_ambient() {
        let inp = inputs(&[]);
        let sim = simulate(&inp, 20.0, 0.05);
        let half = inp.actuators[0]
            .pull_from_ambient_s(inp.halves[0].n_n, 0.6)
            .unwrap();
        assert!((sim.snaps[0].0 - half).abs() < 1e-3, "{:?}", sim.snaps[0]);
        assert!(sim.transient_s.unwrap() > 0.0);
    }

    #[test]
    fn below_threshold_never_snaps() {
        let inp = inputs(&["supply.current_a=0.5"]);
        let sim = simulate(&inp, 30.0, 0.1);
        assert!(sim.snaps.is_empty());
        assert!(sim.steady_period_s.is_none());
        // The beam creeps toward the snap point but stays short of it.
        let w = sim.trace.last().unwrap().w_mm;
        assert!(w < -0.89 && w > -2.12, "{w}");
    }

    #[test]
    fn snap_duration_adds_to_the_period() {
        let base = simulate(
            &inputs(&["environment.cooling_time_constant_s=0.01"]),
            60.0,
            0.05,
        );
        let slow = simulate(
            &inputs(&[
                "environment.cooling_time_constant_s=0.01",
                "model.snap_duration_s=0.1",
            ]),
            60.0,
            0.05,
        );
        let d = slow.steady_period_s.unwrap() - base.steady_period_s.unwrap();
        assert!((d - 0.2).abs() < 0.01, "{d}");
    }

    #[test]
    fn the_trace_is_sampled_on_time_and_starts_cold_with_switch_one_closed() {
        let inp = inputs(&[]);
        let sim = simulate(&inp, 10.0, 0.05);
        // 200 steps per τ_c = 0.4315 s, finer than the 0.05 s samples.
        let tau_c = inp.actuators[0].tau_cool_s;
        assert!((sim.dt_s - tau_c / 200.0).abs() < 1e-15, "{}", sim.dt_s);
        assert_eq!(time_step_s(&inp, 0.001), 0.001);
        assert_eq!(step_count(&inp, 10.0, 0.05), (10.0 / sim.dt_s).ceil());
        assert_eq!(sim.trace.len(), 201);
        for (k, s) in sim.trace.iter().enumerate() {
            assert!((s.t_s - 0.05 * k as f64).abs() < sim.dt_s, "{k}: {}", s.t_s);
        }
        let s0 = sim.trace[0];
        assert_eq!((s0.theta_c, s0.closed), ([0.0, 0.0], [true, false]));
        assert!((s0.w_mm - inp.halves[0].w_rise_mm).abs() < 1e-12);
        // After switch 1's first snap switch 2 pulls, from the far side.
        let after = sim
            .trace
            .iter()
            .find(|s| s.t_s > sim.snaps[0].0 + 0.01)
            .unwrap();
        assert_eq!(after.closed, [false, true]);
        assert!(after.w_mm > 0.0, "{}", after.w_mm);
        assert!(after.theta_c[0] > after.theta_c[1]);
        assert_eq!(sim.snaps[0].1, 1);
        assert_eq!(sim.snaps[1].1, 2);
        assert!(sim.reason.is_none() && sim.stalled_at_s.is_none());
    }

    #[test]
    fn a_snap_opens_both_contacts_while_the_beam_crosses() {
        let inp = inputs(&["model.snap_duration_s=0.1"]);
        let sim = simulate(&inp, 6.0, 0.01);
        let t0 = sim.snaps[0].0;
        let during: Vec<&Sample> = sim
            .trace
            .iter()
            .filter(|s| s.t_s > t0 + 0.005 && s.t_s < t0 + 0.095)
            .collect();
        assert!(during.len() >= 8);
        // From switch 1's snap point straight across to switch 2's rise,
        // at a steady speed (to the integration step).
        let (from, to) = (inp.halves[0].w_snap_mm, -inp.halves[1].w_rise_mm);
        for s in during {
            assert_eq!(s.closed, [false, false]);
            let w = from + (to - from) * (s.t_s - t0) / 0.1;
            let step = (to - from) * sim.dt_s / 0.1;
            assert!((s.w_mm - w).abs() <= step, "{} s: {} vs {w}", s.t_s, s.w_mm);
        }
    }

    #[test]
    fn the_transient_ends_where_the_periods_settle() {
        let sim = simulate(&inputs(&[]), 60.0, 0.05);
        let steady = sim.steady_period_s.unwrap();
        let tail = &sim.periods_s[sim.periods_s.len() - 3..];
        assert!((steady - tail.iter().sum::<f64>() / 3.0).abs() < 1e-12);
        let ones: Vec<f64> = sim.snaps.iter().filter(|s| s.1 == 1).map(|s| s.0).collect();
        let from = ones
            .iter()
            .position(|&t| Some(t) == sim.transient_s)
            .unwrap();
        assert!(sim.periods_s[from..]
            .iter()
            .all(|p| (p - steady).abs() <= 0.01 * steady));
        assert_eq!(sim.first_period_s, Some(ones[1] - ones[0]));
        assert!(sim.oscillates && sim.reason.is_none());
        assert_eq!(sim.first_snap_s, Some(sim.snaps[0].0));
    }

    #[test]
    fn above_the_stall_current_both_contacts_close_and_stay() {
        // The reference stalls above 0.6427 A.
        let sim = simulate(&inputs(&["supply.current_a=0.7"]), 30.0, 0.05);
        assert_eq!(sim.reason, Some(Reason::Stall));
        assert!(!sim.oscillates && sim.steady_period_s.is_none());
        let at = sim.stalled_at_s.unwrap();
        assert!(sim
            .trace
            .iter()
            .filter(|s| s.t_s > at + 0.05)
            .all(|s| s.closed == [true, true]));
        // Switch 1 pulled first, from ambient, and the beam snapped once.
        assert_eq!(sim.snaps.len(), 1);
        assert!(at > sim.snaps[0].0);
        // Below the threshold: said once the actuator has settled short of
        // N (its heating rate times τ under 0.1 % of the temperature N
        // takes, from 8.6 s at 0.5 A), not while it is still heating.
        for (secs, said) in [(1.0, false), (8.25, false), (12.0, true), (30.0, true)] {
            let below = simulate(&inputs(&["supply.current_a=0.5"]), secs, 0.1);
            assert!(below.snaps.is_empty());
            let want = said.then_some(Reason::BelowThreshold);
            assert_eq!(below.reason, want, "{secs} s");
        }
        let one = switch_inputs(&["supply.current_a=0.5"]);
        assert_eq!(
            simulate(&one, 30.0, 0.1).reason,
            Some(Reason::BelowThreshold)
        );
    }

    #[test]
    fn a_stalled_beam_sits_where_the_net_pull_puts_it_as_both_heat() {
        // After the stall both actuators share the supply: each heats until
        // its share of the power balances its loss, and the beam sits at
        // the net pull of switch 2 (pulling when it stalled) against 1.
        let inp = inputs(&["supply.current_a=0.7"]);
        let sim = simulate(&inp, 40.0, 0.05);
        let at = sim.stalled_at_s.unwrap();
        let a = &inp.actuators;
        let end = sim.trace.last().unwrap();
        let p = crate::model::limits::powers_both_w(&inp, end.theta_c);
        for k in 0..2 {
            let loss = a[k].lambda_w_per_c * end.theta_c[k];
            assert!(
                (p[k] - loss).abs() < 1e-6 * loss,
                "{k}: {} W vs {loss} W",
                p[k]
            );
        }
        let h = &inp.halves[1];
        for s in sim.trace.iter().filter(|s| s.t_s > at + 0.05) {
            let net = (a[1].c_t_n_per_c * s.theta_c[1] - a[0].c_t_n_per_c * s.theta_c[0]) / h.n_n;
            let w = -(h.w_rise_mm + (h.w_snap_mm - h.w_rise_mm) * net.clamp(0.0, 1.0));
            assert!((s.w_mm - w).abs() < 1e-12, "{} s: {} vs {w}", s.t_s, s.w_mm);
        }
    }

    #[test]
    fn one_switch_opens_once_after_its_delay() {
        let inp = switch_inputs(&[]);
        let sim = simulate(&inp, 20.0, 0.05);
        let delay = crate::model::predict(&inp).delay_s.unwrap();
        assert_eq!(sim.snaps.len(), 1);
        assert!(
            (sim.snaps[0].0 - delay).abs() < 1e-3,
            "{:?} vs {delay}",
            sim.snaps
        );
        assert!(!sim.oscillates && sim.reason.is_none());
        // The trace stops there: its last sample is the one before.
        let last = sim.trace.last().unwrap().t_s;
        assert!(
            last <= sim.snaps[0].0 && last > sim.snaps[0].0 - 0.05 - sim.dt_s,
            "{last}"
        );
    }

    #[test]
    fn the_steady_period_is_the_last_three_and_the_transient_the_last_outlier() {
        // Snaps of switch 1 at these times: periods 5, 4.5, 4.3, 4.2, 4.21
        // and 4.2 s. Steady is the mean of the last three; 4.3 s is 2.3 %
        // off it, so the transient ends at the snap that starts the first
        // 4.2 s period.
        let ones = [0.0, 5.0, 9.5, 13.8, 18.0, 22.21, 26.41];
        let periods: Vec<f64> = ones.windows(2).map(|w| w[1] - w[0]).collect();
        let (steady, transient) = settle(&periods, &ones);
        let want = (4.2 + 4.21 + 4.2) / 3.0;
        assert!((steady.unwrap() - want).abs() < 1e-9);
        assert_eq!(transient, Some(13.8));
        // Three periods are too few to call it steady.
        assert_eq!(settle(&periods[..3], &ones[..4]), (None, None));
        // Four periods: steady is 4.33 s and the last (4.2 s) is 3 % off,
        // so nothing has settled before the last snap.
        assert_eq!(settle(&periods[..4], &ones[..5]).1, Some(18.0));
    }
}
