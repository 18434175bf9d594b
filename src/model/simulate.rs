//! Time-domain simulation of the oscillator under constant current: both
//! actuators' temperatures, the beam's two-state machine and the contacts.
//!
//! The pulling actuator (its contact closed) heats, `C_th dθ/dt = I²R − λθ`;
//! the released one cools, `C_th dθ/dt = −(C_th/τ_c) θ`. Temperatures are
//! integrated with classic fourth-order Runge–Kutta at a fixed step; a snap
//! happens when the pulling actuator's thermal force `c_T θ` reaches the
//! threshold N of its half (located within the step by linear
//! interpolation), then the beam spends `snap_duration_s` moving with both
//! contacts open. The beam centre is quasi-static between snaps: it moves
//! from `w_rise` toward `w_snap` in proportion to `c_T θ / N`.
//!
//! Independent of the closed forms on purpose (numerical integration, event
//! detection), so agreement between the two is a real check.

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
    /// First full period, s (from power-on to switch 1's second snap).
    pub first_period_s: Option<f64>,
    /// Time from power-on until periods stay within 1 % of steady, s.
    pub transient_s: Option<f64>,
    /// Integration step, s.
    pub dt_s: f64,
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
    let [a1, a2] = inp.actuators;
    let acts = [a1, a2];
    let n = [inp.halves[0].n_n, inp.halves[1].n_n];
    let i2 = inp.current_a * inp.current_a;
    let dt = time_step_s(inp, sample_dt_s);
    let deriv = |k: usize, theta: f64, heating: bool| {
        let a = &acts[k];
        if heating {
            (i2 * a.r_ohm - a.lambda_w_per_c * theta) / a.c_th_ws_per_c
        } else {
            -theta / a.tau_cool_s
        }
    };
    let rk4 = |k: usize, th: f64, heating: bool, h: f64| {
        let k1 = deriv(k, th, heating);
        let k2 = deriv(k, th + 0.5 * h * k1, heating);
        let k3 = deriv(k, th + 0.5 * h * k2, heating);
        let k4 = deriv(k, th + h * k3, heating);
        th + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    };
    let position = |pulling: usize, theta: f64| {
        let h = &inp.halves[pulling];
        let f = (acts[pulling].c_t_n_per_c * theta / h.n_n).clamp(0.0, 1.0);
        let w = h.w_rise_mm + (h.w_snap_mm - h.w_rise_mm) * f;
        if pulling == 0 {
            w
        } else {
            -w
        }
    };
    let two = inp.switches == 2;
    let mut theta = [0.0f64; 2];
    let mut pulling = 0usize;
    let mut snap_left = 0.0f64; // time left in a snap, s
    let mut t = 0.0f64;
    let mut next_sample = 0.0f64;
    let mut trace = Vec::new();
    let mut snaps = Vec::new();
    let steps = (duration_s / dt).ceil() as u64;
    let mut done = false;
    for _ in 0..=steps {
        let in_snap = snap_left > 0.0;
        if t >= next_sample - 1e-12 {
            let w = if in_snap {
                // Moving from the snap point to the other apex.
                let from = position(
                    pulling ^ 1,
                    inp.halves[pulling ^ 1].n_n / acts[pulling ^ 1].c_t_n_per_c,
                );
                let to = position(pulling, 0.0);
                let s = 1.0 - snap_left / inp.snap_duration_s.max(1e-12);
                from + (to - from) * s
            } else {
                position(pulling, theta[pulling])
            };
            trace.push(Sample {
                t_s: t,
                w_mm: w,
                theta_c: theta,
                closed: [!in_snap && pulling == 0, !in_snap && pulling == 1],
            });
            next_sample += sample_dt_s;
        }
        if t >= duration_s || done {
            break;
        }
        let heating = |k: usize| !in_snap && k == pulling;
        let new = [
            rk4(0, theta[0], heating(0), dt),
            rk4(1, theta[1], heating(1), dt),
        ];
        if !in_snap {
            let th_star = n[pulling] / acts[pulling].c_t_n_per_c;
            if new[pulling] >= th_star {
                // Linear interpolation of the crossing inside the step.
                let frac =
                    ((th_star - theta[pulling]) / (new[pulling] - theta[pulling])).clamp(0.0, 1.0);
                let t_snap = t + frac * dt;
                snaps.push((t_snap, pulling as u8 + 1));
                if !two {
                    // A single switch opens once and stays open.
                    done = true;
                }
                // Finish the step: the remainder with both contacts as
                // after the snap.
                let rest = dt * (1.0 - frac);
                let mut th = [0.0; 2];
                for (k, v) in th.iter_mut().enumerate() {
                    *v = rk4(k, theta[k], k == pulling, frac * dt);
                }
                let old = pulling;
                if two {
                    pulling ^= 1;
                }
                snap_left = inp.snap_duration_s;
                let heat_after = |k: usize| snap_left <= 0.0 && two && k == pulling;
                for (k, v) in th.iter_mut().enumerate() {
                    *v = rk4(k, *v, heat_after(k) && k != old, rest);
                }
                snap_left = (snap_left - rest).max(0.0);
                theta = th;
                t += dt;
                continue;
            }
        } else {
            snap_left = (snap_left - dt).max(0.0);
        }
        theta = new;
        t += dt;
    }
    let ones: Vec<f64> = snaps.iter().filter(|s| s.1 == 1).map(|s| s.0).collect();
    let periods: Vec<f64> = ones.windows(2).map(|w| w[1] - w[0]).collect();
    let first_period = ones.get(1).copied();
    let (steady, transient) = settle(&periods, &ones);
    Simulation {
        trace,
        snaps,
        periods_s: periods,
        steady_period_s: steady,
        first_period_s: first_period,
        transient_s: transient,
        dt_s: dt,
    }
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
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        build(&load(&Source::reference(), &sets).unwrap())
            .unwrap()
            .inputs
    }

    #[test]
    fn steady_period_agrees_with_the_leftover_closed_form() {
        for i in ["0.56", "0.60", "0.63"] {
            let inp = inputs(&[&format!("supply.current_a={i}")]);
            let sim = simulate(&inp, 80.0, 0.05);
            let p = crate::model::predict(&inp);
            let closed = p.t_osc_leftover_s.unwrap();
            let steady = sim.steady_period_s.unwrap();
            assert!(
                (steady - closed).abs() < 0.01 * closed,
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
}
