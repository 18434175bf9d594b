//! `cutfold tolerance`: the period band and the sensitivities.

use super::args::PeriodArgs;
use super::{exit, load, print_json, Fail};
use cutfold::model::{text, tolerance};

/// Prints the band from the declared tolerances and the ranked
/// sensitivities.
pub fn run(args: &PeriodArgs) -> Result<u8, Fail> {
    let built = load(&args.design)?;
    let t = &built.tolerance;
    if args.json {
        print_json(serde_json::to_value(t).unwrap_or_default());
    } else {
        println!(
            "{}: {}",
            built.design.design.name,
            text::verdict(&built.inputs, &built.prediction, "  - ")
        );
        print!("{}", tolerance::report_text(t));
    }
    Ok(exit::OK)
}
