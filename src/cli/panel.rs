//! `cutfold panel`: copies of designs on stock sheets.

use super::args::{DesignArgs, PanelArgs};
use super::{exit, load, profile, stock, write, Fail};
use cutfold::panel::{Nest, PanelFormat, PanelOptions};

/// Places, plans and writes the sheets and panel.json; removes the sheets
/// of an earlier, larger panel.
pub fn run(args: &PanelArgs) -> Result<u8, Fail> {
    let prof = profile(&args.fab)?;
    let stock_mm = stock(Some(&args.stock))?.unwrap_or((300.0, 300.0));
    if args.copies == 0 || args.copies > 10_000 {
        return Err(Fail::input(format!(
            "--copies: expected 1 to 10000, found {}",
            args.copies
        )));
    }
    if !(args.clearance_mm.is_finite() && (0.0..=100.0).contains(&args.clearance_mm)) {
        return Err(Fail::input(format!(
            "--clearance-mm: expected 0 to 100 mm, found {}",
            args.clearance_mm
        )));
    }
    let nest = Nest::parse(&args.nest).ok_or_else(|| {
        Fail::input(format!(
            "--nest: expected shape or rect, found {:?}",
            args.nest
        ))
    })?;
    let formats: Vec<PanelFormat> = args
        .format
        .iter()
        .map(|f| {
            PanelFormat::parse(f)
                .ok_or_else(|| Fail::input(format!("--format: expected svg or dxf, found {f:?}")))
        })
        .collect::<Result<_, _>>()?;
    let templates: Vec<Option<String>> = if args.templates.is_empty() {
        vec![None]
    } else {
        args.templates.iter().cloned().map(Some).collect()
    };
    let total_copies = templates.len() * args.copies;
    if total_copies > cutfold::panel::MAX_COPIES {
        return Err(Fail::input(format!(
            "--copies {} of {} templates: {total_copies} copies, more than the {} a panel may hold",
            args.copies,
            templates.len(),
            cutfold::panel::MAX_COPIES
        )));
    }
    let mut sheets = Vec::new();
    for t in templates {
        let built = load(&DesignArgs {
            template: t,
            sets: args.sets.clone(),
            constants: args.constants.clone(),
        })?;
        sheets.push(built.sheet);
    }
    let opts = PanelOptions {
        copies: args.copies,
        stock_mm,
        clearance_mm: args.clearance_mm,
        nest,
        profile: prof,
        formats,
        dxf_version: args.dxf_version,
    };
    let out = cutfold::panel::render(&sheets, &opts).map_err(Fail::design)?;
    for (name, bytes) in &out.files {
        write(&args.output, name, bytes)?;
    }
    for stale in cutfold::panel::stale_files(&args.output, out.report.stocks) {
        std::fs::remove_file(&stale)
            .map_err(|e| Fail::design(format!("{}: cannot remove: {e}", stale.display())))?;
        eprintln!(
            "removed {} (from an earlier, larger panel)",
            stale.display()
        );
    }
    let r = &out.report;
    if args.json {
        if let Some((_, bytes)) = out.files.last() {
            print!("{}", String::from_utf8_lossy(bytes));
        }
    } else {
        println!(
            "{} copies on {} stock sheet(s) of {} × {} mm (area bound {}), utilisation {:.1} %, cut {:.0} mm, travel {:.0} mm (lower bound {:.0} mm), {} pierces, about {:.0} s",
            r.copies,
            r.stocks,
            stock_mm.0,
            stock_mm.1,
            r.area_bound_stocks,
            r.utilisation * 100.0,
            r.job.cut_length_mm,
            r.job.travel_length_mm,
            r.job.travel_lower_bound_mm,
            r.job.pierces,
            r.job.job_time_s
        );
    }
    Ok(exit::OK)
}
