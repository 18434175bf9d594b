//! `cutfold sweep`: one or two parameters over a grid.

use super::args::SweepArgs;
use super::{exit, print_json, study, write, Fail};
use cutfold::study::table;
use cutfold::study::{sweep, Row, Vary};

/// Sweeps, writes CSV, JSON and the plot, and prints the oscillating range.
pub fn run(args: &SweepArgs) -> Result<u8, Fail> {
    if args.vary.len() > 2 {
        return Err(Fail::input("--vary: at most two (a 2-D grid)"));
    }
    let vary: Vec<Vary> = args
        .vary
        .iter()
        .map(|v| Vary::parse(v).map_err(Fail::input))
        .collect::<Result<_, _>>()?;
    let (origins, st) = study(&args.design)?;
    let total =
        cutfold::study::sweep_points(&vary).map_err(|e| Fail::from_error(&origins.origins(), e))?;
    let bar = indicatif::ProgressBar::new(total as u64);
    if total < 20_000 {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let rows = sweep(&st, &vary, &|n| bar.set_position(n as u64))
        .map_err(|e| Fail::from_error(&origins.origins(), e))?;
    bar.finish_and_clear();
    let stem = format!("{}.sweep", st.design.design.name);
    write(
        &args.output,
        &format!("{stem}.csv"),
        table::csv(&vary, &rows).as_bytes(),
    )?;
    write(
        &args.output,
        &format!("{stem}.json"),
        table::json(&vary, &rows).as_bytes(),
    )?;
    write(
        &args.output,
        &format!("{stem}.svg"),
        cutfold::plot::sweep_svg(&vary, &rows).as_bytes(),
    )?;
    let osc: Vec<&Row> = rows.iter().filter(|r| r.oscillates).collect();
    let range = (vary.len() == 1 && !osc.is_empty()).then(|| {
        let lo = osc.first().map(|r| r.values[0]).unwrap_or_default();
        let hi = osc.last().map(|r| r.values[0]).unwrap_or_default();
        (lo, hi)
    });
    let files: Vec<String> = ["csv", "json", "svg"]
        .iter()
        .map(|e| {
            args.output
                .join(format!("{stem}.{e}"))
                .display()
                .to_string()
        })
        .collect();
    if args.json {
        print_json(serde_json::json!({
            "design": st.design.design.name,
            "vary": vary.iter().map(|v| &v.key).collect::<Vec<_>>(),
            "points": rows.len(),
            "oscillating_points": osc.len(),
            "oscillating_range": range.map(|(lo, hi)| [lo, hi]),
            "files": files,
        }));
    } else {
        println!("{} points, {} oscillate", rows.len(), osc.len());
        if let Some((lo, hi)) = range {
            println!("  oscillates for {} from {lo} to {hi}", vary[0].key);
        }
    }
    Ok(exit::OK)
}
