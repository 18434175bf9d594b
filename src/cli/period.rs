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
        print_json(serde_json::json!({
            "design": r["design"],
            "period": r["period"],
            "tolerance": r["tolerance"],
            "model_inputs": r["model_inputs"],
            "folded": r["folded"],
        }));
    } else {
        println!(
            "{}: {}",
            built.design.design.name,
            text::verdict(&built.inputs, p, "  - ")
        );
        print!("{}", text::constants(&built.inputs, p));
    }
    Ok(verdict(p.works()))
}
