//! `cutfold sweep`: one or two parameters over a grid, streamed to disk.

use super::args::SweepArgs;
use super::{exit, print_json, study, Fail};
use cutfold::study::table::{write_sweep, SweepFormat};
use cutfold::study::Vary;

/// Sweeps, writes the requested tables and plot as the rows come, and
/// prints the oscillating range.
pub fn run(args: &SweepArgs) -> Result<u8, Fail> {
    if args.vary.len() > 2 {
        return Err(Fail::input("--vary: at most two (a 2-D grid)"));
    }
    let vary: Vec<Vary> = args
        .vary
        .iter()
        .map(|v| Vary::parse(v).map_err(Fail::input))
        .collect::<Result<_, _>>()?;
    let formats: Vec<SweepFormat> = args
        .format
        .iter()
        .map(|f| {
            SweepFormat::parse(f).ok_or_else(|| {
                Fail::input(format!("--format: expected csv, json or svg, found {f:?}"))
            })
        })
        .collect::<Result<_, _>>()?;
    let (given, st) = study(&args.design)?;
    let origins = given.origins();
    let total = cutfold::study::sweep_points(&vary).map_err(|e| Fail::from_error(&origins, e))?;
    let bar = indicatif::ProgressBar::new(total as u64);
    if total < 20_000 {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let stem = format!("{}.sweep", st.design.design.name);
    let summary = write_sweep(
        &st,
        &vary,
        &args.output,
        &stem,
        &formats,
        &|n| bar.set_position(n as u64),
        &cutfold::plot::sweep_svg,
    )
    .map_err(|e| Fail::from_error(&origins, e))?;
    bar.finish_and_clear();
    for f in &summary.files {
        eprintln!("wrote {}", f.display());
    }
    if args.json {
        print_json(serde_json::json!({
            "design": st.design.design.name,
            "vary": vary.iter().map(|v| &v.key).collect::<Vec<_>>(),
            "points": summary.points,
            "oscillating_points": summary.oscillating,
            "oscillating_range": summary.oscillating_range.map(|(lo, hi)| [lo, hi]),
            "files": summary.files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
        }));
    } else {
        println!(
            "{} points, {} oscillate",
            summary.points, summary.oscillating
        );
        if let (1, Some((lo, hi))) = (vary.len(), summary.oscillating_range) {
            println!("  oscillates for {} from {lo} to {hi}", vary[0].key);
        }
    }
    Ok(exit::OK)
}
