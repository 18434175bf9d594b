//! `cutfold build`: the cutter files, the report, the preview, the folded
//! shape and the build sheet.

use super::args::BuildArgs;
use super::{exit, load, print_json, profile, stock, Fail};
use cutfold::export;
use cutfold::model::text;

/// Builds, checks and writes every requested file.
pub fn run(args: &BuildArgs) -> Result<u8, Fail> {
    export::write::check_folder(&args.output).map_err(Fail::output)?;
    let prof = profile(&args.fab)?;
    let stock_mm = stock(args.stock.as_deref())?;
    let built = load(&args.design)?;
    let (plan, findings) =
        cutfold::fab::drc::gate(&built, &prof, stock_mm).map_err(Fail::design)?;
    let opts = export::Options {
        profile: prof,
        preview: false,
        dxf_version: args.dxf_version,
        dxf_curves: args.dxf_curves,
        formats: args.format.clone(),
    };
    let files = export::render(&built, &plan, &findings, &opts).map_err(Fail::design)?;
    // One set of files, written under a lock on the folder, manifest last.
    let out = export::OutputDir::open(&args.output).map_err(Fail::output)?;
    out.write_set(&built.design.design.name, &files, |p| {
        eprintln!("wrote {}", p.display());
    })
    .map_err(Fail::output)?;
    let p = &built.prediction;
    if args.json {
        print_json(serde_json::json!({
            "design": built.design.design.name,
            "files": files.iter().map(|(n, _)| args.output.join(n).display().to_string()).collect::<Vec<_>>(),
            "verdict": text::headline(&built.inputs, p),
            "period": export::json::report(&built)["period"],
            "findings": findings,
        }));
    } else {
        println!(
            "{}: {}",
            built.design.design.name,
            text::verdict(&built.inputs, p, "  - ")
        );
        for w in &p.warnings {
            println!("  note: {w}");
        }
        for f in &findings {
            println!("  {f}");
        }
    }
    Ok(exit::OK)
}
