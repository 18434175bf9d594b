//! `cutfold period`: the prediction and the constants it used.

use super::args::PeriodArgs;
use super::{load, print_json, verdict, Fail};
use cutfold::model::text;

/// Prints the prediction; exit 1 when the design will not oscillate.
pub fn run(args: &PeriodArgs) -> Result<u8, Fail> {
    let built = load(&args.design)?;
    let p = &built.prediction;
    if args.json {
        let r = cutfold::export::json::report(&built);
        let mut v = serde_json::json!({
            "design": r["design"],
            "period": r["period"],
            "tolerance": r["tolerance"],
            "model_inputs": r["model_inputs"],
            "folded": r["folded"],
        });
        if !r["oscillators"].is_null() {
            v["oscillators"] = r["oscillators"].clone();
        }
        print_json(v);
    } else if built.oscillators.len() > 1 {
        // A design of several devices: each oscillator by its part.
        for o in &built.oscillators {
            println!(
                "{} {}: {}",
                built.design.design.name,
                o.prefix.trim_end_matches('.'),
                text::verdict(&o.inputs, &o.prediction, "  - ")
            );
            print!("{}", text::constants(&o.inputs, &o.prediction));
        }
    } else {
        println!(
            "{}: {}",
            built.design.design.name,
            text::verdict(&built.inputs, p, "  - ")
        );
        print!("{}", text::constants(&built.inputs, p));
    }
    let all_work = p.works() && built.oscillators.iter().all(|o| o.prediction.works());
    Ok(verdict(all_work))
}
