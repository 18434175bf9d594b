//! `cutfold solve`: the value of a key that gives a target period.

use super::args::SolveArgs;
use super::{print_json, study, verdict, Fail};

/// Solves; exit 1 when no value in the range gives the period.
pub fn run(args: &SolveArgs) -> Result<u8, Fail> {
    if !(args.period.is_finite() && args.period > 0.0) {
        return Err(Fail::input(format!(
            "--period: expected a positive number of seconds, found {}",
            args.period
        )));
    }
    let (origins, st) = study(&args.design)?;
    let origins = origins.origins();
    let (lo, hi) = match &args.range {
        Some(r) => {
            let bad = || Fail::input(format!("--range {r}: expected LO:HI with LO < HI"));
            let (a, b) = r.split_once(':').ok_or_else(bad)?;
            let (a, b): (f64, f64) = (
                a.trim().parse().map_err(|_| bad())?,
                b.trim().parse().map_err(|_| bad())?,
            );
            if !(a.is_finite() && b.is_finite() && a < b) {
                return Err(bad());
            }
            (a, b)
        }
        None => st
            .default_range(&args.key)
            .map_err(|e| Fail::from_error(&origins, e))?,
    };
    let sol = st
        .solve(&args.key, args.period, lo, hi, 400)
        .map_err(|e| Fail::from_error(&origins, e))?;
    if args.json {
        print_json(serde_json::to_value(&sol).unwrap_or_default());
    } else if sol.values.is_empty() {
        println!("{}", sol.explain().unwrap_or_default());
    } else {
        for v in &sol.values {
            println!("{} = {v:.6} gives T_osc = {:.3} s", args.key, args.period);
        }
    }
    Ok(verdict(!sol.values.is_empty()))
}
