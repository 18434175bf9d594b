//! `cutfold simulate`: both actuators, the beam and the contacts in time.

use super::args::SimulateArgs;
use super::{load, print_json, verdict, write, Fail};
use cutfold::study::table;

/// Simulates, writes the trace and its plot, prints the periods found.
pub fn run(args: &SimulateArgs) -> Result<u8, Fail> {
    if !(args.duration.is_finite() && args.duration > 0.0 && args.duration <= 36_000.0) {
        return Err(Fail::input(format!(
            "--duration: expected 0 to 36000 s, found {}",
            args.duration
        )));
    }
    if !(args.sample.is_finite() && args.sample >= 1e-4 && args.sample <= args.duration) {
        return Err(Fail::input(format!(
            "--sample: expected 0.0001 s to the duration, found {}",
            args.sample
        )));
    }
    // The trace holds one row per sample: bound it before any work.
    let rows = args.duration / args.sample;
    if rows > cutfold::model::simulate::MAX_TRACE_ROWS as f64 {
        return Err(Fail::input(format!(
            "--duration {} with --sample {}: {rows:.0} trace rows, more than the {} allowed; sample less often",
            args.duration,
            args.sample,
            cutfold::model::simulate::MAX_TRACE_ROWS
        )));
    }
    let built = load(&args.design)?;
    let steps = cutfold::model::simulate::step_count(&built.inputs, args.duration, args.sample);
    if steps > cutfold::model::simulate::MAX_STEPS as f64 {
        return Err(Fail::input(format!(
            "--duration {}: this design's time constants need {steps:.3e} integration steps, more than the {:.0e} allowed; simulate a shorter time",
            args.duration,
            cutfold::model::simulate::MAX_STEPS as f64
        )));
    }
    let sim = cutfold::model::simulate::simulate(&built.inputs, args.duration, args.sample);
    let closed = built.prediction.t_osc_leftover_s;
    let stem = format!("{}.sim", built.design.design.name);
    write(
        &args.output,
        &format!("{stem}.csv"),
        table::trace_csv(&sim).as_bytes(),
    )?;
    write(
        &args.output,
        &format!("{stem}.svg"),
        cutfold::plot::trace_svg(&sim).as_bytes(),
    )?;
    let rel = match (sim.steady_period_s, closed) {
        (Some(s), Some(c)) => Some((s - c) / c),
        _ => None,
    };
    let reason = sim.reason.map(cutfold::model::Reason::code);
    if args.json {
        print_json(serde_json::json!({
            "design": built.design.design.name,
            "current_a": built.inputs.current_a,
            "oscillates": sim.oscillates,
            "limit": reason,
            "steady_period_s": sim.steady_period_s,
            "closed_form_period_s": closed,
            "relative_difference": rel,
            "eq2_period_s": built.prediction.t_osc_eq2_s,
            "first_snap_s": sim.first_snap_s,
            "first_period_s": sim.first_period_s,
            "transient_s": sim.transient_s,
            "stalled_at_s": sim.stalled_at_s,
            "snaps": sim.snaps.len(),
            "periods_s": sim.periods_s,
            "dt_s": sim.dt_s,
        }));
    } else {
        let s = |v: Option<f64>| v.map_or("none".to_string(), |t| format!("{t:.4} s"));
        println!("{} snaps in {} s", sim.snaps.len(), args.duration);
        if let Some(r) = reason {
            println!("  does not oscillate: {r}");
        }
        println!("  steady period (simulated): {}", s(sim.steady_period_s));
        println!("  closed form, leftover heat: {}", s(closed));
        println!(
            "  Eq. 2 (pulls from ambient): {}",
            s(built.prediction.t_osc_eq2_s)
        );
        println!(
            "  first snap {}; first period {}; settled after {}",
            s(sim.first_snap_s),
            s(sim.first_period_s),
            s(sim.transient_s)
        );
        if let Some(t) = sim.stalled_at_s {
            println!("  both contacts closed at {t:.4} s: stall");
        }
    }
    // A single switch works when it opens.
    let single_opened = built.inputs.switches == 1 && !sim.snaps.is_empty();
    Ok(verdict(sim.oscillates || single_opened))
}
