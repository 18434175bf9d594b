//! `cutfold check`: the design-rule check on its own.

use super::args::CheckArgs;
use super::{print_json, profile, sources, stock, verdict, Fail};
use cutfold::error::BuildError;
use cutfold::fab::drc::{self, Finding, Severity};
use cutfold::input::{self, Origins};

/// Prints every finding; exit 1 on any error.
pub fn run(args: &CheckArgs) -> Result<u8, Fail> {
    let prof = profile(&args.fab)?;
    let stock_mm = stock(args.stock.as_deref())?;
    let (source, frags) = sources(&args.design)?;
    let design = input::load_with(&source, &frags, &args.design.sets).map_err(Fail::input)?;
    let origins = Origins::new(&source, &frags, &args.design.sets).map_err(Fail::input)?;
    let findings: Vec<Finding> = match cutfold::build::build(&design) {
        Ok(built) => drc::check_built(&built, &prof, stock_mm).1,
        // Overlapping parts are a finding like any other.
        Err(BuildError::Overlap(o)) => vec![Finding::overlap(&o)],
        Err(e) => return Err(Fail::from_build(&origins, e)),
    };
    let errors = findings
        .iter()
        .filter(|f| f.severity == Severity::Error)
        .count();
    if args.json {
        print_json(
            serde_json::json!({"profile": prof.name, "errors": errors, "findings": findings}),
        );
    } else {
        for f in &findings {
            println!("{f}");
        }
        println!(
            "{}: {errors} error(s), {} warning(s) for the {} profile",
            design.design.name,
            findings.len() - errors,
            prof.name
        );
    }
    Ok(verdict(errors == 0))
}
